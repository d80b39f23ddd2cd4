// Incremental HTTP/1.1 request decoder with limits. See http_request.h.
#include "model/http_request.h"

#include <algorithm>

#include "common/utf8.h"

namespace socnav::model {
namespace {

char lower(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

std::string lowered(std::string s) {
  for (char& c : s) c = lower(c);
  return s;
}

bool is_tchar(unsigned char c) {
  if (c >= '0' && c <= '9') return true;
  if ((c | 0x20) >= 'a' && (c | 0x20) <= 'z') return true;
  for (char t : std::string("!#$%&'*+-.^_`|~"))
    if (c == static_cast<unsigned char>(t)) return true;
  return false;
}

bool is_token(const std::string& s) {
  if (s.empty()) return false;
  for (unsigned char c : s)
    if (!is_tchar(c)) return false;
  return true;
}

std::string trim_ows(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t')) --e;
  return s.substr(b, e - b);
}

// Comma-separated list elements, trimmed and lower-cased, empty ones dropped.
std::vector<std::string> list_elements(const std::string& value) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= value.size()) {
    size_t comma = value.find(',', start);
    if (comma == std::string::npos) comma = value.size();
    std::string e = lowered(trim_ows(value.substr(start, comma - start)));
    if (!e.empty()) out.push_back(e);
    start = comma + 1;
  }
  return out;
}

}  // namespace

std::string printable(const std::string& text, size_t max_bytes) {
  // Escaping at most grows the text, so a prefix of 4 x max_bytes is enough to escape.
  std::string e = escape_for_message(text.size() > 4 * max_bytes ? text.substr(0, 4 * max_bytes) : text);
  if (e.size() <= max_bytes) return e;
  size_t cut = max_bytes;
  while (cut > 0 && (static_cast<unsigned char>(e[cut]) & 0xC0) == 0x80) --cut;  // whole characters
  return e.substr(0, cut) + "...";
}

const std::string* HttpRequest::header(const std::string& lower_name) const {
  for (const auto& [name, value] : headers)
    if (name == lower_name) return &value;
  return nullptr;
}

HttpRequestDecoder::HttpRequestDecoder(HttpLimits limits) : limits_(limits) {}

bool HttpRequestDecoder::fail(int status, std::string message) {
  state_ = State::kError;
  error_status_ = status;
  error_message_ = std::move(message);
  return false;
}

HttpRequestDecoder::State HttpRequestDecoder::feed(const char* data, size_t size) {
  if (pos_ > 0 && (pos_ == buf_.size() || pos_ > (64u << 10))) {
    buf_.erase(0, pos_);
    scan_from_ = scan_from_ > pos_ ? scan_from_ - pos_ : 0;
    pos_ = 0;
  }
  buf_.append(data, size);
  if (state_ == State::kHead || state_ == State::kBody) return decode();
  return state_;  // complete or failed: bytes are kept for next() (or dropped with the decoder)
}

HttpRequestDecoder::State HttpRequestDecoder::next() {
  if (state_ == State::kError) return state_;
  request_ = HttpRequest{};
  phase_ = Phase::kHead;
  state_ = State::kHead;
  started_ = false;
  remaining_ = 0;
  trailer_bytes_ = 0;
  scan_from_ = pos_;
  return decode();
}

bool HttpRequestDecoder::take_line(std::string& line, size_t limit, int status, const char* what) {
  size_t nl = buf_.find('\n', pos_);
  if (nl == std::string::npos) {
    if (buf_.size() - pos_ > limit)
      return fail(status, std::string(what) + " longer than " + std::to_string(limit) + " bytes");
    return false;
  }
  if (nl - pos_ > limit)
    return fail(status, std::string(what) + " longer than " + std::to_string(limit) + " bytes");
  size_t end = nl > pos_ && buf_[nl - 1] == '\r' ? nl - 1 : nl;
  line.assign(buf_, pos_, end - pos_);
  pos_ = nl + 1;
  return true;
}

