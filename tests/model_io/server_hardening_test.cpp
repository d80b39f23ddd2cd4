// Issue 14, classes 10 and 11: what a hostile client can send `socnav serve`. The request
// decoder without sockets (limits, framing errors, chunked bodies), the JSON handling (400 for
// every malformed body, prompt and image limits before any work), and a real ChatServer on a
// localhost port driven with raw sockets: oversized and malformed requests get their status,
// slow and idle clients are cut off by their timeouts, a full queue answers 503, and /health
// answers while chats, slow and idle clients hold the server. Latency figures belong to
// tests/bench/health_under_load.py; the waits here are generous on purpose.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "model/config.h"
#include "model/esocialnav.h"
#include "model/http_codec.h"
#include "model/http_model_answerer.h"
#include "model/http_request.h"
#include "model/http_server.h"
#include "model/tokenizer_trainer.h"
#include "model/vlm.h"
#include "common/input_error.h"

namespace socnav::model {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using Clock = std::chrono::steady_clock;
using State = HttpRequestDecoder::State;

// ---------------------------------------------------------------- decoder, no sockets

State feed(HttpRequestDecoder& d, const std::string& s) { return d.feed(s.data(), s.size()); }

TEST(HttpRequestDecoder, DecodesWholeAndByteByByteAlike) {
  const std::string wire =
      "\r\nPOST /v1/chat/completions?x=1 HTTP/1.1\r\nHost: a\r\nContent-Length: 5\r\n"
      "X-Two:  spaced value \r\n\r\nhelloGET /health HTTP/1.0\r\n\r\n";
  HttpRequestDecoder whole;
  ASSERT_EQ(feed(whole, wire), State::kComplete);
  HttpRequest a = whole.take();
  EXPECT_EQ(a.method, "POST");
  EXPECT_EQ(a.path, "/v1/chat/completions");
  EXPECT_EQ(a.target, "/v1/chat/completions?x=1");
  EXPECT_EQ(a.body, "hello");
  ASSERT_NE(a.header("x-two"), nullptr);
  EXPECT_EQ(*a.header("x-two"), "spaced value");
  EXPECT_TRUE(a.keep_alive);
  // The pipelined second request is already buffered.
  ASSERT_EQ(whole.next(), State::kComplete);
  EXPECT_EQ(whole.request().path, "/health");
  EXPECT_FALSE(whole.request().keep_alive);  // HTTP/1.0 without keep-alive

  HttpRequestDecoder bytes;
  State s = State::kHead;
  size_t i = 0;
  for (; i < wire.size() && s != State::kComplete; ++i) s = bytes.feed(&wire[i], 1);
  ASSERT_EQ(s, State::kComplete);
  EXPECT_EQ(bytes.request().body, "hello");
  EXPECT_EQ(bytes.request().headers, a.headers);
}

TEST(HttpRequestDecoder, ChunkedBodiesWithExtensionsAndTrailers) {
  HttpRequestDecoder d;
  ASSERT_EQ(feed(d, "POST /x HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n"), State::kBody);
  ASSERT_EQ(feed(d, "5;name=v\r\nhello\r\n"), State::kBody);
  ASSERT_EQ(feed(d, "6\r\n world\r\n0\r\nX-Trailer: t\r\n"), State::kBody);
  ASSERT_EQ(feed(d, "\r\n"), State::kComplete);
  EXPECT_EQ(d.request().body, "hello world");
}

// Feeds `wire` and returns the error status (0 when none).
int error_of(const std::string& wire, HttpLimits limits = {}) {
  HttpRequestDecoder d(limits);
  State s = feed(d, wire);
  if (s != State::kError) return 0;
  EXPECT_EQ(d.error_message().find('\n'), std::string::npos);
  return d.error_status();
}

TEST(HttpRequestDecoder, MalformedFramingIsAnErrorStatus) {
  EXPECT_EQ(error_of("POST /x HTTP/1.1\r\nContent-Length: -5\r\n\r\n"), 400);
  EXPECT_EQ(error_of("POST /x HTTP/1.1\r\nContent-Length: 5x\r\n\r\n"), 400);
  EXPECT_EQ(error_of("POST /x HTTP/1.1\r\nContent-Length: 99999999999999999999999\r\n\r\n"), 400);
  EXPECT_EQ(error_of("POST /x HTTP/1.1\r\nContent-Length: 3\r\nContent-Length: 4\r\n\r\n"), 400);
  EXPECT_EQ(error_of("POST /x HTTP/1.1\r\nContent-Length: 3\r\nTransfer-Encoding: chunked\r\n\r\n"), 400);
  EXPECT_EQ(error_of("POST /x HTTP/1.1\r\nTransfer-Encoding: gzip\r\n\r\n"), 501);
  EXPECT_EQ(error_of("GET /x HTTP/2.0\r\n\r\n"), 505);
  EXPECT_EQ(error_of("GET /x\r\n\r\n"), 400);
  EXPECT_EQ(error_of("GET x HTTP/1.1\r\n\r\n"), 400);
  EXPECT_EQ(error_of("GET /\x01 HTTP/1.1\r\n\r\n"), 400);
  EXPECT_EQ(error_of("GET / HTTP/1.1\r\nBad Name: v\r\n\r\n"), 400);
  EXPECT_EQ(error_of("GET / HTTP/1.1\r\nA: b\r\n folded\r\n\r\n"), 400);
  EXPECT_EQ(error_of("GET / HTTP/1.1\r\nExpect: tea\r\n\r\n"), 417);
  EXPECT_EQ(error_of("POST /x HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\nzz\r\n"), 400);
  EXPECT_EQ(error_of("POST /x HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n2\r\nabc\r\n"), 400);
  EXPECT_EQ(error_of("GET / HTTP/1.1\r\nContent-Length: 0\r\n\r\n"), 0);
}

TEST(HttpRequestDecoder, LimitsHoldBeforeTheBytesAreStored) {
  HttpLimits small;
  small.max_header_bytes = 1024;
  small.max_headers = 10;
  small.max_body_bytes = 1000;
  std::string many = "GET / HTTP/1.1\r\n";
  for (int i = 0; i < 11; ++i) many += "X-" + std::to_string(i) + ": v\r\n";
  EXPECT_EQ(error_of(many + "\r\n", small), 431);
  EXPECT_EQ(error_of("GET / HTTP/1.1\r\nX: " + std::string(2000, 'a'), small), 431);  // no end yet
  EXPECT_EQ(error_of("GET /" + std::string(2000, 'a'), small), 414);
  // Content-Length over the limit: refused from the header, before any body byte.
  EXPECT_EQ(error_of("POST /x HTTP/1.1\r\nContent-Length: 1001\r\n\r\n", small), 413);
  // Chunked: refused at the first chunk size that passes the limit, whatever the chunk count.
  HttpRequestDecoder d(small);
  ASSERT_EQ(feed(d, "POST /x HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n"), State::kBody);
  State s = State::kBody;
  int chunks = 0;
  while (s == State::kBody && chunks < 1000) s = feed(d, "64\r\n" + std::string(100, 'z') + "\r\n"), ++chunks;
  EXPECT_EQ(s, State::kError);
  EXPECT_EQ(d.error_status(), 413);
  EXPECT_EQ(chunks, 11);
  EXPECT_EQ(error_of("POST /x HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\nffffffffffffffffff\r\n", small), 413);
  // Trailers count against the header limit.
  EXPECT_EQ(error_of("POST /x HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n" +
                         std::string(600, 'a') + ": 1\r\n" + std::string(600, 'b') + ": 1\r\n",
                     small),
            431);
}

TEST(HttpRequestDecoder, PrintableKeepsMessagesOnOneValidLine) {
  EXPECT_EQ(printable("a\nb\xff\x01"), "a\\nb\\xFF\\x01");
  EXPECT_EQ(printable("caf\xc3\xa9"), "caf\xc3\xa9");
  EXPECT_EQ(printable(std::string(500, 'x'), 10), std::string(10, 'x') + "...");
}

// ---------------------------------------------------------------- JSON and images, no sockets

std::string chat(const std::string& text, const std::string& image_url = "") {
  Json content = Json::array({{{"type", "text"}, {"text", text}}});
  if (!image_url.empty()) content.push_back({{"type", "image_url"}, {"image_url", {{"url", image_url}}}});
  return Json{{"messages", {{{"role", "user"}, {"content", content}}}}}.dump();
}

Image gray(int w, int h) {
  Image im;
  im.width = w;
  im.height = h;
  im.rgb.assign(static_cast<size_t>(w) * h * 3, 90);
  return im;
}

// A PNG that claims width x height: signature and IHDR only (what a size check must read).
std::string png_claiming(std::uint32_t width, std::uint32_t height) {
  std::string png = encode_png(gray(2, 2));
  for (int k = 0; k < 4; ++k) {
    png[16 + k] = static_cast<char>(width >> (24 - 8 * k));
    png[20 + k] = static_cast<char>(height >> (24 - 8 * k));
  }
  return png;
}

// A JPEG header (SOI, APP0, SOF0) that claims width x height.
std::string jpeg_claiming(int width, int height) {
  std::string j = "\xFF\xD8\xFF\xE0";
  j += std::string("\x00\x10JFIF\x00\x01\x01\x00\x00\x01\x00\x01\x00\x00", 16);
  j += "\xFF\xC0";
  j += std::string("\x00\x11\x08", 3);
  j += static_cast<char>(height >> 8);
  j += static_cast<char>(height & 255);
  j += static_cast<char>(width >> 8);
  j += static_cast<char>(width & 255);
  j += std::string("\x03\x01\x22\x00\x02\x11\x01\x03\x11\x01", 10);
  return j;
}

struct Counting {
  std::atomic<int> calls{0};
  Answerer answerer() {
    return [this](const ChatQuery& q) {
      ++calls;
      return image_rule_answer(q);
    };
  }
};

TEST(ServerHardening, EveryMalformedBodyIs400WithOneJsonMessage) {
  Counting counting;
  ServerOptions o;
  auto check = [&](const std::string& body, const std::string& expect) {
    auto [status, out] = handle_chat_completion(body, o, counting.answerer());
    EXPECT_EQ(status, 400) << out;
    EXPECT_EQ(out.find('\n'), std::string::npos);
    Json j = Json::parse(out);  // valid JSON (and so valid UTF-8), whatever the body held
    std::string message = j["error"]["message"].get<std::string>();
    EXPECT_NE(message.find(expect), std::string::npos) << message;
  };
  check(R"({"messages": [{"role": "user", "content": "h)" "\xff\xfe" R"(i"}]})", "not valid UTF-8");
  check("{\"messages\": [{\"role\": \"user\", \"content\": \"\xc3\"}]}", "not valid UTF-8");
  check(R"({"temperature": 1e400, "messages": [{"role": "user", "content": "x"}]})", "not valid JSON");
  check(R"({"seed": -1e999, "messages": [{"role": "user", "content": "x"}]})", "not valid JSON");
  check(std::string(100000, '[') + std::string(100000, ']'), "nested deeper");
  check(R"({"n": 18446744073709551615, "messages": [{"role": "user", "content": "x"}]})", "n:");
  check(R"({"messages": [{"role": "bad\u0001role", "content": "x"}]})", "bad\\x01role");
  check(chat(std::string(1200000, 'q')), "longer than the limit");  // the 1.2 MB question
  check(chat("q", "data:image/png;base64," + base64_encode(png_claiming(20000, 20000))), "20000x20000");
  check(chat("q", "data:image/jpeg;base64," + base64_encode(jpeg_claiming(30000, 30000))), "30000x30000");
  check(chat("q", "data:image/gif;base64," + base64_encode("GIF89a....")), "PNG or JPEG");
  EXPECT_EQ(counting.calls.load(), 0);  // none of them reached the answerer
  EXPECT_EQ(handle_chat_completion(chat("fine"), o, counting.answerer()).first, 200);
}

TEST(ServerHardening, ImageSizeComesFromTheHeaderBeforeDecoding) {
  std::string png = encode_png(gray(17, 9));
  ImageHeader h = read_image_header(png);
  EXPECT_EQ(h.format, "png");
  EXPECT_EQ(h.width, 17);
  EXPECT_EQ(h.height, 9);
  ImageHeader j = read_image_header(jpeg_claiming(640, 480));
  EXPECT_EQ(j.format, "jpeg");
  EXPECT_EQ(j.width, 640);
  EXPECT_EQ(j.height, 480);
  EXPECT_THROW(read_image_header(png.substr(0, 20)), std::invalid_argument);
  EXPECT_THROW(read_image_header(jpeg_claiming(640, 480).substr(0, 12)), std::invalid_argument);
  EXPECT_THROW(read_image_header(png_claiming(0, 5)), std::invalid_argument);
  // A 20000x20000 claim is refused at once (decoding it took 40 s and 1.2 GB).
  auto t0 = Clock::now();
  try {
    decode_image(png_claiming(20000, 20000), "frame");
    ADD_FAILURE() << "decoded";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("larger than allowed"), std::string::npos) << e.what();
  }
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 2.0);
  // A header that lies about the size of the data: refused, not decoded to something else.
  std::string lying = png_claiming(3, 3);
  EXPECT_THROW(decode_image(lying), std::invalid_argument);
  EXPECT_EQ(decode_image(png).width, 17);

  // `socnav ask` reads its --image through the same path: one InputError naming the file.
  fs::path file = fs::temp_directory_path() / ("socnav_big_" + std::to_string(::getpid()) + ".png");
  {
    std::ofstream(file, std::ios::binary) << png_claiming(20000, 20000);
  }
  try {
    read_image_file(file.string());
    ADD_FAILURE() << "read";
  } catch (const InputError& e) {
    std::string m = e.what();
    EXPECT_NE(m.find(file.string()), std::string::npos) << m;
    EXPECT_NE(m.find("20000x20000"), std::string::npos) << m;
  }
  fs::remove(file);
}

