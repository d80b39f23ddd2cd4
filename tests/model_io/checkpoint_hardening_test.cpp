// Issue 14, class 8 (checkpoint lies accepted) and the class-1 config that allocated 50 GB before
// the weights were checked: each lie is one InputError naming the file and the key or tensor,
// raised from config.json and the safetensors headers before anything is allocated; through
// build/socnav it is exit 2 and one line, within 15 s and 4 GB of address space.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <thread>

#include "model/checkpoint.h"
#include "model/esocialnav.h"
#include "model/safetensors.h"
#include "model/vlm.h"
#include "render/image_io.h"
#include "common/input_error.h"
#include "tests/model_io/scratch_dir_test.h"
#include "tests/memory_limit.h"

namespace socnav::model {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::uint64_t kTwoPow32 = std::uint64_t{1} << 32;

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class CheckpointHardening : public ScratchDirTest {
 protected:
  // A copy of the embedded model (Phi 2 x 128, SigLIP 4 x 96, vocab 768) to lie about.
  fs::path embedded_copy(const std::string& name = "model") {
    const fs::path dst = root_ / name;
    fs::create_directories(dst);
    for (const char* f :
         {"config.json", "model.safetensors", "tokenizer.json", "tokenizer_config.json"})
      fs::copy_file(fs::path(default_model_dir()) / f, dst / f);
    return dst;
  }
  static json config(const fs::path& dir) { return json::parse(read_bytes(dir / "config.json")); }
  static void edit_config(const fs::path& dir, const std::function<void(json&)>& edit) {
    json j = config(dir);
    edit(j);
    std::ofstream(dir / "config.json") << j.dump(2);
  }
  // The message of the InputError Vlm::load throws, or what happened instead.
  static std::string load_error(const fs::path& dir) {
    try {
      Vlm::load(dir.string());
    } catch (const InputError& e) {
      return e.what();
    } catch (const std::exception& e) {
      return std::string("not an InputError: ") + e.what();
    }
    return "(no error)";
  }
  // A safetensors file from a raw header string and `data_bytes` zero bytes.
  std::string write_raw_file(const std::string& name, const std::string& header,
                             size_t data_bytes) {
    const std::string p = path(name);
    std::ofstream out(p, std::ios::binary);
    const std::uint64_t n = header.size();
    out.write(reinterpret_cast<const char*>(&n), 8);
    out << header << std::string(data_bytes, '\0');
    return p;
  }
  // Rewrites DIR/model.safetensors with `edit` applied to its header text (re-padded).
  static void edit_header(const fs::path& dir, const std::function<void(std::string&)>& edit) {
    const std::string bytes = read_bytes(dir / "model.safetensors");
    std::uint64_t n = 0;
    std::memcpy(&n, bytes.data(), 8);
    std::string header = bytes.substr(8, n);
    edit(header);
    header.append((8 - header.size() % 8) % 8, ' ');
    std::uint64_t len = header.size();
    std::ofstream out(dir / "model.safetensors", std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(&len), 8);
    out << header << bytes.substr(8 + n);
  }
  // Rewrites DIR/model.safetensors with `edit` applied to its tensors.
  static void edit_weights(
      const fs::path& dir,
      const std::function<void(std::vector<std::pair<std::string, torch::Tensor>>&)>& edit) {
    auto file = SafetensorsFile::open((dir / "model.safetensors").string());
    std::vector<std::pair<std::string, torch::Tensor>> tensors;
    for (const auto& name : file->names()) tensors.emplace_back(name, file->tensor(name).clone());
    file.reset();
    edit(tensors);
    save_safetensors((dir / "model.safetensors").string(), tensors, {{"format", "pt"}});
  }
};

#define EXPECT_HAS(text, fragment) \
  EXPECT_NE(std::string(text).find(fragment), std::string::npos) << "got: " << (text)

TEST_F(CheckpointHardening, TheEmbeddedModelAndItsCopyLoad) {
  EXPECT_EQ(load_error(default_model_dir()), "(no error)");
  EXPECT_EQ(load_error(embedded_copy()), "(no error)");
}

// The checker's list of tensors is exactly what the modules register, for every architecture.
TEST_F(CheckpointHardening, ExpectedTensorsAreExactlyTheModelsParameters) {
  std::vector<VlmConfig> configs;
  for (const char* preset : {"tiny", "esocialnav-tiny"}) configs.push_back(vlm_preset(preset));
  for (const char* lm : {"tiny-phi", "tiny-llama", "tiny-stablelm"})
    for (const char* vision : {"tiny-siglip", "tiny-clip", "tiny-dinov2"}) {
      VlmConfig c = vlm_preset("tiny");
      c.lm = lm_preset(lm);
      c.vision = vision_preset(vision);
      c.processor = default_processor(c.vision);
      if (c.vision.arch == VisionArch::kDinov2)
        c.processor.crop_height = c.processor.crop_width = 32;
      c.projector = parse_projector_type("mlp3x_gelu", c.vision.hidden_size, c.lm.hidden_size, "t");
      configs.push_back(c);
    }
  VlmConfig tied = vlm_preset("tiny");
  tied.lm.tie_word_embeddings = true;
  tied.projector = parse_projector_type("linear", 32, 64, "t");
  tied.vision_feature_layer = 1;
  configs.push_back(tied);
  for (const auto& c : configs) {
    c.validate("test");
    Vlm vlm(c);
    std::map<std::string, std::vector<int64_t>> built, expected;
    for (const auto& item : vlm.named_parameters()) built[item.key()] = item.value().sizes().vec();
    for (const auto& e : expected_tensors(c)) expected[e.name] = e.shape;
    EXPECT_EQ(built, expected) << to_json(c).dump();
  }
}

// hidden_size 2^32 + 128 was read as 128 (and matched the weights).
TEST_F(CheckpointHardening, ConfigIntegersAreRangeCheckedNotNarrowed) {
  const fs::path dir = embedded_copy();
  const std::string config_path = (dir / "config.json").string();
  edit_config(dir, [](json& j) { j["text_config"]["hidden_size"] = kTwoPow32 + 128; });
  std::string e = load_error(dir);
  EXPECT_EQ(e.rfind(config_path, 0), 0u) << e;
  EXPECT_HAS(e, "key \"hidden_size\": expected > 0 and <= 1048576, got 4294967424");

  edit_config(dir, [](json& j) {
    j["text_config"]["hidden_size"] = 128;
    j["hidden_size"] = kTwoPow32 + 128;  // the top-level copy TinyLLaVA writes
  });
  e = load_error(dir);
  EXPECT_EQ(e.rfind(config_path, 0), 0u) << e;
  EXPECT_HAS(e, "key \"hidden_size\"");
  EXPECT_HAS(e, "4294967424");
  edit_config(dir, [](json& j) { j["hidden_size"] = 256; });
  EXPECT_HAS(load_error(dir), "key \"hidden_size\": 256 differs from text_config's 128");

  edit_config(dir, [](json& j) {
    j["hidden_size"] = 128;
    j["vision_config"]["num_hidden_layers"] = kTwoPow32 + 4;
  });
  e = load_error(dir);
  EXPECT_HAS(e, config_path + " (vision_config): key \"num_hidden_layers\"");
  EXPECT_HAS(e, "4294967300");
  edit_config(dir, [](json& j) {
    j["vision_config"]["num_hidden_layers"] = 4;
    j["text_config"]["num_attention_heads"] = -4;
  });
  EXPECT_HAS(load_error(dir), "key \"num_attention_heads\": expected > 0");
  edit_config(dir, [](json& j) {
    j["text_config"]["num_attention_heads"] = 4;
    j["vision_feature_layer"] = kTwoPow32 - 1;  // -1 as uint32
  });
  EXPECT_HAS(load_error(dir), "key \"vision_feature_layer\"");
  edit_config(dir, [](json& j) {
    j["vision_feature_layer"] = -1;
    j["image_processor"]["size"]["height"] = kTwoPow32 + 96;
  });
  EXPECT_HAS(load_error(dir), "(image_processor): key \"height\"");
  edit_config(dir, [](json& j) {
    j["image_processor"]["size"]["height"] = 96;
    j["text_config"]["rope_theta"] = 123456.0;
  });
  EXPECT_EQ(load_error(dir), "(no error)");
  std::string text = read_bytes(dir / "config.json");
  text.replace(text.find("123456.0"), 8, "1e400");  // the JSON parser reads it as inf
  std::ofstream(dir / "config.json") << text;
  e = load_error(dir);  // the JSON parser refuses it: one located InputError, not an exit 1
  EXPECT_EQ(e.rfind(config_path + ": not valid JSON: ", 0), 0u) << e;
  EXPECT_HAS(e, "1e400");
}

// num_hidden_layers 1 on a 2-layer checkpoint silently ignored layer 1 (3: layer 2 missing).
TEST_F(CheckpointHardening, LayerCountsMustMatchTheWeights) {
  const fs::path dir = embedded_copy();
  const std::string weights = (dir / "model.safetensors").string();
  edit_config(dir, [](json& j) { j["text_config"]["num_hidden_layers"] = 1; });
  std::string e = load_error(dir);
  EXPECT_EQ(e.rfind(weights + ": tensor language_model.model.layers.1.", 0), 0u) << e;
  EXPECT_HAS(e, "unexpected");
  EXPECT_HAS(e, "num_hidden_layers is 1");
  EXPECT_HAS(e, "config.json");

  edit_config(dir, [](json& j) { j["text_config"]["num_hidden_layers"] = 3; });
  e = load_error(dir);
  EXPECT_EQ(e.rfind(weights + ": tensor language_model.model.layers.2.", 0), 0u) << e;
  EXPECT_HAS(e, "missing (expected shape");
  EXPECT_HAS(e, "num_hidden_layers is 3");

  // The vision tower: its unused last layers are fine, layers past num_hidden_layers are not.
  edit_config(dir, [](json& j) {
    j["text_config"]["num_hidden_layers"] = 2;
    j["vision_config"]["num_hidden_layers"] = 3;
  });
  e = load_error(dir);
  EXPECT_EQ(
      e.rfind(weights + ": tensor vision_tower._vision_tower.vision_model.encoder.layers.3.", 0),
      0u)
      << e;
  EXPECT_HAS(e, "unexpected");
  edit_config(dir, [](json& j) {
    j["vision_config"]["num_hidden_layers"] = 4;
    j["vision_feature_layer"] = -2;  // layer 3 is then carried but not built: ignorable
  });
  EXPECT_EQ(load_error(dir), "(no error)");

  // A tensor no config describes, and a missing one, by name.
  edit_config(dir, [](json& j) { j["vision_feature_layer"] = -1; });
  edit_weights(
      dir, [](auto& t) { t.emplace_back("language_model.model.extra.weight", torch::ones({2})); });
  EXPECT_HAS(load_error(dir), weights + ": tensor language_model.model.extra.weight: unexpected");
  edit_weights(dir, [](auto& t) {
    t.pop_back();
    t.erase(t.begin());
  });
  EXPECT_HAS(load_error(dir), ": missing (expected shape");
}

// docs/model.md says rope scaling is refused; on phi it was ignored.
TEST_F(CheckpointHardening, RopeScalingIsRefusedOnEveryArchitecture) {
  const fs::path dir = embedded_copy();
  edit_config(dir, [](json& j) {
    j["text_config"]["rope_scaling"] = {{"type", "linear"}, {"factor", 2.0}};
  });
  const std::string e = load_error(dir);
  EXPECT_EQ(e.rfind((dir / "config.json").string(), 0), 0u) << e;
  EXPECT_HAS(e, "key \"rope_scaling\": not supported (phi)");
  edit_config(dir, [](json& j) { j["text_config"]["rope_scaling"] = nullptr; });  // HF's unset
  EXPECT_EQ(load_error(dir), "(no error)");
  for (const char* arch : {"llama", "stablelm"}) {
    json lm = {{"model_type", arch}, {"rope_scaling", {{"type", "dynamic"}, {"factor", 4}}}};
    try {
      parse_lm_config(lm, "lm.json");
      ADD_FAILURE() << arch << ": rope_scaling accepted";
    } catch (const InputError& err) {
      EXPECT_HAS(err.what(), "lm.json: key \"rope_scaling\"");
    }
  }
}

// An eos the model can never emit (outside the vocabulary) generated to max_tokens silently.
TEST_F(CheckpointHardening, OutOfVocabularyEosIsRefused) {
  const fs::path dir = embedded_copy();
  const std::string config_path = (dir / "config.json").string();
  edit_config(dir, [](json& j) { j["text_config"]["eos_token_id"] = 5000; });
  std::string e = load_error(dir);
  EXPECT_EQ(e.rfind(config_path, 0), 0u) << e;
  EXPECT_HAS(e, "key \"eos_token_id\": token id 5000 is outside the vocabulary (vocab_size 768)");
  edit_config(dir, [](json& j) { j["text_config"]["eos_token_id"] = json::array({0, 99999}); });
  EXPECT_HAS(load_error(dir), "token id 99999 is outside the vocabulary");
  edit_config(dir, [](json& j) { j["text_config"]["eos_token_id"] = kTwoPow32; });
  EXPECT_HAS(load_error(dir), "key \"eos_token_id\"");
  edit_config(dir, [](json& j) {
    j["text_config"]["eos_token_id"] = 0;
    j["pad_token_id"] = 768;
  });
  EXPECT_HAS(load_error(dir), "key \"pad_token_id\": token id 768 is outside the vocabulary");
  edit_config(dir, [](json& j) { j["pad_token_id"] = 0; });
  EXPECT_EQ(load_error(dir), "(no error)");

  // The tokenizer's own eos_token: a name it lacks, or not a name at all.
  const std::string tok_config = (dir / "tokenizer_config.json").string();
  auto model_error = [&] {
    try {
      EsocialnavModel::load(dir.string());
    } catch (const InputError& err) {
      return std::string(err.what());
    }
    return std::string("(no error)");
  };
  write("model/tokenizer_config.json", R"({"eos_token": "<|no such token|>"})");
  e = model_error();
  EXPECT_EQ(e.rfind(tok_config, 0), 0u) << e;
  EXPECT_HAS(e, "eos_token '<|no such token|>' is not in the tokenizer's vocabulary");
  write("model/tokenizer_config.json", R"({"eos_token": 5000})");
  e = model_error();
  EXPECT_EQ(e.rfind(tok_config, 0), 0u) << e;
  EXPECT_HAS(e, "eos_token");
  write("model/tokenizer_config.json", R"({"eos_token": {"content": "<|endoftext|>"}})");
  EXPECT_EQ(model_error(), "(no error)");
}

// JSON parsers keep the last of two equal keys: a tensor written twice loaded the wrong bytes.
TEST_F(CheckpointHardening, DuplicateTensorNamesInAHeaderAreRefused) {
  const std::string two = write_raw_file("dup.safetensors",
                                         R"({"a":{"dtype":"F32","shape":[1],"data_offsets":[0,4]},)"
                                         R"("a":{"dtype":"F32","shape":[1],"data_offsets":[4,8]}})",
                                         8);
  expect_input_error([&] { SafetensorsFile::open(two); },
                     {two + ": tensor a: appears twice in the header"});
  const std::string inner =
      write_raw_file("dup_key.safetensors",
                     R"({"w":{"dtype":"F32","shape":[2],"shape":[1],"data_offsets":[0,4]}})", 4);
  expect_input_error([&] { SafetensorsFile::open(inner); },
                     {inner + ": tensor w: key 'shape' appears twice in its header entry"});

  // In a real checkpoint: the last entry written again, identical (accepted before).
  const fs::path dir = embedded_copy();
  edit_header(dir, [](std::string& h) {
    const std::string key = "\"language_model.lm_head.bias\":";
    const size_t at = h.find(key);
    ASSERT_NE(at, std::string::npos);
    const size_t end = h.find('}', at) + 1;
    h.insert(end, "," + h.substr(at, end - at));
  });
  const std::string e = load_error(dir);
  EXPECT_EQ(e, (dir / "model.safetensors").string() +
                   ": tensor language_model.lm_head.bias: appears twice in the header");
}

TEST_F(CheckpointHardening, NonFiniteWeightsAreReportedByTensorName) {
  const fs::path dir = embedded_copy();
  const std::string weights = (dir / "model.safetensors").string();
  const std::string bad = "language_model.model.layers.1.mlp.fc2.weight";
  edit_weights(dir, [&](auto& tensors) {
    for (auto& [name, t] : tensors)
      if (name == bad) {
        t.view(-1)[17] = std::nan("");
        t.view(-1)[40] = INFINITY;
      }
  });
  EXPECT_EQ(load_error(dir), weights + ": tensor " + bad +
                                 ": 2 non-finite values (first: nan at flat index 17 of 65536); "
                                 "the weights are corrupt");

  // F16 and BF16 files too (-inf in a vision bias).
  for (auto dtype : {at::kHalf, at::kBFloat16}) {
    Vlm vlm(vlm_preset("tiny"), 3);
    {
      at::NoGradGuard g;
      vlm.named_parameters()
          ["vision_tower._vision_tower.vision_model.embeddings.patch_embedding.bias"]
              .view(-1)[5] = -INFINITY;
    }
    const fs::path out = root_ / ("half" + std::to_string(static_cast<int>(dtype)));
    VlmSaveOptions save;
    save.dtype = dtype;
    vlm.save_checkpoint(out.string(), save);
    EXPECT_HAS(load_error(out),
               "tensor vision_tower._vision_tower.vision_model.embeddings."
               "patch_embedding.bias: 1 non-finite value (first: -inf at flat "
               "index 5 of 32)");
  }

  // expect_tensor (LoRA adapters, the text encoder) checks the same.
  const std::string path = (root_ / "f64.safetensors").string();
  save_safetensors(path, {{"x", torch::tensor({1.0, std::nan("")}, torch::kFloat64)}});
  auto file = SafetensorsFile::open(path);
  expect_input_error([&] { expect_tensor(*file, "x", {2}); }, {path + ": tensor x: 1 non-finite"});
  EXPECT_EQ(count_non_finite(torch::tensor({1.0f, 2.0f})).count, 0);
  EXPECT_EQ(count_non_finite(torch::ones({3}, torch::kInt32)).count, 0);
}

// The class-1 case: sizes within range that would allocate terabytes (hidden_size 2^20) or
// 16 GB (vocab_size 1.6e7) are refused from the header, in a child limited to 4 GB more address
// space than the test process already maps.
TEST_F(CheckpointHardening, HugeConfigsAreRefusedBeforeAllocation) {
  struct Case {
    const char* name;
    std::function<void(json&)> edit;
    const char* tensor;
  };
  const Case cases[] = {
      {"wide",
       [](json& j) {
         j["hidden_size"] = j["text_config"]["hidden_size"] = 1 << 20;
         j["text_config"]["intermediate_size"] = 1 << 20;
       },
       "language_model.model.embed_tokens.weight: expected shape [768, 1048576], got [768, 128]"},
      {"vocab", [](json& j) { j["vocab_size"] = j["text_config"]["vocab_size"] = 16000000; },
       "language_model.model.embed_tokens.weight: expected shape [16000000, 128], got [768, 128]"},
  };
  for (const auto& c : cases) {
    const fs::path dir = embedded_copy(c.name);
    edit_config(dir, c.edit);
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::close(fds[0]);
      long pages = 0, page = ::sysconf(_SC_PAGESIZE);
      std::ifstream("/proc/self/statm") >> pages;  // mapped now, in pages
      const rlim_t limit = static_cast<rlim_t>(pages) * page + (rlim_t{4} << 30);
      rlimit rl{limit, limit};
      ::setrlimit(RLIMIT_AS, &rl);
      std::string msg;
      int code = 3;
      try {
        Vlm::load(dir.string());
        msg = "(no error)";
      } catch (const InputError& e) {
        msg = e.what(), code = 0;
      } catch (const std::exception& e) {
        msg = std::string("not an InputError: ") + e.what(), code = 1;
      }
      (void)!::write(fds[1], msg.data(), msg.size());
      ::_exit(code);
    }
    ::close(fds[1]);
    std::string msg;
    std::array<char, 4096> buf;
    ssize_t n;
    while ((n = ::read(fds[0], buf.data(), buf.size())) > 0) msg.append(buf.data(), n);
    ::close(fds[0]);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status)) << c.name << ": child died, " << msg;
    EXPECT_EQ(WEXITSTATUS(status), 0) << c.name << ": " << msg;
    EXPECT_EQ(msg.rfind((dir / "model.safetensors").string() + ": tensor ", 0), 0u) << msg;
    EXPECT_HAS(msg, c.tensor);
  }
}

