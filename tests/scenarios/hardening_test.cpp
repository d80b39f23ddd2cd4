// Hardening (issue 14), the scenario/YAML side: every bad input is one InputError (exit 2 through
// the CLI) on one line naming FILE:LINE:COL where there is a file, bounded in time and memory.
// Cases that could hang (a FIFO, /dev/zero) run through the binary under `timeout` and a 4 GB
// address-space limit, so a regression fails the test instead of hanging the run.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>

#include "agents/crowd/crowd.h"
#include "render/image_io.h"
#include "scenarios/library.h"
#include "scenarios/scenario.h"
#include "scenarios/value.h"
#include "common/utf8.h"
#include "tests/memory_limit.h"

namespace socnav::scenarios {
namespace {

namespace fs = std::filesystem;

// A valid scenario's first three lines; cases append to it (line 4 on).
const std::string kBase =
    "format: socnav/scenario@1\n"
    "name: t\n"
    "robot: {start: [0, 0, 0], goal: [5, 0]}\n";

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// One line, starting with `where` (FILE:LINE:COL: ...), containing `text`.
#define EXPECT_ONE_LINE_ERROR(e, where, text)                                  \
  do {                                                                        \
    const std::string e_ = (e);                                               \
    EXPECT_EQ(e_.find('\n'), std::string::npos) << "got: " << e_;             \
    EXPECT_EQ(e_.rfind(where, 0), 0u) << "expected to start with " << (where) \
                                      << ", got: " << e_;                     \
    EXPECT_NE(e_.find(text), std::string::npos) << "got: " << e_;             \
  } while (0)

struct CliRun {
  int code = -1;
  std::string out;
  double seconds = 0;
};

// build/socnav with stdout and stderr together, killed after 15 s, in 4 GB (tests/memory_limit.h).
CliRun socnav(const std::string& args) {
  const std::string cmd = std::string(socnav::testing::memory_limit_prefix()) +
                          "timeout -s KILL 15 " + std::string(SOCNAV_BINARY_DIR) + "/socnav " +
                          args + " 2>&1";
  CliRun r;
  auto t0 = std::chrono::steady_clock::now();
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.seconds = seconds_since(t0);
  return r;
}

// Exit 2, exactly one line "socnav: error: WHERE...TEXT...", within the limits.
#define EXPECT_CLI_ERROR(run, where, text)                                                \
  do {                                                                                    \
    const CliRun r_ = (run);                                                              \
    EXPECT_EQ(r_.code, 2) << r_.out;                                                      \
    ASSERT_FALSE(r_.out.empty());                                                         \
    EXPECT_EQ(r_.out.find('\n'), r_.out.size() - 1) << "not one line: " << r_.out;        \
    EXPECT_EQ(r_.out.rfind(std::string("socnav: error: ") + (where), 0), 0u) << r_.out;   \
    EXPECT_NE(r_.out.find(text), std::string::npos) << r_.out;                            \
    EXPECT_LT(r_.seconds, 15.0);                                                          \
  } while (0)

class Hardening : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("socnav_hardening_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return (dir_ / name).string();
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // A symlink loop (a -> b -> a) and a FIFO in the temp folder.
  void make_specials() {
    fs::create_symlink(dir_ / "loop_b", dir_ / "loop_a");
    fs::create_symlink(dir_ / "loop_a", dir_ / "loop_b");
    ASSERT_EQ(::mkfifo(path("fifo").c_str(), 0600), 0);
  }
  std::string run_args(const std::string& file) const {
    return "run " + file + " --out " + path("out");
  }
  fs::path dir_;
};

// The one UTF-8 check and the one escape for echoed input (common/utf8.h).
TEST(HardeningText, Utf8CheckAndMessageEscape) {
  EXPECT_EQ(utf8_invalid_offset("caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80"),
            std::string::npos);
  EXPECT_EQ(utf8_invalid_offset("ab\xC0\xAF"), 2u);         // overlong
  EXPECT_EQ(utf8_invalid_offset("\xF4\x90\x80\x80"), 0u);  // above U+10FFFF
  EXPECT_EQ(utf8_invalid_offset("\xED\xA0\x80"), 0u);       // surrogate
  EXPECT_EQ(utf8_invalid_offset("x\xE2\x82"), 1u);           // truncated
  EXPECT_EQ(escape_for_message("a\nb\r\tc\x01\x7F\xFF caf\xC3\xA9"),
            "a\\nb\\r\\tc\\x01\\x7F\\xFF caf\xC3\xA9");
  EXPECT_EQ(escape_for_message("\xC2\x85|\xE2\x80\xA8|\xE2\x80\xA9"),
            "\\u0085|\\u2028|\\u2029");  // NEL and line/paragraph separators
  const std::string once = escape_for_message("x\n\xFF");
  EXPECT_EQ(escape_for_message(once), once);  // idempotent: re-thrown messages stay as is
  InputError e({"f\ng.yaml", 2, 3}, "bad '\xFF\n'");
  EXPECT_STREQ(e.what(), "f\\ng.yaml:2:3: bad '\\xFF\\n'");
}

// ---- Class 1: numbers out of range are located input errors, not vector::max_size (exit 1).

TEST_F(Hardening, HugeCoordinatesAreRangeErrorsWhereverAPointIsRead) {
  const std::string msg = "coordinate out of range: expected |x|, |y| <= 1e+06 m, got 1e300";
  EXPECT_ONE_LINE_ERROR(
      error_of([] {
        load_scenario_text(
            "format: socnav/scenario@1\nname: t\nrobot: {start: [0, 0, 0], goal: [1e300, 0]}\n",
            "bad.yaml");
      }),
      "bad.yaml:3:34: robot.goal[0]: ", msg);
  const std::pair<std::string, std::string> cases[] = {
      {"crowd:\n  people:\n    - {start: [2, 2], behaviour: {type: waypoints, "
       "waypoints: [[3, 3], [1e300, 0]]}}\n",
       "bad.yaml:6:"},
      {"crowd:\n  spawns:\n    - {region: [[0, 3], [1e300, 3], [0, 4]], count: 1}\n",
       "bad.yaml:6:"},
      {"crowd:\n  groups:\n    - {formation: walk, waypoints: [[0, 1e300]]}\n"
       "  people:\n    - {start: [2, 2], group: 0}\n",
       "bad.yaml:6:"},
      {"crowd:\n  people:\n    - {start: [2, 2], behaviour: {type: queue, head: [1e300, 3]}}\n",
       "bad.yaml:6:"},
      {"map:\n  doors: [{from: [0, 0], to: [1e300, 0]}]\n", "bad.yaml:5:"},
  };
  for (const auto& [yaml, where] : cases) {
    SCOPED_TRACE(yaml);
    EXPECT_ONE_LINE_ERROR(error_of([&] {
                            Scenario s = load_scenario_text(kBase + yaml, "bad.yaml");
                            agents::Crowd crowd(s, 0);
                          }),
                          where, msg);
  }
  // A person's radius is ranged at load time too (it was only checked after the grid was sized).
  EXPECT_ONE_LINE_ERROR(error_of([] {
                          load_scenario_text(kBase +
                                                 "crowd:\n  attributes: {radius: 1e300}\n"
                                                 "  people:\n    - {start: [2, 2]}\n",
                                             "bad.yaml");
                        }),
                        "bad.yaml:5:24: crowd.attributes.radius: ", "expected a number in [0.1, 0.6]");
  // A density over a huge region would place billions of people: refused like count: > 100000.
  EXPECT_ONE_LINE_ERROR(error_of([] {
                          Scenario s = load_scenario_text(
                              kBase + "crowd:\n  spawns:\n    - {region: [[10, 10], [1e6, 10], "
                                      "[10, 1e6]], density: 10}\n",
                              "bad.yaml");
                          agents::Crowd crowd(s, 0);
                        }),
                        "bad.yaml:6:", "more than 100000");
  // Through the binary: exit 2, one line, before any episode runs.
  write("big.yaml", "format: socnav/scenario@1\nname: t\nrobot: {start: [0, 0, 0], goal: [5, 0]}\n"
                    "crowd:\n  spawns:\n    - {region: [[0, 3], [1e300, 3], [0, 4]], count: 1}\n");
  EXPECT_CLI_ERROR(socnav(run_args(path("big.yaml"))), path("big.yaml") + ":6:", msg);
}

// ---- Class 1: text from YAML is UTF-8, checked once at load time (run used to compute the
// whole episode and then fail writing JSON).

TEST_F(Hardening, YamlTextMustBeUtf8WithoutControlCharacters) {
  auto load = [](const std::string& yaml) {
    return error_of([&] { load_scenario_text(yaml, "bad.yaml"); });
  };
  EXPECT_ONE_LINE_ERROR(load("format: socnav/scenario@1\nname: t\xff\xfe\n"), "bad.yaml:2:8: ",
                        "invalid UTF-8 (byte 0xFF)");
  // Anywhere in the text: a key, a description, a comment, a truncated sequence at the end.
  EXPECT_ONE_LINE_ERROR(load(kBase + "k\xc3\x28: 1\n"), "bad.yaml:4:2: ", "invalid UTF-8");
  EXPECT_ONE_LINE_ERROR(load(kBase + "description: |\n  fine\n  caf\xe9\n"), "bad.yaml:6:6: ",
                        "invalid UTF-8 (byte 0xE9)");
  EXPECT_ONE_LINE_ERROR(load(kBase + "# \xed\xa0\x80 a surrogate\n"), "bad.yaml:4:3: ",
                        "invalid UTF-8");
  EXPECT_ONE_LINE_ERROR(load(kBase + "description: x\xe2\x82"), "bad.yaml:4:15: ",
                        "invalid UTF-8");
  // An escaped surrogate would decode to invalid UTF-8: yaml-cpp refuses it, located.
  EXPECT_ONE_LINE_ERROR(load(kBase + "description: \"\\ud800\"\n"), "bad.yaml:4:", "unicode");
  EXPECT_ONE_LINE_ERROR(load("format: socnav/scenario@1\nname: a\x01" "b\n"), "bad.yaml:2:8: ",
                        "control character 0x01");
  // Valid UTF-8 is kept as written.
  EXPECT_EQ(load_scenario_text(kBase + "description: caf\xc3\xa9 \xe2\x86\x92 \xf0\x9f\x9a\xb6\n",
                               "ok.yaml")
                .description,
            "caf\xc3\xa9 \xe2\x86\x92 \xf0\x9f\x9a\xb6");
  write("utf.yaml", "format: socnav/scenario@1\nname: t\xff\nrobot: {start: [0, 0, 0], goal: [5, 0]}\n");
  EXPECT_CLI_ERROR(socnav(run_args(path("utf.yaml"))), path("utf.yaml") + ":2:8: ",
                   "invalid UTF-8");
  CliRun v = socnav("scenarios validate " + path("utf.yaml"));
  EXPECT_EQ(v.code, 2) << v.out;  // validate used to accept it
}

TEST(HardeningCli, ActionParseRefusesInvalidUtf8) {
  CliRun r = socnav("action parse \"$(printf 'go \\377 left')\"");
  EXPECT_CLI_ERROR(r, "text 1: ", "invalid UTF-8 at byte 4 (0xFF)");
  EXPECT_NE(r.out.find("'go \\xFF left'"), std::string::npos) << r.out;  // echoed escaped
  CliRun two = socnav("action parse 'go left' \"$(printf 'stop\\n\\300')\"");
  EXPECT_CLI_ERROR(two, "text 2: ", "'stop\\n\\xC0'");
  CliRun ok = socnav("action parse 'turn left'");
  EXPECT_EQ(ok.code, 0) << ok.out;
}

// ---- Class 1, 2 and 6: outside files named by extends: are regular files read by the one
// reader; a folder, FIFO, device, symlink loop or over-long name is an error at extends:.

TEST_F(Hardening, ExtendsReadsOnlyRegularFiles) {
  make_specials();
  fs::create_directories(dir_ / "folder");
  const std::string long_name(5000, 'a');
  const std::pair<std::string, std::string> cases[] = {
      {"folder", "is a folder, expected a file"},                  // class 6: used to validate
      {"loop_a", "Too many levels of symbolic links"},             // was filesystem_error, exit 1
      {long_name + ".yaml", "File name too long"},                 // was filesystem_error, exit 1
      {"/dev/zero", "is not a regular file"},                      // used to never return
  };
  for (const auto& [target, text] : cases) {
    SCOPED_TRACE(target.substr(0, 40));
    std::string child = write("child.yaml", "extends: " + target + "\nname: c\n");
    auto t0 = std::chrono::steady_clock::now();
    EXPECT_ONE_LINE_ERROR(error_of([&] { load_scenario(child); }), child + ":1:10: extends: ",
                          text);
    EXPECT_LT(seconds_since(t0), 5.0);
    // The library walk and validate agree: exit 2 with the file's line.
    CliRun v = socnav("scenarios validate " + child);
    EXPECT_EQ(v.code, 2) << v.out;
    EXPECT_NE(v.out.find(child + ":1:10: extends: "), std::string::npos) << v.out;
  }
  // The FIFO only through the binary, under a timeout: a regression must not hang this test.
  std::string child = write("child.yaml", "extends: fifo\nname: c\n");
  EXPECT_CLI_ERROR(socnav(run_args(child)), child + ":1:10: extends: ", "is not a regular file");
  std::string zero = write("zero.yaml", "extends: /dev/zero\nname: c\n");
  EXPECT_CLI_ERROR(socnav(run_args(zero)), zero + ":1:10: extends: ", "is not a regular file");
  std::string lng = write("long.yaml", "extends: " + long_name + "\nname: c\n");
  EXPECT_CLI_ERROR(socnav(run_args(lng)), lng + ":1:10: extends: ", "File name too long");
}

// ---- The same for a replay behaviour's file: (read when the crowd is built).

TEST_F(Hardening, ReplayFileReadsOnlyRegularFiles) {
  make_specials();
  fs::create_directories(dir_ / "folder");
  auto scenario = [&](const std::string& file) {
    return write("replay.yaml", kBase + "crowd:\n  people:\n    - {behaviour: {type: replay, file: " +
                                    file + ", id: 1}}\n");
  };
  const std::string where = ":6:40: crowd.people[0].behaviour.file: ";
  const std::pair<std::string, std::string> cases[] = {
      {"folder", "is a folder, expected a file"},
      {"loop_a", "Too many levels of symbolic links"},
      {std::string(5000, 'b') + ".csv", "File name too long"},
      {"/dev/zero", "is not a regular file"},
      {"missing.csv", "no such track file"},
  };
  for (const auto& [target, text] : cases) {
    SCOPED_TRACE(target.substr(0, 40));
    std::string file = scenario(target);
    EXPECT_ONE_LINE_ERROR(error_of([&] {
                            Scenario s = load_scenario(file);
                            agents::Crowd crowd(s, 0);
                          }),
                          file + where, text);
  }
  std::string file = scenario("fifo");
  EXPECT_CLI_ERROR(socnav(run_args(file)), file + where, "is not a regular file");
  file = scenario("/dev/zero");
  EXPECT_CLI_ERROR(socnav(run_args(file)), file + where, "is not a regular file");
}

// The scenario path itself, and the walk over a folder: filesystem errors are input errors.
TEST_F(Hardening, ScenarioPathsWithFilesystemErrorsAreInputErrors) {
  make_specials();
  EXPECT_ONE_LINE_ERROR(error_of([&] { find_yaml_files(path("loop_a")); }), path("loop_a") + ": ",
                        "Too many levels of symbolic links");
  const std::string long_path = path(std::string(5000, 'c'));
  EXPECT_ONE_LINE_ERROR(error_of([&] { find_yaml_files(long_path); }), long_path + ": ",
                        "File name too long");
  EXPECT_ONE_LINE_ERROR(error_of([&] { find_yaml_files(path("fifo")); }), path("fifo") + ": ",
                        "is not a file or folder");
  EXPECT_ONE_LINE_ERROR(error_of([&] { load_scenario(path("loop_a")); }), path("loop_a") + ": ",
                        "Too many levels of symbolic links");
  EXPECT_ONE_LINE_ERROR(error_of([&] { load_scenario(path("fifo")); }), path("fifo") + ": ",
                        "is not a regular file");
  // A looping link named *.yaml inside a folder is listed, so validating the folder names it.
  fs::create_directories(dir_ / "lib");
  fs::create_symlink(dir_ / "lib" / "y.yaml", dir_ / "lib" / "x.yaml");
  fs::create_symlink(dir_ / "lib" / "x.yaml", dir_ / "lib" / "y.yaml");
  write("lib/ok.yaml", kBase);
  EXPECT_EQ(find_yaml_files(path("lib")).size(), 3u);
  CliRun v = socnav("scenarios validate " + path("lib"));
  EXPECT_EQ(v.code, 2) << v.out;
  EXPECT_NE(v.out.find("x.yaml: cannot open: Too many levels of symbolic links"), std::string::npos)
      << v.out;
  EXPECT_CLI_ERROR(socnav(run_args(long_path)), long_path + ": ", "File name too long");
  EXPECT_CLI_ERROR(socnav(run_args(path("fifo"))), path("fifo") + ": ", "is not a regular file");
}

// render's image and video readers go through the same reader (no hanging case here: the
// regular-file check is what is tested, in-process, on cases that fail fast if it regressed).
TEST_F(Hardening, ImageReadersReadOnlyRegularFiles) {
  make_specials();
  fs::create_directories(dir_ / "folder");
  EXPECT_ONE_LINE_ERROR(error_of([&] { render::read_png(path("folder")); }), path("folder") + ": ",
                        "is a folder");
  EXPECT_ONE_LINE_ERROR(error_of([&] { render::read_png(path("loop_a")); }), path("loop_a") + ": ",
                        "Too many levels of symbolic links");
  int w = 0, h = 0;
  EXPECT_ONE_LINE_ERROR(error_of([&] { render::read_png16(path("folder"), w, h); }),
                        path("folder") + ": ", "is a folder");
  EXPECT_ONE_LINE_ERROR(error_of([&] { render::read_video_frame(path("folder"), 0); }),
                        path("folder") + ": ", "is not a regular file");
  write("empty.png", "");
  EXPECT_ONE_LINE_ERROR(error_of([&] { render::read_png(path("empty.png")); }),
                        path("empty.png") + ": ", "cannot read image");
}

// ---- Class 2: a small file cannot expand into unbounded memory or time.

// A few bytes of vary: may name many variations. Each is validated once, in linear time: a
// scenario used to re-expand its whole vary: block for every variation it materialised (4,000
// variations took 53 s, so 20,000 would take about 20 minutes); a grid over kMaxVariations is
// refused at the block.
TEST_F(Hardening, BigVaryBlocksValidateInLinearTimeOrAreRefused) {
  const std::string scenario =
      kBase + "vary:\n  robot.max_speed: {uniform: [0.5, 1.0]}\n  samples: 20000\n";
  const CliRun ok = socnav("scenarios validate " + write("many.yaml", scenario));
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_LT(ok.seconds, 15.0);
  const CliRun suite = socnav("scenarios validate " +
                              write("many_suite.yaml", "format: socnav/suite@1\nname: s\n"
                                                       "scenarios: [many.yaml]\nseeds: 3\n"
                                                       "policies: [stop]\n"));
  EXPECT_EQ(suite.code, 0) << suite.out;
  EXPECT_LT(suite.seconds, 15.0);
  std::string speeds, radii;
  for (int i = 0; i < 1000; ++i) speeds += (i ? ", " : "") + std::to_string(0.5 + i * 0.0004);
  for (int i = 0; i < 1000; ++i) radii += (i ? ", " : "") + std::to_string(0.2 + i * 0.0001);
  const std::string grid = write("grid.yaml", kBase + "vary:\n  robot.max_speed: [" + speeds +
                                                  "]\n  robot.goal_radius: [" + radii + "]\n");
  EXPECT_CLI_ERROR(socnav("run " + grid + " --out " + path("out")), grid + ":5:3: vary: ",
                   "more than 100000 variations");
}

TEST_F(Hardening, AliasBombsAreRefusedBeforeAnyTreeIsBuilt) {
  // 10 items, then 20 levels of 10 aliases each: 10^21 nodes from 1.4 KB.
  std::string bomb = "format: socnav/scenario@1\nname: t\na0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 20; ++i) {
    std::string prev = "*a" + std::to_string(i - 1);
    bomb += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) bomb += (k ? ", " : "") + prev;
    bomb += "]\n";
  }
  ASSERT_LT(bomb.size(), 1500u);
  auto t0 = std::chrono::steady_clock::now();
  EXPECT_ONE_LINE_ERROR(error_of([&] { parse_yaml(bomb, "bomb.yaml"); }), "bomb.yaml:8:",
                        "more than 250000 YAML nodes once aliases are expanded");
  EXPECT_LT(seconds_since(t0), 2.0);
  // Bytes, not only nodes: one 1 MB scalar named 100 times.
  std::string wide = kBase + "x: &x \"" + std::string(1 << 20, 'a') + "\"\ny: [";
  for (int k = 0; k < 100; ++k) wide += (k ? ", " : "") + std::string("*x");
  wide += "]\n";
  EXPECT_ONE_LINE_ERROR(error_of([&] { parse_yaml(wide, "wide.yaml"); }), "wide.yaml:5:",
                        "bytes of YAML text once aliases are expanded");
  // Key paths are stored on every node: long keys deep down repeated on many nodes.
  std::string deep_keys = kBase;
  for (int i = 0; i < 60; ++i)
    deep_keys += std::string(i, ' ') + std::string(1000, 'k') + std::to_string(i) + ":\n";
  deep_keys += std::string(60, ' ') + "{";
  for (int i = 0; i < 100000; ++i) deep_keys += (i ? ", a" : "a") + std::to_string(i) + ": 1";
  deep_keys += "}\n";
  t0 = std::chrono::steady_clock::now();
  EXPECT_ONE_LINE_ERROR(error_of([&] { parse_yaml(deep_keys, "keys.yaml"); }), "keys.yaml:64:",
                        "key paths over");
  EXPECT_LT(seconds_since(t0), 10.0);
  // An alias inside the node it names would be a cycle.
  EXPECT_ONE_LINE_ERROR(error_of([&] { parse_yaml(kBase + "a: &a [1, *a]\n", "cyc.yaml"); }),
                        "cyc.yaml:4:11: ", "a cycle");
  // Aliases within the limits still work.
  Value ok = parse_yaml("a: &p [1, 2]\nb: *p\n", "ok.yaml");
  EXPECT_EQ(ok.required("b").as_point().y(), 2);
  // Through the binary, in 4 GB of address space and 15 s.
  write("bomb.yaml", bomb);
  EXPECT_CLI_ERROR(socnav(run_args(path("bomb.yaml"))), path("bomb.yaml") + ":8:",
                   "alias bomb");
}

