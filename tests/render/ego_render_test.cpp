// Egocentric renderer: frame format, projection against an independent pinhole model, left/right
// and near/far, attribute colours, heading, gait, walls, sky and ceiling, determinism, threads.
#include <gtest/gtest.h>

#include <thread>

#include "render/ego_renderer.h"
#include "render_test_util.h"

namespace socnav::render {
namespace {

using testing::add_person;
using testing::Mask;
using testing::mask_of;
using testing::outdoor_scenario;
using testing::plain_attributes;
using testing::project;

constexpr std::uint16_t kFirstPerson = kPersonIdBase;  // id of person 0

EgoOptions with_ids_and_depth() {
  EgoOptions o;
  o.ids = true;
  o.depth = true;
  return o;
}

TEST(EgoRender, FrameSizeAndFormat) {
  auto scenario = outdoor_scenario();
  sim::Snapshot s;
  EgoFrame plain = render_ego(s, scenario);
  EXPECT_EQ(plain.width(), 384);
  EXPECT_EQ(plain.height(), 384);
  EXPECT_EQ(plain.rgb.rgb.size(), 384u * 384u * 3u);
  EXPECT_TRUE(plain.depth.empty());
  EXPECT_TRUE(plain.ids.empty());

  scenarios::CameraSpec wide = scenario.robot.camera;
  wide.image_width = 200;
  wide.image_height = 120;
  EgoOptions o = with_ids_and_depth();
  o.camera = &wide;
  EgoFrame f = render_ego(s, scenario, o);
  EXPECT_EQ(f.width(), 200);
  EXPECT_EQ(f.height(), 120);
  EXPECT_EQ(f.rgb.rgb.size(), 200u * 120u * 3u);
  EXPECT_EQ(f.depth.size(), 200u * 120u);
  EXPECT_EQ(f.ids.size(), 200u * 120u);
  // Outdoors, empty map: sky (blue, no depth) on top, ground (finite depth) at the bottom.
  const std::uint8_t* top = f.rgb.pixel(100, 2);
  EXPECT_GT(top[2], top[0] + 30);
  EXPECT_TRUE(std::isinf(f.depth_at(100, 2)));
  EXPECT_TRUE(std::isfinite(f.depth_at(100, 118)));
  EXPECT_EQ(f.id_at(100, 118), kBackgroundId);
}

TEST(EgoRender, PersonThreeMetresAheadCoversTheProjectedRegion) {
  auto scenario = outdoor_scenario();
  const auto& cam = scenario.robot.camera;
  sim::Snapshot s;
  add_person(s, 3.0, 0.0, M_PI);  // facing the robot, standing
  EgoFrame f = render_ego(s, scenario, with_ids_and_depth());
  auto m = mask_of(f, kFirstPerson);
  ASSERT_FALSE(m.empty());
  const double h = 1.7;
  // Top of the head: between 0.97 h and h tall, at about 3 m.
  EXPECT_GE(m.min_y, project(cam, 2.9, 0, h).y - 2);
  EXPECT_LE(m.min_y, project(cam, 3.1, 0, 0.97 * h).y + 2);
  // Soles: shoes reach ~0.2 m towards the camera and stay within 3 cm of the ground.
  EXPECT_GE(m.max_y, project(cam, 3.1, 0, 0.03 * h).y - 2);
  EXPECT_LE(m.max_y, project(cam, 2.75, 0, 0.0).y + 2);
  // Centred, and as wide as shoulders plus arms (0.3 to 0.8 m) at ~3 m.
  EXPECT_NEAR(0.5 * (m.min_x + m.max_x), 192.0, 3.0);
  const double width_px = m.max_x - m.min_x + 1;
  EXPECT_GE(width_px, project(cam, 3.1, -0.15, 1).x - project(cam, 3.1, 0.15, 1).x);
  EXPECT_LE(width_px, project(cam, 2.8, -0.4, 1).x - project(cam, 2.8, 0.4, 1).x);
  // Depth at the chest: the torso front is ~0.12 m in front of the body centre.
  const float d = f.depth_at(192, static_cast<int>(project(cam, 3, 0, 0.7 * h).y));
  EXPECT_GT(d, 2.75f);
  EXPECT_LT(d, 3.05f);
  // Everything else is background.
  long people_pixels = 0;
  for (auto id : f.ids) people_pixels += person_of(id) >= 0 ? 1 : 0;
  EXPECT_EQ(people_pixels, m.pixels);
}

TEST(EgoRender, LeftRightAndNearFar) {
  auto scenario = outdoor_scenario();
  sim::Snapshot s;
  add_person(s, 4.0, 1.5, M_PI);   // near, on the robot's left
  add_person(s, 9.0, -2.0, M_PI);  // far, on the right
  EgoFrame f = render_ego(s, scenario, with_ids_and_depth());
  auto near_left = mask_of(f, kFirstPerson), far_right = mask_of(f, kFirstPerson + 1);
  ASSERT_FALSE(near_left.empty());
  ASSERT_FALSE(far_right.empty());
  EXPECT_LT(near_left.max_x, 192);
  EXPECT_GT(far_right.min_x, 192);
  EXPECT_GT(near_left.pixels, 2 * far_right.pixels);
  EXPECT_GT(near_left.max_y - near_left.min_y, 1.8 * (far_right.max_y - far_right.min_y));
  // Columns follow the projection of the body centres.
  const auto& cam = scenario.robot.camera;
  EXPECT_NEAR(near_left.mean_x, project(cam, 4.0, 1.5, 1).x, 4.0);
  EXPECT_NEAR(far_right.mean_x, project(cam, 9.0, -2.0, 1).x, 3.0);
  const float d_near = f.depth_at(static_cast<int>(near_left.mean_x), static_cast<int>(near_left.mean_y));
  const float d_far = f.depth_at(static_cast<int>(far_right.mean_x), static_cast<int>(far_right.mean_y));
  EXPECT_NEAR(d_near, 4.0, 0.3);
  EXPECT_NEAR(d_far, 9.0, 0.3);

  // The camera turns with the robot: facing +y, a person at (0, 4) is straight ahead.
  sim::Snapshot turned;
  turned.robot.pose = {0, 0, M_PI / 2};
  add_person(turned, 0.0, 4.0, -M_PI / 2);
  auto ahead = mask_of(render_ego(turned, scenario, with_ids_and_depth()), kFirstPerson);
  ASSERT_FALSE(ahead.empty());
  EXPECT_NEAR(ahead.mean_x, 192.0, 3.0);
  // Behind the robot: not drawn at all.
  sim::Snapshot behind;
  add_person(behind, -3.0, 0.0, 0.0);
  EXPECT_TRUE(mask_of(render_ego(behind, scenario, with_ids_and_depth()), kFirstPerson).empty());
}

TEST(EgoRender, AttributeColoursAppearInThePersonsPixels) {
  auto scenario = outdoor_scenario();
  const auto& cam = scenario.robot.camera;
  sim::PersonAttributes a = plain_attributes();
  a.shirt = {200, 30, 30};
  a.trousers = {30, 160, 40};
  a.hat = true;
  a.hat_colour = {30, 40, 210};
  sim::Snapshot s;
  add_person(s, 2.5, 0.0, M_PI, 0.0, a);
  EgoFrame f = render_ego(s, scenario, with_ids_and_depth());
  const double h = a.height;
  auto row = [&](double z) { return static_cast<int>(project(cam, 2.45, 0, z).y); };
  auto col = [&](double y) { return static_cast<int>(project(cam, 2.45, y, 1).x); };
  auto shirt = testing::mean_colour(f, kFirstPerson, row(0.75 * h), row(0.6 * h), col(0.1), col(-0.1));
  ASSERT_GT(shirt.n, 50);
  EXPECT_GT(shirt.r, 2 * shirt.g);
  EXPECT_GT(shirt.r, 2 * shirt.b);
  auto legs = testing::mean_colour(f, kFirstPerson, row(0.4 * h), row(0.15 * h), col(0.12), col(-0.12));
  ASSERT_GT(legs.n, 50);
  EXPECT_GT(legs.g, 1.5 * legs.r);
  EXPECT_GT(legs.g, 1.5 * legs.b);
  auto m = mask_of(f, kFirstPerson);
  auto hat = testing::mean_colour(f, kFirstPerson, m.min_y, m.min_y + 4, 0, f.width());
  ASSERT_GT(hat.n, 5);
  EXPECT_GT(hat.b, 1.5 * hat.r);
  EXPECT_GT(hat.b, 1.5 * hat.g);
}

// Rows of the torso (0.55 h to 0.8 h) for a person 3 m ahead.
Mask torso_band(const EgoFrame& f, const scenarios::CameraSpec& cam) {
  return mask_of(f, kFirstPerson, static_cast<int>(project(cam, 3, 0, 0.8 * 1.7).y),
                 static_cast<int>(project(cam, 3, 0, 0.55 * 1.7).y));
}

TEST(EgoRender, BagSitsOnTheBackSoItShowsTheHeading) {
  auto scenario = outdoor_scenario();
  const auto& cam = scenario.robot.camera;
  sim::PersonAttributes with_bag = plain_attributes();
  with_bag.bag = true;
  auto render_one = [&](double heading, const sim::PersonAttributes& a) {
    sim::Snapshot s;
    add_person(s, 3.0, 0.0, heading, 0.0, a);
    return torso_band(render_ego(s, scenario, with_ids_and_depth()), cam);
  };
  // Walking to the robot's left (+y), the back and the bag face image-right; and vice versa.
  auto left_bag = render_one(M_PI / 2, with_bag), left_plain = render_one(M_PI / 2, plain_attributes());
  auto right_bag = render_one(-M_PI / 2, with_bag);
  EXPECT_GT(left_bag.pixels, left_plain.pixels + 40);
  EXPECT_GT(left_bag.max_x, left_plain.max_x + 3);
  EXPECT_LT(right_bag.min_x, left_plain.min_x - 3);
}

TEST(EgoRender, LegsSwingWithGaitPhaseOnlyWhenWalking) {
  auto scenario = outdoor_scenario();
  const auto& cam = scenario.robot.camera;
  auto legs = [&](double speed, double phase) {
    sim::Snapshot s;
    add_person(s, 3.0, 0.0, M_PI / 2, speed, plain_attributes(), phase);
    EgoFrame f = render_ego(s, scenario, with_ids_and_depth());
    return std::make_pair(mask_of(f, kFirstPerson, static_cast<int>(project(cam, 3, 0, 0.3).y),
                                  static_cast<int>(project(cam, 3, 0, 0.0).y) + 3),
                          f.ids);
  };
  auto [together, ids_together] = legs(1.3, 0.0);
  auto [apart, ids_apart] = legs(1.3, M_PI / 2);  // stride at its widest
  EXPECT_GT(apart.max_x - apart.min_x, together.max_x - together.min_x + 8);
  EXPECT_NE(ids_together, ids_apart);
  // Standing still, the phase changes nothing.
  EXPECT_EQ(legs(0.0, 0.0).second, legs(0.0, M_PI / 2).second);
}

TEST(EgoRender, WallsDoorsAndCeiling) {
  auto scenario = outdoor_scenario(
      "  surface: sidewalk\n"
      "  walls:\n    - {points: [[6, -20], [6, 20]], height: 3, thickness: 0.2}\n"
      "  doors:\n    - {from: [5.9, 2.0], to: [5.9, 3.2]}\n");
  sim::Snapshot s;
  EgoFrame f = render_ego(s, scenario, with_ids_and_depth());
  EXPECT_EQ(f.id_at(192, 192), kWallIdBase);
  EXPECT_NEAR(f.depth_at(192, 192), 5.9, 0.05);  // wall face, 0.1 m before its centre line
  // The wall is 3 m high: its top edge projects to row ~117, sky above it.
  EXPECT_EQ(f.id_at(192, 130), kWallIdBase);
  EXPECT_EQ(f.id_at(192, 100), kBackgroundId);
  EXPECT_TRUE(std::isinf(f.depth_at(192, 100)));
  // ... and the door frame is on the left (+y) at 2 to 3.2 m.
  bool door = false;
  for (int x = 0; x < 192; ++x) door = door || f.id_at(x, 150) == kDoorIdBase;
  EXPECT_TRUE(door);

  auto indoor = outdoor_scenario(
      "  surface: indoor\n  indoor: true\n"
      "  walls:\n    - [[-1, -3], [30, -3]]\n    - [[-1, 3], [30, 3]]\n");
  EgoFrame room = render_ego(s, indoor, with_ids_and_depth());
  // Ceiling at 2.5 m above the camera: finite depth, no sky blue.
  EXPECT_TRUE(std::isfinite(room.depth_at(192, 2)));
  const std::uint8_t* top = room.rgb.pixel(192, 2);
  EXPECT_LT(std::abs(top[2] - top[0]), 20);
}

TEST(EgoRender, LaterRegionsCoverEarlierOnes) {
  auto scenario = outdoor_scenario(
      "  surface: sidewalk\n  regions:\n"
      "    - {surface: road, polygon: [[0, -10], [40, -10], [40, 0], [0, 0]]}\n"
      "    - {surface: grass, polygon: [[0, -10], [40, -10], [40, -5], [0, -5]]}\n");
  sim::Snapshot s;
  s.robot.pose = {0, 0, -M_PI / 2};  // look along -y: sidewalk, then road, then grass
  EgoFrame f = render_ego(s, scenario, with_ids_and_depth());
  const auto& cam = scenario.robot.camera;
  // Robot faces -y, so world (x, y) = (2, -d) appears at camera "forward" d, "left" +2 ...
  auto pixel_at = [&](double ahead, double left) {
    auto p = project(cam, ahead, left, 0.0);
    return f.rgb.pixel(static_cast<int>(p.x), static_cast<int>(p.y));
  };
  const std::uint8_t* road = pixel_at(3.0, 2.0);   // world (2, -3): road
  const std::uint8_t* grass = pixel_at(7.0, 2.0);  // world (2, -7): road and grass: grass wins
  const std::uint8_t* walk = pixel_at(3.0, -2.0);  // world (-2, -3): no region: sidewalk
  EXPECT_LT(road[0] + road[1] + road[2], walk[0] + walk[1] + walk[2] - 120);
  EXPECT_GT(grass[1], grass[0] + 15);
  EXPECT_GT(grass[1], grass[2] + 15);
}

TEST(EgoRender, SameStateSameBytesAndSeededNoise) {
  auto scenario = outdoor_scenario();
  sim::Snapshot s;
  for (int i = 0; i < 8; ++i) add_person(s, 3.0 + i, -2.0 + 0.6 * i, 0.4 * i, 1.0, plain_attributes(), 0.7 * i);
  EgoFrame a = render_ego(s, scenario, with_ids_and_depth());
  EgoFrame b = render_ego(s, scenario, with_ids_and_depth());
  EXPECT_EQ(a.rgb.rgb, b.rgb.rgb);
  EXPECT_EQ(a.ids, b.ids);
  EXPECT_EQ(a.depth, b.depth);
  EgoRenderer fresh;  // a second context gives the same bytes
  EXPECT_EQ(fresh.render(s, scenario, with_ids_and_depth()).rgb.rgb, a.rgb.rgb);

  scenarios::CameraSpec noisy = scenario.robot.camera;
  noisy.noise = true;
  EgoOptions o;
  o.camera = &noisy;
  o.noise_seed = 11;
  EgoFrame n1 = render_ego(s, scenario, o), n2 = render_ego(s, scenario, o);
  EXPECT_EQ(n1.rgb.rgb, n2.rgb.rgb);
  EXPECT_NE(n1.rgb.rgb, a.rgb.rgb);
  o.noise_seed = 12;
  EXPECT_NE(render_ego(s, scenario, o).rgb.rgb, n1.rgb.rgb);
}

TEST(EgoRender, CachedMapsMatchFreshRenders) {
  auto street = outdoor_scenario();
  auto walled = outdoor_scenario("  surface: grass\n  walls:\n    - [[5, -5], [5, 5]]\n");
  sim::Snapshot s;
  add_person(s, 3.0, 0.5, M_PI);
  EgoRenderer renderer;
  auto first = renderer.render(s, street).rgb.rgb;
  auto other = renderer.render(s, walled).rgb.rgb;
  EXPECT_NE(first, other);
  EXPECT_EQ(renderer.render(s, street).rgb.rgb, first);
  EgoRenderer fresh;
  EXPECT_EQ(fresh.render(s, walled).rgb.rgb, other);
}

TEST(EgoRender, TwoThreadsRenderAtOnce) {
  auto scenario = outdoor_scenario();
  sim::Snapshot s1, s2;
  add_person(s1, 3.0, 0.5, M_PI, 1.0);
  add_person(s2, 5.0, -1.0, 0.3, 1.2);
  add_person(s2, 7.0, 1.0, 2.0, 0.8);
  const auto want1 = render_ego(s1, scenario).rgb.rgb;
  const auto want2 = render_ego(s2, scenario).rgb.rgb;
  std::vector<std::vector<std::uint8_t>> got1, got2;
  std::thread t1([&] {
    for (int i = 0; i < 6; ++i) got1.push_back(render_ego(s1, scenario).rgb.rgb);
  });
  std::thread t2([&] {
    for (int i = 0; i < 6; ++i) got2.push_back(render_ego(s2, scenario).rgb.rgb);
  });
  t1.join();
  t2.join();
  for (const auto& g : got1) EXPECT_EQ(g, want1);
  for (const auto& g : got2) EXPECT_EQ(g, want2);
}

TEST(EgoRender, PersonIdBeyondTheIdRangeIsRejected) {
  auto scenario = outdoor_scenario();
  sim::Snapshot s;
  add_person(s, 3.0, 0.0, 0.0);
  s.people[0].id = kMaxPersonId + 1;
  EXPECT_THROW(render_ego(s, scenario), std::length_error);
}

}  // namespace
}  // namespace socnav::render
