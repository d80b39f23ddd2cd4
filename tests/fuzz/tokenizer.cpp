// Fuzz target: a Hugging Face tokenizer.json (model::BpeTokenizer::from_json_text, what
// load_tokenizer runs on the file's text), then one encode/decode round through the loaded
// vocabulary, as the chat template does with every prompt.
#include "model/tokenizer_bpe.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  const std::string text = socnav::fuzz::as_text(data, size);
  socnav::fuzz::expect_input_error([&] {
    auto tok = socnav::model::BpeTokenizer::from_json_text(text, "fuzz/tokenizer.json");
    std::vector<int> ids = tok->encode("What should the robot do? <|endoftext|> Turn left, slowly.");
    std::string back = tok->decode(ids, false);
    if (!socnav::is_valid_utf8(back)) throw std::logic_error("decode gave invalid UTF-8");
    std::vector<int> some;
    for (int id = -2; id < 300 && static_cast<size_t>(id + 2) <= tok->vocab_size() + 2; ++id)
      some.push_back(id);
    if (!socnav::is_valid_utf8(tok->decode(some, true)))
      throw std::logic_error("decode gave invalid UTF-8");
  });
  return 0;
}
