// The HTTP pair end to end: E-SocialNav (a tiny random-weights checkpoint written here) behind
// ChatServer answers over localhost exactly what it answers in process; the openai-compatible
// policy decides from real answers, and a whole episode runs with its decisions over HTTP.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "agents/policies/policy.h"
#include "model/config.h"
#include "model/esocialnav.h"
#include "model/http_client.h"
#include "model/http_codec.h"
#include "model/http_model_answerer.h"
#include "model/http_server.h"
#include "model/tokenizer_trainer.h"
#include "model/vlm.h"
#include "scenarios/scenario.h"
#include "scenarios/suite.h"
#include "sim/episode.h"
#include "sim/episode_output.h"
#include "sim/sweep.h"

namespace socnav {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

Image frame(int w, int h, bool bright_left) {
  Image im;
  im.width = w;
  im.height = h;
  im.rgb.assign(static_cast<size_t>(w) * h * 3, 30);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = &im.rgb[(static_cast<size_t>(y) * w + x) * 3];
      if (bright_left == (2 * x < w)) p[0] = p[1] = p[2] = 200;
      p[2] = static_cast<std::uint8_t>(p[2] + (x * 7 + y * 3) % 40);  // some texture
    }
  return im;
}

// A tiny checkpoint in the Hugging Face layout with our own trained tokenizer.
fs::path tiny_checkpoint() {
  fs::path dir = fs::temp_directory_path() / ("socnav_serve_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  model::BpeTrainOptions bo;
  bo.vocab_size = 300;
  auto tok = model::train_bpe({"A chat between a curious user and an artificial intelligence assistant.",
                               "The robot should continue moving forward at a moderate speed.",
                               "What should the robot do? What do you perceive from the image?"},
                              bo);
  model::VlmConfig c = model::vlm_preset("tiny");
  c.lm.vocab_size = 320;
  c.lm.eos_token_id = tok->eos_id;
  model::Vlm vlm(c, 5);
  vlm.save_checkpoint(dir.string());
  tok->save((dir / "tokenizer.json").string());
  return dir;
}

model::EsocialnavLoadOptions one_thread() {
  model::EsocialnavLoadOptions o;
  o.threads = 1;
  return o;
}

TEST(ServeModel, HttpAnswersEqualInProcessAnswers) {
  fs::path dir = tiny_checkpoint();
  auto served = model::EsocialnavModel::load(dir.string(), one_thread());
  auto local = model::EsocialnavModel::load(dir.string(), one_thread());
  model::ServerOptions so;
  so.port = 0;
  model::ChatServer server(so, model::esocialnav_answerer(*served));
  server.start();

  model::ChatClientOptions co;
  co.endpoint = server.url();
  co.max_tokens = 8;
  co.retries = 0;
  model::ChatClient client(co);
  model::GenerationOptions g;
  g.max_new_tokens = 8;
  for (bool left : {true, false}) {
    Image im = frame(40, 30, left);
    model::ChatReply r = client.ask(im, "What should the robot do?");
    ASSERT_TRUE(r.ok) << r.status;
    EXPECT_EQ(r.text, local->ask(im, {"What should the robot do?"}, g));
  }
  // Token counts come from the model; an image is required.
  Json req = {{"max_tokens", 5},
              {"messages", {{{"role", "user"}, {"content", {{{"type", "text"}, {"text", "What should the robot do?"}},
                                                            {{"type", "image_url"}, {"image_url", {{"url", model::png_data_url(frame(40, 30, true))}}}}}}}}}};
  model::HttpResult raw = model::http_post(server.url() + "/v1/chat/completions", req.dump());
  ASSERT_EQ(raw.status, 200) << raw.body;
  Json out = Json::parse(raw.body);
  EXPECT_GT(out["usage"]["prompt_tokens"].get<int>(), 20);
  EXPECT_LE(out["usage"]["completion_tokens"].get<int>(), 5);
  model::ChatReply no_image = client.ask(Image{}, "What should the robot do?");
  EXPECT_EQ(no_image.http_status, 400);
  EXPECT_NE(no_image.status.find("image"), std::string::npos);
  server.stop();
  fs::remove_all(dir);
}

const char* kScenario = R"(format: socnav/scenario@1
name: api_policy_test
robot: {start: [0, 0, 0], goal: [1.5, 0], radius: 0.3, max_speed: 1.0}
crowd: {people: []}
time_limit: 4
physics_dt: 0.05
decision_period: 0.5
policy: {name: openai-compatible, endpoint: "http://127.0.0.1:1", api_model: yaml-model, retries: 0, timeout_s: 5}
)";

