// Dataset export: the files are in the reference formats (LLaVA conversations, DPO turns, eval
// questions), splits add up, the frames decode, and the same seed gives the same bytes.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <fstream>
#include <sstream>

#include <sys/stat.h>

#include <nlohmann/json.hpp>

#include "agents/action.h"
#include "model/train/png_image.h"
#include "scenarios/suite.h"
#include "sim/dataset/exporter.h"
#include "sim/dataset/facts.h"

namespace socnav::sim::dataset {
namespace {

namespace fs = std::filesystem;

const std::string kFrontal =
    std::string(SOCNAV_SOURCE_DIR) + "/scenarios/canonical/frontal_approach.yaml";

scenarios::Suite frontal_suite(int seeds) {
  scenarios::Suite suite;
  suite.name = "frontal";
  suite.source_file = kFrontal;
  for (int s = 0; s < seeds; ++s) {
    scenarios::EpisodeSpec e;
    e.scenario_file = kFrontal;
    e.scenario_name = "frontal_approach";
    e.seed = static_cast<std::uint64_t>(s);
    suite.episodes.push_back(e);
  }
  return suite;
}

// A small deterministic frame: background by time, a block per person at its bearing. Stands in
// for the OSMesa renderer in this test only (the exporter just writes what it is given).
DatasetFrame blocks(const Snapshot& snap, const scenarios::Scenario&) {
  DatasetFrame f;
  f.rgb.width = 32;
  f.rgb.height = 24;
  f.rgb.rgb.assign(32 * 24 * 3, static_cast<unsigned char>(static_cast<int>(snap.t * 10) % 200));
  for (size_t i = 0; i < snap.people.size(); ++i) {
    Vec2 rel = snap.people[i].position - snap.robot.pose.position();
    int x = std::clamp(static_cast<int>(16 - 16 * std::atan2(rel.y(), rel.x())), 0, 31);
    for (int y = 8; y < 16; ++y) f.rgb.rgb[(y * 32 + x) * 3] = snap.attributes[i].shirt.r;
  }
  return f;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

ExportOptions options(const std::string& dir) {
  ExportOptions o;
  o.out_dir = dir;
  o.samples = 12;
  o.split = 0.75;
  o.seed = 4;
  o.stride = 3;
  o.max_per_episode = 3;
  o.teacher = "goal-straight";
  return o;
}

TEST(Exporter, FilesAreInTheReferenceFormats) {
  const std::string dir = ::testing::TempDir() + "/socnav_dataset_format";
  fs::remove_all(dir);
  long last_progress = 0;
  ExportSummary s = export_dataset(frontal_suite(3), options(dir), blocks,
                                   [&](long done) { last_progress = done; });
  EXPECT_EQ(last_progress, 12);
  EXPECT_EQ(s.train + s.test, 12);
  EXPECT_EQ(s.test, 3);  // whole episodes of 3 frames: one test episode in four
  EXPECT_EQ(s.teacher, "goal-straight");
  EXPECT_EQ(s.visibility_source, "geometry");

  auto sft = nlohmann::json::parse(slurp(fs::path(dir) / "sft.json"));
  ASSERT_TRUE(sft.is_array());
  ASSERT_EQ(sft.size(), static_cast<size_t>(s.train));
  for (const auto& e : sft) {
    ASSERT_EQ(e.size(), 3u);
    ASSERT_TRUE(e["id"].is_string());
    ASSERT_TRUE(e["image"].is_string());
    auto image = model::train::read_png((fs::path(dir) / e["image"].get<std::string>()).string());
    EXPECT_EQ(image.width, 32);
    const auto& conv = e["conversations"];
    ASSERT_EQ(conv.size(), 10u);
    for (size_t i = 0; i < conv.size(); ++i) {
      EXPECT_EQ(conv[i]["from"], i % 2 == 0 ? "human" : "gpt");
      EXPECT_EQ(conv[i].size(), 2u);
    }
    EXPECT_EQ(conv[0]["value"], "<image>\nWhat do you perceive from the image?");
    EXPECT_EQ(conv[6]["value"], "What should the robot do?");
    EXPECT_TRUE(agents::parse_action(conv[7]["value"].get<std::string>()).ok);
  }
  auto dpo = nlohmann::json::parse(slurp(fs::path(dir) / "dpo.json"));
  ASSERT_EQ(dpo.size(), static_cast<size_t>(s.train));
  for (const auto& e : dpo) {
    ASSERT_EQ(e.size(), 3u);
    ASSERT_EQ(e["turns"].size(), 1u);
    const auto& t = e["turns"][0];
    EXPECT_EQ(t.size(), 3u);
    EXPECT_EQ(t["human"], "<image>\nWhat should the robot do?");
    EXPECT_NE(t["chosen"], t["rejected"]);
  }
  std::istringstream eval(slurp(fs::path(dir) / "eval.jsonl"));
  std::string line;
  long lines = 0;
  while (std::getline(eval, line)) {
    auto q = nlohmann::json::parse(line);
    EXPECT_EQ(q.size(), 3u);
    EXPECT_TRUE(q["question_id"].is_string());
    EXPECT_TRUE(q["image"].is_string());
    EXPECT_TRUE(q["text"].is_string());
    ++lines;
  }
  EXPECT_EQ(lines, 5 * s.test);
  auto test = nlohmann::json::parse(slurp(fs::path(dir) / "test.json"));
  EXPECT_EQ(test.size(), static_cast<size_t>(s.test));
  auto manifest = nlohmann::json::parse(slurp(fs::path(dir) / "dataset.json"));
  EXPECT_EQ(manifest["train"], s.train);
  EXPECT_EQ(manifest["questions"].size(), 5u);
  fs::remove_all(dir);
}

TEST(Exporter, SameSeedSameBytesOtherSeedOtherData) {
  const std::string a = ::testing::TempDir() + "/socnav_dataset_a";
  const std::string b = ::testing::TempDir() + "/socnav_dataset_b";
  const std::string c = ::testing::TempDir() + "/socnav_dataset_c";
  for (const auto& d : {a, b, c}) fs::remove_all(d);
  export_dataset(frontal_suite(2), options(a), blocks);
  export_dataset(frontal_suite(2), options(b), blocks);
  ExportOptions other = options(c);
  other.seed = 5;
  export_dataset(frontal_suite(2), other, blocks);
  for (const char* f : {"sft.json", "dpo.json", "eval.jsonl", "test.json", "samples.jsonl",
                        "dataset.json", "images/000000.png", "images/000011.png"}) {
    EXPECT_EQ(slurp(fs::path(a) / f), slurp(fs::path(b) / f)) << f;
  }
  EXPECT_NE(slurp(fs::path(a) / "samples.jsonl"), slurp(fs::path(c) / "samples.jsonl"));
  // Re-exporting into an earlier export replaces it; a foreign non-empty folder is refused.
  ExportOptions fewer = options(a);
  fewer.samples = 4;
  export_dataset(frontal_suite(2), fewer, blocks);
  EXPECT_FALSE(fs::exists(fs::path(a) / "images/000011.png"));
  fs::remove(fs::path(c) / "dataset.json");
  EXPECT_THROW(export_dataset(frontal_suite(2), options(c), blocks), std::invalid_argument);
  for (const auto& d : {a, b, c}) fs::remove_all(d);
}

TEST(Exporter, BadOptionsAreRejected) {
  const std::string dir = ::testing::TempDir() + "/socnav_dataset_bad";
  fs::remove_all(dir);
  ExportOptions o = options(dir);
  o.samples = 0;
  EXPECT_THROW(export_dataset(frontal_suite(1), o, blocks), std::invalid_argument);
  o = options(dir);
  o.split = 1.5;
  EXPECT_THROW(export_dataset(frontal_suite(1), o, blocks), std::invalid_argument);
  o = options(dir);
  EXPECT_THROW(export_dataset(frontal_suite(1), o, DatasetRenderer{}), std::invalid_argument);
  o.teacher = "no-such-policy";
  EXPECT_THROW(export_dataset(frontal_suite(1), o, blocks), std::invalid_argument);
  fs::remove_all(dir);
}

// The frames (or decisions) of a dataset.json count object {action: n}.
long count_sum(const nlohmann::json& counts) {
  long sum = 0;
  for (const auto& [action, n] : counts.items()) sum += n.get<long>();
  return sum;
}

TEST(Exporter, ActionShareCapBalancesTheTeachersActions) {
  // The oracle mostly says "continue forward"; with a cap of 0.5 no action may fill more than 6
  // of the 12 frames, and the cap must actually have bitten (the uncapped export is lopsided).
  const std::string dir = ::testing::TempDir() + "/socnav_dataset_cap";
  fs::remove_all(dir);
  ExportOptions o = options(dir);
  o.teacher = "oracle";
  o.stride = 1;
  o.max_per_episode = 12;
  ExportSummary uncapped = export_dataset(frontal_suite(6), o, blocks);
  long most = 0;
  for (const auto& [action, n] : uncapped.action_counts) most = std::max(most, n);
  ASSERT_GT(most, 6) << "the uncapped frames are already balanced: the test proves nothing";
  EXPECT_EQ(uncapped.decision_action_counts, uncapped.action_counts);  // nothing was skipped

  fs::remove_all(dir);
  o.max_action_share = 0.5;
  ExportSummary capped = export_dataset(frontal_suite(6), o, blocks);
  long total = 0;
  for (const auto& [action, n] : capped.action_counts) {
    EXPECT_LE(n, 6) << action;
    total += n;
  }
  EXPECT_EQ(total, 12);
  // The decisions the cap skipped are still counted: the states' own action frequencies.
  long skipped = 0;
  for (const auto& [action, n] : capped.decision_action_counts) {
    const long frames = capped.action_counts.count(action) ? capped.action_counts.at(action) : 0;
    EXPECT_GE(n, frames) << action;
    skipped += n - frames;
  }
  EXPECT_GT(skipped, 0);
  const auto manifest = nlohmann::json::parse(slurp(fs::path(dir) / "dataset.json"));
  EXPECT_EQ(manifest["max_action_share"], 0.5);
  EXPECT_EQ(count_sum(manifest["decision_action_counts"]), total + skipped);

  o.max_action_share = 0.0;
  EXPECT_THROW(export_dataset(frontal_suite(1), o, blocks), std::invalid_argument);
  fs::remove_all(dir);
}

std::vector<nlohmann::json> jsonl(const fs::path& p) {
  std::vector<nlohmann::json> out;
  std::istringstream in(slurp(p));
  std::string line;
  while (std::getline(in, line)) out.push_back(nlohmann::json::parse(line));
  return out;
}

TEST(Exporter, ObservationSentencesOpenEveryPromptAndFactsAreWritten) {
  const std::string dir = ::testing::TempDir() + "/socnav_dataset_observation";
  fs::remove_all(dir);
  ExportOptions o = options(dir);
  o.observation = {"speed", "route"};  // written in the canonical order whatever the order given
  ExportSummary s = export_dataset(frontal_suite(3), o, blocks);
  const std::regex sentence(
      "The goal is (\\d+ m|less than 1 m) away along the route, which leads "
      "(straight ahead|straight behind|\\d+0 degrees to the (left|right))\\. "
      "The robot is (standing still|moving at \\d\\.\\d m/s|backing up at \\d\\.\\d m/s)\\.");
  for (const char* file : {"sft.json", "test.json"})
    for (const auto& e : nlohmann::json::parse(slurp(fs::path(dir) / file))) {
      const std::string obs = e["observation"].get<std::string>();
      EXPECT_TRUE(std::regex_match(obs, sentence)) << obs;
      EXPECT_EQ(e["conversations"][0]["value"], "<image>\n" + obs + "\nWhat do you perceive from the image?");
      EXPECT_EQ(e["conversations"][6]["value"], "What should the robot do?");  // later turns: plain
    }
  for (const auto& e : nlohmann::json::parse(slurp(fs::path(dir) / "dpo.json"))) {
    const std::string human = e["turns"][0]["human"].get<std::string>();
    EXPECT_EQ(human.rfind("<image>\nThe goal is ", 0), 0u) << human;
    EXPECT_NE(human.find(".\nWhat should the robot do?"), std::string::npos) << human;
    EXPECT_NE(human.find("The robot is "), std::string::npos) << human;
  }
  for (const auto& q : jsonl(fs::path(dir) / "eval.jsonl"))
    EXPECT_EQ(q["text"].get<std::string>().rfind("The goal is ", 0), 0u);
  auto manifest = nlohmann::json::parse(slurp(fs::path(dir) / "dataset.json"));
  EXPECT_EQ(manifest["observation"], nlohmann::json({"speed", "route"}));
  const auto names = manifest["fact_names"];
  ASSERT_EQ(names.size(), fact_names().size());
  long with_people = 0;
  for (const auto& row : jsonl(fs::path(dir) / "samples.jsonl")) {
    ASSERT_EQ(row["facts"].size(), names.size());
    for (const auto& v : row["facts"]) EXPECT_TRUE(v == 0 || v == 1);
    for (size_t k = 0; k < 9; ++k) with_people += row["facts"][k].get<int>();  // person_<side>_<band>
  }
  EXPECT_GT(with_people, 0) << "frontal_approach shows its person in some frames";
  EXPECT_EQ(s.train + s.test, 12);

  o.observation = {"smell"};
  EXPECT_THROW(export_dataset(frontal_suite(1), o, blocks), std::invalid_argument);
  fs::remove_all(dir);
}

TEST(Exporter, DaggerDriverVisitsTheStatesAndTheTeacherLabelsThem) {
  // `stop` drives (it never moves), goal-straight labels: every frame is a state the driver
  // reached, and its label is what the teacher says there, not what the driver did.
  const std::string dir = ::testing::TempDir() + "/socnav_dataset_dagger";
  fs::remove_all(dir);
  ExportOptions o = options(dir);
  o.driver = "stop";
  ExportSummary s = export_dataset(frontal_suite(3), o, blocks);
  EXPECT_EQ(s.driver, "stop");
  EXPECT_EQ(s.teacher, "goal-straight");
  const auto rows = jsonl(fs::path(dir) / "samples.jsonl");
  ASSERT_EQ(rows.size(), 12u);
  for (const auto& row : rows) {
    EXPECT_EQ(row["driver"], "stop");
    EXPECT_EQ(agents::parse_action(row["driver_action"].get<std::string>()).action.maneuver,
              agents::Maneuver::kStop);
    EXPECT_NE(row["action"], row["driver_action"]);
    // The robot stood still at its start: the driver, not the teacher, chose the states.
    EXPECT_NEAR(row["robot"][0].get<double>(), rows[0]["robot"][0].get<double>(), 0.05);
  }
  EXPECT_EQ(nlohmann::json::parse(slurp(fs::path(dir) / "dataset.json"))["driver"], "stop");
  fs::remove_all(dir);
}

TEST(Exporter, AppendAddsTrainFramesAndKeepsTheTestSplit) {
  const std::string dir = ::testing::TempDir() + "/socnav_dataset_append";
  fs::remove_all(dir);
  ExportOptions o = options(dir);
  ExportSummary base = export_dataset(frontal_suite(3), o, blocks);
  const std::string test_before = slurp(fs::path(dir) / "test.json");
  ExportOptions more = options(dir);
  more.append = true;
  more.driver = "stop";
  more.samples = 6;
  more.seed = 9;
  ExportSummary s = export_dataset(frontal_suite(3), more, blocks);
  EXPECT_EQ(s.train, base.train + 6);
  EXPECT_EQ(s.test, base.test);
  EXPECT_EQ(slurp(fs::path(dir) / "test.json"), test_before);
  const auto rows = jsonl(fs::path(dir) / "samples.jsonl");
  ASSERT_EQ(rows.size(), 18u);
  EXPECT_EQ(rows[12]["id"], "000012");
  EXPECT_EQ(rows[17]["driver"], "stop");
  EXPECT_TRUE(fs::exists(fs::path(dir) / "images/000017.png"));
  EXPECT_TRUE(fs::exists(fs::path(dir) / "images/000000.png"));  // earlier frames kept
  auto sft = nlohmann::json::parse(slurp(fs::path(dir) / "sft.json"));
  EXPECT_EQ(sft.size(), static_cast<size_t>(s.train));
  auto manifest = nlohmann::json::parse(slurp(fs::path(dir) / "dataset.json"));
  EXPECT_EQ(manifest["samples"], 18);
  EXPECT_EQ(manifest["seed"], 4);  // the first export's
  ASSERT_EQ(manifest["appended"].size(), 1u);
  EXPECT_EQ(manifest["appended"][0]["driver"], "stop");
  EXPECT_EQ(count_sum(manifest["action_counts"]), 18);
  // Uncapped: every decision offered became a frame, in both exports.
  EXPECT_EQ(count_sum(manifest["decision_action_counts"]), 18);
  // Other prompts or another teacher would mix data; no earlier export: nothing to append to.
  more.observation = {"route"};
  EXPECT_THROW(export_dataset(frontal_suite(1), more, blocks), std::invalid_argument);
  more.observation = {};
  more.teacher = "oracle";
  EXPECT_THROW(export_dataset(frontal_suite(1), more, blocks), std::invalid_argument);
  more.out_dir = dir + "_none";
  EXPECT_THROW(export_dataset(frontal_suite(1), more, blocks), std::invalid_argument);
  // A FIFO where an earlier file should be is a clear error, not a read that never returns.
  more.out_dir = dir;
  more.teacher = o.teacher;
  fs::remove(fs::path(dir) / "eval.jsonl");
  ASSERT_EQ(mkfifo((fs::path(dir) / "eval.jsonl").c_str(), 0600), 0);
  try {
    export_dataset(frontal_suite(1), more, blocks);
    ADD_FAILURE() << "no error for a FIFO";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("eval.jsonl"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace socnav::sim::dataset
