#pragma once
// PNG files <-> Image (8-bit RGB), through libpng. The dataset exporter writes the frames
// with it and the trainer and evaluator read them back, as the Python trainer reads the same
// files. Reading accepts any PNG libpng decodes (grey, palette, alpha, 16-bit are converted to
// 8-bit RGB); broken or truncated files throw InputError naming the file. Torch-free.
#include <string>
#include <vector>

#include "common/image.h"

namespace socnav::model::train {

Image read_png(const std::string& path);
// Decodes PNG bytes; `name_for_errors` stands in for the file name in messages.
Image decode_png(const std::vector<unsigned char>& bytes, const std::string& name_for_errors);
// Encodes with fixed zlib settings, so the same pixels give the same bytes.
std::vector<unsigned char> encode_png(const Image& image);
// Writes atomically (temporary file + rename).
void write_png(const std::string& path, const Image& image);

}  // namespace socnav::model::train
