// The esocialnav policy end to end: a tiny VLM is overfitted here (a few seconds) to answer the
// action question with a canonical stop sentence, saved with its tokenizer, loaded by
// `make_policy("esocialnav", ...)` and asked to decide on a frame; plus the fallbacks (no frame,
// unparseable answer) and the clear error for a missing model folder.
#include "agents/policies/policy.h"

#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "agents/action.h"
#include "agents/policies/esocialnav_policy.h"
#include "model/esocialnav.h"
#include "model/chat_template.h"
#include "model/config.h"
#include "model/tokenizer_trainer.h"
#include "model/vlm.h"
#include "scenarios/scenario.h"
#include "common/input_error.h"

namespace socnav {
namespace {
namespace fs = std::filesystem;

Image frame() {
  Image im;
  im.width = 40;
  im.height = 32;
  im.rgb.resize(40 * 32 * 3);
  for (size_t i = 0; i < im.rgb.size(); ++i) im.rgb[i] = static_cast<uint8_t>((i * 13) % 251);
  return im;
}

// Trains the language model with Adam on one (frame, question, answer) example until greedy
// decoding reproduces the answer, then saves the checkpoint and tokenizer into `dir`.
void write_overfitted_model(const fs::path& dir, const std::string& answer, int steps) {
  std::vector<std::string> corpus = {
      answer, "What should the robot do?",
      "A chat between a curious user and an artificial intelligence assistant."};
  model::BpeTrainOptions bo;
  bo.vocab_size = 300;
  auto tok = model::train_bpe(corpus, bo);
  model::VlmConfig c = model::vlm_preset("tiny");
  c.lm.vocab_size = 300;
  c.lm.eos_token_id = tok->eos_id;
  model::Vlm vlm(c, 5);
  auto chat = model::chat_template("phi");
  auto prompt = model::tokenize_segments(
      *tok, model::render_segments(chat, {{"<image>\nWhat should the robot do?", answer, true}}),
      c.image_token_index);
  model::VlmBatch batch;
  batch.input_ids =
      at::tensor(std::vector<int64_t>(prompt.ids.begin(), prompt.ids.end())).view({1, -1});
  batch.labels =
      at::tensor(std::vector<int64_t>(prompt.labels.begin(), prompt.labels.end())).view({1, -1});
  batch.pixel_values = vlm.pixel_values(frame()).unsqueeze(0);
  vlm.train();
  vlm.set_trainable(false, false, /*lm=*/true, false);  // memorising needs the LM only
  auto params = vlm.lm_parameters();
  std::vector<at::Tensor> m, v;
  for (auto& p : params) m.push_back(at::zeros_like(p)), v.push_back(at::zeros_like(p));
  for (int step = 1; step <= steps; ++step) {
    for (auto& p : params) p.mutable_grad() = at::Tensor();
    vlm.forward(batch).loss.backward();
    at::NoGradGuard g;
    for (size_t i = 0; i < params.size(); ++i) {
      const at::Tensor& grad = params[i].grad();
      m[i].mul_(0.9).add_(grad, 0.1);
      v[i].mul_(0.999).add_(grad * grad, 0.001);
      at::Tensor mh = m[i] / (1 - std::pow(0.9, step)), vh = v[i] / (1 - std::pow(0.999, step));
      params[i].sub_(1e-2 * mh / (vh.sqrt() + 1e-8));
    }
  }
  vlm.eval();
  vlm.save_checkpoint(dir.string());
  tok->save((dir / "tokenizer.json").string());
}

struct Fixture {
  scenarios::Scenario scenario;
  sim::Snapshot snapshot;
};

TEST(EsocialnavPolicy, ParsesTheModelsAnswerIntoTheAction) {
  const fs::path dir =
      fs::temp_directory_path() / ("socnav_policy_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const agents::Action stop{agents::Maneuver::kStop, agents::Speed::kNone, ""};
  write_overfitted_model(dir, agents::format_action(stop), 25);

  Fixture f;
  scenarios::PolicySpec spec;
  spec.name = "esocialnav";
  spec.params = scenarios::Value::empty_map();
  agents::PolicyOptions options;
  options.model.model_dir = dir.string();
  auto policy = agents::make_policy("esocialnav", spec, f.scenario, options);
  EXPECT_TRUE(policy->needs_image());
  const Image im = frame();
  agents::Decision d = policy->decide({f.snapshot, f.scenario, &im});
  EXPECT_EQ(d.text, agents::format_action(stop));
  EXPECT_EQ(d.status, "ok");
  EXPECT_EQ(d.action, stop);
  EXPECT_GT(d.timings_ms.at("generated_tokens"), 3);
  EXPECT_GT(d.timings_ms.at("total_ms"), 0);

  // Without a frame the policy stops and says why.
  agents::Decision blind = policy->decide({f.snapshot, f.scenario, nullptr});
  EXPECT_EQ(blind.action, stop);
  EXPECT_NE(blind.status.find("no camera frame"), std::string::npos);

  // A model that babbles (one new token: an unfinished sentence) stops with a status.
  scenarios::Value params = scenarios::parse_yaml("max_new_tokens: 1\n", "inline.yaml");
  spec.params = params;
  auto terse = agents::make_policy("esocialnav", spec, f.scenario, options);
  agents::Decision cut = terse->decide({f.snapshot, f.scenario, &im});
  EXPECT_EQ(cut.action, stop);
  EXPECT_NE(cut.status.find("unparseable answer"), std::string::npos)
      << cut.status << " / " << cut.text;
  fs::remove_all(dir);
}

TEST(EsocialnavPolicy, MissingModelFolderIsOneClearError) {
  Fixture f;
  scenarios::PolicySpec spec;
  spec.name = "esocialnav";
  spec.params = scenarios::Value::empty_map();
  agents::PolicyOptions options;
  options.model.model_dir = "/nonexistent/esocialnav-model";
  try {
    agents::make_policy("esocialnav", spec, f.scenario, options);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    std::string what = e.what();
    EXPECT_NE(what.find("/nonexistent/esocialnav-model"), std::string::npos) << what;
    EXPECT_NE(what.find("--model"), std::string::npos) << what;
  }
  // Unknown policy-block keys are refused by name.
  spec.params = scenarios::parse_yaml("dialogue: true\n", "inline.yaml");
  EXPECT_THROW(agents::make_policy("esocialnav", spec, f.scenario, options), InputError);
}

// `observation: [kinds]` replaces the checkpoint's sentences: an unknown kind, or both routes,
// is one error at the key; the checkpoint's own kinds, written out, decide as the default does.
TEST(EsocialnavPolicy, ObservationOverrideIsCheckedAndReachesThePrompt) {
  Fixture f;
  f.scenario.robot.goal = {6, 0};
  scenarios::PolicySpec spec;
  spec.name = "esocialnav";
  agents::PolicyOptions options;  // the embedded default (trained with [route, speed])
  for (const char* bad : {"observation: [smell]\n", "observation: [route, route_around_people]\n",
                          "observation: route\n"}) {
    spec.params = scenarios::parse_yaml(bad, "inline.yaml");
    try {
      agents::make_policy("esocialnav", spec, f.scenario, options);
      ADD_FAILURE() << "expected an InputError for " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().file, "inline.yaml") << e.what();
      EXPECT_EQ(e.where().line, 1) << e.what();
    }
  }
  const Image im = frame();
  auto decide = [&](const char* params) {
    spec.params = scenarios::parse_yaml(params, "inline.yaml");
    return agents::make_policy("esocialnav", spec, f.scenario, options)
        ->decide({f.snapshot, f.scenario, &im}).text;
  };
  const std::string checkpoint = decide("{}");
  EXPECT_EQ(decide("observation: [route, speed]\n"), checkpoint);
  // Nobody stands in the way: the route round people is the route.
  EXPECT_EQ(decide("observation: [route_around_people, speed]\n"), checkpoint);
}

TEST(EsocialnavPolicy, EnsembleVotesOnTheManeuverThenTheSpeed) {
  using agents::Maneuver, agents::Speed, agents::vote_on_actions;
  const agents::Action stop{Maneuver::kStop, Speed::kNone, ""};
  const agents::Action left_slow{Maneuver::kTurnLeft, Speed::kSlow, ""};
  const agents::Action left_moderate{Maneuver::kTurnLeft, Speed::kModerate, ""};
  EXPECT_EQ(vote_on_actions({}), std::nullopt);
  EXPECT_EQ(vote_on_actions({std::nullopt, std::nullopt}), std::nullopt);
  EXPECT_EQ(vote_on_actions({std::nullopt, stop}), 1u);
  EXPECT_EQ(vote_on_actions({stop, left_slow}), 0u);                 // a tie: the first listed
  EXPECT_EQ(vote_on_actions({stop, left_slow, left_moderate}), 1u);  // turn left, 2 to 1
  EXPECT_EQ(vote_on_actions({stop, left_slow, left_moderate, left_moderate}), 2u);
  EXPECT_EQ(vote_on_actions({left_slow, stop, stop, left_moderate}), 1u);  // 2 to 2: listed first
}

// A two-member ensemble of one checkpoint decides exactly as the checkpoint alone; the key is
// checked where it is written.
TEST(EsocialnavPolicy, EnsembleOfOneCheckpointDecidesAsTheCheckpoint) {
  Fixture f;
  f.scenario.robot.goal = {6, 0};
  scenarios::PolicySpec spec;
  spec.name = "esocialnav";
  agents::PolicyOptions options;  // the embedded default
  const Image im = frame();
  auto decide = [&](const std::string& params) {
    spec.params = scenarios::parse_yaml(params, "inline.yaml");
    return agents::make_policy("esocialnav", spec, f.scenario, options)
        ->decide({f.snapshot, f.scenario, &im});
  };
  const std::string dir = model::default_model_dir();
  const agents::Decision alone = decide("{}");
  const agents::Decision pair = decide("ensemble: [" + dir + ", " + dir + "]\n");
  EXPECT_EQ(pair.text, alone.text);
  EXPECT_EQ(pair.action, alone.action);
  EXPECT_EQ(pair.timings_ms.at("generated_tokens"), 2 * alone.timings_ms.at("generated_tokens"));
  const std::vector<std::string> bad_keys = {"ensemble: []\n", "ensemble: " + dir + "\n"};
  for (const std::string& bad : bad_keys) {
    try {
      decide(bad);
      ADD_FAILURE() << "expected an InputError for " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().line, 1) << e.what();
    }
  }
  options.model.model_dir = dir;  // --model and an ensemble: which one is meant?
  EXPECT_THROW(decide("ensemble: [" + dir + "]\n"), InputError);
}

}  // namespace
}  // namespace socnav
