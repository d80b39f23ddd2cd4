#include "sim/dataset/dpo.h"

#include <cctype>
#include <utility>

namespace socnav::sim::dataset {
namespace {

using agents::Action;
using agents::Maneuver;
using agents::Speed;

// Fact words and what each becomes in a rejected answer (matched as whole words, any case).
const std::vector<std::pair<std::string, std::string>>& fact_swaps() {
  static const std::vector<std::pair<std::string, std::string>> kSwaps = {
      {"left", "right"},          {"right", "left"},          {"northwest", "northeast"},
      {"northeast", "northwest"}, {"southwest", "southeast"}, {"southeast", "southwest"},
      {"west", "east"},           {"east", "west"},           {"slow", "fast"},
      {"fast", "slow"},           {"close", "far"},           {"far", "close"},
      {"free", "blocked"},        {"clear", "blocked"},       {"blocked", "clear"},
      {"stopped", "moving"},      {"moving", "stopped"},      {"standing", "walking"},
      {"walking", "standing"},    {"stop", "continue"},       {"continue", "stop"},
  };
  return kSwaps;
}

const char* kNumbers[] = {"no", "one", "two", "three", "four", "five", "six",
                          "seven", "eight", "nine", "ten", "eleven", "twelve"};
constexpr int kNumberCount = 13;

int number_index(const std::string& lower) {
  for (int i = 1; i < kNumberCount; ++i)
    if (lower == kNumbers[i]) return i;
  return -1;
}

struct Word {
  size_t begin, end;  // byte range in the text
  std::string lower;
};

std::vector<Word> words_of(const std::string& text) {
  std::vector<Word> out;
  size_t i = 0;
  while (i < text.size()) {
    if (!std::isalpha(static_cast<unsigned char>(text[i]))) {
      ++i;
      continue;
    }
    size_t j = i;
    std::string lower;
    while (j < text.size() && std::isalpha(static_cast<unsigned char>(text[j])))
      lower += static_cast<char>(std::tolower(static_cast<unsigned char>(text[j++])));
    out.push_back({i, j, lower});
    i = j;
  }
  return out;
}

// Keeps a capital first letter when the replaced word had one.
std::string match_case(const std::string& original, std::string replacement) {
  if (!original.empty() && std::isupper(static_cast<unsigned char>(original[0])) && !replacement.empty())
    replacement[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(replacement[0])));
  return replacement;
}

struct Edit {
  size_t begin, end;
  std::string replacement;
};

}  // namespace

Action swapped_action(const Action& a, Rng& rng) {
  Action r = a;
  r.target.clear();
  auto opposite_speed = [](Speed s) {
    return s == Speed::kSlow ? Speed::kFast : (s == Speed::kFast ? Speed::kSlow : Speed::kFast);
  };
  switch (a.maneuver) {
    case Maneuver::kStop:
    case Maneuver::kYield:
      r = {Maneuver::kContinueForward, Speed::kModerate, ""};
      break;
    case Maneuver::kContinueForward:
      if (a.speed != Speed::kNone && rng.bernoulli(0.5)) r.speed = opposite_speed(a.speed);
      else r = {Maneuver::kStop, Speed::kNone, ""};
      break;
    case Maneuver::kTurnLeft: r.maneuver = Maneuver::kTurnRight; break;
    case Maneuver::kTurnRight: r.maneuver = Maneuver::kTurnLeft; break;
    case Maneuver::kVeerLeft: r.maneuver = Maneuver::kVeerRight; break;
    case Maneuver::kVeerRight: r.maneuver = Maneuver::kVeerLeft; break;
    case Maneuver::kSlowDown: r.maneuver = Maneuver::kSpeedUp; break;
    case Maneuver::kSpeedUp: r.maneuver = Maneuver::kSlowDown; break;
    case Maneuver::kFollow: r = {Maneuver::kStop, Speed::kNone, ""}; break;
    case Maneuver::kBackUp: r = {Maneuver::kContinueForward, a.speed, ""}; break;
  }
  if (r == a) r = {a.maneuver == Maneuver::kStop ? Maneuver::kContinueForward : Maneuver::kStop,
                   a.maneuver == Maneuver::kStop ? Speed::kModerate : Speed::kNone, ""};
  return r;
}

std::optional<std::string> swap_one_fact(const std::string& text, Rng& rng) {
  const std::vector<Word> words = words_of(text);
  std::vector<Edit> edits;
  for (size_t k = 0; k < words.size(); ++k) {
    const Word& w = words[k];
    const std::string original = text.substr(w.begin, w.end - w.begin);
    for (const auto& [from, to] : fact_swaps())
      if (w.lower == from) edits.push_back({w.begin, w.end, match_case(original, to)});
    const int n = number_index(w.lower);
    const bool counts_humans = k + 1 < words.size() &&
                               (words[k + 1].lower == "human" || words[k + 1].lower == "humans");
    if (n < 0 || !counts_humans) continue;
    if (n == 1) {
      // "There is one human," -> "There are two humans,": the verb and noun follow the count.
      size_t begin = w.begin;
      std::string repl = match_case(original, "two") + " humans";
      if (k > 0 && words[k - 1].lower == "is") {
        begin = words[k - 1].begin;
        repl = "are " + repl;
      }
      edits.push_back({begin, words[k + 1].end, repl});
    } else {
      const int m = (n + 1 < kNumberCount && (n == 2 || rng.bernoulli(0.5))) ? n + 1 : n - 1;
      if (m >= 2) edits.push_back({w.begin, w.end, match_case(original, kNumbers[m])});
    }
  }
  if (edits.empty()) return std::nullopt;
  const Edit& e = edits[rng.below(edits.size())];
  return text.substr(0, e.begin) + e.replacement + text.substr(e.end);
}

std::vector<DpoTurn> dpo_turns(const Dialog& dialog, DpoScope scope, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<DpoTurn> out;
  for (int q = 0; q < 5; ++q) {
    if (scope == DpoScope::kAction && q != kActionTurn) continue;
    DpoTurn t;
    t.human = (out.empty() ? "<image>\n" : "") + dialog.turns[q].question;
    t.chosen = dialog.turns[q].answer;
    if (q == kActionTurn) {
      t.rejected = agents::format_action(swapped_action(dialog.action, rng));
    } else {
      std::optional<std::string> r = swap_one_fact(t.chosen, rng);
      if (!r) continue;
      t.rejected = *r;
    }
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace socnav::sim::dataset
