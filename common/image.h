#pragma once
// An 8-bit RGB image, rows top to bottom, (height x width x 3) bytes. The renderer produces it;
// policies and the model consume it.
#include <cstdint>
#include <vector>

namespace socnav {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // (height * width * 3)
  bool empty() const { return rgb.empty(); }
  const std::uint8_t* pixel(int x, int y) const { return &rgb[(static_cast<size_t>(y) * width + x) * 3]; }
};

}  // namespace socnav