TEST(OpenAiPolicy, DecidesFromTheServersAnswer) {
  model::ServerOptions so;
  so.port = 0;
  model::ChatServer server(so, model::image_rule_answer);
  server.start();
  scenarios::Scenario scenario = scenarios::load_scenario_text(kScenario, "api_policy_test.yaml");
  agents::PolicyOptions po;
  po.model.endpoint = server.url();  // the command line wins over the YAML's endpoint
  auto policy = agents::make_policy("openai-compatible", scenario.policy, scenario, po);
  EXPECT_TRUE(policy->needs_image());
  sim::Snapshot snap;
  Image left = frame(64, 48, true);
  agents::Decision d = policy->decide({snap, scenario, &left});
  EXPECT_EQ(d.status, "ok");
  EXPECT_EQ(d.text, "The robot should turn left at a slow speed.");
  EXPECT_EQ(d.action.maneuver, agents::Maneuver::kTurnLeft);
  EXPECT_EQ(d.action.speed, agents::Speed::kSlow);
  EXPECT_GE(d.timings_ms.at("api_ms"), 0);

  agents::Decision blind = policy->decide({snap, scenario, nullptr});
  EXPECT_EQ(blind.action.maneuver, agents::Maneuver::kStop);
  EXPECT_NE(blind.status.find("no_image"), std::string::npos);
  server.stop();
}

TEST(OpenAiPolicy, FailuresStopTheRobotWithAStatus) {
  scenarios::Scenario scenario = scenarios::load_scenario_text(kScenario, "api_policy_test.yaml");
  sim::Snapshot snap;
  Image im = frame(16, 16, true);
  // The YAML's endpoint (port 1): nobody listens.
  auto dead = agents::make_policy("openai-compatible", scenario.policy, scenario, {});
  agents::Decision d = dead->decide({snap, scenario, &im});
  EXPECT_EQ(d.action.maneuver, agents::Maneuver::kStop);
  EXPECT_NE(d.status.find("api_error: connection_failed"), std::string::npos) << d.status;

  // An answer the action language cannot parse.
  model::ServerOptions so;
  so.port = 0;
  model::ChatServer server(so, [](const model::ChatQuery&) { return model::ChatAnswer{"Bananas are yellow.", 1, 1, "stop"}; });
  server.start();
  agents::PolicyOptions po;
  po.model.endpoint = server.url();
  auto policy = agents::make_policy("openai-compatible", scenario.policy, scenario, po);
  agents::Decision u = policy->decide({snap, scenario, &im});
  EXPECT_EQ(u.action.maneuver, agents::Maneuver::kStop);
  EXPECT_EQ(u.text, "Bananas are yellow.");
  EXPECT_EQ(u.status.rfind("unparsed: ", 0), 0u) << u.status;

  // No endpoint anywhere, or an unknown key: bad input.
  auto edited = [](const std::string& from, const std::string& to) {
    std::string s = kScenario;
    return s.replace(s.find(from), from.size(), to);
  };
  scenarios::Scenario bare =
      scenarios::load_scenario_text(edited("endpoint: \"http://127.0.0.1:1\", ", ""), "bare.yaml");
  EXPECT_THROW(agents::make_policy("openai-compatible", bare.policy, bare, {}), std::invalid_argument);
  scenarios::Scenario typo = scenarios::load_scenario_text(edited("retries", "retriez"), "typo.yaml");
  EXPECT_THROW(agents::make_policy("openai-compatible", typo.policy, typo, {}), InputError);
  server.stop();
}

