#include "common/yaml_limits.h"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/parser.h>

#include <cstdio>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "common/input_error.h"
#include "common/utf8.h"

namespace socnav {

SourceLocation yaml_location(const std::string& file, const YAML::Mark& m) {
  if (m.line < 0) return {file, 1, 1};  // a mark yaml-cpp could not place: the file's start
  return {file, m.line + 1, m.column + 1};
}

namespace {

// The text must be UTF-8 (JSON outputs and messages carry it) without the control characters
// YAML forbids (tab, LF and CR are allowed).
void check_text(const std::string& text, const std::string& file) {
  size_t bad = utf8_invalid_offset(text);
  if (bad != std::string::npos) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "invalid UTF-8 (byte 0x%02X): YAML files must be UTF-8",
                  static_cast<unsigned char>(text[bad]));
    throw InputError(json_error_location(file, text, bad + 1), buf);
  }
  for (size_t i = 0; i < text.size(); ++i) {
    unsigned char c = static_cast<unsigned char>(text[i]);
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7F) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "control character 0x%02X is not allowed in YAML", c);
      throw InputError(json_error_location(file, text, i + 1), buf);
    }
  }
}

// A pass over the parser's event stream before any tree is built: nesting depth, and the node
// count and scalar bytes once every alias is expanded (an alias costs the size of what it
// names), so a "billion laughs" file is refused at the alias that crosses a limit, in linear
// time.
class LimitCheck : public YAML::EventHandler {
 public:
  explicit LimitCheck(const std::string& file) : file_(file) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { leaf(mark, anchor, 0); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string& value) override {
    leaf(mark, anchor, static_cast<long long>(value.size()));
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    for (const auto& f : open_)
      if (f.anchor == anchor && anchor != YAML::NullAnchor)
        fail(mark, "alias refers to a node that contains it (a cycle)");
    auto it = sizes_.find(anchor);
    add(mark, it == sizes_.end() ? Size{1, 0} : it->second);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    start(mark, anchor);
  }
  void OnSequenceEnd() override { end(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    start(mark, anchor);
  }
  void OnMapEnd() override { end(); }

 private:
  struct Size {
    long long nodes = 0;
    long long bytes = 0;  // scalar text
  };
  struct Open {
    YAML::anchor_t anchor;
    Size before;  // total_ before this collection
  };

  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& message) const {
    throw InputError(yaml_location(file_, mark), message);
  }
  void add(const YAML::Mark& mark, Size n) {
    total_.nodes += n.nodes;
    total_.bytes += n.bytes;
    if (total_.nodes > kMaxYamlNodes) {
      fail(mark, "more than " + std::to_string(kMaxYamlNodes) +
                     " YAML nodes once aliases are expanded (an alias bomb?)");
    }
    if (total_.bytes > kMaxYamlExpandedBytes) {
      fail(mark, "more than " + std::to_string(kMaxYamlExpandedBytes) +
                     " bytes of YAML text once aliases are expanded (an alias bomb?)");
    }
  }
  void leaf(const YAML::Mark& mark, YAML::anchor_t anchor, long long bytes) {
    add(mark, {1, bytes});
    if (anchor != YAML::NullAnchor) sizes_[anchor] = {1, bytes};
  }
  void start(const YAML::Mark& mark, YAML::anchor_t anchor) {
    if (static_cast<int>(open_.size()) >= kMaxYamlDepth) {
      fail(mark, "YAML nested deeper than " + std::to_string(kMaxYamlDepth) + " levels");
    }
    open_.push_back({anchor, total_});
    add(mark, {1, 0});
  }
  void end() {
    Open f = open_.back();
    open_.pop_back();
    if (f.anchor != YAML::NullAnchor) {
      sizes_[f.anchor] = {total_.nodes - f.before.nodes, total_.bytes - f.before.bytes};
    }
  }

  const std::string& file_;
  std::vector<Open> open_;
  std::unordered_map<YAML::anchor_t, Size> sizes_;
  Size total_;
};

}  // namespace

void check_yaml_limits(const std::string& text, const std::string& file) {
  if (text.size() > kMaxYamlBytes) {
    throw InputError({file, 0, 0}, "YAML text of " + std::to_string(text.size()) +
                                       " bytes, more than the " + std::to_string(kMaxYamlBytes) +
                                       " accepted");
  }
  check_text(text, file);
  std::istringstream in(text);
  YAML::Parser parser(in);
  LimitCheck limits(file);
  try {
    parser.HandleNextDocument(limits);
  } catch (const YAML::DeepRecursion& e) {
    throw InputError(yaml_location(file, e.mark),
                     "YAML nested deeper than " + std::to_string(kMaxYamlDepth) + " levels");
  }
}

}  // namespace socnav
