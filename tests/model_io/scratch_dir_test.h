#pragma once
// A gtest fixture with a fresh scratch folder per test (removed afterwards), a way to write text
// files into it, and the check every broken-input test makes: one InputError whose message names
// the file/tensor and says what was expected.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/input_error.h"

namespace socnav::model {

class ScratchDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = std::filesystem::temp_directory_path() /
            ("socnav_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->test_suite_name() + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(root_);
  }
  void TearDown() override { std::filesystem::remove_all(root_); }

  std::string path(const std::string& rel) const { return (root_ / rel).string(); }

  // Writes `text` to root/rel (creating sub-folders) and returns the path.
  std::string write(const std::string& rel, const std::string& text) {
    std::filesystem::path p = root_ / rel;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

  // Expects fn() to throw InputError whose message contains every fragment.
  template <class F>
  void expect_input_error(F&& fn, const std::vector<std::string>& fragments) {
    try {
      fn();
      ADD_FAILURE() << "expected InputError";
    } catch (const InputError& e) {
      for (const auto& f : fragments)
        EXPECT_NE(std::string(e.what()).find(f), std::string::npos)
            << "message '" << e.what() << "' lacks '" << f << "'";
    }
  }

  std::filesystem::path root_;
};

}  // namespace socnav::model