// ---- Class 9: 1500 nested levels name the limit (was "malformed YAML: bad file"), located.

TEST_F(Hardening, DeepNestingNamesTheLimit) {
  const std::string deep =
      kBase + "x: " + std::string(1500, '[') + std::string(1500, ']') + "\n";
  EXPECT_ONE_LINE_ERROR(error_of([&] { parse_yaml(deep, "deep.yaml"); }), "deep.yaml:4:",
                        "YAML nested deeper than 64 levels");
  std::string block = kBase;  // block style, one level per line
  for (int i = 0; i < 1500; ++i) block += std::string(i, ' ') + "k:\n";
  EXPECT_ONE_LINE_ERROR(error_of([&] { parse_yaml(block, "block.yaml"); }), "block.yaml:",
                        "YAML nested deeper than 64 levels");
  // 63 levels under the top-level map are fine.
  const std::string ok = "x: " + std::string(63, '[') + std::string(63, ']') + "\n";
  EXPECT_NO_THROW(parse_yaml(ok, "ok.yaml"));
  write("deep.yaml", deep);
  EXPECT_CLI_ERROR(socnav(run_args(path("deep.yaml"))), path("deep.yaml") + ":4:",
                   "nested deeper than 64 levels");
}

// ---- Class 9: echoed input is escaped (one error, one line); empty files get line:col.