TEST(OpenAiPolicy, WholeEpisodeDecidesOverHttp) {
  model::ServerOptions so;
  so.port = 0;
  model::ChatServer server(so, model::image_rule_answer);
  server.start();
  scenarios::Scenario scenario = scenarios::load_scenario_text(kScenario, "api_policy_test.yaml");
  sim::RunOptions ro;
  ro.policy = "openai-compatible";
  ro.model.endpoint = server.url();
  ro.max_time = 1.6;  // decisions at 0, 0.5, 1.0, 1.5 s
  ro.render_frame = [](const sim::Snapshot&, const scenarios::Scenario&) { return frame(64, 48, false); };
  sim::EpisodeResult r = sim::run_episode(scenario, ro);
  ASSERT_GE(r.log.decisions.size(), 3u);
  for (const auto& d : r.log.decisions) {
    EXPECT_EQ(d.status, "ok");
    EXPECT_EQ(d.text, "The robot should turn right at a slow speed.");
  }
  EXPECT_GE(server.requests_served(), static_cast<long>(r.log.decisions.size()));
  server.stop();
}

// The embedded model over HTTP drives the same episode, byte for byte, as the in-process
// esocialnav policy (greedy both ways; the frames here are a deterministic function of time).
TEST(OpenAiPolicy, SameEpisodeAsTheEmbeddedModelInProcess) {
  auto net = model::EsocialnavModel::load(model::default_model_dir());
  model::ServerOptions so;
  so.port = 0;
  model::ChatServer server(so, model::esocialnav_answerer(*net));
  server.start();
  scenarios::Scenario scenario = scenarios::load_scenario_text(kScenario, "api_policy_test.yaml");
  auto render = [](const sim::Snapshot& snap, const scenarios::Scenario&) {
    return frame(64, 48, static_cast<int>(snap.t * 2) % 2 == 0);
  };
  // The served model reads the route and speed sentences: the HTTP policy must write them too.
  ASSERT_EQ(net->prompt_observation(), (std::vector<std::string>{"route", "speed"}));
  scenario.policy.params = scenarios::parse_yaml(
      "{endpoint: \"http://127.0.0.1:1\", retries: 0, timeout_s: 5, observation: [route, speed]}",
      "api_policy_test.yaml");
  sim::RunOptions over_http;
  over_http.policy = "openai-compatible";
  over_http.model.endpoint = server.url();
  over_http.max_time = 1.6;
  over_http.render_frame = render;
  sim::RunOptions in_process = over_http;
  in_process.policy = "esocialnav";
  sim::EpisodeResult a = sim::run_episode(scenario, over_http);
  sim::EpisodeResult b = sim::run_episode(scenario, in_process);
  ASSERT_EQ(a.log.decisions.size(), b.log.decisions.size());
  ASSERT_GE(a.log.decisions.size(), 3u);
  for (size_t i = 0; i < a.log.decisions.size(); ++i) {
    EXPECT_EQ(a.log.decisions[i].status, "ok") << a.log.decisions[i].status;
    EXPECT_EQ(a.log.decisions[i].text, b.log.decisions[i].text) << i;
  }
  EXPECT_EQ(sim::trajectory_csv(a.log), sim::trajectory_csv(b.log));
  server.stop();
}

// `socnav sweep --endpoint URL`: every openai-compatible episode of a suite asks the given
// server (the YAML's endpoint, port 1, would fail every decision), whatever -j.
TEST(OpenAiPolicy, SweepSendsEveryDecisionToTheGivenEndpoint) {
  model::ServerOptions so;
  so.port = 0;
  model::ChatServer server(so, model::image_rule_answer);
  server.start();
  fs::path dir = fs::temp_directory_path() / ("socnav_api_sweep_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "api_policy_test.yaml") << kScenario;
  std::ofstream(dir / "suite.yaml") << "format: socnav/suite@1\nname: api\n"
                                       "scenarios: [api_policy_test.yaml]\nseeds: 3\n"
                                       "policies: [openai-compatible]\n";
  sim::SweepOptions o;
  o.jobs = 2;
  o.out_dir = (dir / "out").string();
  o.max_time = 1.1;  // decisions at 0, 0.5, 1.0 s
  o.model.endpoint = server.url();
  o.make_renderer = [](std::uint64_t) {
    return [](const sim::Snapshot&, const scenarios::Scenario&) { return frame(64, 48, true); };
  };
  sim::SweepSummary s = sim::run_sweep(scenarios::load_suite((dir / "suite.yaml").string()), o);
  EXPECT_EQ(s.ran, 3);
  EXPECT_EQ(s.failed, 0);
  EXPECT_GE(server.requests_served(), 3 * 3);
  server.stop();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace socnav
