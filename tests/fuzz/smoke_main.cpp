// test_fuzz_smoke: every fuzz target of tests/fuzz/ without libFuzzer, in the normal build and
// every `make test`. For each target: each seed file of tests/fuzz/corpus/<target>/, then
// deterministic byte mutations of them (a seeded xorshift: bit flips, interesting bytes and
// tokens, inserts, erasures, duplicated and spliced slices, truncation), each input timed.
// Fails on any exception escaping a target (InputError is caught inside the targets), on an
// input slower than --max-ms, or on a peak RSS over 1 GiB. The libFuzzer runs (`make fuzz`) go
// much further; this keeps the targets building and the seeds passing.
//
//   test_fuzz_smoke [--mutations N] [--seed S] [--max-ms MS] [--budget-s S] [TARGET ...]
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#define X(name) extern "C" int socnav_fuzz_##name(const std::uint8_t*, size_t);
SOCNAV_FUZZ_TARGET_LIST
#undef X

namespace {

struct Target {
  const char* name;
  int (*run)(const std::uint8_t*, size_t);
};
const Target kTargets[] = {
#define X(name) {#name, socnav_fuzz_##name},
    SOCNAV_FUZZ_TARGET_LIST
#undef X
};

struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    return s;
  }
  size_t below(size_t n) { return n ? static_cast<size_t>(next() % n) : 0; }
};

const char* const kTokens[] = {
    "\n", ": ", "- ", "[", "]", "{", "}", "\"", ",", "*a", "&a ", "<<: ", "!!binary ", "~",
    "-1", "0", "1e400", "-1e300", "nan", "inf", "99999999999999999999", "4294967424",
    "9223372036854775807", "\xff", "\xc3", "\xed\xa0\x80", "\0", "\r\n", "\t", "../", "/dev/zero",
    "extends: ", "null", "true", "0x10", ":\n  ", "Content-Length: ", "Transfer-Encoding: chunked\r\n",
    "\r\n\r\n", "ffffffffffffffff\r\n", "F32", "BF16", "\"shape\":[", "\"data_offsets\":[",
    "1000000", "not ", "slowly", "turn left",
};

std::string mutate(std::string s, Rng& r, const std::vector<std::string>& seeds) {
  const int ops = 1 + static_cast<int>(r.below(4));
  for (int k = 0; k < ops; ++k) {
    const size_t pos = r.below(s.size() + 1);
    switch (r.below(8)) {
      case 0:
        if (!s.empty()) s[r.below(s.size())] ^= static_cast<char>(1u << r.below(8));
        break;
      case 1: {
        static const char kBytes[] = {'\0', '\xff', '\x7f', ':', '-', '[', '{', '"', '\n', '0',
                                      '9', '&', '*', '#', '|', '>', '\\', ' ', ',', '.'};
        if (!s.empty()) s[r.below(s.size())] = kBytes[r.below(sizeof kBytes)];
        break;
      }
      case 2: {
        std::string bytes(1 + r.below(8), '\0');
        for (char& c : bytes) c = static_cast<char>(r.next());
        s.insert(pos, bytes);
        break;
      }
      case 3:
        if (!s.empty()) s.erase(r.below(s.size()), 1 + r.below(16));
        break;
      case 4:
        if (!s.empty()) {
          size_t from = r.below(s.size()), len = 1 + r.below(std::min<size_t>(64, s.size() - from));
          s.insert(pos, s.substr(from, len));
        }
        break;
      case 5: {
        const char* t = kTokens[r.below(sizeof kTokens / sizeof kTokens[0])];
        s.insert(pos, t, std::max<size_t>(1, std::strlen(t)));  // "\0" inserts one NUL
        break;
      }
      case 6:
        s.resize(pos);
        break;
      default: {  // splice: a slice of another seed of this target
        const std::string& o = seeds[r.below(seeds.size())];
        if (!o.empty()) {
          size_t from = r.below(o.size()), len = 1 + r.below(std::min<size_t>(256, o.size() - from));
          s.insert(pos, o.substr(from, len));
        }
        break;
      }
    }
  }
  if (s.size() > (64u << 10)) s.resize(64u << 10);
  return s;
}

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

