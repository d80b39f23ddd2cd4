// Top-down view, side-by-side composites, PNG (8- and 16-bit) and MP4 writing, broken paths.
#include <gtest/gtest.h>

#include <filesystem>

#include "render/image_io.h"
#include "render/topdown.h"
#include "render_test_util.h"
#include "common/input_error.h"

namespace socnav::render {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("socnav_render_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(TopDown, DrawsPeopleRobotPlanAndText) {
  auto scenario = testing::outdoor_scenario();
  sim::Snapshot s;
  sim::PersonAttributes a = testing::plain_attributes();
  a.shirt = {220, 20, 20};
  testing::add_person(s, 2.0, 0.0, M_PI, 1.0, a);   // 2 m ahead of the robot
  testing::add_person(s, 0.0, 3.0, 0.0, 0.0);
  s.people[1].group = 0;
  testing::add_person(s, 0.8, 3.0, 0.0, 0.0);
  s.people[2].group = 0;
  TopDownOptions options;  // 384 px over 16 m: 24 px per metre, robot in the centre
  Image plain = render_topdown(s, scenario, {}, options);
  ASSERT_EQ(plain.width, 384);
  ASSERT_EQ(plain.height, 384);
  const std::uint8_t* person = plain.pixel(192 + 48, 192 - 3);  // beside the heading tick
  EXPECT_GT(person[0], 180);
  EXPECT_LT(person[1], 60);
  const std::uint8_t* robot = plain.pixel(190, 195);
  EXPECT_GT(robot[0] + robot[1] + robot[2], 700);  // white body

  TopDownOverlay overlay;
  for (int i = 0; i <= 10; ++i) overlay.plan.push_back({0.0, -0.3 * i, -M_PI / 2});
  overlay.text = "The robot should turn right at a slow speed.";
  Image with = render_topdown(s, scenario, overlay, options);
  EXPECT_NE(with.rgb, plain.rgb);
  // The plan (downwards, -y) is drawn in blue below the robot.
  const std::uint8_t* plan = with.pixel(192, 192 + 48);
  EXPECT_GT(plan[2], plan[0] + 80);
  // The answer sits on a dark band at the bottom.
  const std::uint8_t* band = with.pixel(2, 383);
  EXPECT_LT(band[0] + band[1] + band[2], 200);
  EXPECT_EQ(render_topdown(s, scenario, overlay, options).rgb, with.rgb);  // deterministic
}

TEST(ImageIo, PngRoundTripsAndSideBySide) {
  auto dir = temp_dir("png");
  Image a;
  a.width = 5;
  a.height = 3;
  for (int i = 0; i < 15; ++i) a.rgb.insert(a.rgb.end(), {static_cast<std::uint8_t>(i * 10), 7, 250});
  write_png((dir / "a.png").string(), a);
  Image back = read_png((dir / "a.png").string());
  EXPECT_EQ(back.width, 5);
  EXPECT_EQ(back.height, 3);
  EXPECT_EQ(back.rgb, a.rgb);

  Image b;
  b.width = 2;
  b.height = 5;
  b.rgb.assign(2 * 5 * 3, 99);
  Image ab = side_by_side(a, b);
  EXPECT_EQ(ab.width, 7);
  EXPECT_EQ(ab.height, 5);
  EXPECT_EQ(ab.pixel(0, 1)[0], a.pixel(0, 0)[0]);  // a is centred vertically
  EXPECT_EQ(ab.pixel(6, 4)[0], 99);

  std::vector<float> depth = {0.5f, 2.25f, std::numeric_limits<float>::infinity(), 70.0f};
  write_depth_png((dir / "d.png").string(), depth, 2, 2);
  int w = 0, h = 0;
  auto mm = read_png16((dir / "d.png").string(), w, h);
  EXPECT_EQ(w, 2);
  EXPECT_EQ(h, 2);
  EXPECT_EQ(mm, (std::vector<std::uint16_t>{500, 2250, 0, 0}));
  std::vector<std::uint16_t> ids = {0, 1, kWallIdBase + 3, 65535};
  write_ids_png((dir / "i.png").string(), ids, 4, 1);
  EXPECT_EQ(read_png16((dir / "i.png").string(), w, h), ids);

  EXPECT_THROW(write_png((dir / "missing" / "x.png").string(), a), InputError);
  EXPECT_THROW(read_png((dir / "nothing.png").string()), InputError);
  EXPECT_THROW(read_png16((dir / "a.png").string(), w, h), InputError);  // 8-bit colour
}

TEST(ImageIo, VideoHasEveryFrame) {
  auto dir = temp_dir("video");
  const std::string path = (dir / "v.mp4").string();
  {
    VideoWriter video(path, 10.0);
    for (int i = 0; i < 7; ++i) {
      Image f;
      f.width = 64;
      f.height = 48;
      f.rgb.assign(64 * 48 * 3, static_cast<std::uint8_t>(30 * i));
      video.add(f);
    }
    EXPECT_EQ(video.frames(), 7);
    Image wrong;
    wrong.width = 32;
    wrong.height = 32;
    wrong.rgb.assign(32 * 32 * 3, 0);
    EXPECT_THROW(video.add(wrong), std::invalid_argument);
  }
  EXPECT_EQ(count_video_frames(path), 7);
  Image last = read_video_frame(path, 6);
  EXPECT_EQ(last.width, 64);
  EXPECT_NEAR(last.pixel(32, 24)[1], 180, 12);  // lossy codec: close, not equal
  EXPECT_THROW(VideoWriter((dir / "no" / "v.mp4").string(), 10.0).add(last), InputError);
}

}  // namespace
}  // namespace socnav::render
