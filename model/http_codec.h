#pragma once
// Encodings for frames that cross HTTP (and the CLI): base64, PNG, and image decoding through
// OpenCV's codecs (PNG, JPEG, BMP...). Torch-free.
#include <cstdint>
#include <string>

#include "sim/core/image.h"

namespace socnav::model {

std::string base64_encode(const std::string& bytes);
// Standard alphabet, '=' padding optional, whitespace ignored; throws std::invalid_argument on
// any other character.
std::string base64_decode(const std::string& text);

// Lossless PNG of an RGB frame. Throws std::invalid_argument for an empty or inconsistent image.
std::string encode_png(const sim::Image& image);
// Any format OpenCV reads, to RGB. Throws std::invalid_argument naming `what` when the bytes are
// not an image or exceed max_pixels.
sim::Image decode_image(const std::string& bytes, const std::string& what = "image",
                        long max_pixels = 4096L * 4096L);
// Reads and decodes an image file; InputError naming the file on failure.
sim::Image read_image_file(const std::string& path);

// "data:image/png;base64,...." <-> bytes. parse throws std::invalid_argument for anything but a
// base64 data URL.
std::string png_data_url(const sim::Image& image);
std::string data_url_bytes(const std::string& url);

}  // namespace socnav::model
