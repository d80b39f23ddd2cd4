// socnav serve --model DIR --port P: E-SocialNav behind an OpenAI-compatible chat-completions
// API (model/http_server.h): POST /v1/chat/completions, GET /v1/models, GET /health. Serves
// until SIGINT / SIGTERM. `--answerer image-rule` serves the documented rule over the image
// instead of a model (tests and demos of the HTTP path without weights). Limits and timeouts
// (body, headers, prompt, image size, a bounded queue): model/http_server.h.
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <thread>

#include "model/esocialnav.h"
#include "model/http_model_answerer.h"
#include "model/http_server.h"
#include "sim/cli/command.h"
#include "sim/cli/option_ranges.h"

namespace socnav::cli {
namespace {

int g_stop_pipe[2] = {-1, -1};

void on_signal(int) {
  char c = 1;
  ssize_t ignored = write(g_stop_pipe[1], &c, 1);  // async-signal-safe
  (void)ignored;
}

struct ServeArgs {
  std::string model_dir;
  std::string host = "127.0.0.1";
  int port = 8080;
  std::string name = "esocialnav";
  std::string answerer = "model";
  int threads = 2;
  double timeout_s = 0;
  bool task_prompt = false;
  int workers = 2;
  int queue_limit = 64;
};

int run(const ServeArgs& a) {
  model::ServerOptions options;
  options.host = a.host;
  options.port = a.port;
  options.model_name = a.name;
  options.request_timeout_s = a.timeout_s;
  options.workers = a.workers;
  options.queue_limit = a.queue_limit;

  std::unique_ptr<model::EsocialnavModel> net;
  model::Answerer answerer;
  std::string what;
  if (a.answerer == "image-rule") {
    answerer = model::image_rule_answer;
    what = "image-rule test answerer (not a model)";
  } else if (a.answerer == "model") {
    model::EsocialnavLoadOptions load;
    load.threads = a.threads;
    load.task_system_prompt = a.task_prompt;
    net = model::EsocialnavModel::load(a.model_dir.empty() ? model::default_model_dir() : a.model_dir, load);
    what = net->describe();
    answerer = model::esocialnav_answerer(*net);
  } else {
    throw UsageError("--answerer must be model or image-rule, got '" + a.answerer + "'");
  }

  // SIGINT / SIGTERM: the handler (any thread may run it; libraries start threads before
  // main) only writes to a pipe; a waiting thread reads it and stops the server.
  if (pipe(g_stop_pipe) != 0) throw std::runtime_error("serve: cannot create a pipe");
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);  // a client that hangs up mid-answer must not end the server

  model::ChatServer server(options, answerer);
  int port = 0;
  try {
    port = server.bind();
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());  // the address the user asked for is taken: bad input, exit 2
  }
  std::printf("socnav serve: %s  on http://%s:%d  (POST /v1/chat/completions, GET /v1/models, /health)\n",
              what.c_str(), a.host.c_str(), port);
  std::fflush(stdout);
  std::thread waiter([&] {
    char c;
    while (read(g_stop_pipe[0], &c, 1) < 0 && errno == EINTR) {
    }
    server.stop();
  });
  server.listen();
  on_signal(0);  // release the waiter if listen ended on its own
  waiter.join();
  std::printf("socnav serve: stopped after %ld requests\n", server.requests_served());
  return 0;
}

CommandRegistrar reg("serve", [](CLI::App& app) -> std::function<int()> {
  auto args = std::make_shared<ServeArgs>();
  auto* cmd = app.add_subcommand("serve", "Serve the model behind an OpenAI-compatible chat API");
  cmd->add_option("--model", args->model_dir, "Checkpoint folder (default: the embedded model)");
  cmd->add_option("--port", args->port, "TCP port (0: any free port)")
      ->transform(IntRange(0, 65535))
      ->capture_default_str();
  cmd->add_option("--host", args->host, "Address to listen on")->capture_default_str();
  cmd->add_option("--name", args->name, "Model name reported by the API")->capture_default_str();
  cmd->add_option("--answerer", args->answerer,
                  "model, or image-rule (a documented test rule, no model)")->capture_default_str();
  cmd->add_option("--threads", args->threads, "Torch threads")
      ->transform(IntRange(1, 256))
      ->capture_default_str();
  cmd->add_option("--timeout", args->timeout_s, "Generation budget per request in s (0: none)")
      ->check(RealRange(0, 3600));
  cmd->add_flag("--task-prompt", args->task_prompt, "Prepend E-SocialNav's task prompt");
  cmd->add_option("--workers", args->workers,
                  "Threads decoding chat requests (answers: one at a time)")
      ->transform(IntRange(1, 64))
      ->capture_default_str();
  cmd->add_option("--queue", args->queue_limit, "Chat requests that may wait; more get 503")
      ->transform(IntRange(1, 100000))
      ->capture_default_str();
  return [args] { return run(*args); };
});

}  // namespace
}  // namespace socnav::cli