// The model refuses a prompt beyond its context as bad input (400), not as an allocation.
TEST(ServerHardening, PromptBeyondTheModelContextIs400) {
  fs::path dir = fs::temp_directory_path() / ("socnav_hardening_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  BpeTrainOptions bo;
  bo.vocab_size = 300;
  auto tok = train_bpe({"What should the robot do?", "The robot should stop."}, bo);
  VlmConfig c = vlm_preset("tiny");
  c.lm.vocab_size = 320;
  c.lm.eos_token_id = tok->eos_id;
  Vlm(c, 5).save_checkpoint(dir.string());
  tok->save((dir / "tokenizer.json").string());
  EsocialnavLoadOptions lo;
  lo.threads = 1;
  auto net = EsocialnavModel::load(dir.string(), lo);
  ServerOptions o;
  o.max_prompt_bytes = 1u << 20;  // let the prompt through to the model
  std::string url = png_data_url(gray(32, 24));
  auto [status, body] = handle_chat_completion(chat(std::string(20000, 'q'), url), o, esocialnav_answerer(*net));
  EXPECT_EQ(status, 400) << body;
  EXPECT_NE(body.find("context"), std::string::npos) << body;
  // The model still answers afterwards.
  EXPECT_EQ(handle_chat_completion(chat("What should the robot do?", url), o, esocialnav_answerer(*net)).first, 200);
  fs::remove_all(dir);
}

// ---------------------------------------------------------------- a real server, raw sockets

int connect_to(int port) {
  int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

bool send_all(int fd, const std::string& s) {
  for (size_t sent = 0; sent < s.size();) {
    ssize_t n = ::send(fd, s.data() + sent, s.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) return false;
    sent += static_cast<size_t>(n);
  }
  return true;
}

bool readable(int fd, double timeout_s) {
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, static_cast<int>(timeout_s * 1000)) > 0;
}

struct Response {
  int status = 0;  // 0: none within the time (or the connection closed first)
  std::string head, body;
  bool closed = false;  // the server closed the connection after it
};

// Reads one response (Content-Length framed), then checks briefly whether the server closed.
// Bytes read past the end of a response, kept for the next read on the same connection: two
// pipelined responses may arrive in one recv.
std::map<int, std::string>& unread() {
  static std::map<int, std::string> bytes;
  return bytes;
}

Response read_response(int fd, double timeout_s = 10, bool check_close = false) {
  Response r;
  std::string buf = std::move(unread()[fd]);
  unread().erase(fd);
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  size_t head_end = std::string::npos, need = 0;
  auto parse_head = [&] {  // true for an interim 100 response
    if (head_end != std::string::npos || (head_end = buf.find("\r\n\r\n")) == std::string::npos)
      return false;
    head_end += 4;
    r.head = buf.substr(0, head_end);
    size_t cl = r.head.find("Content-Length: ");
    need = cl == std::string::npos ? 0 : std::stoul(r.head.substr(cl + 16));
    return r.head.rfind("HTTP/1.1 100", 0) == 0;
  };
  auto interim = [&] {  // the caller reads again for the final response
    r.status = 100;
    if (buf.size() > head_end) unread()[fd] = buf.substr(head_end);
    return r;
  };
  if (parse_head()) return interim();
  while (Clock::now() < until) {
    if (head_end != std::string::npos && buf.size() >= head_end + need) break;
    if (!readable(fd, 0.05)) continue;
    char tmp[65536];
    ssize_t n = ::recv(fd, tmp, sizeof(tmp), 0);
    if (n <= 0) {
      r.closed = true;
      break;
    }
    buf.append(tmp, static_cast<size_t>(n));
    if (parse_head()) return interim();
  }
  if (head_end == std::string::npos || buf.size() < head_end + need) return r;
  r.status = std::stoi(r.head.substr(9, 3));
  r.body = buf.substr(head_end, need);
  if (buf.size() > head_end + need) unread()[fd] = buf.substr(head_end + need);
  if (check_close && !r.closed && readable(fd, 0.5)) {
    char tmp[256];
    r.closed = ::recv(fd, tmp, sizeof(tmp), 0) <= 0;
  }
  return r;
}

Response round_trip(int port, const std::string& wire, double timeout_s = 10) {
  int fd = connect_to(port);
  if (fd < 0) return {};
  send_all(fd, wire);
  Response r = read_response(fd, timeout_s, true);
  ::close(fd);
  return r;
}

Response health(int port, double timeout_s = 10) {
  return round_trip(port, "GET /health HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n", timeout_s);
}

std::string post(const std::string& body) {
  return "POST /v1/chat/completions HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n"
         "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
}

// An answerer that waits until released (and counts who is inside).
struct Gate {
  std::mutex m;
  std::condition_variable cv;
  bool open = false;
  std::atomic<int> inside{0};
  Answerer answerer() {
    return [this](const ChatQuery& q) {
      ++inside;
      std::unique_lock<std::mutex> lock(m);
      cv.wait(lock, [&] { return open; });
      return image_rule_answer(q);
    };
  }
  void release() {
    {
      std::lock_guard<std::mutex> lock(m);
      open = true;
    }
    cv.notify_all();
  }
};

ServerOptions local(ServerOptions o = {}) {
  o.port = 0;
  return o;
}

TEST(ServerHardeningSocket, MalformedAndOversizedRequestsGetTheirStatus) {
  ServerOptions o = local();
  o.max_body_bytes = 1u << 20;
  ChatServer server(o, image_rule_answer);
  server.start();
  const int port = server.port();

  Response neg = round_trip(port, "POST /v1/chat/completions HTTP/1.1\r\nContent-Length: -5\r\n\r\n");
  EXPECT_EQ(neg.status, 400) << neg.head;
  EXPECT_TRUE(neg.closed);
  EXPECT_NE(Json::parse(neg.body)["error"]["message"].get<std::string>().find("Content-Length"), std::string::npos);

  EXPECT_EQ(round_trip(port, post(std::string(2u << 20, ' '))).status, 413);
  std::string headers = "GET /health HTTP/1.1\r\n";
  for (int i = 0; i < 200; ++i) headers += "X-" + std::to_string(i) + ": v\r\n";
  EXPECT_EQ(round_trip(port, headers + "\r\n").status, 431);
  EXPECT_EQ(round_trip(port, "GET /health HTTP/1.1\r\nX: " + std::string(20000, 'a') + "\r\n\r\n").status, 431);
  Response bad_utf8 = round_trip(port, post(R"({"messages": [{"role": "user", "content": ")" "\xff" R"("}]})"));
  EXPECT_EQ(bad_utf8.status, 400);
  EXPECT_FALSE(bad_utf8.closed);  // a well-framed bad body keeps the connection
  EXPECT_EQ(round_trip(port, post(R"({"temperature": 1e400, "messages": [{"role": "user", "content": "x"}]})")).status, 400);
  EXPECT_EQ(round_trip(port, "DELETE /health HTTP/1.1\r\n\r\n").status, 405);
  EXPECT_EQ(round_trip(port, "GET /nothing HTTP/1.1\r\n\r\n").status, 404);

  // A chunked body with no end: cut off with 413 as soon as it passes the limit, although the
  // client means to send 100 MB.
  int fd = connect_to(port);
  ASSERT_GE(fd, 0);
  ASSERT_TRUE(send_all(fd, "POST /v1/chat/completions HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n"));
  const std::string chunk = "10000\r\n" + std::string(0x10000, 'a') + "\r\n";
  size_t sent = 0;
  while (sent < (100u << 20) && !readable(fd, 0) && send_all(fd, chunk)) sent += chunk.size();
  Response big = read_response(fd);
  ::close(fd);
  EXPECT_EQ(big.status, 413) << big.head;
  EXPECT_LT(sent, 8u << 20);
  EXPECT_NE(big.body.find("chunked request body is larger"), std::string::npos) << big.body;

  // Keep-alive, pipelining and Expect: 100-continue on one connection.
  fd = connect_to(port);
  ASSERT_TRUE(send_all(fd, "GET /health HTTP/1.1\r\n\r\nGET /v1/models HTTP/1.1\r\n\r\n"));
  EXPECT_EQ(read_response(fd).status, 200);
  Response models = read_response(fd);
  EXPECT_EQ(models.status, 200);
  EXPECT_EQ(Json::parse(models.body)["data"][0]["id"], "esocialnav");
  std::string body = chat("What should the robot do?", png_data_url(gray(8, 8)));
  ASSERT_TRUE(send_all(fd, "POST /v1/chat/completions HTTP/1.1\r\nExpect: 100-continue\r\nContent-Length: " +
                               std::to_string(body.size()) + "\r\n\r\n"));
  EXPECT_EQ(read_response(fd).status, 100);
  ASSERT_TRUE(send_all(fd, body));
  Response answered = read_response(fd, 10, true);
  EXPECT_EQ(answered.status, 200) << answered.body;
  EXPECT_FALSE(answered.closed);
  ::close(fd);
  server.stop();
}

TEST(ServerHardeningSocket, SlowAndIdleClientsAreCutOff) {
  ServerOptions o = local();
  o.header_timeout_s = 0.6;
  o.read_timeout_s = 1.2;
  o.idle_timeout_s = 0.4;
  ChatServer server(o, image_rule_answer);
  server.start();
  const int port = server.port();

  // A header line every 0.15 s: answered 408 once the header budget is spent, and closed.
  int slow = connect_to(port);
  ASSERT_TRUE(send_all(slow, "POST /v1/chat/completions HTTP/1.1\r\n"));
  auto t0 = Clock::now();
  bool cut = false;
  for (int i = 0; i < 100 && !cut; ++i) {
    if (readable(slow, 0.15)) cut = true;
    else if (!send_all(slow, "X-Slow-" + std::to_string(i) + ": v\r\n")) break;
  }
  Response r = read_response(slow);
  double took = std::chrono::duration<double>(Clock::now() - t0).count();
  ::close(slow);
  EXPECT_EQ(r.status, 408) << r.head;
  EXPECT_NE(r.body.find("headers not received within 0.6 s"), std::string::npos) << r.body;
  EXPECT_GE(took, 0.5);
  EXPECT_LT(took, 8.0);

  // Headers done, body trickling: 408 once the request budget is spent.
  int trickle = connect_to(port);
  ASSERT_TRUE(send_all(trickle, "POST /v1/chat/completions HTTP/1.1\r\nContent-Length: 1000\r\n\r\n{"));
  Response body_late = read_response(trickle);
  ::close(trickle);
  EXPECT_EQ(body_late.status, 408);

  // An idle connection is closed without a word.
  int idle = connect_to(port);
  ASSERT_TRUE(readable(idle, 8.0));
  char c;
  EXPECT_EQ(::recv(idle, &c, 1, 0), 0);
  ::close(idle);
  EXPECT_EQ(health(port).status, 200);
  server.stop();
}

TEST(ServerHardeningSocket, HealthAnswersWhileChatsSlowAndIdleClientsHoldTheServer) {
  Gate gate;
  ServerOptions o = local();
  o.workers = 2;
  o.queue_limit = 8;
  o.max_connections = 64;
  ChatServer server(o, gate.answerer());
  server.start();
  const int port = server.port();

  std::vector<int> fds;
  for (int i = 0; i < 16; ++i) fds.push_back(connect_to(port));                  // idle
  for (int i = 0; i < 16; ++i) {                                                  // slow
    int fd = connect_to(port);
    send_all(fd, "POST /v1/chat/completions HTTP/1.1\r\nX-A: b\r\n");
    fds.push_back(fd);
  }
  std::vector<int> chats;
  const std::string request = post(chat("What should the robot do?", png_data_url(gray(16, 16))));
  for (int i = 0; i < 12; ++i) {  // 8 queued, 0-2 taken by the workers, the rest refused
    chats.push_back(connect_to(port));
    send_all(chats.back(), request);
  }
  for (int i = 0; i < 200 && gate.inside.load() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(gate.inside.load(), 1);  // the answerer is held by one request

  // /health answers from the I/O thread, whatever the workers do.
  for (int i = 0; i < 5; ++i) {
    Response h = health(port, 5);
    ASSERT_EQ(h.status, 200) << "probe " << i;
    EXPECT_EQ(Json::parse(h.body)["status"], "ok");
  }
  // Beyond the queue: 503 with Retry-After, at once.
  int refused = 0;
  std::vector<bool> was_refused(chats.size(), false);
  for (size_t i = 0; i < chats.size(); ++i)
    if (int fd = chats[i]; readable(fd, 0.0)) {
      was_refused[i] = true;
      Response r = read_response(fd, 5);
      EXPECT_EQ(r.status, 503) << r.head;
      EXPECT_NE(r.head.find("Retry-After: 1"), std::string::npos);
      ++refused;
    }
  Response busy = health(port, 5);
  EXPECT_GE(Json::parse(busy.body)["waiting"].get<int>(), 8);
  EXPECT_GE(refused, 1);

  gate.release();
  int answered = 0;
  for (size_t i = 0; i < chats.size(); ++i) {
    if (was_refused[i]) continue;
    Response r = read_response(chats[i], 20);
    EXPECT_EQ(r.status, 200) << r.head;
    if (r.status == 200) ++answered;
  }
  EXPECT_EQ(answered + refused, 12);
  EXPECT_GE(answered, 8);
  for (int fd : chats) ::close(fd);
  for (int fd : fds) ::close(fd);
  EXPECT_GE(server.requests_served(), 8);
  server.stop();
}

TEST(ServerHardeningSocket, ConnectionCapClosesTheLongestIdle) {
  ServerOptions o = local();
  o.max_connections = 4;
  o.idle_timeout_s = 30;
  ChatServer server(o, image_rule_answer);
  server.start();
  const int port = server.port();
  std::vector<int> idle;
  for (int i = 0; i < 4; ++i) {
    idle.push_back(connect_to(port));
    std::this_thread::sleep_for(std::chrono::milliseconds(30));  // accepted in this order
  }
  EXPECT_EQ(health(port).status, 200);  // the fifth connection evicts the first idle one
  ASSERT_TRUE(readable(idle[0], 5.0));
  char c;
  EXPECT_EQ(::recv(idle[0], &c, 1, 0), 0);
  for (int fd : idle) ::close(fd);
  server.stop();
}

// A memory budget across connections: many clients each within max_body_bytes cannot together
// make the server hold more than max_request_bytes_total. The one that would pass it gets 503 and
// is closed; the others' requests complete, and a small request afterwards is served.
TEST(ServerHardeningSocket, RequestsUnderWayShareOneMemoryBudget) {
  ServerOptions o = local();
  o.max_body_bytes = 1u << 20;
  o.max_request_bytes_total = 1u << 20;
  ChatServer server(o, image_rule_answer);
  server.start();
  const int port = server.port();
  const std::string body = chat("hello");
  auto head_for = [](size_t length) {
    return "POST /v1/chat/completions HTTP/1.1\r\nContent-Type: application/json\r\n"
           "Content-Length: " + std::to_string(length) + "\r\n\r\n";
  };
  const std::string padded = body + std::string(450000 - body.size(), ' ');  // valid JSON
  // Two clients send 300 KB of their 450 KB bodies: about 600 KB held, within the 1 MiB budget.
  int a = connect_to(port), b = connect_to(port);
  ASSERT_TRUE(send_all(a, head_for(padded.size()) + padded.substr(0, 300000)));
  ASSERT_TRUE(send_all(b, head_for(padded.size()) + padded.substr(0, 300000)));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  // A third one's 500 KB (of 900 KB) would make 1.1 MB: refused.
  int c = connect_to(port);
  ASSERT_TRUE(send_all(c, head_for(900000) + std::string(500000, ' ')));
  Response refused = read_response(c, 10, true);
  EXPECT_EQ(refused.status, 503) << refused.head << refused.body;
  EXPECT_NE(refused.body.find("server busy"), std::string::npos) << refused.body;
  EXPECT_TRUE(refused.closed);
  // The first two finish their bodies and are answered (one after the other: a whole body waiting
  // for its answer counts too).
  ASSERT_TRUE(send_all(a, padded.substr(300000)));
  EXPECT_EQ(read_response(a).status, 200);
  ASSERT_TRUE(send_all(b, padded.substr(300000)));
  EXPECT_EQ(read_response(b).status, 200);
  EXPECT_EQ(round_trip(port, post(body)).status, 200);  // the budget is free again
  for (int fd : {a, b, c}) ::close(fd);
  server.stop();
}

TEST(ServerHardeningSocket, OptionsAreValidated) {
  ServerOptions o;
  o.workers = 0;
  EXPECT_THROW(ChatServer(o, image_rule_answer), std::invalid_argument);
  o = ServerOptions{};
  o.header_timeout_s = std::nan("");
  EXPECT_THROW(ChatServer(o, image_rule_answer), std::invalid_argument);
  o = ServerOptions{};
  o.port = 70000;
  EXPECT_THROW(ChatServer(o, image_rule_answer), std::invalid_argument);
}

}  // namespace
}  // namespace socnav::model
