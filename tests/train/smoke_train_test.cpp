// A seconds-long smoke training on a tiny exported dataset: every stage runs and writes its
// files, the saved model loads and answers, a resumed run equals an uninterrupted one, bad
// configs are InputErrors, and `socnav eval-model` scores the result.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "model/esocialnav.h"
#include "model/tokenizer.h"
#include "model/train/examples.h"
#include "model/train/png_image.h"
#include "model/train/train_config.h"
#include "model/train/trainer.h"
#include "common/input_error.h"
#include "sim/dataset/exporter.h"

namespace socnav::model::train {
namespace {

namespace fs = std::filesystem;

const std::string kFrontal = std::string(SOCNAV_SOURCE_DIR) + "/scenarios/canonical/frontal_approach.yaml";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Frames with a coloured block per person (the exporter writes whatever it is given).
sim::dataset::DatasetFrame blocks(const sim::Snapshot& snap, const scenarios::Scenario&) {
  sim::dataset::DatasetFrame f;
  f.rgb.width = f.rgb.height = 32;
  f.rgb.rgb.assign(32 * 32 * 3, 90);
  for (size_t i = 0; i < snap.people.size(); ++i) {
    sim::Vec2 rel = snap.people[i].position - snap.robot.pose.position();
    int x = std::clamp(static_cast<int>(16 - 16 * std::atan2(rel.y(), rel.x())), 0, 31);
    int size = std::clamp(static_cast<int>(24 / std::max(1.0, rel.norm())), 1, 12);
    for (int y = 16 - size; y < 16 + size; ++y)
      for (int dx = 0; dx < size && x + dx < 32; ++dx) f.rgb.rgb[(y * 32 + x + dx) * 3] = snap.attributes[i].shirt.r;
  }
  return f;
}

// A tiny export of frontal_approach (16 frames, 3 episodes) into DIR under the test temp folder.
fs::path export_smoke_dataset(const std::string& dir, const std::vector<std::string>& observation) {
  fs::path d = fs::path(::testing::TempDir()) / dir;
  fs::remove_all(d);
  scenarios::Suite suite;
  suite.name = "smoke";
  for (int s = 0; s < 3; ++s) {
    scenarios::EpisodeSpec e;
    e.scenario_file = kFrontal;
    e.scenario_name = "frontal_approach";
    e.seed = static_cast<std::uint64_t>(s);
    suite.episodes.push_back(e);
  }
  sim::dataset::ExportOptions o;
  o.out_dir = d.string();
  o.samples = 16;
  o.split = 0.75;
  o.stride = 2;
  o.max_per_episode = 4;
  o.teacher = "goal-straight";
  o.observation = observation;
  sim::dataset::export_dataset(suite, o, blocks);
  return d;
}

const fs::path& dataset_dir() {
  static const fs::path dir = export_smoke_dataset("socnav_smoke_data", {});
  return dir;
}

// The same frames with the route and speed sentences in their prompts.
const fs::path& observation_dataset_dir() {
  static const fs::path dir = export_smoke_dataset("socnav_smoke_data_observation", {"route", "speed"});
  return dir;
}

TrainConfig smoke_config(const std::string& out) {
  TrainConfig c = load_train_config(std::string(SOCNAV_SOURCE_DIR) + "/model/train/configs/smoke.yaml");
  c.data = dataset_dir().string();
  c.out = out;
  return c;
}

RunOptions quiet() {
  RunOptions o;
  o.log = [](const std::string&) {};
  return o;
}

long csv_rows(const fs::path& p) {
  std::istringstream in(slurp(p));
  std::string line;
  long n = -1;  // header
  while (std::getline(in, line)) ++n;
  return n;
}

TEST(SmokeTraining, EveryStageRunsAndTheModelAnswers) {
  const fs::path out = fs::path(::testing::TempDir()) / "socnav_smoke_train";
  fs::remove_all(out);
  TrainConfig c = smoke_config(out.string());
  train_tokenizer(c, quiet());
  EXPECT_TRUE(fs::exists(out / "tokenizer" / "tokenizer.json"));
  StageResult f = train_foundation(c, quiet());
  EXPECT_EQ(f.steps, 6);  // 3 SigLIP + 3 LM steps (max_steps in smoke.yaml)
  EXPECT_TRUE(fs::exists(out / "foundation" / "vision.safetensors"));
  EXPECT_TRUE(fs::exists(out / "foundation" / "lm.safetensors"));
  StageResult s = train_sft(c, quiet());
  EXPECT_EQ(s.steps, 3);
  EXPECT_EQ(csv_rows(out / "sft-projector" / "loss.csv"), 3);
  EXPECT_TRUE(std::isfinite(s.final_loss));
  // A finished stage is not retrained.
  EXPECT_TRUE(train_sft(c, quiet()).skipped);
  // Killed after its last step was saved but before done.json: the resumed stage runs no step
  // and still reports the last epoch's mean loss, from loss.csv (6 decimals).
  {
    fs::remove(out / "sft-projector" / "done.json");
    StageResult resumed = train_sft(c, quiet());
    EXPECT_FALSE(resumed.skipped);
    EXPECT_EQ(resumed.steps, 3);
    EXPECT_NEAR(resumed.final_loss, s.final_loss, 1e-5);
    EXPECT_EQ(csv_rows(out / "sft-projector" / "loss.csv"), 3);
  }
  // A stage resumed after its last logged epoch records no final loss (null): still skipped.
  {
    const fs::path done = out / "foundation" / "done.json";
    std::string text = slurp(done);
    const size_t at = text.find("\"final_loss\"");
    ASSERT_NE(at, std::string::npos);
    const size_t end = text.find_first_of(",}", at);
    text.replace(at, end - at, "\"final_loss\": null");
    std::ofstream(done) << text;
    StageResult again = train_foundation(c, quiet());
    EXPECT_TRUE(again.skipped);
    EXPECT_EQ(again.steps, 6);
    EXPECT_TRUE(std::isnan(again.final_loss));
  }
  for (const char* loss : {"paper", "standard"}) {
    c.dpo.loss = loss;
    StageResult d = train_dpo(c, quiet());
    EXPECT_EQ(d.steps, 3) << loss;
    const std::string csv = slurp(out / dpo_dir_name(c.dpo) / "loss.csv");
    EXPECT_EQ(csv.substr(0, csv.find('\n')), "step,epoch,loss,lr,elapsed_s,reward_accuracy,margin");
  }
  c.sft.variant = "projector+lora+vision";
  EXPECT_EQ(train_sft(c, quiet()).steps, 3);
  const std::string report = write_training_report(c);
  const std::string md = slurp(report);
  EXPECT_NE(md.find("sft-projector+lora+vision"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "loss-dpo-paper.svg"));

  // The saved checkpoint loads through the inference API and answers.
  auto model = EsocialnavModel::load((out / "dpo-paper").string(), {1});
  GenerationOptions go;
  go.max_new_tokens = 8;
  auto tests = read_conversations((dataset_dir() / "test.json").string());
  ASSERT_FALSE(tests.empty());
  Image frame = read_png((dataset_dir() / tests[0].image).string());
  AskTimings t;
  model->ask(frame, {"What should the robot do?"}, go, &t);
  EXPECT_GT(t.generated_tokens, 0);

  // socnav eval-model scores it (exit 0, AA and the majority baseline in results.json).
  const fs::path eval_out = out / "eval";
  const std::string cmd = std::string(SOCNAV_BINARY_DIR) + "/socnav eval-model --model " + (out / "dpo-paper").string() +
                          " --data " + dataset_dir().string() + " --out " + eval_out.string() +
                          " --max-new-tokens 8 --threads 1 > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  auto results = nlohmann::json::parse(slurp(eval_out / "results.json"));
  EXPECT_EQ(results["aa_total"].get<long>(), static_cast<long>(tests.size()));
  EXPECT_TRUE(results["majority_aa"].is_number());
  EXPECT_GE(results["aa_maneuver"].get<double>(), results["aa"].get<double>());
  EXPECT_TRUE(results["metrics"]["all"]["rouge_l_f"].is_number());
  EXPECT_TRUE(results["metrics"]["all"]["bertscore_f1"].is_null());  // no encoder given
  // Bad input to eval-model: exit 2.
  const std::string bad = std::string(SOCNAV_BINARY_DIR) + "/socnav eval-model --data /nonexistent/socnav > /dev/null 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(bad.c_str())), 2);
  fs::remove_all(out);
}

TEST(SmokeTraining, ResumedRunEqualsUninterrupted) {
  const fs::path a = fs::path(::testing::TempDir()) / "socnav_resume_a";
  const fs::path b = fs::path(::testing::TempDir()) / "socnav_resume_b";
  for (const auto& d : {a, b}) fs::remove_all(d);
  for (const auto& d : {a, b}) {
    TrainConfig c = smoke_config(d.string());
    train_tokenizer(c, quiet());
    train_foundation(c, quiet());
  }
  TrainConfig ca = smoke_config(a.string()), cb = smoke_config(b.string());
  ca.sft.optim.max_steps = cb.sft.optim.max_steps = 4;
  ca.checkpoint_every = cb.checkpoint_every = 1;
  train_sft(ca, quiet());
  // b: stop after 2 steps (as if killed), then run again to 4.
  RunOptions two = quiet();
  two.stop_after = 2;
  StageResult first = train_sft(cb, two);
  EXPECT_FALSE(first.complete);
  EXPECT_FALSE(fs::exists(b / "sft-projector" / "done.json"));
  StageResult r = train_sft(cb, quiet());
  EXPECT_EQ(r.steps, 4);
  EXPECT_EQ(csv_rows(b / "sft-projector" / "loss.csv"), 4);
  EXPECT_EQ(slurp(a / "sft-projector" / "model.safetensors"), slurp(b / "sft-projector" / "model.safetensors"));
  for (const auto& d : {a, b}) fs::remove_all(d);
}

// An f16 safetensors file's bytes with -0 written as +0: a weight without gradient (a key bias
// under softmax) steps by -lr * 0 and turns -0 into +0, which is the same weight.
std::string f16_weights(const fs::path& file) {
  std::string b = slurp(file);
  std::uint64_t header = 0;
  std::memcpy(&header, b.data(), sizeof header);  // little-endian, as the format says
  for (size_t i = 8 + header; i + 1 < b.size(); i += 2)
    if (static_cast<unsigned char>(b[i]) == 0x00 && static_cast<unsigned char>(b[i + 1]) == 0x80) b[i + 1] = 0;
  return b;
}

TEST(SmokeTraining, WarmStartBeginsFromTheGivenRun) {
  // DAgger's warm rounds: SFT starts from a finished run's weights, not the foundations. With
  // the learning rate at 0 nothing moves, so the warm run saves its source's weights.
  const fs::path out = fs::path(::testing::TempDir()) / "socnav_smoke_warm";
  fs::remove_all(out);
  TrainConfig c = smoke_config(out.string());
  c.sft.variant = "full";
  train_tokenizer(c, quiet());
  train_foundation(c, quiet());
  ASSERT_TRUE(train_sft(c, quiet()).complete);
  auto still = [&](const std::string& name, const std::string& warm_start) {
    TrainConfig w = smoke_config((out / name).string());
    w.sft.variant = "full";
    w.sft.optim.lr = 0;
    w.sft.warm_start = warm_start;
    fs::create_directories(out / name);
    fs::create_directory_symlink(out / "tokenizer", out / name / "tokenizer");
    fs::create_directory_symlink(out / "foundation", out / name / "foundation");
    EXPECT_EQ(train_sft(w, quiet()).steps, 3);
    return f16_weights(out / name / "sft-full" / "model.safetensors");
  };
  const std::string source = f16_weights(out / "sft-full" / "model.safetensors");
  EXPECT_TRUE(still("warm", (out / "sft-full").string()) == source);
  EXPECT_TRUE(still("cold", "") != source);  // from the foundations: another projector
  // done.json records where it started.
  EXPECT_NE(slurp(out / "warm" / "sft-full" / "done.json").find((out / "sft-full").string()), std::string::npos);
  TrainConfig missing = smoke_config((out / "warm").string());
  missing.sft.variant = "full";
  missing.sft.warm_start = (out / "nothing").string();
  RunOptions again = quiet();
  again.restart = true;
  EXPECT_THROW(train_sft(missing, again), std::invalid_argument);
  fs::remove_all(out);
}

TEST(SmokeTraining, FactsObjectiveActionWeightAndObservationReachTheCheckpoint) {
  const fs::path out = fs::path(::testing::TempDir()) / "socnav_smoke_facts";
  fs::remove_all(out);
  TrainConfig c = smoke_config(out.string());
  c.data = observation_dataset_dir().string();
  c.model.observation = {"route", "speed"};
  c.foundation.objective = "facts";
  c.foundation.mirror = true;
  c.foundation.vision.max_steps = 0;  // two whole epochs: the second one mirrored
  c.foundation.vision.epochs = 2;
  c.sft.variant = "projector+lora+vision";
  c.sft.action_weight = 5;
  c.sft.lora.r = 4;
  train_tokenizer(c, quiet());
  StageResult f = train_foundation(c, quiet());
  EXPECT_GT(f.steps, 3);
  const std::string csv = slurp(out / "foundation" / "vision" / "loss.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "step,epoch,loss,lr,elapsed_s,fact_accuracy,action_accuracy");
  StageResult s = train_sft(c, quiet());
  EXPECT_EQ(s.steps, 3);
  EXPECT_TRUE(std::isfinite(s.final_loss));
  auto config = nlohmann::json::parse(slurp(out / "sft-projector+lora+vision" / "config.json"));
  EXPECT_EQ(config["socnav_prompt_observation"], nlohmann::json({"route", "speed"}));
  auto model = EsocialnavModel::load((out / "sft-projector+lora+vision").string(), {1});
  EXPECT_EQ(model->prompt_observation(), (std::vector<std::string>{"route", "speed"}));
  // A model trained on the image alone keeps the old prompt (no key in its config).
  TrainConfig plain = smoke_config((out / "plain").string());
  train_tokenizer(plain, quiet());
  train_foundation(plain, quiet());
  train_sft(plain, quiet());
  EXPECT_FALSE(nlohmann::json::parse(slurp(out / "plain" / "sft-projector" / "config.json"))
                   .contains("socnav_prompt_observation"));
  EXPECT_TRUE(EsocialnavModel::load((out / "plain" / "sft-projector").string(), {1})->prompt_observation().empty());

  // eval-model asks the observation model with the test samples' sentences (exit 0), and
  // refuses test data without them (exit 2).
  const std::string eval = std::string(SOCNAV_BINARY_DIR) + "/socnav eval-model --model " +
                           (out / "sft-projector+lora+vision").string() + " --questions action --max-new-tokens 4 " +
                           "--threads 1 --out " + (out / "eval").string() + " --data ";
  EXPECT_EQ(std::system((eval + observation_dataset_dir().string() + " > /dev/null 2>&1").c_str()), 0);
  EXPECT_EQ(WEXITSTATUS(std::system((eval + dataset_dir().string() + " > /dev/null 2>&1").c_str())), 2);
  fs::remove_all(out);
}

TEST(SmokeTraining, TheTable2FamiliesTrainAndLoad) {
  // The paper's Table 2 grid: the config picks the vision tower and the LM family.
  for (const auto& [vision, lm] : std::vector<std::pair<std::string, std::string>>{{"clip", "llama"},
                                                                                 {"dinov2", "stablelm"}}) {
    const fs::path out = fs::path(::testing::TempDir()) / ("socnav_smoke_" + vision + "_" + lm);
    fs::remove_all(out);
    TrainConfig c = smoke_config(out.string());
    c.model.vision_arch = vision;
    c.model.lm_arch = lm;
    c.foundation.objective = "facts";
    train_tokenizer(c, quiet());
    train_foundation(c, quiet());
    EXPECT_EQ(train_sft(c, quiet()).steps, 3) << vision << "+" << lm;
    auto model = EsocialnavModel::load((out / "sft-projector").string(), {1});
    EXPECT_NE(model->describe().find(vision == "clip" ? "clip" : "dinov2"), std::string::npos) << model->describe();
    EXPECT_NE(model->describe().find(lm), std::string::npos) << model->describe();
    fs::remove_all(out);
  }
}

TEST(SmokeTraining, ActionWeightsLandOnTheActionAnswerOnly) {
  const fs::path out = fs::path(::testing::TempDir()) / "socnav_smoke_weights";
  fs::remove_all(out);
  TrainConfig c = smoke_config(out.string());
  train_tokenizer(c, quiet());
  auto tok = load_tokenizer((out / "tokenizer" / "tokenizer.json").string());
  const DialogSample d = read_conversations((dataset_dir() / "sft.json").string()).front();
  const EncodedText e = encode_dialog(*tok, d.turns, -200, false);
  const std::vector<float> w = action_answer_weights(*tok, d.turns, e, -200, false, 5.0);
  ASSERT_EQ(w.size(), e.ids.size());
  std::vector<int> heavy;
  for (size_t i = 0; i < w.size(); ++i) {
    if (w[i] == 5.0f) heavy.push_back(e.ids[i]);
    else EXPECT_EQ(w[i], 1.0f);
  }
  ASSERT_TRUE(is_action_question(d.turns[3].question));
  EXPECT_EQ(tok->decode(heavy), " " + d.turns[3].answer + "<|endoftext|>");  // after "ASSISTANT:"
  fs::remove_all(out);
}

TEST(SmokeTraining, RareActionsAreRepeatedByTheirRarity) {
  auto dialog = [](const std::string& action) {
    DialogSample d;
    d.turns = {{"<image>\nWhat do you perceive from the image?", "People."},
               {"What should the robot do?", action}};
    return d;
  };
  std::vector<DialogSample> dialogs;
  for (int i = 0; i < 64; ++i) dialogs.push_back(dialog("forward"));
  for (int i = 0; i < 16; ++i) dialogs.push_back(dialog("veer"));
  dialogs.push_back(dialog("stop"));
  EXPECT_TRUE(rare_action_repeats(dialogs, 0).empty());
  auto r = rare_action_repeats(dialogs, 0.5);  // sqrt(64 / n), at most 8
  EXPECT_EQ(r.at("forward"), 1);
  EXPECT_EQ(r.at("veer"), 2);
  EXPECT_EQ(r.at("stop"), 8);
  EXPECT_EQ(r.size(), 3u);  // only action answers are counted
  EXPECT_EQ(rare_action_repeats(dialogs, 1.0).at("stop"), 8);  // capped
  EXPECT_EQ(rare_action_repeats(dialogs, 1.0).at("veer"), 4);
}

TEST(SmokeTraining, BrokenFactsAreInputErrorsAtTheLine) {
  const fs::path data = fs::path(::testing::TempDir()) / "socnav_broken_facts";
  const fs::path out = fs::path(::testing::TempDir()) / "socnav_broken_facts_out";
  for (const auto& d : {data, out}) fs::remove_all(d);
  fs::copy(observation_dataset_dir(), data, fs::copy_options::recursive);
  TrainConfig c = smoke_config(out.string());
  c.data = data.string();
  c.model.observation = {"route", "speed"};
  c.foundation.objective = "facts";
  train_tokenizer(c, quiet());
  auto expect_error = [&](const std::string& second_line, const std::string& what) {
    std::istringstream in(slurp(observation_dataset_dir() / "samples.jsonl"));
    std::string first, line, rest;
    std::getline(in, first);
    std::getline(in, line);  // replaced
    while (std::getline(in, line)) rest += line + "\n";
    std::ofstream(data / "samples.jsonl", std::ios::trunc) << first << "\n" << second_line << "\n" << rest;
    try {
      train_foundation(c, quiet());
      FAIL() << "no error for " << second_line;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect_error("{\"id\": \"000001\", \"action\": \"x\", \"facts\": [1, 0]}", "samples.jsonl:2:1");
  expect_error("not json", "samples.jsonl:2:1");
  expect_error("{\"id\": \"000001\", \"action\": \"x\"}", "facts");
  for (const auto& d : {data, out}) fs::remove_all(d);
}

TEST(SmokeTraining, ObservationTheDatasetLacksIsAnErrorAtTheKey) {
  const fs::path out = fs::path(::testing::TempDir()) / "socnav_smoke_no_observation";
  fs::remove_all(out);
  TrainConfig c = parse_train_config("format: socnav/train@1\ndata: " + dataset_dir().string() + "\nout: " +
                                         out.string() + "\nmodel:\n  observation: [route]\n",
                                     "t.yaml");
  try {
    train_tokenizer(c, quiet());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t.yaml:5:16"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("model.observation"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'route'"), std::string::npos) << e.what();
  }
  // The other way round: prompts with sentences, a config without them.
  c = smoke_config(out.string());
  c.data = observation_dataset_dir().string();
  EXPECT_THROW(train_tokenizer(c, quiet()), InputError);
  fs::remove_all(out);
}

TEST(TrainConfigFile, BadConfigsNameTheKey) {
  auto expect_error = [](const std::string& yaml, const std::string& what) {
    try {
      parse_train_config(yaml, "t.yaml");
      FAIL() << "no error for " << yaml;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  const std::string head = "format: socnav/train@1\ndata: d\nout: o\n";
  EXPECT_NO_THROW(parse_train_config(head, "t.yaml"));
  expect_error("data: d\nout: o\n", "format");
  expect_error(head + "sft: {lr: fast}\n", "t.yaml:4:");
  expect_error(head + "sft: {variant: everything}\n", "sft.variant");
  expect_error(head + "dpo: {loss: ipo}\n", "dpo.loss");
  expect_error(head + "model: {image_size: 100, patch_size: 16}\n", "multiple of patch_size");
  expect_error(head + "foundation: {vision: {epoch: 3}}\n", "foundation.vision.epoch");
  expect_error(head + "lerning_rate: 1\n", "unknown key");
  expect_error(head + "seed: -1\n", "seed");
  expect_error(head + "model: {observation: [route, smell]}\n", "model.observation[1]");
  expect_error(head + "model: {observation: [route, route]}\n", "listed twice");
  expect_error(head + "foundation: {objective: clip}\n", "foundation.objective");
  expect_error(head + "sft: {action_weight: 0}\n", "sft.action_weight");
  expect_error(head + "sft: {rare_action_power: -1}\n", "sft.rare_action_power");
  expect_error(head + "sft: {rare_action_power: 0.5}\n", "set 'sft.single_turn'");  // nothing to repeat
  EXPECT_EQ(parse_train_config(head + "sft: {single_turn: action, rare_action_power: 0.5}\n", "t.yaml")
                .sft.rare_action_power, 0.5);
  expect_error(head + "sft: {warm_start: out/r1/sft-full}\n", "set 'sft.variant' to full");
  EXPECT_EQ(parse_train_config(head + "sft: {variant: full, warm_start: r1}\n", "t.yaml").sft.warm_start, "r1");
  expect_error("format: socnav/train@1\ndata: [d\n", "t.yaml:");
  expect_error(head + "model: " + std::string(3000, '[') + "\n", "t.yaml:");  // too deep
  expect_error(head + "model: " + std::string(70, '[') + "\n", "nested deeper than 64 levels");
  // The scenario files' limits hold here too (common/yaml_limits.h): an alias bomb is refused at
  // the alias that crosses the node limit, before yaml-cpp builds (or walks) any tree.
  std::string bomb = head + "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 9; ++i) {
    const std::string p = "*a" + std::to_string(i - 1);
    bomb += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [" + p + ", " + p + ", " + p +
            ", " + p + ", " + p + ", " + p + ", " + p + ", " + p + ", " + p + ", " + p + "]\n";
  }
  expect_error(bomb, "an alias bomb?");
  expect_error(head + "task_prompt: \"caf\xe9\"\n", "t.yaml:4:");  // Latin-1, not UTF-8
  // Not a regular file: one located error, not a hang on a FIFO or a read of /dev/zero.
  for (const char* path : {"/dev/zero", "/tmp"}) {
    try {
      load_train_config(path);
      FAIL() << "no error for " << path;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
  TrainConfig paper = load_train_config(std::string(SOCNAV_SOURCE_DIR) + "/model/train/configs/paper.yaml");
  EXPECT_EQ(paper.sft.optim.epochs, 20);
  EXPECT_DOUBLE_EQ(paper.sft.optim.lr, 5e-5);
  EXPECT_DOUBLE_EQ(paper.sft.optim.warmup_ratio, 0.03);
  EXPECT_EQ(paper.dpo.optim.epochs, 5);
  EXPECT_DOUBLE_EQ(paper.dpo.beta, 0.1);
}

TEST(TrainData, BrokenDatasetFilesAreInputErrors) {
  const fs::path dir = fs::path(::testing::TempDir()) / "socnav_broken_data";
  fs::create_directories(dir);
  auto expect_error = [&](const std::string& text, const std::string& what, bool dpo = false) {
    std::ofstream(dir / "f.json") << text;
    try {
      if (dpo) read_preferences((dir / "f.json").string());
      else read_conversations((dir / "f.json").string());
      FAIL() << "no error for " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect_error("[{\"id\": \"a\", \"image\": \"x.png\", \"conversations\": [", "f.json:1:");
  expect_error("{}", "expected a JSON array");
  expect_error("[{\"image\": \"x.png\", \"conversations\": []}]", "'id'");
  expect_error("[{\"id\": \"a\", \"image\": \"x.png\", \"conversations\": [{\"from\": \"human\", \"value\": \"q\"}]}]",
               "even-length");
  expect_error("[{\"id\": \"a\", \"image\": \"x.png\", \"conversations\": [{\"from\": \"gpt\", \"value\": \"q\"}, "
               "{\"from\": \"human\", \"value\": \"a\"}]}]",
               "turn 1");
  expect_error("[{\"id\": \"a\", \"image\": \"x.png\", \"turns\": [{\"human\": \"q\", \"chosen\": \"c\"}]}]", "'rejected'", true);
  expect_error("[{\"id\": \"a\", \"image\": \"x.png\", \"turns\": []}]", "turns", true);
  EXPECT_THROW(read_conversations((dir / "missing.json").string()), InputError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace socnav::model::train
