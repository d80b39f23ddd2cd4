// PNG frames: round trip, deterministic bytes, and every kind of broken file gives InputError.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "model/train/png_image.h"
#include "common/input_error.h"

namespace socnav::model::train {
namespace {

Image gradient(int w, int h) {
  Image im;
  im.width = w;
  im.height = h;
  im.rgb.resize(static_cast<size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      unsigned char* p = &im.rgb[(static_cast<size_t>(y) * w + x) * 3];
      p[0] = static_cast<unsigned char>(x * 7);
      p[1] = static_cast<unsigned char>(y * 5);
      p[2] = static_cast<unsigned char>((x ^ y) * 3);
    }
  return im;
}

TEST(Png, RoundTripAndDeterministicBytes) {
  Image im = gradient(37, 21);
  auto bytes = encode_png(im);
  EXPECT_EQ(bytes, encode_png(im));
  Image back = decode_png(bytes, "mem.png");
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 21);
  EXPECT_EQ(back.rgb, im.rgb);
  const std::string path = ::testing::TempDir() + "/socnav_png_test.png";
  write_png(path, im);
  EXPECT_EQ(read_png(path).rgb, im.rgb);
  std::filesystem::remove(path);
}

TEST(Png, BrokenInputIsAnInputError) {
  auto bytes = encode_png(gradient(16, 16));
  EXPECT_THROW(decode_png({}, "empty.png"), InputError);
  EXPECT_THROW(decode_png({'G', 'I', 'F', '8', '9', 'a', 0, 0, 0}, "gif.png"), InputError);
  std::vector<unsigned char> truncated(bytes.begin(), bytes.begin() + bytes.size() / 2);
  EXPECT_THROW(decode_png(truncated, "half.png"), InputError);
  std::vector<unsigned char> corrupt = bytes;
  for (size_t i = 40; i < corrupt.size() - 20; ++i) corrupt[i] ^= 0x5a;  // scrambled IDAT + CRCs
  EXPECT_THROW(decode_png(corrupt, "corrupt.png"), InputError);
  try {
    read_png("/nonexistent/socnav/frame.png");
    FAIL() << "no error for a missing file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/socnav/frame.png"), std::string::npos);
  }
}

}  // namespace
}  // namespace socnav::model::train
