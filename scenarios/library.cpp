#include "scenarios/library.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace socnav::scenarios {
namespace {

namespace fs = std::filesystem;

double polygon_area(const std::vector<sim::Vec2>& p) {
  double a = 0;
  for (size_t i = 0, j = p.size() - 1; i < p.size(); j = i++)
    a += p[j].x() * p[i].y() - p[i].x() * p[j].y();
  return std::abs(a) / 2;
}

std::string trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  size_t b = 0;
  while (b < s.size() && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  return s.substr(b);
}

// The sentence starting at `from`: up to the first ". " / "? " or the end.
std::string sentence_at(const std::string& text, size_t from) {
  size_t end = from;
  while (end < text.size()) {
    char c = text[end];
    if ((c == '.' || c == '?') && (end + 1 == text.size() || text[end + 1] == ' ')) {
      ++end;
      break;
    }
    ++end;
  }
  return trim(text.substr(from, end - from));
}

}  // namespace

std::vector<std::string> find_yaml_files(const std::string& path) {
  // error_code forms throughout: an over-long name or a symlink loop is bad input (exit 2), not a
  // filesystem_error.
  auto fail = [&](const std::string& where, const std::error_code& ec) {
    throw InputError({where, 0, 0}, "cannot read: " + ec.message());
  };
  std::error_code ec;
  fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found) throw InputError({path, 0, 0}, "no such file or folder");
  if (ec) fail(path, ec);
  if (fs::is_regular_file(st)) return {path};
  if (!fs::is_directory(st)) {
    throw InputError({path, 0, 0}, "is not a file or folder (a FIFO, socket or device?)");
  }
  std::vector<std::string> out;
  fs::recursive_directory_iterator it(path, ec), end;
  if (ec) fail(path, ec);
  for (; it != end; it.increment(ec)) {
    if (ec) fail(path, ec);
    const fs::path& p = it->path();
    if (p.extension() != ".yaml") continue;
    // A file that cannot even be looked at (a symlink loop) is listed, so loading it reports why;
    // a dangling link or a folder named *.yaml is skipped.
    std::error_code entry_ec;
    bool regular = it->is_regular_file(entry_ec);
    if (regular || (entry_ec && entry_ec != std::errc::no_such_file_or_directory))
      out.push_back(p.string());
  }
  if (ec) fail(path, ec);
  std::sort(out.begin(), out.end());
  return out;
}

bool is_suite_file(const std::string& path) {
  Value doc = parse_yaml_file(path);
  const Value* format = doc.is_map() ? doc.find("format") : nullptr;
  return format && format->is_scalar() && format->scalar == "socnav/suite@1";
}

std::string purpose_of(const std::string& description) {
  size_t p = description.find("Purpose:");
  if (p != std::string::npos) return trim(sentence_at(description, p + 8));
  return sentence_at(description, 0);
}

PeopleCount count_people(const Scenario& s) {
  PeopleCount c;
  c.at_start = static_cast<long long>(s.crowd.people.size());
  if (!s.crowd.spawns.is_list()) return c;
  for (const auto& spawn : s.crowd.spawns.list) {
    if (!spawn.is_map()) continue;
    if (spawn.string("type", "region") == "source") {
      c.from_sources += spawn.integer("max", 20, 1, 10000);
    } else if (spawn.has("count")) {
      c.at_start += spawn.integer("count", 0, 0, 100000);
    } else if (spawn.has("density")) {
      c.at_start += std::llround(spawn.number("density", 0, 0, 10) *
                                 polygon_area(spawn.required("region").as_points()));
    }
  }
  return c;
}

}  // namespace socnav::scenarios
