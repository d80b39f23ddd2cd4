#pragma once
// An OpenAI-compatible chat-completions server (cpp-httplib) in front of anything that answers
// questions about an image — E-SocialNav (`socnav serve`) or, in tests and demos, the documented
// rule answerer below.
//
//   POST /v1/chat/completions  {"model", "messages": [{"role": "user", "content": [
//                                 {"type": "text", "text": "What should the robot do?"},
//                                 {"type": "image_url", "image_url": {"url": "data:image/png;base64,..."}}]}],
//                               "max_tokens", "temperature", "top_p", "seed"}
//        -> {"object": "chat.completion", "choices": [{"message": {"role": "assistant",
//            "content": "..."}, "finish_reason": "stop" | "length"}], "usage": {...}}
//   GET  /v1/models            -> {"object": "list", "data": [{"id": NAME, ...}]}
//   GET  /health               -> {"status": "ok", "model": NAME}
//
// Mapping: every user message is one question, asked in order (the model answers the earlier
// ones itself, as in E-SocialNav's five-question dialog); assistant and system messages are
// accepted and not used; at most one image (a base64 data URL, PNG or JPEG; nothing is
// fetched; its size is read from the PNG/JPEG header and checked before decoding). Errors are
// OpenAI-style {"error": {"message", "type"}}: 400 for every malformed body (invalid JSON or
// UTF-8, numbers out of range, too long a prompt, too large an image), 404, 405, 408 (request
// not received in time), 413 (body too large, chunked included), 414/431 (request line /
// headers too large), 503 (queue full) or 500 (the answerer failed). Torch-free.
//
// Serving: one I/O thread multiplexes every connection (poll), so slow or idle clients hold no
// thread; /health and /v1/models are answered on it at once. Chat requests go to a bounded
// queue served by `workers` threads (JSON and image decoding in parallel, the answerer one at
// a time). Headers must arrive within header_timeout_s, the whole request within
// read_timeout_s; idle keep-alive connections close after idle_timeout_s.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "model/http_codec.h"
#include "common/image.h"

namespace socnav::model {

struct ChatQuery {
  Image image;                    // empty when the request had none
  std::vector<std::string> questions;  // user messages, in order (at least one)
  int max_tokens = 128;
  double temperature = 0;
  double top_p = 1;
  std::uint64_t seed = 0;
  double timeout_s = 0;                // server's per-request budget; 0 = none
};

struct ChatAnswer {
  std::string text;
  int prompt_tokens = 0;
  int completion_tokens = 0;
  std::string finish_reason = "stop";  // "stop" or "length"
};

// Answers a query; throws std::invalid_argument / InputError for a request it cannot answer
// (becomes HTTP 400), anything else becomes HTTP 500.
using Answerer = std::function<ChatAnswer(const ChatQuery&)>;

// A deterministic rule over the image — NOT a model; for tests and demos of the HTTP path:
// no image -> "The robot should stop, wait for clear path."; mostly red (mean R > 1.5 x mean G
// and B) -> the same stop; left half brighter than the right by > 10 (0-255 scale) -> "The robot
// should turn left at a slow speed."; right brighter -> "... turn right at a slow speed.";
// otherwise "The robot should continue moving forward at a moderate speed."
ChatAnswer image_rule_answer(const ChatQuery& query);

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8080;                       // 0: any free port (see ChatServer::port())
  std::string model_name = "esocialnav";
  size_t max_body_bytes = 32u << 20;     // 413 above (Content-Length or chunked)
  size_t max_header_bytes = 16u << 10;   // request line + headers; 414 / 431 above
  int max_headers = 100;                 // 431 above
  size_t max_prompt_bytes = kMaxPromptBytes;  // text of all user messages together; 400 above
  long max_image_pixels = kMaxImagePixels;    // width x height from the image header; 400 above
  int max_json_depth = 64;               // nesting of the request body; 400 above
  double header_timeout_s = 10;          // request line + headers from their first byte; 408
  double read_timeout_s = 30;            // whole request from its first byte; 408
  double idle_timeout_s = 5;             // keep-alive connection without a request: closed
  double write_timeout_s = 30;           // a response not taken by the client: connection closed
  double request_timeout_s = 0;          // generation budget per request (ChatQuery::timeout_s)
  int max_tokens_limit = 1024;           // requests asking for more get 400
  int workers = 2;                       // threads decoding chat requests (answers: one at a time)
  int queue_limit = 64;                  // chat requests waiting for a worker; 503 above
  int max_connections = 512;             // then the longest-idle one is closed, or 503
  // Bytes of all requests being received or waiting for an answer, across connections: the
  // request whose bytes would pass it gets 503 and its connection closes (512 connections x
  // max_body_bytes would otherwise be 16 GiB).
  size_t max_request_bytes_total = 256u << 20;
  void validate() const;                 // throws std::invalid_argument
};

class ChatServer {
 public:
  ChatServer(ServerOptions options, Answerer answerer);
  ~ChatServer();  // stops and joins
  ChatServer(const ChatServer&) = delete;
  ChatServer& operator=(const ChatServer&) = delete;

  // Binds; throws std::runtime_error when the address is taken. Returns the bound port.
  int bind();
  void listen();   // serves until stop() (binds if needed); finishes answers under way
  void start();    // bind() if needed, then listen() on a background thread
  void stop();     // safe from any thread; listen() returns
  int port() const { return port_; }
  std::string url() const;  // "http://HOST:PORT"
  long requests_served() const;  // chat completions answered (any status)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int port_ = -1;
};

// The JSON handling, usable without sockets (and tested so). Returns (HTTP status, JSON body).
std::pair<int, std::string> handle_chat_completion(const std::string& body, const ServerOptions& options,
                                                   const Answerer& answerer);

}  // namespace socnav::model
