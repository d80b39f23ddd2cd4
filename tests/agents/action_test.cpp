// The action language: every phrase family, synonyms, punctuation and case, negation, hedges,
// targets, unparseable text, and the exact format -> parse round trip (docs/actions.md).
#include <gtest/gtest.h>

#include "agents/action.h"

namespace socnav::agents {
namespace {

Action parsed(const std::string& text) {
  ParseResult r = parse_action(text);
  EXPECT_TRUE(r.ok) << text << ": " << r.status;
  return r.action;
}

void expect_action(const std::string& text, Maneuver m, Speed s = Speed::kNone,
                   const std::string& target = "") {
  Action a = parsed(text);
  EXPECT_EQ(a.maneuver, m) << text << " -> " << to_string(a.maneuver);
  EXPECT_EQ(a.speed, s) << text << " -> " << to_string(a.speed);
  EXPECT_EQ(a.target, target) << text;
}

TEST(ActionParse, PaperExamples) {
  expect_action("The robot should continue moving forward at a moderate speed.",
                Maneuver::kContinueForward, Speed::kModerate);
  expect_action("The robot should stop, wait for clear path.", Maneuver::kStop);
  expect_action("turn left at a slow speed", Maneuver::kTurnLeft, Speed::kSlow);
  expect_action("move slightly to the right to avoid the group", Maneuver::kVeerRight);
}

TEST(ActionParse, EveryFamilyWithSynonyms) {
  // Forward.
  for (const char* t : {"go straight", "keep going", "proceed ahead", "The robot should carry on.",
                        "keep moving forward", "advance", "maintain its course",
                        "Continue straight ahead."})
    expect_action(t, Maneuver::kContinueForward);
  // Stop.
  for (const char* t : {"stop", "halt", "The robot should wait.", "pause for a moment",
                        "stand still", "stay in place", "remain stationary", "hold its position",
                        "come to a complete stop", "freeze"})
    expect_action(t, Maneuver::kStop);
  // Slow down / speed up.
  for (const char* t : {"slow down", "decelerate", "reduce its speed", "go slower", "ease off"})
    expect_action(t, Maneuver::kSlowDown);
  for (const char* t : {"speed up", "accelerate", "increase speed", "move faster", "pick up the pace"})
    expect_action(t, Maneuver::kSpeedUp);
  // Turns and veers.
  for (const char* t : {"turn left", "take a left", "head left", "steer to the left", "turn west"})
    expect_action(t, Maneuver::kTurnLeft);
  for (const char* t : {"turn right", "make a right", "go right", "turn east"})
    expect_action(t, Maneuver::kTurnRight);
  for (const char* t : {"veer left", "move slightly to the left", "keep to the left",
                        "shift a little to the left", "turn slightly left", "head northwest",
                        "overtake the slow walker on the left"})
    expect_action(t, Maneuver::kVeerLeft);
  for (const char* t : {"veer right", "stay on the right side", "move to the right side of the "
                        "sidewalk", "bear right", "sidestep to the right"})
    expect_action(t, Maneuver::kVeerRight);
  expect_action("veer sharply left", Maneuver::kTurnLeft);
  // Yield, follow, back up.
  expect_action("yield to the pedestrian", Maneuver::kYield);
  expect_action("give way to the cyclist", Maneuver::kYield, Speed::kNone, "the cyclist");
  expect_action("let the man in the red shirt pass", Maneuver::kYield, Speed::kNone,
                "the man in the red shirt");
  expect_action("wait for the person to cross", Maneuver::kYield);
  expect_action("Follow the person ahead at a slow speed.", Maneuver::kFollow, Speed::kSlow,
                "the person ahead");
  expect_action("walk behind the group", Maneuver::kFollow, Speed::kNone, "the group");
  for (const char* t : {"back up", "reverse", "move backward", "back away", "retreat", "step back"})
    expect_action(t, Maneuver::kBackUp);
}

TEST(ActionParse, SpeedWords) {
  expect_action("go forward slowly", Maneuver::kContinueForward, Speed::kSlow);
  expect_action("proceed with caution", Maneuver::kContinueForward, Speed::kSlow);
  expect_action("move forward at a normal pace", Maneuver::kContinueForward, Speed::kModerate);
  expect_action("go ahead quickly", Maneuver::kContinueForward, Speed::kFast);
  expect_action("back up at high speed", Maneuver::kBackUp, Speed::kFast);
  // "slow" inside "slow down" is the maneuver, not a speed word.
  expect_action("slow down", Maneuver::kSlowDown, Speed::kNone);
  // Stop and yield never carry a speed.
  expect_action("stop quickly", Maneuver::kStop, Speed::kNone);
  // "not too fast" is a slow forward, not a stop.
  expect_action("The robot should not go too fast.", Maneuver::kContinueForward, Speed::kSlow);
}

TEST(ActionParse, PunctuationAndCase) {
  for (const char* t : {"THE ROBOT SHOULD TURN LEFT!!!", "  the robot should turn left  ",
                        "The robot should... turn left?", "\"Turn left.\"", "turn-left",
                        "The robot should turn left\n"})
    expect_action(t, Maneuver::kTurnLeft);
  expect_action("The robot shouldn\xe2\x80\x99t stop.", Maneuver::kContinueForward);  // U+2019
}

TEST(ActionParse, NegationIsNotTheNegatedAction) {
  ParseResult r = parse_action("Do not turn left.");
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.code, ParseStatus::kNegatedOnly);
  expect_action("don't turn left, turn right", Maneuver::kTurnRight);
  expect_action("turn right instead of left", Maneuver::kTurnRight);
  expect_action("Instead of turning left, turn right.", Maneuver::kTurnRight);
  expect_action("never stop, keep moving", Maneuver::kContinueForward);
  expect_action("no need to stop, continue", Maneuver::kContinueForward);
  expect_action("The robot should avoid turning left and slow down.", Maneuver::kSlowDown);
  // Negated motion is a stop; a negated stop alone is a (weak) forward.
  expect_action("The robot should not move.", Maneuver::kStop);
  ParseResult weak = parse_action("The robot should not stop.");
  EXPECT_TRUE(weak.ok);
  EXPECT_EQ(weak.action.maneuver, Maneuver::kContinueForward);
  EXPECT_LE(weak.confidence, 0.6);
}

TEST(ActionParse, CombinationRules) {
  expect_action("Slow down and turn left.", Maneuver::kTurnLeft, Speed::kSlow);
  expect_action("continue forward but keep to the right", Maneuver::kVeerRight);
  expect_action("Continue moving forward slightly to the right at a moderate speed.",
                Maneuver::kVeerRight, Speed::kModerate);
  expect_action("stop and let the woman with the dog pass", Maneuver::kYield, Speed::kNone,
                "the woman with the dog");
  expect_action("wait for the person to pass, then continue forward", Maneuver::kYield);
  expect_action("continue forward but slow down", Maneuver::kSlowDown);
  // Reasons are not actions.
  expect_action("keep moving forward, as the person is moving from the northwest to the "
                "southwest", Maneuver::kContinueForward);
}

TEST(ActionParse, HedgesAndSynonymsLowerConfidence) {
  double canonical = parse_action("The robot should turn left.").confidence;
  double plain = parse_action("turn left").confidence;
  double synonym = parse_action("take a left").confidence;
  double hedged = parse_action("Perhaps the robot should take a left.").confidence;
  EXPECT_EQ(canonical, 1.0);
  EXPECT_LT(plain, canonical);
  EXPECT_LT(synonym, plain);
  EXPECT_LT(hedged, synonym);
  EXPECT_GT(hedged, 0.0);
  EXPECT_EQ(parse_action("Maybe turn left.").action.maneuver, Maneuver::kTurnLeft);
}

TEST(ActionParse, UnparseableIsAStatus) {
  for (const char* t : {"", "   ", "...", "I like trains", "The sky is blue.", "left"}) {
    ParseResult r = parse_action(t);
    EXPECT_FALSE(r.ok) << t;
    EXPECT_EQ(r.confidence, 0.0);
    EXPECT_NE(r.status, "ok");
  }
  EXPECT_EQ(parse_action("").code, ParseStatus::kEmpty);
  EXPECT_EQ(parse_action("I like trains").code, ParseStatus::kNoAction);
  // Arbitrary bytes never throw.
  std::string junk;
  for (int i = 0; i < 256; ++i) junk += static_cast<char>(i);
  EXPECT_NO_THROW(parse_action(junk));
}

TEST(ActionParse, FormatParseRoundTripIsExact) {
  std::vector<Action> actions = all_actions();
  EXPECT_EQ(actions.size(), 2u + 9u * 4u);  // stop, yield + 9 maneuvers x (none + 3 speeds)
  for (const char* target : {"the person on the left", "the man in the red shirt",
                             "the group ahead"}) {
    actions.push_back({Maneuver::kYield, Speed::kNone, target});
    actions.push_back({Maneuver::kFollow, Speed::kSlow, target});
    actions.push_back({Maneuver::kFollow, Speed::kNone, target});
  }
  for (const Action& a : actions) {
    ParseResult r = parse_action(format_action(a));
    ASSERT_TRUE(r.ok) << format_action(a);
    EXPECT_EQ(r.action, a) << format_action(a);
    EXPECT_EQ(r.confidence, 1.0) << format_action(a);
  }
}

// A target ends where a speed word or a maneuver verb begins, so the canonical sentence of what
// was parsed parses back to the same action (fuzz_action found "steady" inside a target, which
// the second parse read as the speed).
TEST(ActionParse, TargetsStopAtSpeedWordsAndVerbs) {
  ParseResult r = parse_action("Follow the woman steady then go down slowly.");
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.action.target, "the woman");
  EXPECT_EQ(parse_action("Follow the man then turn left.").action.target, "the man");
  EXPECT_EQ(parse_action("Follow the woman in the back slowly.").action.target, "the woman");
  // Before the fix: target "the man steady", canonical "... follow the man steady at a slow
  // speed.", which parses as moderate.
  for (const char* text : {"Slowly follow the man steady.",
                           "Yield to the group of people walking ahead at a slow speed."}) {
    ParseResult first = parse_action(text);
    ASSERT_TRUE(first.ok) << text;
    ParseResult again = parse_action(format_action(first.action));
    ASSERT_TRUE(again.ok) << format_action(first.action);
    EXPECT_EQ(again.action, first.action) << text << " -> " << format_action(first.action);
  }
}

TEST(ActionParse, MatchIgnoresTarget) {
  Action a{Maneuver::kFollow, Speed::kSlow, "the person on the left"};
  Action b{Maneuver::kFollow, Speed::kSlow, ""};
  EXPECT_TRUE(actions_match(a, b));
  b.speed = Speed::kModerate;
  EXPECT_FALSE(actions_match(a, b));
}

TEST(ActionNames, RoundTrip) {
  for (const Action& a : all_actions()) {
    Maneuver m;
    Speed s;
    ASSERT_TRUE(maneuver_from_string(to_string(a.maneuver), m));
    ASSERT_TRUE(speed_from_string(to_string(a.speed), s));
    EXPECT_EQ(m, a.maneuver);
    EXPECT_EQ(s, a.speed);
  }
  Maneuver m;
  EXPECT_FALSE(maneuver_from_string("fly", m));
}

}  // namespace
}  // namespace socnav::agents
