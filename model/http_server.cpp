// OpenAI-compatible chat-completions server. See http_server.h.
#include "model/http_server.h"

#include <httplib.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

#include "model/http_codec.h"
#include "sim/core/input_error.h"

namespace socnav::model {
namespace {

using Json = nlohmann::json;

struct BadRequest : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

std::string error_json(const std::string& message, const std::string& type) {
  return Json{{"error", {{"message", message}, {"type", type}, {"param", nullptr}, {"code", nullptr}}}}
      .dump();
}

// The text and image of one user message's content (a string, or a list of parts).
void read_user_content(const Json& content, size_t index, std::string& text, std::string& image_url,
                       int& images) {
  std::string where = "messages[" + std::to_string(index) + "].content";
  if (content.is_string()) {
    text = content.get<std::string>();
    return;
  }
  if (!content.is_array()) throw BadRequest(where + ": expected a string or a list of parts");
  for (size_t k = 0; k < content.size(); ++k) {
    const Json& part = content[k];
    std::string pw = where + "[" + std::to_string(k) + "]";
    if (!part.is_object() || !part.contains("type") || !part["type"].is_string())
      throw BadRequest(pw + ": expected {\"type\": \"text\" | \"image_url\", ...}");
    std::string type = part["type"].get<std::string>();
    if (type == "text") {
      if (!part.contains("text") || !part["text"].is_string()) throw BadRequest(pw + ".text: expected a string");
      text += (text.empty() ? "" : "\n") + part["text"].get<std::string>();
    } else if (type == "image_url") {
      const Json& iu = part.contains("image_url") ? part["image_url"] : Json();
      std::string url = iu.is_string() ? iu.get<std::string>()
                        : iu.is_object() && iu.contains("url") && iu["url"].is_string() ? iu["url"].get<std::string>()
                                                                                       : "";
      if (url.empty()) throw BadRequest(pw + ".image_url.url: expected a data URL string");
      image_url = url;
      ++images;
    } else {
      throw BadRequest(pw + ": unsupported content part type '" + type + "' (text, image_url)");
    }
  }
}

ChatQuery parse_request(const std::string& body, const ServerOptions& options) {
  Json j;
  try {
    j = Json::parse(body);
  } catch (const Json::parse_error& e) {
    throw BadRequest(std::string("request body is not valid JSON: ") + e.what());
  }
  if (!j.is_object()) throw BadRequest("request body must be a JSON object");
  if (j.contains("stream") && j["stream"].is_boolean() && j["stream"].get<bool>())
    throw BadRequest("stream: streaming responses are not supported");
  if (j.contains("n") && !(j["n"].is_number_integer() && j["n"].get<int>() == 1) && !j["n"].is_null())
    throw BadRequest("n: only one choice per request is supported");
  if (!j.contains("messages") || !j["messages"].is_array() || j["messages"].empty())
    throw BadRequest("messages: expected a non-empty list");

  ChatQuery q;
  std::string image_url;
  int images = 0;
  for (size_t i = 0; i < j["messages"].size(); ++i) {
    const Json& m = j["messages"][i];
    if (!m.is_object() || !m.contains("role") || !m["role"].is_string())
      throw BadRequest("messages[" + std::to_string(i) + "]: expected {\"role\": ..., \"content\": ...}");
    std::string role = m["role"].get<std::string>();
    if (role == "system" || role == "developer" || role == "assistant") continue;  // not used
    if (role != "user")
      throw BadRequest("messages[" + std::to_string(i) + "].role: '" + role +
                       "' is not supported (system, user, assistant)");
    std::string text;
    read_user_content(m.contains("content") ? m["content"] : Json(), i, text, image_url, images);
    if (text.empty()) throw BadRequest("messages[" + std::to_string(i) + "]: a user message needs text");
    q.questions.push_back(text);
  }
  if (q.questions.empty()) throw BadRequest("messages: no user message");
  if (images > 1) throw BadRequest("messages: at most one image per request");
  if (images == 1) q.image = decode_image(data_url_bytes(image_url), "image_url");

  auto number = [&](const char* key, double fallback, double lo, double hi) {
    if (!j.contains(key) || j[key].is_null()) return fallback;
    if (!j[key].is_number()) throw BadRequest(std::string(key) + ": expected a number");
    double v = j[key].get<double>();
    if (!(v >= lo && v <= hi))
      throw BadRequest(std::string(key) + ": " + j[key].dump() + " is outside [" +
                       Json(lo).dump() + ", " + Json(hi).dump() + "]");
    return v;
  };
  const char* max_key = j.contains("max_completion_tokens") ? "max_completion_tokens" : "max_tokens";
  if (j.contains(max_key) && !j[max_key].is_null() && !j[max_key].is_number_integer())
    throw BadRequest(std::string(max_key) + ": expected an integer");
  q.max_tokens = static_cast<int>(number(max_key, q.max_tokens, 1, options.max_tokens_limit));
  q.temperature = number("temperature", 0, 0, 2);
  q.top_p = number("top_p", 1, 1e-9, 1);
  if (j.contains("seed") && !j["seed"].is_null()) {
    if (!j["seed"].is_number_integer()) throw BadRequest("seed: expected an integer");
    q.seed = static_cast<std::uint64_t>(j["seed"].get<std::int64_t>());
  }
  q.timeout_s = options.request_timeout_s;
  return q;
}

std::atomic<long> g_completion_id{0};

}  // namespace

ChatAnswer image_rule_answer(const ChatQuery& query) {
  ChatAnswer a;
  const char* stop = "The robot should stop, wait for clear path.";
  const sim::Image& im = query.image;
  if (im.empty()) {
    a.text = stop;
  } else {
    double sum[3] = {0, 0, 0}, left = 0, right = 0;
    long nl = 0, nr = 0;
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x) {
        const std::uint8_t* p = im.pixel(x, y);
        double lum = (p[0] + p[1] + p[2]) / 3.0;
        for (int c = 0; c < 3; ++c) sum[c] += p[c];
        if (2 * x < im.width) left += lum, ++nl;
        else right += lum, ++nr;
      }
    double n = static_cast<double>(im.width) * im.height;
    double r = sum[0] / n, g = sum[1] / n, b = sum[2] / n;
    left = nl ? left / nl : 0;
    right = nr ? right / nr : 0;
    if (r > 1.5 * g && r > 1.5 * b) a.text = stop;
    else if (left > right + 10) a.text = "The robot should turn left at a slow speed.";
    else if (right > left + 10) a.text = "The robot should turn right at a slow speed.";
    else a.text = "The robot should continue moving forward at a moderate speed.";
  }
  // Word counts stand in for token counts: this answerer has no tokenizer.
  for (const auto& q : query.questions) a.prompt_tokens += 1 + static_cast<int>(std::count(q.begin(), q.end(), ' '));
  a.completion_tokens = 1 + static_cast<int>(std::count(a.text.begin(), a.text.end(), ' '));
  if (a.completion_tokens > query.max_tokens) a.finish_reason = "length";
  return a;
}

