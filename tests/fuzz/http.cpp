// Fuzz target: the HTTP/1.1 request decoder of `socnav serve` (model::HttpRequestDecoder). The
// input is fed in pieces (sizes taken from its first byte) as a socket would deliver it, with
// small limits so the limit paths are reached; pipelined requests are taken one by one. It
// never throws; an error is a status with one printable line, and nothing it keeps may exceed
// the limits.
#include <algorithm>

#include "model/http_request.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using socnav::model::HttpRequestDecoder;
  if (size == 0) return 0;
  socnav::model::HttpLimits limits;
  limits.max_header_bytes = 1024;
  limits.max_headers = 16;
  limits.max_body_bytes = 4096;
  HttpRequestDecoder decoder(limits);
  const size_t piece = 1 + data[0] % 64;
  const char* bytes = reinterpret_cast<const char*>(data + 1);
  size_t left = size - 1;
  int requests = 0;
  HttpRequestDecoder::State state = decoder.state();
  while (state != HttpRequestDecoder::State::kError) {
    if (state == HttpRequestDecoder::State::kComplete) {
      socnav::model::HttpRequest r = decoder.take();
      if (r.body.size() > limits.max_body_bytes) throw std::logic_error("body over the limit");
      if (r.headers.size() > static_cast<size_t>(limits.max_headers))
        throw std::logic_error("more headers than the limit");
      if (++requests > 100000) throw std::logic_error("endless pipelined requests");
      state = decoder.next();
      continue;
    }
    if (left == 0) break;
    const size_t n = std::min(piece, left);
    state = decoder.feed(bytes, n);
    bytes += n;
    left -= n;
  }
  if (state == HttpRequestDecoder::State::kError) {
    const int status = decoder.error_status();
    if (status < 400 || status > 599) throw std::logic_error("error status outside 4xx/5xx");
    if (decoder.error_message().empty()) throw std::logic_error("error without a message");
    socnav::fuzz::check_message(decoder.error_message());
  }
  return 0;
}
