// Base64, PNG and image decoding for HTTP frames. See http_codec.h.
#include "model/http_codec.h"

// jpeglib.h needs <cstdio> first.
#include <cstdio>
#include <csetjmp>
#include <jpeglib.h>

#include <stdexcept>
#include <vector>

#include "model/train/png_image.h"
#include "common/outside_file.h"
#include "common/input_error.h"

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

// libjpeg reports fatal errors through error_exit, which must not return: jump back to
// decode_jpeg. Warnings (a truncated but decodable file) are not printed either.
struct JpegError {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
};

[[noreturn]] void jpeg_error_exit(j_common_ptr info) {
  std::longjmp(reinterpret_cast<JpegError*>(info->err)->jump, 1);
}

// JPEG bytes to 8-bit RGB through libjpeg(-turbo), into *out; false when they do not decode
// (CMYK included). The EXIF orientation tag is not applied: a frame is used as stored. Only
// trivially destructible locals live here, so a longjmp from libjpeg skips no destructor.
bool decode_jpeg(const std::string& bytes, Image* out) {
  jpeg_decompress_struct info{};
  JpegError error{};
  info.err = jpeg_std_error(&error.manager);
  error.manager.error_exit = jpeg_error_exit;
  error.manager.output_message = [](j_common_ptr) {};
  if (setjmp(error.jump)) {
    jpeg_destroy_decompress(&info);
    return false;
  }
  jpeg_create_decompress(&info);
  jpeg_mem_src(&info, reinterpret_cast<const unsigned char*>(bytes.data()),
               static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&info, TRUE);
  info.out_color_space = JCS_RGB;
  jpeg_start_decompress(&info);
  out->width = static_cast<int>(info.output_width);
  out->height = static_cast<int>(info.output_height);
  out->rgb.resize(static_cast<size_t>(out->width) * out->height * 3);
  while (info.output_scanline < info.output_height) {
    JSAMPROW row = &out->rgb[static_cast<size_t>(info.output_scanline) * out->width * 3];
    jpeg_read_scanlines(&info, &row, 1);
  }
  jpeg_finish_decompress(&info);
  jpeg_destroy_decompress(&info);
  return true;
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

std::string encode_png(const Image& image) {
  const std::vector<unsigned char> bytes = train::encode_png(image);  // checks the size
  return std::string(bytes.begin(), bytes.end());
}

ImageHeader read_image_header(const std::string& bytes, const std::string& what) {
  auto u8 = [&](size_t i) { return static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i])); };
  auto be16 = [&](size_t i) { return (u8(i) << 8) | u8(i + 1); };
  auto be32 = [&](size_t i) { return (be16(i) << 16) | be16(i + 2); };
  ImageHeader h;
  static const char kPng[] = "\x89PNG\r\n\x1a\n";
  if (bytes.size() >= 8 && bytes.compare(0, 8, kPng, 8) == 0) {
    // Signature, then the IHDR chunk: length 13, "IHDR", width, height (big-endian, 1..2^31-1).
    if (bytes.size() < 24 || be32(8) != 13 || bytes.compare(12, 4, "IHDR") != 0)
      throw std::invalid_argument(what + ": PNG without a valid IHDR header");
    std::uint32_t w = be32(16), h32 = be32(20);
    if (w == 0 || h32 == 0 || w > 0x7FFFFFFFu || h32 > 0x7FFFFFFFu)
      throw std::invalid_argument(what + ": PNG header gives a size of " + std::to_string(w) + "x" +
                                  std::to_string(h32));
    h.format = "png";
    h.width = static_cast<int>(w);
    h.height = static_cast<int>(h32);
    return h;
  }
  if (bytes.size() >= 3 && u8(0) == 0xFF && u8(1) == 0xD8 && u8(2) == 0xFF) {
    // Marker segments after SOI until a start-of-frame (SOF0..SOF15 but DHT, JPG, DAC) gives
    // height and width; a scan (SOS) or the end before one is malformed.
    size_t i = 2;
    while (true) {
      while (i < bytes.size() && u8(i) == 0xFF) ++i;  // fill bytes
      if (i >= bytes.size()) break;
      const std::uint32_t marker = u8(i++);
      if (marker == 0xD8 || marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) continue;  // no length
      if (marker == 0xD9 || marker == 0xDA || i + 2 > bytes.size()) break;
      const std::uint32_t length = be16(i);
      if (length < 2) break;
      const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
      if (sof) {
        if (length < 7 || i + 7 > bytes.size()) break;
        std::uint32_t height = be16(i + 3), width = be16(i + 5);
        if (width == 0 || height == 0)
          throw std::invalid_argument(what + ": JPEG header gives a size of " + std::to_string(width) + "x" +
                                      std::to_string(height));
        h.format = "jpeg";
        h.width = static_cast<int>(width);
        h.height = static_cast<int>(height);
        return h;
      }
      i += length;
    }
    throw std::invalid_argument(what + ": JPEG without a readable frame header");
  }
  throw std::invalid_argument(what + ": not a readable image (PNG or JPEG expected)");
}

Image decode_image(const std::string& bytes, const std::string& what, long max_pixels) {
  if (bytes.empty()) throw std::invalid_argument(what + ": no image data");
  const ImageHeader header = read_image_header(bytes, what);
  if (static_cast<long long>(header.width) * header.height > max_pixels)
    throw std::invalid_argument(what + ": " + std::to_string(header.width) + "x" +
                                std::to_string(header.height) + " is larger than allowed (" +
                                std::to_string(max_pixels) + " pixels)");
  if (header.format == "png") {
    // libpng through model/train/png_image: errors come back as exceptions, nothing is printed.
    Image out;
    try {
      out = train::decode_png(std::vector<unsigned char>(bytes.begin(), bytes.end()), what);
    } catch (const InputError& e) {
      throw std::invalid_argument(what + ": not a readable image (" + e.message() + ")");
    }
    if (out.width != header.width || out.height != header.height)
      throw std::invalid_argument(what + ": decoded size differs from the png header");
    return out;
  }
  Image out;
  if (!decode_jpeg(bytes, &out))
    throw std::invalid_argument(what + ": not a readable image (a corrupt or CMYK jpeg)");
  if (out.width != header.width || out.height != header.height)  // never larger than checked
    throw std::invalid_argument(what + ": decoded size differs from the jpeg header");
  return out;
}

Image read_image_file(const std::string& path, long max_pixels) {
  std::string bytes = read_outside_file(path, kMaxImageFileBytes);
  try {
    return decode_image(bytes, path, max_pixels);
  } catch (const std::invalid_argument& e) {
    std::string m = e.what();
    throw InputError(SourceLocation{path, 0, 0}, m.substr(m.find(": ") + 2));
  }
}

std::string png_data_url(const Image& image) {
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
