#pragma once
// Client for any OpenAI-compatible chat-completions server (socnav serve, llama.cpp server,
// vLLM, Ollama, hosted APIs): one frame (base64 PNG data URL) and one question in, the answer
// text out. Failures are values, never exceptions: connection errors, timeouts, HTTP 429 and
// 5xx are retried with exponential backoff (backoff_s, 2 x backoff_s, ...); other 4xx and
// malformed replies fail at once. Torch-free.
#include <string>

#include "common/image.h"

namespace socnav::model {

struct ChatClientOptions {
  // http(s)://HOST[:PORT][/PATH]: a path ending in /chat/completions is used as is, one ending
  // in /v1 gets /chat/completions appended, anything else /v1/chat/completions.
  std::string endpoint = "http://127.0.0.1:8080";
  std::string model = "esocialnav";  // the "model" field of the request
  std::string api_key;               // sent as "Authorization: Bearer KEY" when not empty
  double connect_timeout_s = 5;
  double timeout_s = 60;             // read/write timeout of one attempt
  int retries = 2;                   // extra attempts after the first
  double backoff_s = 0.5;
  int max_tokens = 128;
  double temperature = 0;            // greedy, as the paper's evaluation
  void validate() const;             // throws std::invalid_argument
};

struct ChatReply {
  bool ok = false;
  std::string text;            // the assistant's answer when ok
  std::string status = "ok";   // ok, or e.g. "timeout", "connection_failed: ...", "http_400: ..."
  int http_status = 0;         // of the last attempt; 0 when no response arrived
  int attempts = 0;
  double ms = 0;               // wall time of the whole call, retries included (diagnostic)
  std::string finish_reason;   // "stop" / "length" when the server said
};

class ChatClient {
 public:
  explicit ChatClient(ChatClientOptions options);  // validates; throws std::invalid_argument
  // image may be empty (a text-only question).
  ChatReply ask(const Image& image, const std::string& question) const;
  const ChatClientOptions& options() const { return options_; }
  // Split endpoint (for messages): scheme://host:port and the request path.
  const std::string& base_url() const { return base_url_; }
  const std::string& path() const { return path_; }

 private:
  ChatClientOptions options_;
  std::string base_url_, path_;
};

// One plain request (health checks, tests): (HTTP status, body); status 0 and the error text as
// body when no response arrived.
struct HttpResult {
  int status = 0;
  std::string body;
};
HttpResult http_get(const std::string& url, double timeout_s = 10);
HttpResult http_post(const std::string& url, const std::string& body,
                     const std::string& content_type = "application/json", double timeout_s = 10);

// The request body ask() sends (exposed for tests and logs).
std::string chat_request_json(const ChatClientOptions& options, const Image& image,
                              const std::string& question);

}  // namespace socnav::model
