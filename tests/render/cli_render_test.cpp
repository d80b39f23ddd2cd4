// The CLI contract of `socnav render` and `socnav run --video/--frames`: outputs written, broken
// input exits 2. Runs the socnav binary built next to the tests.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "render/ego_renderer.h"
#include "render/image_io.h"

namespace socnav::render {
namespace {

namespace fs = std::filesystem;

const std::string kSocnav = std::string(SOCNAV_BINARY_DIR) + "/socnav";
const std::string kFrontal =
    std::string(SOCNAV_SOURCE_DIR) + "/scenarios/canonical/frontal_approach.yaml";

int socnav(const std::string& args) {
  if (!fs::exists(kSocnav)) {
    ADD_FAILURE() << kSocnav << " is missing: build the socnav target before test_render";
    return -1;
  }
  int status = std::system((kSocnav + " " + args + " > /dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

fs::path temp_dir(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("socnav_cli_render_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(CliRender, WritesFrameDepthIdsAndTopDown) {
  auto dir = temp_dir("ok");
  const std::string d = dir.string();
  ASSERT_EQ(socnav("render " + kFrontal + " --t 2 --out " + d + "/f.png --depth " + d +
                   "/d.png --ids " + d + "/i.png --topdown " + d + "/t.png --seed 3"),
            0);
  Image frame = read_png(d + "/f.png");
  EXPECT_EQ(frame.width, 384);
  EXPECT_EQ(frame.height, 384);
  int w = 0, h = 0;
  auto ids = read_png16(d + "/i.png", w, h);
  EXPECT_EQ(w, 384);
  long person_pixels = 0;
  for (auto id : ids) person_pixels += person_of(id) == 0 ? 1 : 0;
  EXPECT_GT(person_pixels, 100);  // the oncoming person is in view
  auto depth = read_png16(d + "/d.png", w, h);
  EXPECT_EQ(depth.size(), 384u * 384u);
  EXPECT_EQ(read_png(d + "/t.png").width, 384);
}

TEST(CliRender, BrokenInputExitsTwo) {
  auto dir = temp_dir("bad");
  const std::string d = dir.string();
  std::ofstream(d + "/broken.yaml") << "format: socnav/scenario@1\nname: [unclosed\n";
  EXPECT_EQ(socnav("render " + d + "/broken.yaml --t 1 --out " + d + "/f.png"), 2);
  EXPECT_EQ(socnav("render " + d + "/missing.yaml --t 1 --out " + d + "/f.png"), 2);
  EXPECT_EQ(socnav("render " + kFrontal + " --t -1 --out " + d + "/f.png"), 2);
  EXPECT_EQ(socnav("render " + kFrontal + " --t 1 --out " + d + "/no/such/dir/f.png"), 2);
  EXPECT_FALSE(fs::exists(d + "/f.png"));
}

TEST(CliRender, RunWritesVideoAndDecisionFrames) {
  auto dir = temp_dir("run");
  const std::string d = dir.string();
  ASSERT_EQ(socnav("run " + kFrontal + " --max-time 3 --out " + d + " --video --frames"), 0);
  // Decisions every 0.5 s over 3 s: t = 0, 0.5, ..., 2.5.
  long pngs = 0;
  for (const auto& e : fs::directory_iterator(d + "/frames")) pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, 6);
  EXPECT_EQ(count_video_frames(d + "/episode.mp4"), 6);
  Image first = read_video_frame(d + "/episode.mp4", 0);
  EXPECT_EQ(first.width, 2 * 384);  // camera and top-down side by side
  EXPECT_EQ(first.height, 384);
  // episode.json: one timing entry per decision, beside the decisions themselves.
  std::ifstream episode_file(d + "/episode.json");
  auto episode = nlohmann::json::parse(episode_file);
  ASSERT_EQ(episode["decisions"].size(), 6u);
  ASSERT_EQ(episode["timings"]["decisions"].size(), 6u);
  EXPECT_EQ(episode["timings"]["decisions"][1]["t"], 0.5);
  EXPECT_TRUE(episode["timings"]["decisions"][1].contains("plan"));
  // --out naming an existing file is bad input (exit 2), not a crash after the episode ran.
  EXPECT_EQ(socnav("run " + kFrontal + " --max-time 1 --out " + d + "/episode.json"), 2);

  auto physics = temp_dir("run_physics");
  ASSERT_EQ(socnav("run " + kFrontal + " --max-time 1 --out " + physics.string() +
                   " --video --video-rate physics"),
            0);
  EXPECT_EQ(count_video_frames(physics.string() + "/episode.mp4"), 20);  // 1 s at dt 0.05 s
}

}  // namespace
}  // namespace socnav::render
