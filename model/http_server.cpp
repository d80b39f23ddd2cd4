// OpenAI-compatible chat-completions server. See http_server.h.
#include "model/http_server.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <ctime>
#include <deque>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

#include "model/http_codec.h"
#include "model/http_request.h"
#include "common/input_error.h"
#include "common/utf8.h"

namespace socnav::model {
namespace {

using Json = nlohmann::json;

struct BadRequest : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Never throws on odd bytes: a message or an answer with invalid UTF-8 is still one JSON line.
std::string dump(const Json& j) { return j.dump(-1, ' ', false, Json::error_handler_t::replace); }

std::string error_json(const std::string& message, const std::string& type,
                       const char* code = nullptr) {
  return dump(Json{{"error", {{"message", printable(message, 400)}, {"type", type}, {"param", nullptr},
                              {"code", code ? Json(code) : Json(nullptr)}}}});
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
      throw BadRequest(pw + ": unsupported content part type '" + printable(type, 40) +
                       "' (text, image_url)");
    }
  }
}

Json parse_body(const std::string& body, int max_depth) {
  if (size_t bad = utf8_invalid_offset(body); bad != std::string::npos)
    throw BadRequest("request body is not valid UTF-8 (byte " + std::to_string(bad) + ")");
  // The depth check runs while parsing, before a deep body is built.
  Json::parser_callback_t depth_check = [max_depth](int depth, Json::parse_event_t, Json&) {
    if (depth > max_depth)
      throw BadRequest("request body is nested deeper than " + std::to_string(max_depth) + " levels");
    return true;
  };
  try {
    return Json::parse(body, depth_check);
  } catch (const Json::exception& e) {  // syntax errors, and numbers such as 1e400 (out_of_range)
    throw BadRequest(std::string("request body is not valid JSON: ") + e.what());
  }
}

ChatQuery parse_request(const std::string& body, const ServerOptions& options) {
  Json j = parse_body(body, options.max_json_depth);
  if (!j.is_object()) throw BadRequest("request body must be a JSON object");
  if (j.contains("stream") && j["stream"].is_boolean() && j["stream"].get<bool>())
    throw BadRequest("stream: streaming responses are not supported");
  if (j.contains("n") && !j["n"].is_null() &&
      !(j["n"].is_number_integer() && j["n"].get<std::int64_t>() == 1))
    throw BadRequest("n: only one choice per request is supported");
  if (!j.contains("messages") || !j["messages"].is_array() || j["messages"].empty())
    throw BadRequest("messages: expected a non-empty list");

  ChatQuery q;
  std::string image_url;
  int images = 0;
  size_t prompt_bytes = 0;
  for (size_t i = 0; i < j["messages"].size(); ++i) {
    const Json& m = j["messages"][i];
    if (!m.is_object() || !m.contains("role") || !m["role"].is_string())
      throw BadRequest("messages[" + std::to_string(i) + "]: expected {\"role\": ..., \"content\": ...}");
    std::string role = m["role"].get<std::string>();
    if (role == "system" || role == "developer" || role == "assistant") continue;  // not used
    if (role != "user")
      throw BadRequest("messages[" + std::to_string(i) + "].role: '" + printable(role, 40) +
                       "' is not supported (system, user, assistant)");
    std::string text;
    read_user_content(m.contains("content") ? m["content"] : Json(), i, text, image_url, images);
    if (text.empty()) throw BadRequest("messages[" + std::to_string(i) + "]: a user message needs text");
    prompt_bytes += text.size();
    if (prompt_bytes > options.max_prompt_bytes)
      throw BadRequest("messages: the user messages are longer than the limit of " +
                       std::to_string(options.max_prompt_bytes) + " bytes");
    q.questions.push_back(std::move(text));
  }
  if (q.questions.empty()) throw BadRequest("messages: no user message");
  if (images > 1) throw BadRequest("messages: at most one image per request");

  auto number = [&](const char* key, double fallback, double lo, double hi) {
    if (!j.contains(key) || j[key].is_null()) return fallback;
    if (!j[key].is_number()) throw BadRequest(std::string(key) + ": expected a number");
    double v = j[key].get<double>();
    if (!(v >= lo && v <= hi))
      throw BadRequest(std::string(key) + ": " + dump(j[key]) + " is outside [" + dump(Json(lo)) +
                       ", " + dump(Json(hi)) + "]");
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
    q.seed = j["seed"].is_number_unsigned() ? j["seed"].get<std::uint64_t>()
                                            : static_cast<std::uint64_t>(j["seed"].get<std::int64_t>());
  }
  q.timeout_s = options.request_timeout_s;
  // Last: the image is the expensive part, decoded only for an otherwise valid request (and
  // its size is checked from its header before decoding).
  if (images == 1) q.image = decode_image(data_url_bytes(image_url), "image_url", options.max_image_pixels);
  return q;
}

