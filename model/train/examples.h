#pragma once
// Reading an exported dataset folder (sft.json, dpo.json, test.json; formats in docs/dataset.md)
// and turning conversations into token ids with labels through the model library's "phi"
// conversation template (model/chat_template.h, TinyLLaVA's, as the reference gives it):
//
//   SYSTEM USER: <image>\nQ1 ASSISTANT: A1<|endoftext|>USER: Q2 ASSISTANT: A2<|endoftext|>...
//
// Labels are -100 everywhere except on the assistant answers and their end-of-text token (loss
// on assistant tokens only). "<image>" becomes the model's image placeholder id. Torch-free.
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "model/tokenizer.h"

namespace socnav::model::train {

inline constexpr const char* kImageTag = "<image>";

struct QaTurn {
  std::string question;  // may start with "<image>\n"
  std::string answer;
};

struct DialogSample {
  std::string id;
  std::string image;     // path relative to the dataset folder
  std::vector<QaTurn> turns;
  // The observation sentences the first question opens with (after "<image>\n"), when the
  // dataset was exported with --observation; single-question prompts need them too.
  std::string observation;
};

struct PreferenceSample {
  std::string id;
  std::string image;
  std::string question;  // with "<image>\n"
  std::string chosen, rejected;
};

// Throw InputError naming the file and the entry for anything not in the expected format.
std::vector<DialogSample> read_conversations(const std::string& path);   // sft.json / test.json
std::vector<PreferenceSample> read_preferences(const std::string& path); // dpo.json (one per turn)

struct EncodedText {
  std::vector<int> ids;     // image placeholder = image_token_id
  std::vector<int> labels;  // same length, -100 where no loss
  std::vector<float> weights;  // empty, or same length: per-token loss weights (training)
};

// The training text of a dialog (answers labelled). `task_prompt` prepends the ESocialNav task
// prompt to the first question, as its compiled files do.
EncodedText encode_dialog(const Tokenizer& tok, const std::vector<QaTurn>& turns, int image_token_id,
                          bool task_prompt);
// True for E-SocialNav's action question ("What should the robot do?"), with or without a prefix.
bool is_action_question(const std::string& question);
// Per-token loss weights (same length as `encoded`, the encoding of `turns`): `weight` on the
// answer tokens of the action question's turn, 1 everywhere else. A turn's tokens are found by
// encoding the dialog up to it (the template tokenises turn by turn, so every prefix dialog is a
// prefix of the ids).
std::vector<float> action_answer_weights(const Tokenizer& tok, const std::vector<QaTurn>& turns,
                                         const EncodedText& encoded, int image_token_id, bool task_prompt,
                                         double weight);
// How often each action answer's single-turn example is seen: round((n_max / n)^power), at
// most 8, where n counts the dialogs whose action question has that answer and n_max is the
// commonest answer's count. Empty when power is 0 (every example once).
std::map<std::string, int> rare_action_repeats(const std::vector<DialogSample>& dialogs, double power);
// The inference prompt for one question (ends in "ASSISTANT:"), image placeholder included when
// the question has "<image>".
std::vector<int> encode_prompt(const Tokenizer& tok, const std::string& question, int image_token_id,
                               bool task_prompt);

// Every text of a dataset folder's train split, formatted as dialogs without the image tag:
// the corpus of the tokenizer and the stage-0 language model.
std::vector<std::string> corpus_lines(const std::vector<DialogSample>& dialogs,
                                      const std::vector<PreferenceSample>& preferences, bool task_prompt);

}  // namespace socnav::model::train
