// OpenAI-compatible chat-completions client. See http_client.h.
#include "model/http_client.h"

#include <httplib.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>

#include "model/http_codec.h"

namespace socnav::model {
namespace {

using Json = nlohmann::json;

bool retryable(int status) { return status == 429 || status >= 500; }

std::string server_message(const std::string& body) {
  try {
    Json j = Json::parse(body);
    if (j.contains("error") && j["error"].is_object() && j["error"].contains("message") &&
        j["error"]["message"].is_string())
      return j["error"]["message"].get<std::string>();
  } catch (const std::exception&) {
  }
  return body.substr(0, 200);
}

}  // namespace

void ChatClientOptions::validate() const {
  if (endpoint.rfind("http://", 0) != 0 && endpoint.rfind("https://", 0) != 0)
    throw std::invalid_argument("endpoint '" + endpoint + "' must start with http:// or https://");
  if (model.empty()) throw std::invalid_argument("api model name must not be empty");
  if (!(connect_timeout_s > 0) || !(timeout_s > 0))
    throw std::invalid_argument("timeouts must be positive");
  if (retries < 0 || retries > 20) throw std::invalid_argument("retries must be in [0, 20]");
  if (!(backoff_s >= 0)) throw std::invalid_argument("backoff must be >= 0");
  if (max_tokens < 1) throw std::invalid_argument("max_tokens must be >= 1");
}

ChatClient::ChatClient(ChatClientOptions options) : options_(std::move(options)) {
  options_.validate();
  const std::string& e = options_.endpoint;
  size_t host_start = e.find("://") + 3;
  size_t slash = e.find('/', host_start);
  base_url_ = slash == std::string::npos ? e : e.substr(0, slash);
  std::string path = slash == std::string::npos ? "" : e.substr(slash);
  while (!path.empty() && path.back() == '/') path.pop_back();
  auto ends_with = [&](const std::string& s) {
    return path.size() >= s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0;
  };
  if (ends_with("/chat/completions")) path_ = path;
  else if (ends_with("/v1")) path_ = path + "/chat/completions";
  else path_ = path + "/v1/chat/completions";
  if (base_url_.size() <= host_start) throw std::invalid_argument("endpoint '" + e + "' has no host");
}

std::string chat_request_json(const ChatClientOptions& options, const Image& image,
                              const std::string& question) {
  Json content = Json::array({{{"type", "text"}, {"text", question}}});
  if (!image.empty())
    content.push_back({{"type", "image_url"}, {"image_url", {{"url", png_data_url(image)}}}});
  Json j = {{"model", options.model},
            {"messages", Json::array({{{"role", "user"}, {"content", content}}})},
            {"max_tokens", options.max_tokens},
            {"temperature", options.temperature},
            {"stream", false}};
  return j.dump();
}

ChatReply ChatClient::ask(const Image& image, const std::string& question) const {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed_ms = [&] {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  ChatReply reply;
  std::string body;
  try {
    body = chat_request_json(options_, image, question);
  } catch (const std::exception& e) {
    reply.status = std::string("bad_image: ") + e.what();
    return reply;
  }
  httplib::Client client(base_url_);
  client.set_tcp_nodelay(true);  // headers and body go out without waiting for an ACK
  auto secs = [](double t) { return static_cast<time_t>(t); };
  auto usecs = [](double t) { return static_cast<time_t>((t - std::floor(t)) * 1e6); };
  client.set_connection_timeout(secs(options_.connect_timeout_s), usecs(options_.connect_timeout_s));
  client.set_read_timeout(secs(options_.timeout_s), usecs(options_.timeout_s));
  client.set_write_timeout(secs(options_.timeout_s), usecs(options_.timeout_s));
  httplib::Headers headers;
  if (!options_.api_key.empty()) headers.emplace("Authorization", "Bearer " + options_.api_key);

  for (int attempt = 0; attempt <= options_.retries; ++attempt) {
    if (attempt > 0)
      std::this_thread::sleep_for(std::chrono::duration<double>(options_.backoff_s * std::pow(2.0, attempt - 1)));
    reply.attempts = attempt + 1;
    const auto ta = std::chrono::steady_clock::now();
    auto res = client.Post(path_.c_str(), headers, body, "application/json");
    if (!res) {
      httplib::Error err = res.error();
      double attempt_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - ta).count();
      reply.http_status = 0;
      if (err == httplib::Error::ConnectionTimeout) reply.status = "timeout: no connection within " + std::to_string(options_.connect_timeout_s) + " s";
      else if (err == httplib::Error::Read && attempt_s >= 0.9 * options_.timeout_s)
        reply.status = "timeout: no answer within " + std::to_string(options_.timeout_s) + " s";
      else reply.status = "connection_failed: " + httplib::to_string(err) + " (" + base_url_ + ")";
      continue;  // network trouble: retry
    }
    reply.http_status = res->status;
    if (res->status != 200) {
      reply.status = "http_" + std::to_string(res->status) + ": " + server_message(res->body);
      if (retryable(res->status)) continue;
      break;
    }
    try {
      Json j = Json::parse(res->body);
      const Json& choice = j.at("choices").at(0);
      const Json& content = choice.at("message").at("content");
      if (!content.is_string()) throw std::runtime_error("message.content is not a string");
      reply.text = content.get<std::string>();
      if (choice.contains("finish_reason") && choice["finish_reason"].is_string())
        reply.finish_reason = choice["finish_reason"].get<std::string>();
      reply.ok = true;
      reply.status = "ok";
    } catch (const std::exception& e) {
      reply.status = std::string("bad_response: ") + e.what();
    }
    break;
  }
  reply.ms = elapsed_ms();
  return reply;
}

namespace {

// "http://host:port/path" -> ("http://host:port", "/path").
std::pair<std::string, std::string> split_url(const std::string& url) {
  size_t host_start = url.find("://");
  if (host_start == std::string::npos) throw std::invalid_argument("URL '" + url + "' has no scheme");
  size_t slash = url.find('/', host_start + 3);
  if (slash == std::string::npos) return {url, "/"};
  return {url.substr(0, slash), url.substr(slash)};
}

template <class Send>
HttpResult send(const std::string& url, double timeout_s, Send&& fn) {
  auto [base, path] = split_url(url);
  httplib::Client client(base);
  auto secs = static_cast<time_t>(timeout_s);
  auto usecs = static_cast<time_t>((timeout_s - std::floor(timeout_s)) * 1e6);
  client.set_connection_timeout(secs, usecs);
  client.set_read_timeout(secs, usecs);
  client.set_write_timeout(secs, usecs);
  auto res = fn(client, path);
  if (!res) return {0, httplib::to_string(res.error())};
  return {res->status, res->body};
}

}  // namespace

HttpResult http_get(const std::string& url, double timeout_s) {
  return send(url, timeout_s, [](httplib::Client& c, const std::string& path) { return c.Get(path.c_str()); });
}

HttpResult http_post(const std::string& url, const std::string& body, const std::string& content_type,
                     double timeout_s) {
  return send(url, timeout_s, [&](httplib::Client& c, const std::string& path) {
    return c.Post(path.c_str(), body, content_type.c_str());
  });
}

}  // namespace socnav::model
