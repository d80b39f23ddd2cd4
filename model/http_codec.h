#pragma once
// Encodings for frames that cross HTTP (and the CLI): base64, PNG, and image decoding (PNG and
// JPEG, size-checked from the header, then libpng or libjpeg). Torch-free and OpenCV-free.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/image.h"

namespace socnav::model {

std::string base64_encode(const std::string& bytes);
// Standard alphabet, '=' padding optional, whitespace ignored; throws std::invalid_argument on
// any other character.
std::string base64_decode(const std::string& text);

// Lossless PNG of an RGB frame. Throws std::invalid_argument for an empty or inconsistent image.
std::string encode_png(const Image& image);
inline constexpr long kMaxImagePixels = 4096L * 4096L;
inline constexpr size_t kMaxImageFileBytes = 64u << 20;
// Text of all questions of one request together (`socnav serve`, `socnav ask`).
inline constexpr size_t kMaxPromptBytes = 32u << 10;

// Format and size read from the header alone (PNG IHDR, JPEG SOFn), so that a small file that
// claims 20000x20000 is refused before anything is decoded or allocated.
struct ImageHeader {
  std::string format;  // "png" or "jpeg"
  int width = 0;       // pixels
  int height = 0;
};
// Throws std::invalid_argument naming `what` for bytes that are not a PNG or JPEG, or whose
// header is truncated or malformed.
ImageHeader read_image_header(const std::string& bytes, const std::string& what = "image");

// PNG or JPEG to RGB: the header is read and width x height checked against max_pixels first,
// then libpng or libjpeg decodes (a JPEG's EXIF orientation is not applied). Throws std::invalid_argument naming `what` when the bytes are not such an
// image, are too large or do not decode. The one image path of `socnav serve` and `socnav ask`.
Image decode_image(const std::string& bytes, const std::string& what = "image",
                        long max_pixels = kMaxImagePixels);
// Reads (a regular file of at most kMaxImageFileBytes) and decodes an image file; InputError
// naming the file on failure.
Image read_image_file(const std::string& path, long max_pixels = kMaxImagePixels);

// "data:image/png;base64,...." <-> bytes. parse throws std::invalid_argument for anything but a
// base64 data URL.
std::string png_data_url(const Image& image);
std::string data_url_bytes(const std::string& url);

}  // namespace socnav::model