std::atomic<long> g_completion_id{0};

}  // namespace

ChatAnswer image_rule_answer(const ChatQuery& query) {
  ChatAnswer a;
  const char* stop = "The robot should stop, wait for clear path.";
  const Image& im = query.image;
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
  return {200, dump(out)};
}


void ServerOptions::validate() const {
  auto positive = [](double v, const char* what) {
    if (!(v > 0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("server option ") + what + " must be positive and finite");
  };
  if (port < 0 || port > 65535) throw std::invalid_argument("server option port must be in [0, 65535]");
  positive(static_cast<double>(max_body_bytes), "max_body_bytes");
  positive(static_cast<double>(max_header_bytes), "max_header_bytes");
  positive(max_headers, "max_headers");
  positive(static_cast<double>(max_prompt_bytes), "max_prompt_bytes");
  positive(static_cast<double>(max_image_pixels), "max_image_pixels");
  positive(max_json_depth, "max_json_depth");
  positive(header_timeout_s, "header_timeout_s");
  positive(read_timeout_s, "read_timeout_s");
  positive(idle_timeout_s, "idle_timeout_s");
  positive(write_timeout_s, "write_timeout_s");
  if (!(request_timeout_s >= 0) || !std::isfinite(request_timeout_s))
    throw std::invalid_argument("server option request_timeout_s must be >= 0 and finite");
  positive(max_tokens_limit, "max_tokens_limit");
  positive(workers, "workers");
  positive(queue_limit, "queue_limit");
  positive(max_connections, "max_connections");
  positive(static_cast<double>(max_request_bytes_total), "max_request_bytes_total");
}

namespace {

using Clock = std::chrono::steady_clock;

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

const char* reason(int status) {
  switch (status) {
    case 200: return "OK";
    case 400: return "Bad Request";
    case 404: return "Not Found";
    case 405: return "Method Not Allowed";
    case 408: return "Request Timeout";
    case 413: return "Content Too Large";
    case 414: return "URI Too Long";
    case 417: return "Expectation Failed";
    case 431: return "Request Header Fields Too Large";
    case 500: return "Internal Server Error";
    case 501: return "Not Implemented";
    case 503: return "Service Unavailable";
    case 505: return "HTTP Version Not Supported";
    default: return "Unknown";
  }
}

std::string http_response(int status, const std::string& body, bool keep_alive,
                          const std::string& extra_headers = "") {
  return "HTTP/1.1 " + std::to_string(status) + " " + reason(status) +
         "\r\nContent-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) +
         "\r\nConnection: " + (keep_alive ? "keep-alive" : "close") + "\r\n" + extra_headers + "\r\n" +
         body;
}

std::string error_type(int status) { return status >= 500 ? "server_error" : "invalid_request_error"; }

struct Connection {
  enum class Phase {
    kReading,   // a request is arriving (or the connection is idle between requests)
    kWaiting,   // a chat request is queued or being answered
    kWriting,   // a response is being sent
    kDraining,  // after an error: response sent, output shut, input read and dropped, then closed
  };
  int fd = -1;
  std::uint64_t id = 0;
  HttpRequestDecoder decoder;
  Phase phase = Phase::kReading;
  std::string out;  // bytes still to send from out_sent on
  size_t out_sent = 0;
  bool keep_alive = true;
  bool close_after_write = false;
  bool continue_sent = false;
  bool request_started = false;
  size_t held_bytes = 0;  // decoder.buffered_bytes() as last counted in Impl::held_total
  Clock::time_point idle_since, request_start, write_start, drain_until;

  explicit Connection(const HttpLimits& limits) : decoder(limits) {}
};

struct Job {
  std::uint64_t connection;
  std::string body;
};

struct Done {
  std::uint64_t connection;
  int status;
  std::string body;
};

}  // namespace

struct ChatServer::Impl {
  ServerOptions options;
  Answerer answerer;
  int listen_fd = -1;
  int wake[2] = {-1, -1};
  std::atomic<bool> stopping{false};
  std::atomic<long> served{0};
  std::thread thread;

  // Owned by the I/O thread.
  std::map<std::uint64_t, std::unique_ptr<Connection>> connections;
  std::uint64_t next_id = 1;
  Clock::time_point accept_paused_until{};

  // Shared with the workers.
  std::mutex queue_mutex;
  std::condition_variable queue_cv;
  std::deque<Job> queue;
  bool workers_stop = false;
  std::mutex done_mutex;
  std::vector<Done> done;
  std::mutex answer_mutex;  // the model answers one request at a time
  std::atomic<int> waiting{0};  // queued or being answered
  // The memory budget (ServerOptions::max_request_bytes_total): request bytes the decoders hold
  // (I/O thread only) and bodies queued or being answered (released by the workers).
  size_t held_total = 0;
  std::atomic<size_t> queued_bytes{0};

  ~Impl() {
    if (listen_fd >= 0) ::close(listen_fd);
    for (int fd : wake)
      if (fd >= 0) ::close(fd);
  }

  HttpLimits limits() const {
    HttpLimits l;
    l.max_header_bytes = options.max_header_bytes;
    l.max_headers = options.max_headers;
    l.max_body_bytes = options.max_body_bytes;
    return l;
  }

  void notify() {
    char c = 1;
    ssize_t ignored = ::write(wake[1], &c, 1);  // non-blocking; a full pipe already wakes
    (void)ignored;
  }

  void worker() {
    Answerer locked = [this](const ChatQuery& q) {
      std::lock_guard<std::mutex> lock(answer_mutex);
      return answerer(q);
    };
    while (true) {
      Job job;
      {
        std::unique_lock<std::mutex> lock(queue_mutex);
        queue_cv.wait(lock, [&] { return workers_stop || !queue.empty(); });
        if (workers_stop) return;
        job = std::move(queue.front());
        queue.pop_front();
      }
      auto [status, body] = handle_chat_completion(job.body, options, locked);
      queued_bytes -= job.body.size();
      job.body = std::string();
      ++served;
      {
        std::lock_guard<std::mutex> lock(done_mutex);
        done.push_back({job.connection, status, std::move(body)});
      }
      notify();
    }
  }

  void respond(Connection& c, int status, const std::string& body, bool close_after,
               const std::string& extra_headers = "") {
    if (close_after) c.close_after_write = true;
    if (c.out.empty()) c.write_start = Clock::now();
    c.out += http_response(status, body, c.keep_alive && !c.close_after_write, extra_headers);
    c.phase = Connection::Phase::kWriting;
  }

  void respond_error(Connection& c, int status, const std::string& message, bool close_after) {
    respond(c, status, error_json(message, error_type(status)), close_after);
  }

  void dispatch(Connection& c, HttpRequest request) {
    c.keep_alive = request.keep_alive;
    const std::string& path = request.path;
    const std::string& method = request.method;
    auto only = [&](const char* allowed) {
      if (method == allowed) return true;
      respond_error(c, 405, "method " + printable(method, 32) + " not allowed for " + printable(path, 80) +
                                " (" + allowed + ")", false);
      return false;
    };
    if (path == "/health") {
      if (!only("GET")) return;
      respond(c, 200, dump(Json{{"status", "ok"}, {"model", options.model_name},
                                {"waiting", waiting.load()}, {"connections", connections.size()}}),
              false);
    } else if (path == "/v1/models") {
      if (!only("GET")) return;
      Json out = {{"object", "list"},
                  {"data", Json::array({{{"id", options.model_name}, {"object", "model"},
                                         {"created", 0}, {"owned_by", "socnav"}}})}};
      respond(c, 200, dump(out), false);
    } else if (path == "/v1/chat/completions") {
      if (!only("POST")) return;
      std::lock_guard<std::mutex> lock(queue_mutex);
      if (static_cast<int>(queue.size()) >= options.queue_limit) {
        respond(c, 503,
                error_json("server busy: " + std::to_string(queue.size()) +
                               " chat requests are waiting; retry later", "server_error"),
                false, "Retry-After: 1\r\n");
        return;
      }
      queued_bytes += request.body.size();
      queue.push_back({c.id, std::move(request.body)});
      ++waiting;
      c.phase = Connection::Phase::kWaiting;
      queue_cv.notify_one();
    } else {
      respond_error(c, 404, "no route for " + printable(method, 32) + " " + printable(path, 200), false);
    }
  }

  // Acts on the decoder's state after new bytes (or after next()).
  void advance(Connection& c, HttpRequestDecoder::State state) {
    using State = HttpRequestDecoder::State;
    if (!c.request_started && c.decoder.started()) {
      c.request_started = true;
      c.request_start = Clock::now();
    }
    if (state == State::kError) {
      c.keep_alive = false;
      respond_error(c, c.decoder.error_status(), c.decoder.error_message(), true);
    } else if (state == State::kBody) {
      if (c.decoder.request().expect_continue && !c.continue_sent) {
        c.continue_sent = true;
        if (c.out.empty()) c.write_start = Clock::now();
        c.out += "HTTP/1.1 100 Continue\r\n\r\n";
      }
    } else if (state == State::kComplete) {
      dispatch(c, c.decoder.take());
    }
    count_held(c);
  }

  void count_held(Connection& c) {
    const size_t now = c.decoder.buffered_bytes();
    held_total = held_total - c.held_bytes + now;
    c.held_bytes = now;
  }

  // After new bytes: a request still arriving that takes the server past its memory budget is
  // refused (503) and its bytes dropped; requests already whole are not affected.
  void enforce_budget(Connection& c) {
    if (c.phase != Connection::Phase::kReading || !c.decoder.started()) return;
    if (held_total + queued_bytes.load() <= options.max_request_bytes_total) return;
    c.decoder = HttpRequestDecoder(limits());
    count_held(c);
    c.keep_alive = false;
    respond(c, 503,
            error_json("server busy: requests under way hold more than " +
                           std::to_string(options.max_request_bytes_total) +
                           " bytes; retry later", "server_error"),
            true, "Retry-After: 1\r\n");
  }

  // Reads what is there (a bounded amount per call, for fairness). Returns false to close.
  bool read_some(Connection& c) {
    char buf[64 * 1024];
    for (int round = 0; round < 4 && c.phase == Connection::Phase::kReading; ++round) {
      ssize_t n = ::recv(c.fd, buf, sizeof(buf), 0);
      if (n == 0) return false;  // the client closed (idle, or gave up mid-request)
      if (n < 0) {
        if (errno == EINTR) continue;
        return errno == EAGAIN || errno == EWOULDBLOCK;
      }
      advance(c, c.decoder.feed(buf, static_cast<size_t>(n)));
      enforce_budget(c);
    }
    return true;
  }

  bool drain_some(Connection& c) {
    char buf[64 * 1024];
    for (int round = 0; round < 16; ++round) {
      ssize_t n = ::recv(c.fd, buf, sizeof(buf), 0);
      if (n == 0) return false;
      if (n < 0) return errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR;
    }
    return true;
  }

  // Sends what it can. Returns false to close.
  bool flush(Connection& c) {
    while (c.out_sent < c.out.size()) {
      ssize_t n = ::send(c.fd, c.out.data() + c.out_sent, c.out.size() - c.out_sent, MSG_NOSIGNAL);
      if (n < 0) {
        if (errno == EINTR) continue;
        return errno == EAGAIN || errno == EWOULDBLOCK;
      }
      c.out_sent += static_cast<size_t>(n);
    }
    c.out.clear();
    c.out_sent = 0;
    if (c.phase != Connection::Phase::kWriting) return true;  // e.g. a 100 Continue
    if (c.close_after_write || !c.keep_alive) {
      if (!c.close_after_write) return false;
      // After an error the client may still be sending: stop writing, read and drop its bytes
      // for a moment, so that it sees the response instead of a reset.
      ::shutdown(c.fd, SHUT_WR);
      c.phase = Connection::Phase::kDraining;
      c.drain_until = Clock::now() + std::chrono::seconds(2);
      return true;
    }
    c.phase = Connection::Phase::kReading;
    c.continue_sent = false;
    c.request_started = false;
    c.idle_since = Clock::now();
    advance(c, c.decoder.next());  // a pipelined request may be buffered already
    return true;
  }

  // When the connection's current wait ends, and what then happens.
  Clock::time_point deadline(const Connection& c) const {
    Clock::time_point far = Clock::time_point::max();
    Clock::time_point d = far;
    if (!c.out.empty()) d = c.write_start + seconds(options.write_timeout_s);
    switch (c.phase) {
      case Connection::Phase::kReading:
        if (!c.request_started) return std::min(d, c.idle_since + seconds(options.idle_timeout_s));
        if (c.decoder.state() == HttpRequestDecoder::State::kHead)
          return std::min(d, c.request_start + seconds(options.header_timeout_s));
        return std::min(d, c.request_start + seconds(options.read_timeout_s));
      case Connection::Phase::kDraining:
        return std::min(d, c.drain_until);
      default:
        return d;
    }
  }

  // Returns false to close.
  bool on_deadline(Connection& c, Clock::time_point now) {
    if (!c.out.empty() && now >= c.write_start + seconds(options.write_timeout_s)) return false;
    if (c.phase == Connection::Phase::kDraining) return false;
    if (c.phase != Connection::Phase::kReading) return true;
    if (!c.request_started) return false;  // idle keep-alive connection
    bool head = c.decoder.state() == HttpRequestDecoder::State::kHead;
    char budget[32];
    std::snprintf(budget, sizeof(budget), "%g", head ? options.header_timeout_s : options.read_timeout_s);
    c.keep_alive = false;
    respond_error(c, 408,
                  std::string(head ? "request headers" : "request") + " not received within " + budget + " s",
                  true);
    return true;
  }

  void close_connection(std::uint64_t id) {
    auto it = connections.find(id);
    if (it == connections.end()) return;
    held_total -= it->second->held_bytes;
    ::close(it->second->fd);
    connections.erase(it);
  }

  void accept_all() {
    while (true) {
      int fd = ::accept4(listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd < 0) {
        if (errno == EINTR || errno == ECONNABORTED) continue;
        if (errno != EAGAIN && errno != EWOULDBLOCK)  // EMFILE and the like: back off a little
          accept_paused_until = Clock::now() + std::chrono::milliseconds(100);
        return;
      }
      int yes = 1;
      setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof(yes));  // no Nagle + delayed-ACK stalls
      if (static_cast<int>(connections.size()) >= options.max_connections) {
        // Make room by closing the connection idle the longest; with none idle, refuse.
        auto victim = connections.end();
        for (auto it = connections.begin(); it != connections.end(); ++it) {
          const Connection& c = *it->second;
          if (c.phase == Connection::Phase::kReading && !c.request_started &&
              (victim == connections.end() || c.idle_since < victim->second->idle_since))
            victim = it;
        }
        if (victim != connections.end()) {
          close_connection(victim->first);
        } else {
          std::string r = http_response(
              503, error_json("server busy: " + std::to_string(connections.size()) + " connections open",
                              "server_error"),
              false, "Retry-After: 1\r\n");
          ssize_t ignored = ::send(fd, r.data(), r.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
          (void)ignored;
          ::close(fd);
          continue;
        }
      }
      auto c = std::make_unique<Connection>(limits());
      c->fd = fd;
      c->id = next_id++;
      c->idle_since = Clock::now();
      connections.emplace(c->id, std::move(c));
    }
  }

  void take_done() {
    std::vector<Done> finished;
    {
      std::lock_guard<std::mutex> lock(done_mutex);
      finished.swap(done);
    }
    for (Done& d : finished) {
      --waiting;
      auto it = connections.find(d.connection);
      if (it == connections.end()) continue;  // the client left meanwhile
      Connection& c = *it->second;
      respond(c, d.status, d.body, false);
      if (!flush(c)) close_connection(d.connection);
    }
  }

  void serve() {
    std::vector<std::thread> pool;
    for (int i = 0; i < options.workers; ++i) pool.emplace_back([this] { worker(); });
    std::vector<pollfd> fds;
    std::vector<std::uint64_t> ids;
    std::vector<std::uint64_t> to_close;
    while (!stopping) {
      const Clock::time_point now = Clock::now();
      Clock::time_point wake_at = now + std::chrono::seconds(1);
      fds.clear();
      ids.clear();
      fds.push_back({wake[0], POLLIN, 0});
      fds.push_back({listen_fd, static_cast<short>(now >= accept_paused_until ? POLLIN : 0), 0});
      if (now < accept_paused_until) wake_at = std::min(wake_at, accept_paused_until);
      for (auto& [id, c] : connections) {
        short events = 0;
        if (!c->out.empty()) events |= POLLOUT;
        if (c->phase == Connection::Phase::kReading || c->phase == Connection::Phase::kDraining)
          events |= POLLIN;
        fds.push_back({c->fd, events, 0});
        ids.push_back(id);
        wake_at = std::min(wake_at, deadline(*c));
      }
      auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(wake_at - now).count() + 1;
      int ready = ::poll(fds.data(), fds.size(), static_cast<int>(std::clamp<long long>(wait, 0, 1000)));
      if (ready < 0 && errno != EINTR) break;
      if (fds[0].revents & POLLIN) {
        char sink[256];
        while (::read(wake[0], sink, sizeof(sink)) > 0) {
        }
      }
      take_done();
      to_close.clear();
      for (size_t k = 2; k < fds.size(); ++k) {
        const short rev = fds[k].revents;
        if (rev == 0) continue;
        auto it = connections.find(ids[k - 2]);
        if (it == connections.end()) continue;
        Connection& c = *it->second;
        bool keep = true;
        if (rev & (POLLERR | POLLNVAL)) keep = false;
        if (keep && (rev & POLLOUT)) keep = flush(c);
        if (keep && (rev & (POLLIN | POLLHUP))) {
          if (c.phase == Connection::Phase::kReading) keep = read_some(c);
          else if (c.phase == Connection::Phase::kDraining) keep = drain_some(c);
          else if (rev & POLLHUP) keep = false;  // gone both ways: a queued answer is dropped
        }
        // A response made from what was just read goes out now, not after another poll.
        if (keep && !c.out.empty() && !(rev & POLLOUT)) keep = flush(c);
        if (!keep) to_close.push_back(c.id);
      }
      const Clock::time_point after = Clock::now();
      for (auto& [id, c] : connections)
        if (after >= deadline(*c) && (!on_deadline(*c, after) || (!c->out.empty() && !flush(*c))))
          to_close.push_back(id);
      for (std::uint64_t id : to_close) close_connection(id);
      if (fds[1].revents & POLLIN) accept_all();
    }
    {
      std::lock_guard<std::mutex> lock(queue_mutex);
      workers_stop = true;
      queue.clear();
    }
    queue_cv.notify_all();
    for (auto& t : pool) t.join();  // answers under way finish first
    while (!connections.empty()) close_connection(connections.begin()->first);
  }
};

ChatServer::ChatServer(ServerOptions options, Answerer answerer) : impl_(std::make_unique<Impl>()) {
  options.validate();
  impl_->options = std::move(options);
  impl_->answerer = std::move(answerer);
  if (::pipe2(impl_->wake, O_NONBLOCK | O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("serve: cannot create a pipe: ") + std::strerror(errno));
}

ChatServer::~ChatServer() {
  stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

int ChatServer::bind() {
  Impl& m = *impl_;
  if (m.listen_fd >= 0) return port_;
  const std::string where = m.options.host + ":" + (m.options.port ? std::to_string(m.options.port) : "any port");
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  if (::getaddrinfo(m.options.host.c_str(), std::to_string(m.options.port).c_str(), &hints, &found) != 0)
    throw std::runtime_error("serve: cannot resolve " + where);
  int fd = -1;
  for (addrinfo* a = found; a; a = a->ai_next) {
    fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    // SO_REUSEADDR only: SO_REUSEPORT would let a second server silently share a taken port.
    int yes = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
    if (::bind(fd, a->ai_addr, a->ai_addrlen) == 0 && ::listen(fd, 511) == 0) break;
    ::close(fd);
    fd = -1;
  }
  ::freeaddrinfo(found);
  if (fd < 0) throw std::runtime_error("serve: cannot bind " + where + " (in use?)");
  sockaddr_storage addr{};
  socklen_t len = sizeof(addr);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = ntohs(addr.ss_family == AF_INET6 ? reinterpret_cast<sockaddr_in6*>(&addr)->sin6_port
                                           : reinterpret_cast<sockaddr_in*>(&addr)->sin_port);
  m.listen_fd = fd;
  return port_;
}

void ChatServer::listen() {
  bind();
  impl_->serve();
}

void ChatServer::start() {
  bind();
  impl_->thread = std::thread([this] { impl_->serve(); });
}

void ChatServer::stop() {
  impl_->stopping = true;
  impl_->notify();
}

std::string ChatServer::url() const {
  return "http://" + impl_->options.host + ":" + std::to_string(port_);
}

long ChatServer::requests_served() const { return impl_->served; }

}  // namespace socnav::model