HttpRequestDecoder::State HttpRequestDecoder::decode() {
  while (state_ == State::kHead || state_ == State::kBody) {
    const size_t avail = buf_.size() - pos_;
    switch (phase_) {
      case Phase::kHead: {
        if (!started_) {  // empty lines before a request line are ignored (RFC 9112 2.2)
          while (pos_ < buf_.size() && (buf_[pos_] == '\r' || buf_[pos_] == '\n')) ++pos_;
          if (pos_ == buf_.size()) return state_;
          started_ = true;
          scan_from_ = pos_;
        }
        // The head ends at the first empty line.
        size_t end = std::string::npos;
        size_t i = std::max(scan_from_, pos_);
        while (true) {
          size_t nl = buf_.find('\n', i);
          if (nl == std::string::npos) {
            scan_from_ = buf_.size();
            break;
          }
          if (nl + 1 < buf_.size() && buf_[nl + 1] == '\n') {
            end = nl + 2;
            break;
          }
          if (nl + 2 < buf_.size() && buf_[nl + 1] == '\r' && buf_[nl + 2] == '\n') {
            end = nl + 3;
            break;
          }
          if (nl + 2 >= buf_.size()) {  // the terminator may still be arriving
            scan_from_ = nl;
            break;
          }
          i = nl + 1;
        }
        const size_t head_bytes = end == std::string::npos ? buf_.size() - pos_ : end - pos_;
        if (head_bytes > limits_.max_header_bytes) {
          size_t first_nl = buf_.find('\n', pos_);
          if (first_nl == std::string::npos || first_nl - pos_ > limits_.max_header_bytes)
            fail(414, "request line longer than " + std::to_string(limits_.max_header_bytes) + " bytes");
          else
            fail(431, "request headers longer than " + std::to_string(limits_.max_header_bytes) + " bytes");
          return state_;
        }
        if (end == std::string::npos) return state_;
        if (!parse_head(end)) return state_;
        pos_ = end;
        state_ = phase_ == Phase::kDone ? State::kComplete : State::kBody;
        break;
      }
      case Phase::kLengthBody: {
        size_t n = std::min(remaining_, avail);
        request_.body.append(buf_, pos_, n);
        pos_ += n;
        remaining_ -= n;
        if (remaining_ > 0) return state_;
        phase_ = Phase::kDone;
        state_ = State::kComplete;
        break;
      }
      case Phase::kChunkSize: {
        std::string line;
        if (!take_line(line, 1024, 400, "chunk size line")) return state_;
        size_t k = 0;
        unsigned long long size = 0;
        int digits = 0;
        for (; k < line.size(); ++k) {
          char c = lower(line[k]);
          int v = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
          if (v < 0) break;
          if (size > 0 || v > 0) ++digits;
          if (digits > 15) {
            fail(413, "chunk size '" + printable(line, 40) + "' is larger than the body limit of " +
                          std::to_string(limits_.max_body_bytes) + " bytes");
            return state_;
          }
          size = size * 16 + static_cast<unsigned long long>(v);
        }
        std::string rest = trim_ows(line.substr(k));
        if (k == 0 || (!rest.empty() && rest[0] != ';')) {
          fail(400, "malformed chunk size line '" + printable(line, 40) + "'");
          return state_;
        }
        if (size == 0) {
          phase_ = Phase::kTrailers;
          break;
        }
        if (size > limits_.max_body_bytes - request_.body.size()) {
          fail(413, "chunked request body is larger than the limit of " +
                        std::to_string(limits_.max_body_bytes) + " bytes");
          return state_;
        }
        remaining_ = static_cast<size_t>(size);
        phase_ = Phase::kChunkData;
        break;
      }
      case Phase::kChunkData: {
        size_t n = std::min(remaining_, avail);
        request_.body.append(buf_, pos_, n);
        pos_ += n;
        remaining_ -= n;
        if (remaining_ > 0) return state_;
        phase_ = Phase::kChunkDataEnd;
        break;
      }
      case Phase::kChunkDataEnd: {
        if (avail == 0) return state_;
        if (buf_[pos_] == '\n') {
          ++pos_;
        } else if (buf_[pos_] == '\r') {
          if (avail < 2) return state_;
          if (buf_[pos_ + 1] != '\n') {
            fail(400, "chunk data not followed by CRLF");
            return state_;
          }
          pos_ += 2;
        } else {
          fail(400, "chunk data longer than its chunk size");
          return state_;
        }
        phase_ = Phase::kChunkSize;
        break;
      }
      case Phase::kTrailers: {
        std::string line;
        const size_t before = pos_;
        if (!take_line(line, limits_.max_header_bytes, 431, "chunked trailer")) return state_;
        trailer_bytes_ += pos_ - before;
        if (trailer_bytes_ > limits_.max_header_bytes) {
          fail(431, "chunked trailers longer than " + std::to_string(limits_.max_header_bytes) + " bytes");
          return state_;
        }
        if (line.empty()) {
          phase_ = Phase::kDone;
          state_ = State::kComplete;
        }
        break;
      }
      case Phase::kDone:
        state_ = State::kComplete;
        break;
    }
  }
  return state_;
}