std::pair<int, std::string> handle_chat_completion(const std::string& body,
                                                   const ServerOptions& options,
                                                   const Answerer& answerer) {
  ChatAnswer answer;
  try {
    ChatQuery q = parse_request(body, options);
    answer = answerer(q);
  } catch (const InputError& e) {
    return {400, error_json(e.what(), "invalid_request_error")};
  } catch (const std::invalid_argument& e) {
    return {400, error_json(e.what(), "invalid_request_error")};
  } catch (const std::exception& e) {
    return {500, error_json(std::string("internal error: ") + e.what(), "server_error")};
  }
  Json out = {
      {"id", "chatcmpl-" + std::to_string(++g_completion_id)},
      {"object", "chat.completion"},
      {"created", static_cast<long long>(std::time(nullptr))},  // informative only
      {"model", options.model_name},
      {"choices", Json::array({{{"index", 0},
                                {"message", {{"role", "assistant"}, {"content", answer.text}}},
                                {"finish_reason", answer.finish_reason}}})},
      {"usage", {{"prompt_tokens", answer.prompt_tokens},
                 {"completion_tokens", answer.completion_tokens},
                 {"total_tokens", answer.prompt_tokens + answer.completion_tokens}}}};
  return {200, out.dump()};
}

// httplib::Server that can also close a socket that was bound but never served (httplib only
// closes it from stop() while listening).
struct ListeningServer : httplib::Server {
  void close_if_idle() {
    if (is_running()) return;
    socket_t sock = svr_sock_.exchange(INVALID_SOCKET);
    if (sock != INVALID_SOCKET) ::close(sock);
  }
};