int main(int argc, char** argv) {
  long mutations = 5000;
  std::uint64_t seed = 14;
  double max_ms = 2000, budget_s = 2;
  std::vector<std::string> only;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "test_fuzz_smoke: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--mutations") mutations = std::atol(value());
    else if (a == "--seed") seed = std::strtoull(value(), nullptr, 10);
    else if (a == "--max-ms") max_ms = std::atof(value());
    else if (a == "--budget-s") budget_s = std::atof(value());
    else if (a.rfind("--", 0) == 0 || a == "-h") {
      std::fprintf(stderr, "usage: test_fuzz_smoke [--mutations N] [--seed S] [--max-ms MS] "
                           "[--budget-s S] [TARGET ...]\n");
      return 2;
    } else only.push_back(a);
  }
  const std::filesystem::path corpus = std::filesystem::path(SOCNAV_SOURCE_DIR) / "tests/fuzz/corpus";
  int failures = 0;
  for (const Target& t : kTargets) {
    if (!only.empty() && std::find(only.begin(), only.end(), t.name) == only.end()) continue;
    std::vector<std::filesystem::path> files;
    std::error_code ec;
    for (std::filesystem::directory_iterator e(corpus / t.name, ec), end; !ec && e != end; e.increment(ec))
      if (e->is_regular_file()) files.push_back(e->path());
    std::sort(files.begin(), files.end());
    if (files.empty()) {
      std::printf("FAIL %-12s no seed files in %s\n", t.name, (corpus / t.name).c_str());
      ++failures;
      continue;
    }
    std::vector<std::string> seeds;
    for (const auto& f : files) seeds.push_back(read_file(f));
    Rng rng{seed * 0x9e3779b97f4a7c15ULL + std::hash<std::string>{}(t.name) + 1};
    const auto start = std::chrono::steady_clock::now();
    double slowest_ms = 0;
    long ran = 0, failed_here = 0;
    auto one = [&](const std::string& input, const std::string& what) {
      const auto t0 = std::chrono::steady_clock::now();
      try {
        t.run(reinterpret_cast<const std::uint8_t*>(input.data()), input.size());
      } catch (const std::exception& e) {
        std::printf("FAIL %-12s %s: unexpected exception: %s\n", t.name, what.c_str(), e.what());
        ++failed_here;
      } catch (...) {
        std::printf("FAIL %-12s %s: unexpected non-std exception\n", t.name, what.c_str());
        ++failed_here;
      }
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      slowest_ms = std::max(slowest_ms, ms);
      if (ms > max_ms) {
        std::printf("FAIL %-12s %s: took %.0f ms (limit %.0f)\n", t.name, what.c_str(), ms, max_ms);
        ++failed_here;
      }
      ++ran;
    };
    for (size_t i = 0; i < files.size(); ++i) one(seeds[i], "seed " + files[i].filename().string());
    long m = 0;
    for (; m < mutations; ++m) {
      // A time budget per target keeps the ctest run short on a loaded machine; the sequence
      // is deterministic, so a budget only shortens it.
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > budget_s)
        break;
      const size_t from = rng.below(seeds.size());
      std::string input = mutate(seeds[from], rng, seeds);
      one(input, "mutation " + std::to_string(m) + " of seed " + files[from].filename().string());
      if (failed_here > 5) break;
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("%s %-12s %zu seeds + %ld mutations in %.2f s, slowest %.1f ms\n",
                failed_here ? "FAIL" : "ok  ", t.name, files.size(), m, s, slowest_ms);
    failures += failed_here;
  }
  struct rusage ru {};
  getrusage(RUSAGE_SELF, &ru);
  const double rss_mb = ru.ru_maxrss / 1024.0;
  std::printf("peak RSS %.0f MB\n", rss_mb);
  if (rss_mb > 1024) {
    std::printf("FAIL peak RSS over 1024 MB\n");
    ++failures;
  }
  return failures ? 1 : 0;
}
