#include "model/image_preprocess.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/input_error.h"

namespace socnav::model {
namespace {

// PIL's bicubic kernel (a = -0.5) and its fixed-point precision for 8-bit images.
double bicubic_filter(double x) {
  constexpr double a = -0.5;
  if (x < 0.0) x = -x;
  if (x < 1.0) return ((a + 2.0) * x - (a + 3.0)) * x * x + 1;
  if (x < 2.0) return (((x - 5) * x + 8) * x - 4) * a;
  return 0.0;
}
constexpr double kBicubicSupport = 2.0;
constexpr int kPrecisionBits = 32 - 8 - 2;

// One output sample's source window and fixed-point weights (PIL precompute_coeffs followed by
// normalize_coeffs_8bpc).
struct Taps {
  int first = 0;                // first source index
  std::vector<std::int32_t> w;  // one weight per source index from `first`
};

std::vector<Taps> precompute_taps(int in_size, int out_size) {
  const double scale = static_cast<double>(static_cast<float>(in_size) - 0.0f) / out_size;
  const double filterscale = std::max(scale, 1.0);
  const double support = kBicubicSupport * filterscale;
  std::vector<Taps> taps(out_size);
  for (int xx = 0; xx < out_size; ++xx) {
    const double center = 0.0 + (xx + 0.5) * scale;
    const double ss = 1.0 / filterscale;
    int xmin = static_cast<int>(center - support + 0.5);
    if (xmin < 0) xmin = 0;
    int xmax = static_cast<int>(center + support + 0.5);
    if (xmax > in_size) xmax = in_size;
    xmax -= xmin;
    std::vector<double> k(std::max(xmax, 0));
    double ww = 0.0;
    for (int x = 0; x < xmax; ++x) {
      k[x] = bicubic_filter((x + xmin - center + 0.5) * ss);
      ww += k[x];
    }
    Taps& t = taps[xx];
    t.first = xmin;
    t.w.resize(k.size());
    for (size_t x = 0; x < k.size(); ++x) {
      double v = ww != 0.0 ? k[x] / ww : k[x];
      t.w[x] = v < 0 ? static_cast<std::int32_t>(-0.5 + v * (1 << kPrecisionBits))
                     : static_cast<std::int32_t>(0.5 + v * (1 << kPrecisionBits));
    }
  }
  return taps;
}

std::uint8_t clip8(std::int32_t in) {
  std::int32_t v = in >> kPrecisionBits;  // arithmetic shift, as PIL's lookup table does
  return static_cast<std::uint8_t>(std::clamp(v, 0, 255));
}

Image resample_horizontal(const Image& in, int out_w) {
  const auto taps = precompute_taps(in.width, out_w);
  Image out;
  out.width = out_w;
  out.height = in.height;
  out.rgb.resize(static_cast<size_t>(out_w) * in.height * 3);
  for (int y = 0; y < in.height; ++y) {
    const std::uint8_t* row = &in.rgb[static_cast<size_t>(y) * in.width * 3];
    std::uint8_t* dst = &out.rgb[static_cast<size_t>(y) * out_w * 3];
    for (int xx = 0; xx < out_w; ++xx) {
      const Taps& t = taps[xx];
      const std::uint8_t* src = row + static_cast<size_t>(t.first) * 3;
      std::int32_t s0 = 1 << (kPrecisionBits - 1), s1 = s0, s2 = s0;
      for (size_t x = 0; x < t.w.size(); ++x, src += 3) {
        s0 += src[0] * t.w[x];
        s1 += src[1] * t.w[x];
        s2 += src[2] * t.w[x];
      }
      dst[xx * 3] = clip8(s0), dst[xx * 3 + 1] = clip8(s1), dst[xx * 3 + 2] = clip8(s2);
    }
  }
  return out;
}

Image resample_vertical(const Image& in, int out_h) {
  const auto taps = precompute_taps(in.height, out_h);
  Image out;
  out.width = in.width;
  out.height = out_h;
  out.rgb.resize(static_cast<size_t>(in.width) * out_h * 3);
  const size_t stride = static_cast<size_t>(in.width) * 3;
  std::vector<std::int32_t> acc(stride);
  for (int yy = 0; yy < out_h; ++yy) {
    const Taps& t = taps[yy];
    std::fill(acc.begin(), acc.end(), 1 << (kPrecisionBits - 1));
    // Row by row, so the inner loop runs over contiguous bytes (same sums, same order per pixel).
    for (size_t y = 0; y < t.w.size(); ++y) {
      const std::uint8_t* src = &in.rgb[(t.first + y) * stride];
      const std::int32_t w = t.w[y];
      for (size_t i = 0; i < stride; ++i) acc[i] += src[i] * w;
    }
    std::uint8_t* dst = &out.rgb[yy * stride];
    for (size_t i = 0; i < stride; ++i) dst[i] = clip8(acc[i]);
  }
  return out;
}

void check_image(const Image& image) {
  if (image.width <= 0 || image.height <= 0 || image.empty())
    throw InputError({}, "image: empty (" + std::to_string(image.width) + "x" +
                             std::to_string(image.height) + ")");
  if (image.rgb.size() != static_cast<size_t>(image.width) * image.height * 3)
    throw InputError({}, "image: buffer holds " + std::to_string(image.rgb.size()) +
                             " bytes, expected width x height x 3 = " +
                             std::to_string(static_cast<size_t>(image.width) * image.height * 3));
}

}  // namespace

Image resize_bicubic(const Image& image, int width, int height) {
  if (image.empty() || width <= 0 || height <= 0)
    throw std::invalid_argument("resize_bicubic: empty image or non-positive size");
  // PIL: the horizontal pass first, then the vertical one; each only when the size changes.
  if (width == image.width && height == image.height) return image;
  if (width == image.width) return resample_vertical(image, height);
  Image out = resample_horizontal(image, width);
  return height == image.height ? out : resample_vertical(out, height);
}

Image center_crop(const Image& image, int width, int height) {
  Image out;
  out.width = width;
  out.height = height;
  out.rgb.assign(static_cast<size_t>(width) * height * 3, 0);
  // Offsets of the crop in the source (negative: the source sits inside a black border).
  const int top =
      (image.height - height) >= 0 ? (image.height - height) / 2 : -((height - image.height) / 2);
  const int left =
      (image.width - width) >= 0 ? (image.width - width) / 2 : -((width - image.width) / 2);
  for (int y = 0; y < height; ++y) {
    int sy = y + top;
    if (sy < 0 || sy >= image.height) continue;
    for (int x = 0; x < width; ++x) {
      int sx = x + left;
      if (sx < 0 || sx >= image.width) continue;
      std::copy_n(image.pixel(sx, sy), 3, &out.rgb[(static_cast<size_t>(y) * width + x) * 3]);
    }
  }
  return out;
}

Image pad_to_square(const Image& image, std::array<std::uint8_t, 3> fill) {
  if (image.width == image.height) return image;
  const int side = std::max(image.width, image.height);
  Image out;
  out.width = out.height = side;
  out.rgb.resize(static_cast<size_t>(side) * side * 3);
  for (size_t i = 0; i < out.rgb.size(); i += 3) std::copy(fill.begin(), fill.end(), &out.rgb[i]);
  const int x0 = (side - image.width) / 2, y0 = (side - image.height) / 2;
  for (int y = 0; y < image.height; ++y)
    std::copy_n(image.pixel(0, y), static_cast<size_t>(image.width) * 3,
                &out.rgb[(static_cast<size_t>(y + y0) * side + x0) * 3]);
  return out;
}

std::vector<float> preprocess_image(const Image& input, const ImageProcessorConfig& cfg) {
  check_image(input);
  Image image = input;
  if (cfg.pad_to_square) {
    std::array<std::uint8_t, 3> fill{};
    for (int c = 0; c < 3; ++c)
      fill[c] = static_cast<std::uint8_t>(static_cast<int>(cfg.mean[c] * 255));
    image = pad_to_square(image, fill);
  }
  if (cfg.resize == ImageProcessorConfig::Resize::kExact) {
    image = resize_bicubic(image, cfg.width, cfg.height);
  } else {
    // HF get_resize_output_image_size(default_to_square=False): the short side becomes
    // shortest_edge, the long side int(shortest_edge * long / short).
    const bool portrait = image.width <= image.height;
    const int short_side = portrait ? image.width : image.height;
    const int long_side = portrait ? image.height : image.width;
    const int new_long =
        static_cast<int>(static_cast<double>(cfg.shortest_edge) * long_side / short_side);
    image = portrait ? resize_bicubic(image, cfg.shortest_edge, new_long)
                     : resize_bicubic(image, new_long, cfg.shortest_edge);
  }
  if (cfg.center_crop) image = center_crop(image, cfg.crop_width, cfg.crop_height);

  const size_t plane = static_cast<size_t>(image.width) * image.height;
  std::vector<float> out(plane * 3);
  for (int c = 0; c < 3; ++c) {
    const float mean = cfg.mean[c], std = cfg.std[c];
    float* dst = &out[c * plane];
    for (size_t i = 0; i < plane; ++i) {
      // HF rescale multiplies in float64 and stores float32; normalise runs in float32.
      const float x =
          static_cast<float>(static_cast<double>(image.rgb[i * 3 + c]) * cfg.rescale_factor);
      dst[i] = (x - mean) / std;
    }
  }
  return out;
}

}  // namespace socnav::model