// Every case above through build/socnav: exit 2, one line naming the file, in 15 s and 4 GB.
TEST_F(CheckpointHardening, TheCliAnswersEachLieWithExitTwoAndOneLine) {
  const fs::path socnav = fs::path(SOCNAV_BINARY_DIR) / "socnav";
  if (!fs::exists(socnav)) GTEST_SKIP() << "build/socnav not built";
  Image frame;
  frame.width = frame.height = 96;
  frame.rgb.assign(96 * 96 * 3, 128);
  const std::string png = (root_ / "frame.png").string();
  render::write_png(png, frame);
  struct Case {
    const char* name;
    std::function<void(const fs::path&)> lie;
    std::string file;  // relative to the checkpoint
    const char* text;
  };
  auto config_edit = [](std::function<void(json&)> f) {
    return [f](const fs::path& dir) { edit_config(dir, f); };
  };
  const std::vector<Case> cases = {
      {"narrowed", config_edit([](json& j) { j["text_config"]["hidden_size"] = kTwoPow32 + 128; }),
       "config.json", "hidden_size"},
      {"layers", config_edit([](json& j) { j["text_config"]["num_hidden_layers"] = 1; }),
       "model.safetensors", "tensor language_model.model.layers.1."},
      {"rope", config_edit([](json& j) {
         j["text_config"]["rope_scaling"] = {{"factor", 2}};
       }),
       "config.json", "rope_scaling"},
      {"eos", config_edit([](json& j) { j["text_config"]["eos_token_id"] = 768; }), "config.json",
       "eos_token_id"},
      {"eos_name",
       [](const fs::path& dir) {
         std::ofstream(dir / "tokenizer_config.json") << R"({"eos_token": "<|nope|>"})";
       },
       "tokenizer_config.json", "eos_token"},
      {"dup",
       [](const fs::path& dir) {
         edit_header(dir, [](std::string& h) {
           const size_t at = h.find("\"language_model.lm_head.bias\":");
           const size_t end = h.find('}', at) + 1;
           h.insert(end, "," + h.substr(at, end - at));
         });
       },
       "model.safetensors", "tensor language_model.lm_head.bias: appears twice"},
      {"nan",
       [](const fs::path& dir) {
         edit_weights(dir, [](auto& tensors) { tensors[3].second.view(-1)[0] = NAN; });
       },
       "model.safetensors", "non-finite"},
      {"huge",
       config_edit([](json& j) { j["vocab_size"] = j["text_config"]["vocab_size"] = 16000000; }),
       "model.safetensors", "tensor language_model.model.embed_tokens.weight: expected shape"},
  };
  for (const auto& c : cases) {
    const fs::path dir = embedded_copy(c.name);
    c.lie(dir);
    const std::string cmd = std::string(socnav::testing::memory_limit_prefix()) +
                            "timeout -s KILL 15 " + socnav.string() +
                            " ask --model " + dir.string() + " --image " + png +
                            " 'What should the robot do?' 2>&1";
    const auto t0 = std::chrono::steady_clock::now();
    FILE* pipe = ::popen(cmd.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string out;
    std::array<char, 4096> buf;
    size_t n;
    while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
    const int status = ::pclose(pipe);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << c.name << ": " << out;
    EXPECT_EQ(out.find('\n'), out.size() - 1) << c.name << ": not one line: " << out;
    EXPECT_EQ(out.rfind("socnav: error: " + (dir / c.file).string(), 0), 0u)
        << c.name << ": " << out;
    EXPECT_HAS(out, c.text);
    EXPECT_LT(seconds, 15.0) << c.name;
  }
}

}  // namespace
}  // namespace socnav::model
