#pragma once
// Conversation templates: a dialog (questions, answers) -> the prompt text the model was trained
// on, and its token ids with training labels.
//
//   phi    (TinyLLaVA "phi", the E-SocialNav model; shared/reference/esocialnav.md):
//          "<system> USER: <image>\n<q1> ASSISTANT: <a1><|endoftext|>USER: <q2> ASSISTANT:"
//   llama  (TinyLLaVA "llama", TinyLlama): the same with "</s>" as end of answer
//   zephyr (Hugging Face H4 / TinyLlama-Chat / StableLM-2-Zephyr style):
//          "<|system|>\n<system><eos>\n<|user|>\n<q1><eos>\n<|assistant|>\n<a1><eos>\n<|user|>\n..."
//          ending in "<|assistant|>\n" for generation; eos "</s>" (TinyLlama) or
//          "<|endoftext|>" (StableLM) — see zephyr_template().
// As in TinyLLaVA, "<image>" is removed from any question that has it and put back at its front
// as "<image>\n". The prompt for generation ends where the answer would begin ("ASSISTANT:").
// Torch-free.
#include <string>
#include <vector>

namespace socnav::model {

class Tokenizer;

constexpr const char* kImagePlaceholder = "<image>";
constexpr int kDefaultImageTokenIndex = -200;  // TinyLLaVA's IMAGE_TOKEN_INDEX
constexpr int kIgnoreLabel = -100;

// LLaVA's system text, and the task prompt E-SocialNav's compiled data put before the first
// question (both verbatim from the reference).
extern const char* const kLlavaSystemPrompt;
extern const char* const kSocialNavTaskPrompt;

struct ChatTemplate {
  enum class Style { kVicuna, kZephyr };
  std::string name;
  Style style = Style::kVicuna;
  std::string system;  // default system text ("" = none)
  std::string eos;     // end of an answer
};

// "phi", "llama", "zephyr"; throws std::invalid_argument listing the known names.
ChatTemplate chat_template(const std::string& name);
ChatTemplate zephyr_template(const std::string& eos);
std::vector<std::string> chat_template_names();

struct ChatTurn {
  std::string question;
  std::string answer;
  bool answered = true;  // false: the turn to generate (must be the last)
};

struct PromptOptions {
  bool task_system_prompt = false;  // prepend kSocialNavTaskPrompt + " " to the first question
  bool use_default_system = true;   // the template's system text...
  std::string system;               // ...or this one when use_default_system is false
};

// A prompt cut into pieces: answers (with their eos) are `trainable`, the rest is context.
struct PromptSegment {
  std::string text;
  bool trainable = false;
};

std::vector<PromptSegment> render_segments(const ChatTemplate& tmpl,
                                           const std::vector<ChatTurn>& dialog,
                                           const PromptOptions& options = {});
// The segments joined: the exact prompt string.
std::string render_prompt(const ChatTemplate& tmpl, const std::vector<ChatTurn>& dialog,
                          const PromptOptions& options = {});
// A one-question prompt for generation, the image first: render_prompt of
// {{"<image>\n" + question, "", false}}.
std::string render_question(const ChatTemplate& tmpl, const std::string& question,
                            bool with_image = true, const PromptOptions& options = {});

// Text split at "<image>": pieces.size() == placeholders + 1.
std::vector<std::string> split_at_image(const std::string& prompt);

struct TokenizedPrompt {
  std::vector<int> ids;     // image_token_index where each "<image>" was
  std::vector<int> labels;  // same length; kIgnoreLabel except answer tokens (their own id)
  int image_count = 0;
};

// Tokenises like TinyLLaVA's tokenizer_image_token: each piece between placeholders is encoded
// on its own and joined with image_token_index; a BOS id goes first when the tokenizer wants
// one (SentencePiece / Llama: yes; byte-level BPE / GPT-2 family: no). Segments are encoded one
// by one, so labels mark exactly the answer tokens.
TokenizedPrompt tokenize_segments(const Tokenizer& tokenizer,
                                  const std::vector<PromptSegment>& segments,
                                  int image_token_index = kDefaultImageTokenIndex);
TokenizedPrompt tokenize_prompt(const Tokenizer& tokenizer, const std::string& prompt,
                                int image_token_index = kDefaultImageTokenIndex);

}  // namespace socnav::model
