#pragma once
// An incremental HTTP/1.1 request decoder with hard limits, for `socnav serve` (ChatServer):
// bytes go in as they arrive from a socket, whole requests come out. Everything a client
// controls is bounded before it is stored: the request line and headers (431 / 414 above
// max_header_bytes, 431 above max_headers), the body (413 above max_body_bytes, for
// Content-Length at once and for chunked bodies as the chunks arrive). Malformed framing is an
// error with an HTTP status and one printable line (400 for bad syntax or a Content-Length such
// as "-5", 400 for Content-Length together with Transfer-Encoding, 501 for a transfer coding
// other than chunked, 505 for a version other than HTTP/1.0 and 1.1, 417 for an Expect other
// than 100-continue). After an error the connection cannot be resynchronised: close it.
// No sockets, no threads, no allocation beyond the limits: fuzzable as is.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace socnav::model {

struct HttpLimits {
  size_t max_header_bytes = 16u << 10;  // request line + headers (+ chunked trailers)
  int max_headers = 100;
  size_t max_body_bytes = 32u << 20;
};

struct HttpRequest {
  std::string method;   // "GET", "POST", ...
  std::string target;   // as sent: "/v1/chat/completions?x=1"
  std::string path;     // target without the query
  int minor_version = 1;  // HTTP/1.<minor_version>
  std::vector<std::pair<std::string, std::string>> headers;  // names lower-cased, values trimmed
  std::string body;     // de-chunked
  bool keep_alive = true;        // HTTP/1.1 unless "Connection: close"; 1.0 only with keep-alive
  bool expect_continue = false;  // "Expect: 100-continue"
  // The first value of header `lower_name`, or nullptr.
  const std::string* header(const std::string& lower_name) const;
};

class HttpRequestDecoder {
 public:
  enum class State {
    kHead,      // waiting for the request line and headers
    kBody,      // headers done (request().method etc. valid), waiting for the body
    kComplete,  // request() is whole; take() it, then next()
    kError,     // error_status() / error_message(); close the connection
  };

  explicit HttpRequestDecoder(HttpLimits limits = {});

  // Appends bytes and decodes as far as they go. Returns the state afterwards. Bytes after a
  // complete request (pipelining) are kept for next().
  State feed(const char* data, size_t size);
  State state() const { return state_; }
  // True once any byte of the current request has arrived (an idle keep-alive connection is not
  // in the middle of a request).
  bool started() const { return started_; }
  const HttpRequest& request() const { return request_; }
  // Bytes this decoder holds for the current request (its input buffer and the body so far):
  // what the server's memory budget across connections counts.
  size_t buffered_bytes() const { return buf_.size() + request_.body.size(); }
  HttpRequest take() { return std::move(request_); }
  // Starts on the next request with the bytes already buffered; returns its state.
  State next();

  int error_status() const { return error_status_; }
  const std::string& error_message() const { return error_message_; }

 private:
  enum class Phase { kHead, kLengthBody, kChunkSize, kChunkData, kChunkDataEnd, kTrailers, kDone };
  State decode();
  bool fail(int status, std::string message);
  bool parse_head(size_t end);
  // The next line from pos_ (without CR LF), or false when none is complete yet; `limit` bounds
  // how long an incomplete line may grow (fails with `status` above it).
  bool take_line(std::string& line, size_t limit, int status, const char* what);

  HttpLimits limits_;
  std::string buf_;
  size_t pos_ = 0;         // decoded up to here
  size_t scan_from_ = 0;   // where the search for the end of the head resumes
  Phase phase_ = Phase::kHead;
  State state_ = State::kHead;
  bool started_ = false;
  size_t remaining_ = 0;   // body or chunk bytes still expected
  size_t trailer_bytes_ = 0;
  HttpRequest request_;
  int error_status_ = 0;
  std::string error_message_;
};

// `text` made safe for a one-line message (escape_for_message: valid UTF-8, control
// characters escaped), at most max_bytes (then "...").
std::string printable(const std::string& text, size_t max_bytes = 120);

}  // namespace socnav::model
