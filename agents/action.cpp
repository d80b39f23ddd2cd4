// The action parser: text -> clauses -> stemmed tokens -> maneuver phrases (with negation
// scope) -> one Action by the combination rules of docs/actions.md. Token matching, not regex:
// every phrase family is a short table below, so the grammar reads like the documentation.
#include "agents/action.h"

#include <algorithm>
#include <cctype>
#include <set>

namespace socnav::agents {
namespace {

// ---------------------------------------------------------------------------------------------
// Tokens and clauses

struct Token {
  std::string raw;   // lowercase word as written
  std::string stem;  // verb base form for known verbs ("turning" -> "turn"), else raw
};
using Clause = std::vector<Token>;

// The speed word c[i] names, or kNone. Adjectives such as "low" count only before a speed noun
// ("low speed", not "low wall"). The speed finder and the end of a yield/follow target both use
// it, so a target never swallows a word that would read as a speed in the canonical sentence.
Speed speed_word(const Clause& c, size_t i) {
  const std::string& w = c[i].raw;
  const std::string next = i + 1 < c.size() ? c[i + 1].raw : "";
  Speed s = Speed::kNone;
  if (w == "slow" || w == "slowly" || w == "cautiously" || w == "carefully" || w == "low" ||
      w == "caution" || w == "cautious" || w == "careful")
    s = Speed::kSlow;
  else if (w == "moderate" || w == "moderately" || w == "medium" || w == "steady" ||
           w == "average" || w == "normal" || w == "regular" || w == "usual")
    s = Speed::kModerate;
  else if (w == "fast" || w == "quickly" || w == "quick" || w == "rapidly" || w == "briskly" ||
           w == "swiftly" || w == "high" || w == "full")
    s = Speed::kFast;
  const bool needs_noun = w == "low" || w == "high" || w == "full" || w == "normal" ||
                          w == "regular" || w == "usual" || w == "average" || w == "quick";
  const bool noun = next == "speed" || next == "pace" || next == "rate" || next == "velocity";
  return needs_noun && !noun ? Speed::kNone : s;
}

const std::set<std::string>& known_verbs() {
  static const std::set<std::string> kVerbs = {
      "turn",     "stop",   "move",      "continue",   "slow",    "yield",   "follow",
      "back",     "wait",   "veer",      "proceed",    "keep",    "go",      "head",
      "reverse",  "accelerate", "decelerate", "speed", "halt",    "pause",   "pass",
      "step",     "steer",  "shift",     "give",       "let",     "allow",   "walk",
      "drive",    "advance", "reduce",   "increase",   "trail",   "retreat", "stay",
      "remain",   "hold",   "bear",      "drift",      "swerve",  "navigate", "overtake",
      "maintain", "lower",  "decrease",  "raise",      "hurry",   "resume",  "carry",
      "edge",     "slide",  "pull",      "sidestep",   "nudge",   "deviate", "adjust",
      "rotate",   "pivot",  "swing",     "travel",     "roll",    "make",    "take",
      "brake",    "freeze", "stand",     "tail",       "fall",    "press",   "ease",
      "come",     "cross",  "avoid",     "circle",     "get",     "cut"};
  return kVerbs;
}

// Maps "turning", "turns", "turned", "stopping", "moves" ... to the known base verb.
std::string stem(const std::string& w) {
  const auto& verbs = known_verbs();
  if (verbs.count(w)) return w;
  auto try_base = [&](const std::string& base) { return verbs.count(base) ? base : std::string(); };
  auto ends = [&](const char* suffix) {
    std::string s(suffix);
    return w.size() > s.size() + 1 && w.compare(w.size() - s.size(), s.size(), s) == 0;
  };
  for (const char* suffix : {"ing", "ed", "es", "s"}) {
    if (!ends(suffix)) continue;
    std::string base = w.substr(0, w.size() - std::string(suffix).size());
    if (auto b = try_base(base); !b.empty()) return b;
    if (auto b = try_base(base + "e"); !b.empty()) return b;  // moving -> move
    if (base.size() > 2 && base[base.size() - 1] == base[base.size() - 2]) {
      if (auto b = try_base(base.substr(0, base.size() - 1)); !b.empty()) return b;  // stopping
    }
  }
  return w;
}

// Lowercases, expands contractions, and splits into clauses at punctuation and at connectives
// (and, then, but, while, before, so); reason phrases ("to avoid ...", "because ...") are cut
// off, since they describe the scene, not the action.
std::vector<Clause> tokenize(const std::string& text, int& word_count) {
  std::string s;
  for (size_t i = 0; i < text.size(); ++i) {
    unsigned char c = static_cast<unsigned char>(text[i]);
    // UTF-8 right single quotation mark (U+2019) as an apostrophe.
    if (c == 0xE2 && i + 2 < text.size() && static_cast<unsigned char>(text[i + 1]) == 0x80 &&
        static_cast<unsigned char>(text[i + 2]) == 0x99) {
      s += '\'';
      i += 2;
      continue;
    }
    s += static_cast<char>(std::tolower(c));
  }
  auto replace_all = [&](const std::string& from, const std::string& to) {
    for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
      s.replace(p, from.size(), to);
  };
  replace_all("can't", "can not");
  replace_all("won't", "will not");
  replace_all("n't", " not");

  std::vector<std::vector<std::string>> raw_clauses(1);
  std::string word;
  auto flush = [&] {
    if (!word.empty()) raw_clauses.back().push_back(word);
    word.clear();
  };
  for (char c : s) {
    unsigned char u = static_cast<unsigned char>(c);
    if (std::isalnum(u)) {
      word += c;
    } else if (c == '.' || c == ',' || c == ';' || c == ':' || c == '!' || c == '?' ||
               c == '(' || c == ')' || c == '\n') {
      flush();
      if (!raw_clauses.back().empty()) raw_clauses.emplace_back();
    } else {
      flush();  // spaces, hyphens ("north-west"), apostrophes, quotes
    }
  }
  flush();
  // "north west" (from "north-west") is one compass word.
  for (auto& rc : raw_clauses) {
    for (size_t i = 0; i + 1 < rc.size(); ++i) {
      if ((rc[i] == "north" || rc[i] == "south") && (rc[i + 1] == "west" || rc[i + 1] == "east")) {
        rc[i] += rc[i + 1];
        rc.erase(rc.begin() + static_cast<long>(i) + 1);
      }
    }
  }

  static const std::set<std::string> kConnectives = {"and", "then", "but", "while", "before",
                                                     "also", "afterwards"};
  static const std::vector<std::vector<std::string>> kReasons = {
      {"to", "avoid"}, {"avoiding"}, {"so", "that"}, {"so", "as"}, {"in", "order"},
      {"because"}, {"since"}, {"as", "the"}, {"as", "there"}, {"as", "a"}, {"as", "it"},
      {"as", "they"}, {"as", "he"}, {"as", "she"}, {"due", "to"}, {"given", "that"},
      {"to", "prevent"}, {"to", "keep", "a"}, {"to", "maintain"}, {"to", "give"}};

  std::vector<Clause> clauses;
  word_count = 0;
  for (const auto& rc : raw_clauses) {
    Clause current;
    bool cut = false;  // inside a reason phrase: skip to the next connective or clause
    for (size_t i = 0; i < rc.size(); ++i) {
      ++word_count;
      const std::string& w = rc[i];
      if (kConnectives.count(w)) {
        if (!current.empty()) clauses.push_back(current);
        current.clear();
        cut = false;
        continue;
      }
      if (!cut) {
        for (const auto& r : kReasons) {
          if (i + r.size() > rc.size()) continue;
          if (std::equal(r.begin(), r.end(), rc.begin() + static_cast<long>(i))) cut = true;
        }
        // A bare "avoid <verb>ing" (no "to") is a negator, handled in negated_at().
      }
      if (cut) continue;
      current.push_back({w, stem(w)});
    }
    if (!current.empty()) clauses.push_back(current);
  }
  return clauses;
}

// ---------------------------------------------------------------------------------------------
// Phrase patterns. A pattern is a list of slots; a slot is "a|b|c" (one of the words, matched
// on the stem), "?a|b" (optional), or "*N" (skip 0..N words). Slots "<dir>" and "<compass>"
// capture a direction.

enum class Family {
  kForward, kStop, kSlowDown, kSpeedUp, kTurn, kVeer, kYield, kFollow, kBackUp,
};

struct Pattern {
  Family family;
  std::vector<std::string> slots;
  bool canonical;  // the phrasing format_action writes (no synonym penalty)
  bool object_in_gap = false;  // yield: the skipped words name who ("let X pass")
};

std::vector<std::string> split_words(const std::string& s) {
  std::vector<std::string> out;
  std::string w;
  for (char c : s) {
    if (c == ' ') {
      if (!w.empty()) out.push_back(w);
      w.clear();
    } else {
      w += c;
    }
  }
  if (!w.empty()) out.push_back(w);
  return out;
}

const std::vector<Pattern>& patterns() {
  auto p = [](Family f, const char* s, bool canonical = false, bool object_in_gap = false) {
    return Pattern{f, split_words(s), canonical, object_in_gap};
  };
  // Lateral verbs: "turn" family changes heading; "veer" family shifts sideways.
  const char* turn_verbs = "turn|head|steer|swing|rotate|pivot|go";
  const char* veer_verbs =
      "veer|move|step|shift|drift|edge|keep|stay|bear|swerve|slide|pull|nudge|deviate|adjust|"
      "pass|overtake|get|navigate|circle|walk|drive|proceed|continue|cut";
  static const std::vector<Pattern> kPatterns = [&] {
    std::vector<Pattern> v = {
        // Canonical sentences first (format_action's words).
        p(Family::kForward, "continue move forward", true),
        p(Family::kStop, "stop", true),
        p(Family::kStop, "wait for ?a|the clear path", true),
        p(Family::kSlowDown, "slow down", true),
        p(Family::kSpeedUp, "speed up", true),
        p(Family::kTurn, "turn <dir>", true),
        p(Family::kVeer, "move slightly to the <dir>", true),
        p(Family::kYield, "yield to", true),
        p(Family::kYield, "yield", true),
        p(Family::kFollow, "follow", true),
        p(Family::kBackUp, "back up", true),

        // Yield: give way to someone.
        p(Family::kYield, "give way ?to"),
        p(Family::kYield, "give *2 right of way ?to"),
        p(Family::kYield, "make way for"),
        p(Family::kYield, "let *6 pass|by|through|cross|go", false, true),
        p(Family::kYield, "allow *6 to pass|cross|go", false, true),
        p(Family::kYield, "wait for *6 to pass|cross|go|walk|move", false, true),

        // Stop.
        p(Family::kStop, "wait"),
        p(Family::kStop, "halt"),
        p(Family::kStop, "pause"),
        p(Family::kStop, "freeze"),
        p(Family::kStop, "brake"),
        p(Family::kStop, "stand still|by|in"),
        p(Family::kStop, "stay|remain still|put|stationary|stopped|motionless|where|here"),
        p(Family::kStop, "stay|remain in place|position"),
        p(Family::kStop, "keep still|stationary"),
        p(Family::kStop, "stay"),
        p(Family::kStop, "hold *2 position|still|place|ground"),
        p(Family::kStop, "come to *2 stop|halt|standstill"),

        // Back up.
        p(Family::kBackUp, "back off|away|out|down"),
        p(Family::kBackUp, "reverse"),
        p(Family::kBackUp, "retreat"),
        p(Family::kBackUp, "move|go|step|drive|roll|walk *2 back|backward|backwards|backward"),
        p(Family::kBackUp, "move|go|head|drive *2 south"),

        // Follow.
        p(Family::kFollow, "walk|stay|keep|move|go|remain|fall|drive|travel ?in behind"),
        p(Family::kFollow, "trail"),
        p(Family::kFollow, "tail"),
        p(Family::kFollow, "go after"),

        // Slow down / speed up.
        p(Family::kSlowDown, "slow *2 down"),
        p(Family::kSlowDown, "slow its|the|your|their pace|speed"),
        p(Family::kSlowDown, "decelerate"),
        p(Family::kSlowDown, "reduce|lower|decrease|cut *2 speed|pace|velocity"),
        p(Family::kSlowDown, "go|move|drive|walk|proceed|travel slower"),
        p(Family::kSlowDown, "move|go|drive|proceed more slowly"),
        p(Family::kSlowDown, "ease off|up"),
        p(Family::kSpeedUp, "accelerate"),
        p(Family::kSpeedUp, "increase|raise *2 speed|pace|velocity"),
        p(Family::kSpeedUp, "go|move|drive|walk|proceed|travel faster"),
        p(Family::kSpeedUp, "move|go|drive|proceed more quickly"),
        p(Family::kSpeedUp, "pick up *2 pace|speed"),
        p(Family::kSpeedUp, "hurry"),
    };
    // Lateral maneuvers: "take a left", "make a left turn", "turn to the left", "veer right".
    v.push_back(p(Family::kTurn, "take|make a <dir>"));
    v.push_back(p(Family::kTurn, (std::string(turn_verbs) + " *3 <dir>").c_str()));
    v.push_back(p(Family::kTurn,
                  (std::string(turn_verbs) + "|" + veer_verbs + " *3 <compass>").c_str()));
    v.push_back(p(Family::kVeer, "sidestep|sidestepping *3 <dir>"));
    v.push_back(p(Family::kVeer, (std::string(veer_verbs) + " *5 <dir>").c_str()));
    v.push_back(p(Family::kVeer, "sidestep"));
    v.push_back(p(Family::kVeer, "step|move|get|pull aside|over"));
    v.push_back(p(Family::kVeer, "go|move|navigate|walk|steer|drive around"));

    // Forward (after the lateral ones, so "continue to the left" is a veer).
    for (const char* s :
         {"continue *2 forward|ahead|straight|on|onward|onwards", "continue ?on ?its|the|your path",
          "keep *2 forward|go|move|ahead|straight|walk|drive|roll", "carry on", "press on",
          "go|move|drive|walk|head|proceed|advance|navigate|travel|roll|steer *2 "
          "forward|ahead|straight|onward|onwards|north",
          "straight ahead", "proceed", "advance", "resume", "continue",
          "maintain|keep *2 course|direction|heading|path|speed|pace",
          "stay|remain on *2 course|path|track", "pass through", "go", "move", "drive"}) {
      v.push_back(p(Family::kForward, s));
    }
    return v;
  }();
  return kPatterns;
}

struct Match {
  Family family;
  int clause = 0;
  int begin = 0, end = 0;      // token span [begin, end)
  int object_begin = -1, object_end = -1;  // skipped words that name the person (yield/follow)
  int direction = 0;           // -1 left, +1 right, 0 none
  int compass = 0;             // 1 west/east (a turn), 2 northwest/northeast (a veer)
  bool canonical = false;
  bool negated = false;
  bool slow_instead = false;  // "not too fast"
};

bool slot_matches(const std::string& slot, const Token& t, int& direction, int& compass) {
  if (slot == "<dir>") {
    if (t.raw == "left" || t.raw == "leftward" || t.raw == "leftwards") direction = -1;
    else if (t.raw == "right" || t.raw == "rightward" || t.raw == "rightwards") direction = 1;
    else return false;
    return true;
  }
  if (slot == "<compass>") {
    // Compass words in the robot's frame (north = straight ahead), as in SNEI answers.
    if (t.raw == "west" || t.raw == "northwest") direction = -1;
    else if (t.raw == "east" || t.raw == "northeast") direction = 1;
    else return false;
    compass = t.raw.compare(0, 5, "north") == 0 ? 2 : 1;
    return true;
  }
  size_t start = 0;
  while (start <= slot.size()) {
    size_t bar = slot.find('|', start);
    std::string alt = slot.substr(start, bar == std::string::npos ? std::string::npos : bar - start);
    if (alt == t.stem || alt == t.raw) return true;
    if (bar == std::string::npos) break;
    start = bar + 1;
  }
  return false;
}

bool is_negator_word(const std::string& w) { return w == "not" || w == "never"; }

// Matches slots[si..] at clause[ti..]; fills the end and the captured direction. Skips never
// cross a negator (so "turn, not left" cannot borrow "left").
bool match_at(const std::vector<std::string>& slots, size_t si, const Clause& c, size_t ti,
              Match& m, int& skip_begin, int& skip_end) {
  if (si == slots.size()) {
    m.end = static_cast<int>(ti);
    return true;
  }
  const std::string& slot = slots[si];
  if (slot[0] == '*') {
    int n = std::stoi(slot.substr(1));
    for (int k = 0; k <= n && ti + k <= c.size(); ++k) {
      if (k > 0 && is_negator_word(c[ti + k - 1].raw)) break;
      int sb = skip_begin, se = skip_end;
      if (k > 0 && skip_begin < 0) {
        sb = static_cast<int>(ti);
        se = static_cast<int>(ti + k);
      }
      if (match_at(slots, si + 1, c, ti + k, m, sb, se)) {
        skip_begin = sb;
        skip_end = se;
        return true;
      }
    }
    return false;
  }
  if (slot[0] == '?') {
    std::string s = slot.substr(1);
    int d = m.direction;
    int comp = m.compass;
    if (ti < c.size() && slot_matches(s, c[ti], d, comp)) {
      Match saved = m;
      m.direction = d;
      m.compass = comp;
      if (match_at(slots, si + 1, c, ti + 1, m, skip_begin, skip_end)) return true;
      m = saved;
    }
    return match_at(slots, si + 1, c, ti, m, skip_begin, skip_end);
  }
  if (ti >= c.size()) return false;
  int d = m.direction;
  int comp = m.compass;
  if (!slot_matches(slot, c[ti], d, comp)) return false;
  Match saved = m;
  m.direction = d;
  m.compass = comp;
  if (match_at(slots, si + 1, c, ti + 1, m, skip_begin, skip_end)) return true;
  m = saved;
  return false;
}

// Whether a negator governs the phrase starting at `begin`: "not"/"never" up to 3 words before
// (inside the clause), "no"/"without"/"avoid" right before, "instead of"/"rather than" up to 2.
bool negated_at(const Clause& c, int begin) {
  for (int k = 1; k <= 3 && begin - k >= 0; ++k)
    if (is_negator_word(c[begin - k].raw)) return true;
  if (begin >= 1) {
    const std::string& w = c[begin - 1].raw;
    if (w == "no" || w == "without" || w == "avoid" || w == "nor") return true;
  }
  if (begin >= 3 && c[begin - 3].raw == "no" && c[begin - 2].raw == "need" &&
      c[begin - 1].raw == "to")
    return true;
  for (int k = 1; k <= 2 && begin - k - 1 >= 0; ++k) {
    const std::string& a = c[begin - k - 1].raw;
    const std::string& b = c[begin - k].raw;
    if ((a == "instead" && b == "of") || (a == "rather" && b == "than")) return true;
  }
  return false;
}

// All phrase matches of one clause, left to right, longest first at a position, without
// overlaps.
std::vector<Match> match_clause(const Clause& c, int clause_index) {
  std::vector<Match> out;
  size_t ti = 0;
  while (ti < c.size()) {
    Match best;
    bool found = false;
    for (const Pattern& pat : patterns()) {
      Match m;
      m.family = pat.family;
      m.clause = clause_index;
      m.begin = static_cast<int>(ti);
      m.canonical = pat.canonical;
      int sb = -1, se = -1;
      if (!match_at(pat.slots, 0, c, ti, m, sb, se)) continue;
      if (pat.object_in_gap) {
        m.object_begin = sb;
        m.object_end = se;
      }
      // Longest match wins at a position; among equals the earlier (more specific) pattern.
      if (!found || m.end > best.end) {
        best = m;
        found = true;
      }
    }
    if (!found) {
      ++ti;
      continue;
    }
    best.negated = negated_at(c, best.begin);
    // "do not go too fast" negates the speed, not the motion: a slow forward.
    size_t e = static_cast<size_t>(best.end);
    if (best.negated && best.family == Family::kForward && e + 1 < c.size() &&
        (c[e].raw == "too" || c[e].raw == "so") &&
        (c[e + 1].raw == "fast" || c[e + 1].raw == "quickly")) {
      best.negated = false;
      best.slow_instead = true;
    }
    out.push_back(best);
    ti = static_cast<size_t>(best.end);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Speed words, hedges, targets

struct SpeedHit {
  Speed speed = Speed::kNone;
  int clause = -1, begin = -1;
};

// Speed phrases outside maneuver spans: "at a slow speed", "slowly", "moderate pace", "fast".
std::vector<SpeedHit> find_speeds(const std::vector<Clause>& clauses,
                                  const std::vector<Match>& matches) {
  std::vector<SpeedHit> out;
  for (size_t ci = 0; ci < clauses.size(); ++ci) {
    const Clause& c = clauses[ci];
    for (size_t i = 0; i < c.size(); ++i) {
      bool inside = false;
      for (const auto& m : matches)
        if (m.clause == static_cast<int>(ci) && static_cast<int>(i) >= m.begin &&
            static_cast<int>(i) < m.end)
          inside = true;
      if (inside) continue;
      const Speed s = speed_word(c, i);
      if (s == Speed::kNone) continue;
      if (i >= 1 && (is_negator_word(c[i - 1].raw) ||
                     (i >= 2 && is_negator_word(c[i - 2].raw) && c[i - 1].raw == "too")))
        continue;  // "not too fast": no speed word
      out.push_back({s, static_cast<int>(ci), static_cast<int>(i)});
    }
  }
  return out;
}

bool has_hedge(const std::vector<Clause>& clauses) {
  static const std::set<std::string> kHedges = {"maybe",  "perhaps", "possibly", "probably",
                                                "might",  "could",   "likely",   "may",
                                                "consider", "suggest", "unsure", "guess"};
  for (const auto& c : clauses) {
    for (size_t i = 0; i < c.size(); ++i) {
      if (kHedges.count(c[i].raw)) return true;
      if (c[i].raw == "i" && i + 1 < c.size() && (c[i + 1].raw == "think" || c[i + 1].raw == "believe"))
        return true;
      if (c[i].raw == "it" && i + 1 < c.size() && c[i + 1].raw == "seems") return true;
    }
  }
  return false;
}

bool has_slight(const Clause& c) {
  for (size_t i = 0; i < c.size(); ++i) {
    const std::string& w = c[i].raw;
    if (w == "slightly" || w == "gently" || w == "gradually" || w == "marginally" ||
        w == "somewhat")
      return true;
    if (w == "a" && i + 1 < c.size() && (c[i + 1].raw == "little" || c[i + 1].raw == "bit"))
      return true;
  }
  return false;
}

bool has_sharp(const Clause& c) {
  for (const auto& t : c)
    if (t.raw == "sharply" || t.raw == "sharp" || t.raw == "hard") return true;
  return false;
}

std::string join(const Clause& c, int begin, int end) {
  std::string s;
  for (int i = begin; i < end; ++i) s += (s.empty() ? "" : " ") + c[i].raw;
  return s;
}

// Who a yield / follow refers to: the skipped words of "let X pass", or the words after "yield
// to" / "follow" up to a speed phrase or the end of the clause. "the person" means any.
std::string extract_target(const Clause& c, const Match& m) {
  int b = m.object_begin, e = m.object_end;
  if (b < 0) {
    b = m.end;
    e = static_cast<int>(c.size());
    // Up to a speed word or a verb the parser knows (it would read as another maneuver when
    // the canonical sentence is parsed again).
    for (int i = b; i < e; ++i) {
      const std::string& w = c[i].raw;
      if (speed_word(c, static_cast<size_t>(i)) != Speed::kNone ||
          known_verbs().count(c[i].stem) || w == "at" || w == "with" || w == "until" ||
          w == "closely") {
        e = i;
        break;
      }
    }
  }
  while (b < e && (c[b].raw == "to" || c[b].raw == "for")) ++b;
  // Words a cut before a verb leaves dangling ("the man then [turn]", "the woman in the [back]").
  static const std::set<std::string> kDangling = {"to",  "first", "a",   "now", "the", "in",
                                                  "on",  "of",    "and", "then", "who", "that",
                                                  "is",  "are",   "was"};
  while (e > b && kDangling.count(c[e - 1].raw)) --e;
  std::string target = join(c, b, e);
  static const std::set<std::string> kAny = {"the person", "person", "them", "him", "her",
                                             "the human", "the pedestrian", "the other person",
                                             "it", "someone"};
  return kAny.count(target) ? std::string() : target;
}

Maneuver lateral(Family f, int dir) {
  if (f == Family::kTurn) return dir < 0 ? Maneuver::kTurnLeft : Maneuver::kTurnRight;
  return dir < 0 ? Maneuver::kVeerLeft : Maneuver::kVeerRight;
}

std::string normalise_words(const std::string& text) {
  std::string out;
  for (char c : text) {
    unsigned char u = static_cast<unsigned char>(c);
    if (std::isalnum(u)) out += static_cast<char>(std::tolower(u));
    else if (!out.empty() && out.back() != ' ') out += ' ';
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

const char* to_string(ParseStatus s) {
  switch (s) {
    case ParseStatus::kOk: return "ok";
    case ParseStatus::kEmpty: return "empty";
    case ParseStatus::kNoAction: return "no_action";
    case ParseStatus::kNegatedOnly: return "negated_only";
  }
  return "no_action";
}

const char* to_string(Maneuver m) {
  switch (m) {
    case Maneuver::kContinueForward: return "continue_forward";
    case Maneuver::kStop: return "stop";
    case Maneuver::kSlowDown: return "slow_down";
    case Maneuver::kSpeedUp: return "speed_up";
    case Maneuver::kTurnLeft: return "turn_left";
    case Maneuver::kTurnRight: return "turn_right";
    case Maneuver::kVeerLeft: return "veer_left";
    case Maneuver::kVeerRight: return "veer_right";
    case Maneuver::kYield: return "yield";
    case Maneuver::kFollow: return "follow";
    case Maneuver::kBackUp: return "back_up";
  }
  return "stop";
}

const char* to_string(Speed s) {
  switch (s) {
    case Speed::kNone: return "none";
    case Speed::kSlow: return "slow";
    case Speed::kModerate: return "moderate";
    case Speed::kFast: return "fast";
  }
  return "none";
}

bool maneuver_from_string(const std::string& name, Maneuver& out) {
  for (int m = 0; m < kManeuverCount; ++m) {
    if (name == to_string(static_cast<Maneuver>(m))) {
      out = static_cast<Maneuver>(m);
      return true;
    }
  }
  return false;
}

bool speed_from_string(const std::string& name, Speed& out) {
  for (Speed s : {Speed::kNone, Speed::kSlow, Speed::kModerate, Speed::kFast}) {
    if (name == to_string(s)) {
      out = s;
      return true;
    }
  }
  return false;
}

bool has_speed(Maneuver m) { return m != Maneuver::kStop && m != Maneuver::kYield; }

bool actions_match(const Action& predicted, const Action& truth) {
  return predicted.maneuver == truth.maneuver && predicted.speed == truth.speed;
}

std::vector<Action> all_actions() {
  std::vector<Action> out;
  for (int m = 0; m < kManeuverCount; ++m) {
    auto man = static_cast<Maneuver>(m);
    out.push_back({man, Speed::kNone, ""});
    if (!has_speed(man)) continue;
    for (Speed s : {Speed::kSlow, Speed::kModerate, Speed::kFast}) out.push_back({man, s, ""});
  }
  return out;
}

double speed_value(Speed s, double max_speed) {
  double v = 0;
  switch (s) {
    case Speed::kNone: v = 0; break;
    case Speed::kSlow: v = 0.3; break;
    case Speed::kModerate: v = 0.6; break;
    case Speed::kFast: v = 1.0; break;
  }
  return std::min(v, max_speed);
}

std::string format_action(const Action& a) {
  std::string body;
  switch (a.maneuver) {
    case Maneuver::kContinueForward: body = "continue moving forward"; break;
    case Maneuver::kStop: body = "stop, wait for clear path"; break;
    case Maneuver::kSlowDown: body = "slow down"; break;
    case Maneuver::kSpeedUp: body = "speed up"; break;
    case Maneuver::kTurnLeft: body = "turn left"; break;
    case Maneuver::kTurnRight: body = "turn right"; break;
    case Maneuver::kVeerLeft: body = "move slightly to the left"; break;
    case Maneuver::kVeerRight: body = "move slightly to the right"; break;
    case Maneuver::kYield: body = "yield to the person"; break;
    case Maneuver::kFollow: body = "follow the person"; break;
    case Maneuver::kBackUp: body = "back up"; break;
  }
  if (!a.target.empty() && (a.maneuver == Maneuver::kYield || a.maneuver == Maneuver::kFollow)) {
    body = a.maneuver == Maneuver::kYield ? "yield to " + a.target : "follow " + a.target;
  }
  if (has_speed(a.maneuver) && a.speed != Speed::kNone) {
    body += std::string(" at a ") + to_string(a.speed) + " speed";
  }
  return "The robot should " + body + ".";
}

ParseResult parse_action(const std::string& text) {
  ParseResult r;
  int words = 0;
  std::vector<Clause> clauses = tokenize(text, words);
  if (words == 0) {
    r.code = ParseStatus::kEmpty;
    r.status = "unparseable: empty answer";
    return r;
  }

  std::vector<Match> all;
  for (size_t ci = 0; ci < clauses.size(); ++ci) {
    auto ms = match_clause(clauses[ci], static_cast<int>(ci));
    all.insert(all.end(), ms.begin(), ms.end());
  }
  // Compass words: west/east turn, northwest/northeast veer. Then the turn/veer strength
  // modifiers of the clause.
  for (auto& m : all) {
    if (m.compass == 1) m.family = Family::kTurn;
    if (m.compass == 2) m.family = Family::kVeer;
    if (m.family == Family::kTurn && has_slight(clauses[m.clause])) m.family = Family::kVeer;
    else if (m.family == Family::kVeer && has_sharp(clauses[m.clause])) m.family = Family::kTurn;
  }
  // A lateral phrase without a side ("step aside", "go around") keeps right (docs/actions.md).
  bool defaulted_side = false;
  for (auto& m : all) {
    if ((m.family == Family::kTurn || m.family == Family::kVeer) && m.direction == 0) {
      m.direction = 1;
      defaulted_side = true;
    }
  }

  std::vector<Match> positive, negated;
  for (const auto& m : all) (m.negated ? negated : positive).push_back(m);

  double confidence = 0.9;
  Match primary;
  bool have = false;
  if (!positive.empty()) {
    primary = positive.front();
    have = true;
    // Combination rules: a forward or speed-change phrase followed by a more specific one
    // ("continue forward and veer right", "slow down and turn left") takes the specific one;
    // "stop and let the person pass" is a yield; "slow down and stop" a stop.
    auto is_speedish = [](Family f) {
      return f == Family::kForward || f == Family::kSlowDown || f == Family::kSpeedUp;
    };
    Family speed_change = primary.family;
    bool merged = false;
    for (size_t i = 1; i < positive.size(); ++i) {
      const Match& m = positive[i];
      if (is_speedish(primary.family) &&
          (m.family == Family::kTurn || m.family == Family::kVeer || m.family == Family::kFollow ||
           m.family == Family::kYield || m.family == Family::kBackUp ||
           (m.family == Family::kStop && primary.family == Family::kSlowDown) ||
           (primary.family == Family::kForward &&
            (m.family == Family::kSlowDown || m.family == Family::kSpeedUp)))) {
        if (primary.family == Family::kSlowDown || primary.family == Family::kSpeedUp)
          speed_change = primary.family;
        else
          speed_change = m.family;
        primary = m;
        merged = true;
      } else if (primary.family == Family::kStop && m.family == Family::kYield) {
        primary = m;
        merged = true;
      }
    }
    // What follows a wait ("stop, then continue forward") is the plan after it, not a conflict.
    bool waits = primary.family == Family::kStop || primary.family == Family::kYield;
    bool other = false;
    for (const auto& m : positive)
      if (m.family != primary.family && !(merged && is_speedish(m.family)) &&
          !(waits && (m.family == Family::kStop || m.family == Family::kForward)))
        other = true;
    if (merged) {
      r.notes.push_back("combined phrases");
    }
    if (other) {
      confidence *= 0.8;
      r.notes.push_back("other maneuvers ignored");
    }
    // A merged speed change lends its speed word when none is given.
    r.action.speed = Speed::kNone;
    if (merged && (speed_change == Family::kSlowDown || speed_change == Family::kSpeedUp) &&
        primary.family != Family::kSlowDown && primary.family != Family::kSpeedUp) {
      r.action.speed = speed_change == Family::kSlowDown ? Speed::kSlow : Speed::kFast;
    }
  } else {
    // Only negated phrases: "do not move" is a stop, "do not stop" a (weak) forward; anything
    // else ("do not turn left") says what not to do, which is not an action.
    for (const auto& m : negated) {
      if (m.family == Family::kForward) {
        primary = m;
        primary.family = Family::kStop;
        have = true;
        confidence = 0.8;
        r.notes.push_back("negated motion read as stop");
        break;
      }
      if (m.family == Family::kStop) {
        primary = m;
        primary.family = Family::kForward;
        have = true;
        confidence = 0.6;
        r.notes.push_back("negated stop read as continue forward");
        break;
      }
    }
    if (!have) {
      if (!negated.empty()) {
        r.code = ParseStatus::kNegatedOnly;
        r.status = "unparseable: only negated maneuvers in '" + text + "'";
      } else {
        r.code = ParseStatus::kNoAction;
        r.status = "unparseable: no maneuver phrase in '" + text + "'";
      }
      return r;
    }
  }
  if (!negated.empty() && !positive.empty()) r.notes.push_back("negated phrase skipped");

  Action& a = r.action;
  switch (primary.family) {
    case Family::kForward: a.maneuver = Maneuver::kContinueForward; break;
    case Family::kStop: a.maneuver = Maneuver::kStop; break;
    case Family::kSlowDown: a.maneuver = Maneuver::kSlowDown; break;
    case Family::kSpeedUp: a.maneuver = Maneuver::kSpeedUp; break;
    case Family::kTurn:
    case Family::kVeer: a.maneuver = lateral(primary.family, primary.direction); break;
    case Family::kYield: a.maneuver = Maneuver::kYield; break;
    case Family::kFollow: a.maneuver = Maneuver::kFollow; break;
    case Family::kBackUp: a.maneuver = Maneuver::kBackUp; break;
  }
  if (primary.compass) r.notes.push_back("compass direction");
  if (defaulted_side && (primary.family == Family::kTurn || primary.family == Family::kVeer) &&
      primary.direction == 1) {
    confidence *= 0.7;
    r.notes.push_back("no side given: keep right");
  }
  if (!primary.canonical) {
    confidence *= 0.9;
    r.notes.push_back("synonym");
  }
  if (a.maneuver == Maneuver::kYield || a.maneuver == Maneuver::kFollow)
    a.target = extract_target(clauses[primary.clause], primary);

  // Speed: a word in the primary phrase's clause first, else anywhere; none for stop / yield.
  if (has_speed(a.maneuver)) {
    auto speeds = find_speeds(clauses, all);
    const SpeedHit* pick = nullptr;
    for (const auto& s : speeds)
      if (s.clause == primary.clause) {
        pick = &s;
        break;
      }
    if (!pick && !speeds.empty()) pick = &speeds.front();
    if (pick) a.speed = pick->speed;
    if (primary.slow_instead) a.speed = Speed::kSlow;
  } else {
    a.speed = Speed::kNone;
  }

  if (has_hedge(clauses)) {
    confidence *= 0.8;
    r.notes.push_back("hedged");
  }
  r.ok = true;
  r.code = ParseStatus::kOk;
  r.status = "ok";
  r.confidence = normalise_words(text) == normalise_words(format_action(a)) ? 1.0 : confidence;
  if (r.confidence == 1.0) r.notes.clear();
  return r;
}

}  // namespace socnav::agents