TEST_F(Hardening, EchoedInputIsEscapedToOneLine) {
  EXPECT_ONE_LINE_ERROR(
      error_of([] { load_scenario_text("format: \"a\\nb\\tc\\x01\"\nname: t\n", "bad.yaml"); }),
      "bad.yaml:1:9: format: ", "unsupported format 'a\\nb\\tc\\x01'");
  // A multi-line block scalar echoed by a message.
  EXPECT_ONE_LINE_ERROR(error_of([] {
                          load_scenario_text(kBase + "crowd:\n  people:\n    - start: [2, 2]\n"
                                                     "      reaction: |\n        one\n        two\n",
                                             "bad.yaml");
                        }),
                        "bad.yaml:", "unknown reaction 'one\\ntwo\\n'");
  // The file name too: a path holding a newline.
  EXPECT_ONE_LINE_ERROR(error_of([] { parse_yaml("a: [", "dir\nname.yaml"); }),
                        "dir\\nname.yaml:", "malformed YAML");
  // The scenario's own policy name is located and escaped; so is a --policy name.
  write("policy.yaml", kBase + "policy: \"no\\nsuch\"\n");
  EXPECT_CLI_ERROR(socnav(run_args(path("policy.yaml"))), path("policy.yaml") + ":4:9: policy: ",
                   "unknown policy 'no\\nsuch'");
  write("ok.yaml", kBase);
  EXPECT_CLI_ERROR(socnav(run_args(path("ok.yaml")) + " --policy \"$(printf 'x\\ny')\""), "",
                   "unknown policy 'x\\ny'");
}

TEST_F(Hardening, EmptyFilesGetALineAndColumn) {
  for (const std::string text : {"", "\n\n", "# only a comment\n", "---\n"}) {
    SCOPED_TRACE(text);
    std::string file = write("empty.yaml", text);
    EXPECT_ONE_LINE_ERROR(error_of([&] { load_scenario(file); }), file + ":1:1: ",
                          "expected a scenario document");
  }
  std::string file = write("empty.yaml", "");
  EXPECT_CLI_ERROR(socnav(run_args(file)), file + ":1:1: ", "expected a scenario document");
  // An empty value inside a map is located at its key.
  EXPECT_ONE_LINE_ERROR(error_of([] { load_scenario_text(kBase + "time_limit:\n", "bad.yaml"); }),
                        "bad.yaml:4:1: ", "time_limit: expected a number");
}

}  // namespace
}  // namespace socnav::scenarios
