// The HTTP path for real: ChatServer on a free localhost port with the documented rule answerer
// (a deterministic rule over the image, not a model), ChatClient talking to it, the retries and
// timeouts against servers that fail on purpose, and the request validation without sockets.
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <iterator>
#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "model/http_client.h"
#include "model/http_codec.h"
#include "model/http_server.h"
#include "common/input_error.h"

namespace socnav::model {
namespace {

using Json = nlohmann::json;

Image solid(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  Image im;
  im.width = w;
  im.height = h;
  im.rgb.resize(static_cast<size_t>(w) * h * 3);
  for (size_t i = 0; i < im.rgb.size(); i += 3) im.rgb[i] = r, im.rgb[i + 1] = g, im.rgb[i + 2] = b;
  return im;
}

// Bright on the left half, dark on the right.
Image left_bright(int w, int h) {
  Image im = solid(w, h, 20, 20, 20);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w / 2; ++x) {
      std::uint8_t* p = &im.rgb[(static_cast<size_t>(y) * w + x) * 3];
      p[0] = p[1] = p[2] = 220;
    }
  return im;
}

ChatServer make_server(Answerer answerer, ServerOptions o = {}) {
  o.port = 0;  // any free port
  return ChatServer(o, std::move(answerer));
}

ChatClientOptions client_for(const ChatServer& s) {
  ChatClientOptions o;
  o.endpoint = s.url();
  o.timeout_s = 10;
  o.retries = 0;
  o.backoff_s = 0.01;
  return o;
}

TEST(HttpCodec, Base64KnownVectorsAndErrors) {
  EXPECT_EQ(base64_encode(""), "");
  EXPECT_EQ(base64_encode("f"), "Zg==");
  EXPECT_EQ(base64_encode("fo"), "Zm8=");
  EXPECT_EQ(base64_encode("foo"), "Zm9v");
  EXPECT_EQ(base64_encode("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64_decode("Zm9vYmFy"), "foobar");
  EXPECT_EQ(base64_decode("Zm9v\nYg=="), "foob");
  EXPECT_EQ(base64_decode("Zm9vYg"), "foob");  // padding optional
  std::string bytes;
  for (int i = 0; i < 256; ++i) bytes += static_cast<char>(i);
  EXPECT_EQ(base64_decode(base64_encode(bytes)), bytes);
  EXPECT_THROW(base64_decode("Zm9v*"), std::invalid_argument);
  EXPECT_THROW(base64_decode("Z"), std::invalid_argument);
}

TEST(HttpCodec, PngRoundTripIsLossless) {
  Image im = left_bright(17, 9);
  im.rgb[5] = 77;
  std::string png = encode_png(im);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  Image back = decode_image(png);
  EXPECT_EQ(back.width, 17);
  EXPECT_EQ(back.height, 9);
  EXPECT_EQ(back.rgb, im.rgb);  // channel order preserved
  EXPECT_EQ(decode_image(data_url_bytes(png_data_url(im))).rgb, im.rgb);
  EXPECT_THROW(decode_image("not an image"), std::invalid_argument);
  EXPECT_THROW(decode_image(png, "frame", 10), std::invalid_argument);  // too many pixels
  EXPECT_THROW(data_url_bytes("http://example.com/x.png"), std::invalid_argument);
  EXPECT_THROW(data_url_bytes("data:image/png,raw"), std::invalid_argument);
  EXPECT_THROW(encode_png(Image{}), std::invalid_argument);
}

// JPEG frames (files PIL wrote, tests/data/frame_17x9*.jpg: red left half, blue right half) decode
// through libjpeg to RGB in the order stored; grey comes out as RGB; CMYK and truncated data are
// one std::invalid_argument, never a crash or a message on stderr.
TEST(HttpCodec, JpegDecodesToRgb) {
  const std::string dir = std::string(SOCNAV_SOURCE_DIR) + "/tests/data/";
  const Image colour = read_image_file(dir + "frame_17x9.jpg");
  ASSERT_EQ(colour.width, 17);
  ASSERT_EQ(colour.height, 9);
  const std::uint8_t* left = colour.pixel(2, 4);
  const std::uint8_t* right = colour.pixel(14, 4);
  EXPECT_GT(left[0], 150);
  EXPECT_LT(left[2], 90);
  EXPECT_GT(right[2], 150);
  EXPECT_LT(right[0], 90);
  const Image grey = read_image_file(dir + "frame_17x9_grey.jpg");
  ASSERT_EQ(grey.rgb.size(), 17u * 9u * 3u);
  EXPECT_EQ(grey.pixel(3, 3)[0], grey.pixel(3, 3)[2]);
  EXPECT_THROW(read_image_file(dir + "frame_17x9_cmyk.jpg"), InputError);
  std::string bytes;
  {
    std::ifstream in(dir + "frame_17x9.jpg", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  for (size_t cut : {bytes.size() / 2, bytes.size() - 40}) {
    try {
      const Image partial = decode_image(bytes.substr(0, cut), "frame");
      EXPECT_EQ(partial.width, 17);  // libjpeg may fill a truncated scan; the size still holds
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("frame"), std::string::npos) << e.what();
    }
  }
}

TEST(HttpServerJson, RejectsBadRequestsWithOpenAiErrors) {
  ServerOptions o;
  o.max_tokens_limit = 256;
  auto status = [&](const std::string& body) {
    return handle_chat_completion(body, o, image_rule_answer).first;
  };
  auto message = [&](const std::string& body) {
    return Json::parse(handle_chat_completion(body, o, image_rule_answer).second)["error"]["message"]
        .get<std::string>();
  };
  EXPECT_EQ(status("{not json"), 400);
  EXPECT_NE(message("{not json").find("not valid JSON"), std::string::npos);
  EXPECT_EQ(status("[]"), 400);
  EXPECT_NE(message(R"({"messages": []})").find("messages"), std::string::npos);
  EXPECT_NE(message(R"({"messages": [{"role": "assistant", "content": "hi"}]})").find("no user message"),
            std::string::npos);
  EXPECT_NE(message(R"({"messages": [{"role": "tool", "content": "x"}]})").find("'tool'"), std::string::npos);
  EXPECT_NE(message(R"({"stream": true, "messages": [{"role": "user", "content": "x"}]})").find("stream"),
            std::string::npos);
  EXPECT_NE(message(R"({"max_tokens": 100000, "messages": [{"role": "user", "content": "x"}]})").find("max_tokens"),
            std::string::npos);
  EXPECT_NE(message(R"({"temperature": "hot", "messages": [{"role": "user", "content": "x"}]})").find("temperature"),
            std::string::npos);
  EXPECT_NE(message(R"({"messages": [{"role": "user", "content": [{"type": "image_url", "image_url": {"url": "https://x/y.png"}}, {"type": "text", "text": "q"}]}]})")
                .find("only data: URLs"),
            std::string::npos);
  EXPECT_NE(message(R"({"messages": [{"role": "user", "content": [{"type": "audio", "x": 1}]}]})").find("'audio'"),
            std::string::npos);
  std::string url = png_data_url(solid(4, 4, 1, 2, 3));
  Json two = {{"messages", {{{"role", "user"}, {"content", {{{"type", "text"}, {"text", "q"}},
                                                            {{"type", "image_url"}, {"image_url", {{"url", url}}}},
                                                            {{"type", "image_url"}, {"image_url", {{"url", url}}}}}}}}}};
  EXPECT_NE(message(two.dump()).find("at most one image"), std::string::npos);
  Json broken = {{"messages", {{{"role", "user"}, {"content", {{{"type", "text"}, {"text", "q"}},
                                                               {{"type", "image_url"}, {"image_url", {{"url", "data:image/png;base64,AAAA"}}}}}}}}}};
  EXPECT_NE(message(broken.dump()).find("not a readable image"), std::string::npos);
  // An answerer that fails: its own error is a 500.
  auto failing = [](const ChatQuery&) -> ChatAnswer { throw std::runtime_error("out of memory"); };
  auto r = handle_chat_completion(R"({"messages": [{"role": "user", "content": "x"}]})", o, failing);
  EXPECT_EQ(r.first, 500);
  EXPECT_NE(r.second.find("out of memory"), std::string::npos);
}

TEST(HttpServerJson, MapsMessagesToQuestions) {
  ChatQuery seen;
  auto record = [&](const ChatQuery& q) {
    seen = q;
    return ChatAnswer{"fine", 3, 1, "stop"};
  };
  Json req = {{"model", "anything"},
              {"max_completion_tokens", 64},
              {"temperature", 0.5},
              {"top_p", 0.9},
              {"seed", 7},
              {"messages", {{{"role", "system"}, {"content", "be brief"}},
                            {{"role", "user"}, {"content", {{{"type", "text"}, {"text", "What do you perceive?"}},
                                                            {{"type", "image_url"}, {"image_url", {{"url", png_data_url(solid(8, 6, 9, 9, 9))}}}}}}},
                            {{"role", "assistant"}, {"content", "people"}},
                            {{"role", "user"}, {"content", "What should the robot do?"}}}}};
  auto [status, body] = handle_chat_completion(req.dump(), ServerOptions{}, record);
  ASSERT_EQ(status, 200) << body;
  EXPECT_EQ(seen.questions, (std::vector<std::string>{"What do you perceive?", "What should the robot do?"}));
  EXPECT_EQ(seen.image.width, 8);
  EXPECT_EQ(seen.image.height, 6);
  EXPECT_EQ(seen.max_tokens, 64);
  EXPECT_DOUBLE_EQ(seen.temperature, 0.5);
  EXPECT_DOUBLE_EQ(seen.top_p, 0.9);
  EXPECT_EQ(seen.seed, 7u);
  Json out = Json::parse(body);
  EXPECT_EQ(out["object"], "chat.completion");
  EXPECT_EQ(out["model"], "esocialnav");
  EXPECT_EQ(out["choices"][0]["message"]["content"], "fine");
  EXPECT_EQ(out["choices"][0]["finish_reason"], "stop");
  EXPECT_EQ(out["usage"]["total_tokens"], 4);
}

TEST(HttpServerClient, RuleAnswererOverRealHttp) {
  ChatServer server = make_server(image_rule_answer);
  server.start();
  ASSERT_GT(server.port(), 0);
  ChatClient client(client_for(server));

  ChatReply r = client.ask(solid(32, 24, 200, 30, 30), "What should the robot do?");
  ASSERT_TRUE(r.ok) << r.status;
  EXPECT_EQ(r.text, "The robot should stop, wait for clear path.");
  EXPECT_EQ(r.http_status, 200);
  EXPECT_EQ(r.attempts, 1);
  EXPECT_EQ(r.finish_reason, "stop");
  EXPECT_EQ(client.ask(left_bright(32, 24), "What should the robot do?").text,
            "The robot should turn left at a slow speed.");
  EXPECT_EQ(client.ask(solid(32, 24, 90, 90, 90), "What should the robot do?").text,
            "The robot should continue moving forward at a moderate speed.");

  // Endpoint spellings all reach the same route.
  for (const std::string& e : {server.url() + "/v1", server.url() + "/v1/chat/completions", server.url() + "/"}) {
    ChatClientOptions o = client_for(server);
    o.endpoint = e;
    EXPECT_TRUE(ChatClient(o).ask(left_bright(8, 8), "q").ok) << e;
  }

  HttpResult models = http_get(server.url() + "/v1/models");
  EXPECT_EQ(models.status, 200);
  EXPECT_EQ(Json::parse(models.body)["data"][0]["id"], "esocialnav");
  HttpResult health = http_get(server.url() + "/health");
  EXPECT_EQ(health.status, 200);
  EXPECT_EQ(Json::parse(health.body)["status"], "ok");
  HttpResult missing = http_get(server.url() + "/v2/nothing");
  EXPECT_EQ(missing.status, 404);
  EXPECT_NE(Json::parse(missing.body)["error"]["message"].get<std::string>().find("/v2/nothing"), std::string::npos);
  HttpResult bad = http_post(server.url() + "/v1/chat/completions", "{\"messages\": 3}");
  EXPECT_EQ(bad.status, 400);
  EXPECT_GE(server.requests_served(), 6);
  server.stop();
}

TEST(HttpServerClient, BodyTooLargeIs413) {
  ServerOptions o;
  o.max_body_bytes = 1000;
  ChatServer server = make_server(image_rule_answer, o);
  server.start();
  ChatReply r = ChatClient(client_for(server)).ask(solid(64, 64, 1, 2, 3), std::string(2000, 'x'));
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.http_status, 413);
  EXPECT_EQ(r.attempts, 1);  // a 4xx is not retried
}

TEST(HttpServerClient, ClientErrorsAreStatusesNotExceptions) {
  // Nothing listens on a port that a server bound and released.
  int dead_port;
  {
    ChatServer s = make_server(image_rule_answer);
    dead_port = s.bind();
  }
  ChatClientOptions o;
  o.endpoint = "http://127.0.0.1:" + std::to_string(dead_port);
  o.retries = 2;
  o.backoff_s = 0.01;
  ChatReply r = ChatClient(o).ask(solid(4, 4, 0, 0, 0), "q");
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.attempts, 3);
  EXPECT_EQ(r.http_status, 0);
  EXPECT_NE(r.status.find("connection_failed"), std::string::npos) << r.status;

  ChatClientOptions ftp;
  ftp.endpoint = "ftp://x";
  EXPECT_THROW(ChatClient{ftp}, std::invalid_argument);
  ChatClientOptions neg;
  neg.retries = -1;
  EXPECT_THROW(ChatClient{neg}, std::invalid_argument);
}

TEST(HttpServerClient, TimeoutThenRetryWithBackoff) {
  std::atomic<int> calls{0};
  // Slow on the first call only (0.8 s; the server answers one request at a time).
  ChatServer server = make_server([&](const ChatQuery& q) {
    if (calls++ == 0) std::this_thread::sleep_for(std::chrono::milliseconds(800));
    return image_rule_answer(q);
  });
  server.start();
  ChatClientOptions o = client_for(server);
  o.timeout_s = 0.3;
  o.retries = 0;
  ChatReply slow = ChatClient(o).ask(left_bright(8, 8), "q");
  EXPECT_FALSE(slow.ok);
  EXPECT_EQ(slow.attempts, 1);
  EXPECT_NE(slow.status.find("timeout"), std::string::npos) << slow.status;
  std::this_thread::sleep_for(std::chrono::milliseconds(700));  // let the slow call finish

  // Again slow first, but the backoff (0.8 s) outlasts it: the retry gets the answer.
  calls = 0;
  o.retries = 2;
  o.backoff_s = 0.8;
  ChatReply retried = ChatClient(o).ask(left_bright(8, 8), "q");
  EXPECT_TRUE(retried.ok) << retried.status;
  EXPECT_EQ(retried.attempts, 2);
  EXPECT_EQ(retried.text, "The robot should turn left at a slow speed.");
  EXPECT_GE(retried.ms, 1000);  // 0.3 s timeout + 0.8 s backoff
}

TEST(HttpServerClient, ServerErrorsAreRetriedClientErrorsAreNot) {
  std::atomic<int> calls{0};
  ChatServer server = make_server([&](const ChatQuery& q) -> ChatAnswer {
    ++calls;
    if (q.questions[0] == "bad") throw std::invalid_argument("the model needs an image");
    throw std::runtime_error("model crashed");
  });
  server.start();
  ChatClientOptions o = client_for(server);
  o.retries = 2;
  o.backoff_s = 0.01;
  ChatReply r500 = ChatClient(o).ask(Image{}, "boom");
  EXPECT_FALSE(r500.ok);
  EXPECT_EQ(r500.http_status, 500);
  EXPECT_EQ(r500.attempts, 3);
  EXPECT_EQ(calls.load(), 3);
  EXPECT_NE(r500.status.find("model crashed"), std::string::npos) << r500.status;
  calls = 0;
  ChatReply r400 = ChatClient(o).ask(Image{}, "bad");
  EXPECT_EQ(r400.http_status, 400);
  EXPECT_EQ(r400.attempts, 1);
  EXPECT_EQ(calls.load(), 1);
  EXPECT_NE(r400.status.find("needs an image"), std::string::npos) << r400.status;
}

TEST(HttpServerClient, BindingATakenPortFails) {
  ChatServer a = make_server(image_rule_answer);
  int port = a.bind();
  ServerOptions o;
  o.port = port;
  ChatServer b(o, image_rule_answer);
  EXPECT_THROW(b.bind(), std::runtime_error);
}

}  // namespace
}  // namespace socnav::model
