// Tokenizers: GPT-2 facts derivable without its vocabulary (byte map, pre-tokenisation splits, the
// ids of the first merges), a tiny tokenizer.json whose merges we know, broken files, SentencePiece
// through a model trained here, and our own BPE trainer.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "model/tokenizer.h"
#include "model/tokenizer_bpe.h"
#include "model/tokenizer_sentencepiece.h"
#include "model/tokenizer_trainer.h"
#include "common/input_error.h"
#include "tests/model_io/scratch_dir_test.h"

namespace socnav::model {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using Ids = std::vector<int>;
using Strings = std::vector<std::string>;

class TokenizerTest : public ScratchDirTest {};

// GPT-2's vocabulary begins with the 256 byte symbols in the order of its bytes_to_unicode()
// list (printable bytes first), and merge rank r has id 256 + r (256 + 50000 merges = 50256 =
// <|endoftext|>). Returns that ordering: gpt2_byte_ids()[byte] = id.
std::array<int, 256> gpt2_byte_ids() {
  std::array<int, 256> ids{};
  int next = 0;
  for (int b = 0; b < 256; ++b)
    if ((b >= '!' && b <= '~') || (b >= 0xA1 && b <= 0xAC) || (b >= 0xAE && b <= 0xFF)) ids[b] = next++;
  for (int b = 0; b < 256; ++b)
    if (!((b >= '!' && b <= '~') || (b >= 0xA1 && b <= 0xAC) || (b >= 0xAE && b <= 0xFF))) ids[b] = next++;
  return ids;
}

// A tokenizer.json with GPT-2's byte ids and the given merges (ids 256.. in order) and added
// tokens after them.
Json tokenizer_json(const std::vector<std::pair<std::string, std::string>>& merges,
                    const Json& added = Json::array(), bool merges_as_arrays = false) {
  Json vocab = Json::object();
  auto ids = gpt2_byte_ids();
  std::vector<std::string> by_id(256);
  for (int b = 0; b < 256; ++b) by_id[ids[b]] = byte_to_unicode()[b];
  for (int i = 0; i < 256; ++i) vocab[by_id[i]] = i;
  Json merge_list = Json::array();
  int next = 256;
  for (const auto& [l, r] : merges) {
    if (!vocab.contains(l + r)) vocab[l + r] = next++;
    merge_list.push_back(merges_as_arrays ? Json::array({l, r}) : Json(l + " " + r));
  }
  Json j = {{"version", "1.0"},
            {"added_tokens", added},
            {"normalizer", nullptr},
            {"pre_tokenizer", {{"type", "ByteLevel"}, {"add_prefix_space", false}, {"trim_offsets", true}, {"use_regex", true}}},
            {"post_processor", {{"type", "ByteLevel"}}},
            {"decoder", {{"type", "ByteLevel"}}},
            {"model", {{"type", "BPE"}, {"dropout", nullptr}, {"unk_token", nullptr}, {"vocab", vocab}, {"merges", merge_list}}}};
  return j;
}

Json added_token(int id, const std::string& content, bool special, bool lstrip = false,
                 bool rstrip = false, bool single_word = false) {
  return {{"id", id}, {"content", content}, {"single_word", single_word}, {"lstrip", lstrip},
          {"rstrip", rstrip}, {"normalized", !special}, {"special", special}};
}

// The first seven merges of GPT-2's merges.txt.
const std::vector<std::pair<std::string, std::string>> kGpt2FirstMerges = {
    {"Ġ", "t"}, {"Ġ", "a"}, {"h", "e"}, {"i", "n"}, {"r", "e"}, {"o", "n"}, {"Ġt", "he"}};

TEST(ByteLevel, ByteToUnicodeIsTheGpt2Map) {
  const auto& m = byte_to_unicode();
  EXPECT_EQ(m[' '], "Ġ");    // U+0120
  EXPECT_EQ(m['\n'], "Ċ");   // U+010A
  EXPECT_EQ(m['\t'], "ĉ");   // U+0109
  EXPECT_EQ(m[0x00], "Ā");   // U+0100: the first non-printable byte
  EXPECT_EQ(m[0x7F], "ġ");   // U+0121: DEL follows space
  EXPECT_EQ(m[0xAD], "Ń");   // U+0143: soft hyphen, the last of the 68 remapped bytes
  EXPECT_EQ(m['A'], "A");
  EXPECT_EQ(m[0xE9], "é");   // printable Latin-1 maps to itself
  std::set<std::string> distinct(m.begin(), m.end());
  EXPECT_EQ(distinct.size(), 256u);
  EXPECT_EQ(bytes_to_unicode_string(" the\n"), "ĠtheĊ");
}

TEST(ByteLevel, Gpt2PreTokenisationSplits) {
  // Expected splits reasoned from the pattern (and cross-checked once against Python's `regex`
  // module running GPT-2's encoder.py pattern; see docs/model-io.md).
  const std::vector<std::pair<std::string, Strings>> cases = {
      {"Hello world", {"Hello", " world"}},
      {"Hello, world!", {"Hello", ",", " world", "!"}},
      {"I'm here", {"I", "'m", " here"}},
      {"don't you've we'll he'd they're it's", {"don", "'t", " you", "'ve", " we", "'ll", " he", "'d", " they", "'re", " it", "'s"}},
      {"IT'S", {"IT", "'", "S"}},  // contractions are case-sensitive
      {"hello  world", {"hello", " ", " world"}},  // \s+(?!\S) leaves the last space to the word
      {"  hello", {" ", " hello"}},
      {"trailing   ", {"trailing", "   "}},
      {"a\n\nb", {"a", "\n", "\n", "b"}},
      {"a\n\n b", {"a", "\n\n", " b"}},
      {"tab\there", {"tab", "\t", "here"}},
      {"123 4567 89a", {"123", " 4567", " 89", "a"}},
      {"x=1.5;", {"x", "=", "1", ".", "5", ";"}},
      {"$$$ ...", {"$$$", " ..."}},
      {"café naïve Ærø", {"café", " naïve", " Ærø"}},
      {"日本語 text", {"日本語", " text"}},
      {"ok 😀!", {"ok", " 😀!"}},
      {"The robot should stop, wait for clear path.",
       {"The", " robot", " should", " stop", ",", " wait", " for", " clear", " path", "."}},
      {"", {}},
  };
  for (const auto& [text, expected] : cases) EXPECT_EQ(gpt2_pre_tokenize(text), expected) << text;
}

TEST_F(TokenizerTest, Gpt2FirstMergesGiveTheReferenceIds) {
  auto t = BpeTokenizer::from_json_text(
      tokenizer_json(kGpt2FirstMerges, Json::array({added_token(50256, "<|endoftext|>", true)})).dump(), "gpt2-head");
  // Facts of the real GPT-2 tokenizer that these merges already determine.
  EXPECT_EQ(t->encode(" "), Ids({220}));
  EXPECT_EQ(t->encode("\n"), Ids({198}));
  EXPECT_EQ(t->encode("!"), Ids({0}));
  EXPECT_EQ(t->encode(" the"), Ids({262}));
  EXPECT_EQ(t->encode(" a"), Ids({257}));
  EXPECT_EQ(t->encode(" t"), Ids({256}));
  EXPECT_EQ(t->encode("<|endoftext|>"), Ids({50256}));
  EXPECT_EQ(t->token_id("Ġthe"), 262);
  // With only these merges "There" stays in pieces: T, he, re.
  EXPECT_EQ(t->encode_tokens("There"), Strings({"T", "he", "re"}));
  EXPECT_EQ(t->encode_tokens(" the theatre"), Strings({"Ġthe", "Ġthe", "a", "t", "re"}));
  EXPECT_EQ(t->decode(t->encode(" the theatre\n")), " the theatre\n");
  EXPECT_EQ(t->vocab_size(), 50257u);
}

class TinyBpe : public TokenizerTest {
 protected:
  void SetUp() override {
    TokenizerTest::SetUp();
    merges_ = {{"h", "e"}, {"l", "l"}, {"he", "ll"}, {"hell", "o"}, {"Ġ", "w"}, {"o", "r"},
               {"Ġw", "or"}, {"Ġwor", "l"}, {"Ġworl", "d"}, {"b", "c"}, {"a", "b"}};
    // ids: 256 he, 257 ll, 258 hell, 259 hello, 260 Ġw, 261 or, 262 Ġwor, 263 Ġworl, 264 Ġworld,
    // 265 bc, 266 ab; added: 270 <|endoftext|>, 271 four spaces, 272 <mask>, 273 xy.
    added_ = Json::array({added_token(270, "<|endoftext|>", true), added_token(271, "    ", false),
                          added_token(272, "<mask>", true, /*lstrip=*/true),
                          added_token(273, "xy", false, false, false, /*single_word=*/true)});
    path_ = write("tokenizer.json", tokenizer_json(merges_, added_).dump(1));
    tok_ = load_tokenizer(path_);
  }
  std::vector<std::pair<std::string, std::string>> merges_;
  Json added_;
  std::string path_;
  std::unique_ptr<Tokenizer> tok_;
};

TEST_F(TinyBpe, MergesByRank) {
  const auto byte = gpt2_byte_ids();
  EXPECT_EQ(tok_->kind(), "bpe");
  EXPECT_EQ(tok_->encode("hello world"), Ids({259, 264}));
  EXPECT_EQ(tok_->encode("hellohello"), Ids({259, 259}));
  EXPECT_EQ(tok_->encode("help"), Ids({256, byte['l'], byte['p']}));
  EXPECT_EQ(tok_->encode("Hello"), Ids({byte['H'], byte['e'], 257, byte['o']}));
  // "b c" has the lower rank, so "abc" is a + bc even though "a b" also applies.
  EXPECT_EQ(tok_->encode("abc"), Ids({byte['a'], 265}));
  EXPECT_EQ(tok_->encode("ab"), Ids({266}));
  EXPECT_EQ(tok_->encode(""), Ids{});
}

TEST_F(TinyBpe, TiesGoLeftmostAndLongWordsStayFast) {
  const auto byte = gpt2_byte_ids();
  EXPECT_EQ(tok_->encode("lll"), Ids({257, byte['l']}));  // (l l) l, not l (l l)
  // Short words are merged by scanning, long ones from a heap: the same result either side of
  // the switch (48 symbols).
  for (size_t n : {47u, 48u, 49u, 97u}) {
    Ids run = tok_->encode("he" + std::string(n, 'l') + "o");
    EXPECT_EQ(run.front(), 258) << n;  // he ll -> hell
    EXPECT_EQ(tok_->decode(run), "he" + std::string(n, 'l') + "o");
    EXPECT_EQ(run.size(), 1 + (n - 2) / 2 + (n % 2) + 1) << n;
  }
  // A 200001-letter "word" (think of a base64 blob in the text): O(n log n) merging.
  Ids ids = tok_->encode(std::string(200001, 'l'));
  ASSERT_EQ(ids.size(), 100001u);
  EXPECT_EQ(ids.front(), 257);
  EXPECT_EQ(ids.back(), byte['l']);
}

TEST_F(TinyBpe, RankOrderChangesTheResult) {
  std::vector<std::pair<std::string, std::string>> reversed = {{"a", "b"}, {"b", "c"}};
  auto t = BpeTokenizer::from_json_text(tokenizer_json(reversed).dump(), "reversed");
  EXPECT_EQ(t->encode_tokens("abc"), Strings({"ab", "c"}));
}

TEST_F(TinyBpe, AddedTokensBeforePreTokenisation) {
  const auto byte = gpt2_byte_ids();
  EXPECT_EQ(tok_->encode("hello world<|endoftext|>"), Ids({259, 264, 270}));
  EXPECT_EQ(tok_->encode("<|endoftext|>hello"), Ids({270, 259}));
  // An incomplete special token is ordinary text.
  EXPECT_EQ(tok_->encode("<|endoftext|"),
            Ids({byte['<'], byte['|'], byte['e'], byte['n'], byte['d'], byte['o'], byte['f'],
                 byte['t'], byte['e'], byte['x'], byte['t'], byte['|']}));
  // Phi-2 style run-of-spaces token, matched leftmost-longest: 6 spaces = 4-space token + 2.
  EXPECT_EQ(tok_->encode("a    b"), Ids({byte['a'], 271, byte['b']}));
  EXPECT_EQ(tok_->encode("a      b"), Ids({byte['a'], 271, byte[' '], byte[' '], byte['b']}));
  // lstrip swallows the space before <mask>.
  EXPECT_EQ(tok_->encode("a <mask>"), Ids({byte['a'], 272}));
  // single_word: only between non-word characters.
  EXPECT_EQ(tok_->encode("a xy b"), Ids({byte['a'], byte[' '], 273, byte[' '], byte['b']}));
  EXPECT_EQ(tok_->encode("axy"), Ids({byte['a'], byte['x'], byte['y']}));
  EXPECT_TRUE(tok_->is_special(270));
  EXPECT_FALSE(tok_->is_special(271));
}

TEST_F(TinyBpe, DecodeRoundTripsAnyUtf8) {
  for (const std::string s : {"hello world", "  Leading and trailing  ", "café 日本 😀\n\tx",
                              "a    b<|endoftext|>", "x=1.5; y='s'", "\x01\x7f control"})
    EXPECT_EQ(tok_->decode(tok_->encode(s)), s) << s;
  EXPECT_EQ(tok_->decode({259, 270, 264}, /*skip_special_tokens=*/true), "hello world");
  EXPECT_EQ(tok_->decode({259, 270, 264}), "hello<|endoftext|> world");
  // Ids cut mid-character: U+FFFD, never invalid UTF-8.
  Ids euro = tok_->encode("€");  // 3 bytes, 3 byte tokens
  ASSERT_EQ(euro.size(), 3u);
  EXPECT_EQ(tok_->decode({euro[0], euro[1]}), "\xEF\xBF\xBD");
  // Ids outside the vocabulary (past its end, or a hole between vocab and added ids) are
  // skipped, as Hugging Face does; id_to_token names them.
  EXPECT_EQ(tok_->decode({259, 99999, 268, -1, 264}), "hello world");
  EXPECT_THROW(tok_->id_to_token(268), std::out_of_range);
}

TEST_F(TinyBpe, SpecialIdsAndConfig) {
  EXPECT_EQ(tok_->eos_id, 270);  // <|endoftext|> by convention
  EXPECT_EQ(tok_->bos_id, 270);
  EXPECT_EQ(tok_->pad_id, 270);
  write("tokenizer_config.json", R"({"eos_token": {"content": "<mask>"}, "bos_token": "<|endoftext|>", "pad_token": null})");
  auto t = load_tokenizer(root_.string());  // the folder: finds tokenizer.json
  EXPECT_EQ(t->eos_id, 272);
  EXPECT_EQ(t->bos_id, 270);
  EXPECT_EQ(t->pad_id, 272);  // none given: pad with eos
  write("tokenizer_config.json", R"({"eos_token": "</s>"})");
  expect_input_error([&] { load_tokenizer(path_); }, {"tokenizer_config.json", "eos_token '</s>'"});
}

TEST_F(TinyBpe, MergesAsArraysAndSaveRoundTrip) {
  auto a = BpeTokenizer::from_json_text(tokenizer_json(merges_, added_, /*arrays=*/true).dump(), "arrays");
  auto* b = dynamic_cast<BpeTokenizer*>(tok_.get());
  ASSERT_NE(b, nullptr);
  for (const std::string s : {"hello world", "abc ab", "a    b <mask>"})
    EXPECT_EQ(a->encode(s), b->encode(s));
  std::string saved = (root_ / "saved.json").string();
  b->save(saved);
  auto c = load_tokenizer(saved);
  for (const std::string s : {"hello world", "abc ab", "a    b <mask> xy"})
    EXPECT_EQ(c->encode(s), b->encode(s));
  EXPECT_EQ(c->vocab_size(), b->vocab_size());
}

TEST_F(TinyBpe, InvalidUtf8TextIsAnInputError) {
  expect_input_error([&] { tok_->encode("ok \xC3("); }, {"not valid UTF-8", "byte 3"});
  expect_input_error([&] { tok_->encode("\xED\xA0\x80"); }, {"not valid UTF-8"});  // surrogate
}

TEST_F(TokenizerTest, BrokenTokenizerFiles) {
  std::string bad_json = write("bad.json", "{\n  \"model\": {\n    \"vocab\": {,}\n}");
  expect_input_error([&] { load_tokenizer(bad_json); }, {"bad.json:3:", "not valid JSON"});

  Json no_vocab = tokenizer_json({});
  no_vocab["model"].erase("vocab");
  std::string p1 = write("novocab.json", no_vocab.dump());
  expect_input_error([&] { load_tokenizer(p1); }, {"novocab.json", "model.vocab"});

  Json no_model = tokenizer_json({});
  no_model.erase("model");
  std::string p1b = write("nomodel.json", no_model.dump());
  expect_input_error([&] { load_tokenizer(p1b); }, {"nomodel.json", "'model'"});

  Json unknown_merge = tokenizer_json({{"h", "e"}});
  unknown_merge["model"]["merges"].push_back("he zz");
  std::string p2 = write("merge.json", unknown_merge.dump());
  expect_input_error([&] { load_tokenizer(p2); }, {"merge.json", "model.merges[1]", "'zz' is not in model.vocab"});

  Json unmerged = tokenizer_json({{"h", "e"}});
  unmerged["model"]["merges"].push_back("e h");  // "eh" was never added to the vocab
  std::string p3 = write("result.json", unmerged.dump());
  expect_input_error([&] { load_tokenizer(p3); }, {"model.merges[1]", "merged token 'eh'"});

  Json bad_merge = tokenizer_json({});
  bad_merge["model"]["merges"] = Json::array({"abc"});
  std::string p4 = write("fmt.json", bad_merge.dump());
  expect_input_error([&] { load_tokenizer(p4); }, {"model.merges[0]", "LEFT RIGHT"});

  Json missing_byte = tokenizer_json({});
  missing_byte["model"]["vocab"].erase("Ā");
  std::string p5 = write("bytes.json", missing_byte.dump());
  expect_input_error([&] { load_tokenizer(p5); }, {"bytes.json", "byte-level symbol", "0x00"});

  Json normalizer = tokenizer_json({});
  normalizer["normalizer"] = {{"type", "NFKC"}};
  std::string p6 = write("norm.json", normalizer.dump());
  expect_input_error([&] { load_tokenizer(p6); }, {"normalizer 'NFKC'"});

  Json metaspace = tokenizer_json({});
  metaspace["pre_tokenizer"] = {{"type", "Metaspace"}};
  std::string p7 = write("meta.json", metaspace.dump());
  expect_input_error([&] { load_tokenizer(p7); }, {"pre_tokenizer 'Metaspace'", "ByteLevel"});

  Json wordpiece = tokenizer_json({});
  wordpiece["model"]["type"] = "WordPiece";
  std::string p8 = write("wp.json", wordpiece.dump());
  expect_input_error([&] { load_tokenizer(p8); }, {"model.type 'WordPiece'"});

  Json clash = tokenizer_json({}, Json::array({added_token(5, "<x>", true)}));
  std::string p9 = write("clash.json", clash.dump());
  expect_input_error([&] { load_tokenizer(p9); }, {"added_tokens", "id 5"});

  Json neg = tokenizer_json({});
  neg["model"]["vocab"]["zz"] = -3;
  std::string p10 = write("neg.json", neg.dump());
  expect_input_error([&] { load_tokenizer(p10); }, {"model.vocab['zz']", "-3"});

  expect_input_error([&] { load_tokenizer((root_ / "none.json").string()); }, {"none.json", "not found"});
  fs::create_directories(root_ / "empty");
  expect_input_error([&] { load_tokenizer((root_ / "empty").string()); }, {"empty", "no tokenizer.json"});
  std::string arr = write("arr.json", "[1,2]");
  expect_input_error([&] { load_tokenizer(arr); }, {"arr.json", "JSON object"});
}

TEST(Utf8, ValidationAndLossyRepair) {
  EXPECT_EQ(utf8_invalid_at("plain ascii"), std::string::npos);
  EXPECT_EQ(utf8_invalid_at("caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80"), std::string::npos);
  EXPECT_EQ(utf8_invalid_at("ab\xC0\xAF"), 2u);      // overlong
  EXPECT_EQ(utf8_invalid_at("\xF4\x90\x80\x80"), 0u);  // above U+10FFFF
  EXPECT_EQ(utf8_invalid_at("x\xE2\x82"), 1u);        // truncated
  EXPECT_EQ(utf8_lossy("x\xE2\x82y"), "x\xEF\xBF\xBDy");  // one U+FFFD for the maximal prefix
  EXPECT_EQ(utf8_lossy("\xFF\xFE"), "\xEF\xBF\xBD\xEF\xBF\xBD");
}

// SentencePiece: a tiny BPE model trained here with the library's own trainer (through the shim,
// in the same process as libtorch: the protobuf clash would crash here).
TEST_F(TokenizerTest, SentencePieceModelTrainedHere) {
  std::string corpus;
  for (int i = 0; i < 30; ++i)
    corpus += "The robot should continue moving forward at a moderate speed.\n"
              "The robot should stop, wait for clear path.\n"
              "The human will continue walking from the northwest to the southwest.\n";
  std::string input = write("corpus.txt", corpus);
  std::string prefix = (root_ / "sp").string();
  train_sentencepiece("--input=" + input + " --model_prefix=" + prefix +
                      " --vocab_size=80 --model_type=bpe --character_coverage=1.0 --unk_id=0"
                      " --bos_id=1 --eos_id=2 --pad_id=3 --minloglevel=2");

  auto t = load_tokenizer(prefix + ".model");
  EXPECT_EQ(t->kind(), "sentencepiece");
  EXPECT_EQ(t->vocab_size(), 80u);
  EXPECT_EQ(t->bos_id, 1);
  EXPECT_EQ(t->eos_id, 2);
  EXPECT_EQ(t->pad_id, 3);
  EXPECT_EQ(t->token_id("</s>"), 2);
  EXPECT_EQ(t->token_id("no-such-piece"), -1);
  const std::string text = "The robot should stop.";
  Ids ids = t->encode(text);
  ASSERT_FALSE(ids.empty());
  EXPECT_LT(ids.size(), text.size());  // merges happened
  EXPECT_EQ(t->decode(ids), text);
  // Control pieces in the text become their ids; decode shows them unless skipped.
  Ids with_eos = t->encode(text + "</s>");
  ASSERT_EQ(with_eos.size(), ids.size() + 1);
  EXPECT_EQ(with_eos.back(), 2);
  EXPECT_EQ(t->decode(with_eos), text + "</s>");
  EXPECT_EQ(t->decode(with_eos, true), text);
  EXPECT_TRUE(t->is_special(2));
  EXPECT_EQ(t->decode({500}), "");  // outside the vocabulary: skipped
  EXPECT_THROW(t->id_to_token(500), std::out_of_range);

  std::string junk = write("junk.model", "this is not a protobuf");
  expect_input_error([&] { load_tokenizer(junk); }, {"junk.model", "not a SentencePiece model"});
}

TEST_F(TokenizerTest, TrainerBuildsAValidDeterministicTokenizer) {
  Strings corpus;
  for (int i = 0; i < 20; ++i) {
    corpus.push_back("The robot should continue moving forward at a moderate speed.");
    corpus.push_back("The robot should turn left at a slow speed.<|endoftext|>");
    corpus.push_back("There is one human, a person wearing a black hat, moving from the northwest.");
  }
  BpeTrainOptions opt;
  opt.vocab_size = 400;
  opt.special_tokens = {"<|endoftext|>", "<image>"};
  auto a = train_bpe(corpus, opt);
  auto b = train_bpe(corpus, opt);
  EXPECT_EQ(a->to_json_text(), b->to_json_text());  // deterministic
  EXPECT_LE(a->vocab_size(), 400u);
  EXPECT_GT(a->vocab_size(), 258u + 20u);
  EXPECT_EQ(a->token_id("<|endoftext|>"), 0);
  EXPECT_EQ(a->token_id("<image>"), 1);
  EXPECT_EQ(a->eos_id, 0);
  // Frequent words became single tokens; special tokens were never merged into words.
  EXPECT_EQ(a->encode_tokens(" robot"), Strings({"Ġrobot"}));
  EXPECT_EQ(a->encode("<image>\nThe robot"), (Ids{1, a->token_id("Ċ"), a->token_id("The"), a->token_id("Ġrobot")}));
  for (const auto& [l, r] : a->merges()) EXPECT_EQ((l + r).find("endoftext"), std::string::npos);
  for (const std::string s : {"The robot should stop.", "unseen wörds 😀 12345"})
    EXPECT_EQ(a->decode(a->encode(s)), s);

  std::string path = (root_ / "trained.json").string();
  a->save(path);
  auto c = load_tokenizer(path);
  EXPECT_EQ(c->encode("The robot should turn left at a slow speed."),
            a->encode("The robot should turn left at a slow speed."));
  EXPECT_EQ(c->eos_id, 0);

  opt.vocab_size = 100;
  EXPECT_THROW(train_bpe(corpus, opt), std::invalid_argument);
}

}  // namespace
}  // namespace socnav::model
