// Same scenario and seed, same bytes: across runs and with two episodes running at once.
#include <gtest/gtest.h>

#include <thread>

#include "crowd_test_util.h"

namespace socnav {
namespace {

std::string busy_scenario(const std::string& model) {
  return crowd_test::scenario_yaml(
      "  model: " + model + "\n"
      "  attributes: {radius: [0.2, 0.3], preferred_speed: [1.0, 1.4]}\n"
      "  people:\n"
      "    - {start: [0, -0.8], group: 0}\n"
      "    - {start: [0, 0], group: 0}\n"
      "    - {start: [6, 3], group: 1}\n"
      "    - {start: [7, 3], group: 1}\n"
      "    - {start: [10, 0], behaviour: {type: waypoints, waypoints: [[0, 0], [10, 0]], loop: true}, reaction: scared}\n"
      "  groups:\n"
      "    - {formation: walk, waypoints: [[12, 0], [0, 0]], loop: true}\n"
      "    - {formation: conversation, centre: [6.5, 3.5]}\n"
      "  spawns:\n"
      "    - {region: [[0, 5], [8, 5], [8, 9], [0, 9]], count: 6, behaviour: wander, reaction: curious}\n"
      "    - {type: source, region: [[-3, -3], [-1, -3], [-1, -1], [-3, -1]], rate: 2, max: 5, "
      "sink: [[12, -3], [14, -3], [14, 3], [12, 3]]}\n",
      "[2, -4, 0.5]", "[8, -4]", 12);
}

std::string csv(const std::string& yaml, std::uint64_t seed) {
  return sim::trajectory_csv(crowd_test::run(yaml, "goal-straight", seed).log);
}

TEST(Determinism, SameSeedSameBytesForOneAndTwoThreads) {
  for (const char* model : {"sfm", "orca"}) {
    const std::string yaml = busy_scenario(model);
    const std::string sequential = csv(yaml, 5);
    EXPECT_EQ(sequential, csv(yaml, 5)) << model;
    std::string a, b;
    std::thread ta([&] { a = csv(yaml, 5); });
    std::thread tb([&] { b = csv(yaml, 5); });
    ta.join();
    tb.join();
    EXPECT_EQ(a, sequential) << model;
    EXPECT_EQ(b, sequential) << model;
    EXPECT_NE(csv(yaml, 6), sequential) << model << ": the seed must matter";
  }
}

}  // namespace
}  // namespace socnav
