// `socnav dataset` through the CLI with the real OSMesa renderer: id-image visibility, frames at
// the camera's size, and exit code 2 for bad input.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "model/train/png_image.h"

namespace {

namespace fs = std::filesystem;

int socnav(const std::string& args) {
  const std::string cmd = std::string(SOCNAV_BINARY_DIR) + "/socnav " + args + " > /dev/null 2>&1";
  return WEXITSTATUS(std::system(cmd.c_str()));
}

TEST(DatasetCli, RendersFramesAndUsesTheIdImage) {
  const fs::path out = fs::path(::testing::TempDir()) / "socnav_dataset_cli";
  fs::remove_all(out);
  const std::string scenario = std::string(SOCNAV_SOURCE_DIR) + "/scenarios/canonical/frontal_approach.yaml";
  ASSERT_EQ(socnav("dataset " + scenario + " --out " + out.string() + " --samples 4 --stride 4 --seed 1"), 0);
  std::ifstream in(out / "dataset.json");
  auto manifest = nlohmann::json::parse(in);
  EXPECT_EQ(manifest["visibility"], "id-image");
  EXPECT_EQ(manifest["train"].get<int>() + manifest["test"].get<int>(), 4);
  auto frame = socnav::model::train::read_png((out / "images" / "000000.png").string());
  EXPECT_EQ(frame.width, 384);
  EXPECT_EQ(frame.height, 384);
  // Bad input: exit 2 with one message (each socnav start costs about a second of CPU: one case
  // here, the rest at library level in exporter_test.cpp).
  EXPECT_EQ(socnav("dataset " + scenario + " --out " + out.string() + " --teacher nobody"), 2);
  fs::remove_all(out);
}

}  // namespace