bool HttpRequestDecoder::parse_head(size_t end) {
  std::vector<std::string> lines;
  for (size_t p = pos_; p < end;) {
    size_t nl = buf_.find('\n', p);
    size_t e = nl > p && buf_[nl - 1] == '\r' ? nl - 1 : nl;
    lines.emplace_back(buf_, p, e - p);
    p = nl + 1;
  }
  while (!lines.empty() && lines.back().empty()) lines.pop_back();
  if (lines.empty()) return fail(400, "empty request");

  // Request line: METHOD SP TARGET SP HTTP/1.x
  const std::string& rl = lines[0];
  size_t sp1 = rl.find(' ');
  size_t sp2 = sp1 == std::string::npos ? sp1 : rl.find(' ', sp1 + 1);
  if (sp2 == std::string::npos || rl.find(' ', sp2 + 1) != std::string::npos)
    return fail(400, "malformed request line '" + printable(rl, 80) + "'");
  request_.method = rl.substr(0, sp1);
  request_.target = rl.substr(sp1 + 1, sp2 - sp1 - 1);
  std::string version = rl.substr(sp2 + 1);
  if (!is_token(request_.method) || request_.method.size() > 32)
    return fail(400, "malformed request method '" + printable(request_.method, 40) + "'");
  if (request_.target.empty()) return fail(400, "empty request target");
  for (unsigned char c : request_.target)
    if (c <= 0x20 || c >= 0x7F)
      return fail(400, "request target '" + printable(request_.target, 80) + "' has a byte that is not allowed");
  if (version == "HTTP/1.1") {
    request_.minor_version = 1;
  } else if (version == "HTTP/1.0") {
    request_.minor_version = 0;
  } else if (version.rfind("HTTP/", 0) == 0 && version.size() > 5 && version[5] >= '0' && version[5] <= '9') {
    return fail(505, "HTTP version '" + printable(version, 20) + "' is not supported (HTTP/1.0, HTTP/1.1)");
  } else {
    return fail(400, "malformed request line '" + printable(rl, 80) + "'");
  }
  std::string path = request_.target;
  if (path.rfind("http://", 0) == 0 || path.rfind("https://", 0) == 0) {  // absolute form
    size_t slash = path.find('/', path.find("//") + 2);
    path = slash == std::string::npos ? "/" : path.substr(slash);
  } else if (path[0] != '/' && !(path == "*" && request_.method == "OPTIONS")) {
    return fail(400, "request target '" + printable(path, 80) + "' must start with '/'");
  }
  request_.path = path.substr(0, path.find('?'));

  // Header fields.
  if (static_cast<int>(lines.size()) - 1 > limits_.max_headers)
    return fail(431, "more than " + std::to_string(limits_.max_headers) + " request headers");
  for (size_t i = 1; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    if (line[0] == ' ' || line[0] == '\t') return fail(400, "obsolete header line folding is not accepted");
    size_t colon = line.find(':');
    std::string name = colon == std::string::npos ? line : line.substr(0, colon);
    if (colon == std::string::npos || !is_token(name))
      return fail(400, "malformed header line '" + printable(line, 80) + "'");
    std::string value = trim_ows(line.substr(colon + 1));
    for (unsigned char c : value)
      if ((c < 0x20 && c != '\t') || c == 0x7F)
        return fail(400, "header " + name + " has a control character");
    request_.headers.emplace_back(lowered(name), std::move(value));
  }

  // Framing (RFC 9112 6): chunked, or one Content-Length, never both.
  bool chunked = false, has_length = false;
  unsigned long long length = 0;
  for (const auto& [name, value] : request_.headers) {
    if (name == "transfer-encoding") {
      for (const std::string& coding : list_elements(value)) {
        if (coding != "chunked" || chunked)
          return fail(coding == "chunked" ? 400 : 501,
                      "Transfer-Encoding '" + printable(value, 40) + "' is not supported (only chunked)");
        chunked = true;
      }
    } else if (name == "content-length") {
      for (const std::string& v : list_elements(value.empty() ? std::string("x") : value)) {
        bool digits = !v.empty() && v.size() <= 19;
        unsigned long long n = 0;
        for (char c : v) {
          if (c < '0' || c > '9') digits = false;
          else n = n * 10 + static_cast<unsigned long long>(c - '0');
        }
        if (!digits)
          return fail(400, "Content-Length '" + printable(value, 40) + "' is not a non-negative integer");
        if (has_length && n != length) return fail(400, "conflicting Content-Length headers");
        has_length = true;
        length = n;
      }
    }
  }
  if (chunked && has_length) return fail(400, "both Content-Length and Transfer-Encoding: chunked");
  if (chunked && request_.minor_version == 0) return fail(400, "Transfer-Encoding in an HTTP/1.0 request");
  if (has_length && length > limits_.max_body_bytes)
    return fail(413, "request body of " + std::to_string(length) + " bytes is larger than the limit of " +
                         std::to_string(limits_.max_body_bytes) + " bytes");

  request_.keep_alive = request_.minor_version == 1;
  if (const std::string* c = request_.header("connection"))
    for (const std::string& token : list_elements(*c)) {
      if (token == "close") request_.keep_alive = false;
      if (token == "keep-alive") request_.keep_alive = true;
    }
  if (const std::string* e = request_.header("expect")) {
    if (lowered(*e) != "100-continue")
      return fail(417, "Expect '" + printable(*e, 40) + "' is not supported (100-continue)");
    request_.expect_continue = request_.minor_version == 1;
  }

  if (chunked) {
    phase_ = Phase::kChunkSize;
  } else if (length > 0) {
    phase_ = Phase::kLengthBody;
    remaining_ = static_cast<size_t>(length);  // no reserve: a body is stored as it arrives
  } else {
    phase_ = Phase::kDone;
  }
  return true;
}

}  // namespace socnav::model
