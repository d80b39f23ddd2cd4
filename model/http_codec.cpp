// Base64, PNG and image decoding for HTTP frames. See http_codec.h.
#include "model/http_codec.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <vector>

#include "model/text_file.h"
#include "sim/core/input_error.h"

namespace socnav::model {
namespace {

constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

int base64_value(unsigned char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+' || c == '-') return 62;  // '-' and '_': the URL-safe alphabet
  if (c == '/' || c == '_') return 63;
  return -1;
}

}  // namespace

std::string base64_encode(const std::string& bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    std::uint32_t v = (static_cast<unsigned char>(bytes[i]) << 16) |
                      (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                      static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    std::uint32_t v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string base64_decode(const std::string& text) {
  std::string out;
  out.reserve(text.size() / 4 * 3);
  std::uint32_t acc = 0;
  int bits = 0;
  bool padding = false;
  for (size_t i = 0; i < text.size(); ++i) {
    unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
    if (c == '=') {
      padding = true;
      continue;
    }
    int v = base64_value(c);
    if (v < 0 || padding)
      throw std::invalid_argument("base64: invalid character at offset " + std::to_string(i));
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((acc >> bits) & 0xFF);
    }
  }
  if (bits >= 6) throw std::invalid_argument("base64: truncated input");
  return out;
}

std::string encode_png(const sim::Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<size_t>(image.width) * image.height * 3)
    throw std::invalid_argument("encode_png: empty or inconsistent image");
  cv::Mat bgr(image.height, image.width, CV_8UC3);
  for (int y = 0; y < image.height; ++y) {
    const std::uint8_t* src = image.pixel(0, y);
    uchar* dst = bgr.ptr(y);
    for (int x = 0; x < image.width; ++x, src += 3, dst += 3) {
      dst[0] = src[2];
      dst[1] = src[1];
      dst[2] = src[0];
    }
  }
  std::vector<uchar> buf;
  if (!cv::imencode(".png", bgr, buf)) throw std::runtime_error("encode_png: OpenCV failed");
  return std::string(buf.begin(), buf.end());
}

sim::Image decode_image(const std::string& bytes, const std::string& what, long max_pixels) {
  if (bytes.empty()) throw std::invalid_argument(what + ": no image data");
  std::vector<uchar> buf(bytes.begin(), bytes.end());
  cv::Mat bgr;
  try {
    bgr = cv::imdecode(buf, cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    throw std::invalid_argument(what + ": not a readable image (" + e.what() + ")");
  }
  if (bgr.empty()) throw std::invalid_argument(what + ": not a readable image (PNG, JPEG, ...)");
  if (static_cast<long>(bgr.cols) * bgr.rows > max_pixels)
    throw std::invalid_argument(what + ": " + std::to_string(bgr.cols) + "x" +
                                std::to_string(bgr.rows) + " is larger than allowed");
  sim::Image out;
  out.width = bgr.cols;
  out.height = bgr.rows;
  out.rgb.resize(static_cast<size_t>(out.width) * out.height * 3);
  for (int y = 0; y < bgr.rows; ++y) {
    const uchar* src = bgr.ptr(y);
    std::uint8_t* dst = &out.rgb[static_cast<size_t>(y) * out.width * 3];
    for (int x = 0; x < bgr.cols; ++x, src += 3, dst += 3) {
      dst[0] = src[2];
      dst[1] = src[1];
      dst[2] = src[0];
    }
  }
  return out;
}

sim::Image read_image_file(const std::string& path) {
  std::string bytes = read_text_file(path);
  try {
    return decode_image(bytes, path);
  } catch (const std::invalid_argument& e) {
    std::string m = e.what();
    throw InputError(SourceLocation{path, 0, 0}, m.substr(m.find(": ") + 2));
  }
}

std::string png_data_url(const sim::Image& image) {
  return "data:image/png;base64," + base64_encode(encode_png(image));
}

std::string data_url_bytes(const std::string& url) {
  if (url.rfind("data:", 0) != 0)
    throw std::invalid_argument("image_url: only data: URLs are accepted (the server fetches "
                                "nothing), got '" + url.substr(0, 40) + "'");
  size_t comma = url.find(',');
  if (comma == std::string::npos) throw std::invalid_argument("image_url: data URL without ','");
  std::string meta = url.substr(5, comma - 5);
  if (meta.size() < 7 || meta.compare(meta.size() - 7, 7, ";base64") != 0)
    throw std::invalid_argument("image_url: data URL must be base64 (\"data:image/png;base64,...\")");
  return base64_decode(url.substr(comma + 1));
}

}  // namespace socnav::model