struct ChatServer::Impl {
  ServerOptions options;
  Answerer answerer;
  ListeningServer server;
  std::mutex answer_mutex;  // the model answers one request at a time
  std::thread thread;
  std::atomic<long> served{0};
  bool bound = false;
};

ChatServer::ChatServer(ServerOptions options, Answerer answerer) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.options = std::move(options);
  m.answerer = std::move(answerer);
  auto& s = m.server;
  // SO_REUSEADDR only: httplib's default also sets SO_REUSEPORT, which lets a second server
  // silently share a port that is already taken.
  s.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, reinterpret_cast<const void*>(&yes), sizeof(yes));
  });
  s.set_tcp_nodelay(true);  // no Nagle + delayed-ACK stalls on small responses
  s.set_payload_max_length(m.options.max_body_bytes);
  auto secs = [](double t) { return static_cast<time_t>(t); };
  auto usecs = [](double t) { return static_cast<time_t>((t - std::floor(t)) * 1e6); };
  s.set_read_timeout(secs(m.options.read_timeout_s), usecs(m.options.read_timeout_s));
  s.set_write_timeout(secs(m.options.write_timeout_s), usecs(m.options.write_timeout_s));

  s.Post("/v1/chat/completions", [&m](const httplib::Request& req, httplib::Response& res) {
    std::pair<int, std::string> r;
    {
      std::lock_guard<std::mutex> lock(m.answer_mutex);
      r = handle_chat_completion(req.body, m.options, m.answerer);
    }
    ++m.served;
    res.status = r.first;
    res.set_content(r.second, "application/json");
  });
  s.Get("/v1/models", [&m](const httplib::Request&, httplib::Response& res) {
    Json out = {{"object", "list"},
                {"data", Json::array({{{"id", m.options.model_name}, {"object", "model"},
                                       {"created", 0}, {"owned_by", "socnav"}}})}};
    res.set_content(out.dump(), "application/json");
  });
  s.Get("/health", [&m](const httplib::Request&, httplib::Response& res) {
    res.set_content(Json{{"status", "ok"}, {"model", m.options.model_name}}.dump(), "application/json");
  });
  s.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    std::string message = res.status == 404   ? "no route for " + req.method + " " + req.path
                          : res.status == 413 ? "request body too large"
                          : res.status == 405 ? "method not allowed"
                                              : "HTTP " + std::to_string(res.status);
    res.set_content(error_json(message, "invalid_request_error"), "application/json");
  });
  s.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
    std::string what = "unknown";
    try {
      std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    res.status = 500;
    res.set_content(error_json("internal error: " + what, "server_error"), "application/json");
  });
}

ChatServer::~ChatServer() {
  stop();
  if (impl_->thread.joinable()) impl_->thread.join();
  impl_->server.close_if_idle();
}

int ChatServer::bind() {
  Impl& m = *impl_;
  if (m.bound) return port_;
  if (m.options.port == 0) {
    port_ = m.server.bind_to_any_port(m.options.host);
    if (port_ < 0) throw std::runtime_error("serve: cannot bind " + m.options.host + " (any port)");
  } else {
    if (!m.server.bind_to_port(m.options.host, m.options.port))
      throw std::runtime_error("serve: cannot bind " + m.options.host + ":" +
                               std::to_string(m.options.port) + " (in use?)");
    port_ = m.options.port;
  }
  m.bound = true;
  return port_;
}

void ChatServer::listen() {
  bind();
  impl_->server.listen_after_bind();
}

void ChatServer::start() {
  bind();
  impl_->thread = std::thread([this] { impl_->server.listen_after_bind(); });
  // httplib's stop() is a no-op until listen has begun: wait for it, so stop() always works.
  for (int i = 0; i < 5000 && !impl_->server.is_running(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

void ChatServer::stop() {
  impl_->server.stop();
  if (!impl_->thread.joinable()) impl_->server.close_if_idle();  // bound, never listened
}

std::string ChatServer::url() const {
  return "http://" + impl_->options.host + ":" + std::to_string(port_);
}

long ChatServer::requests_served() const { return impl_->served; }

}  // namespace socnav::model
