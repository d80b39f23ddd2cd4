#pragma once
// Image preprocessing exactly as the Hugging Face processors do it, so pixel values match the
// Python pipeline bit for bit: PIL's bicubic resampling (8-bit, fixed-point, separable,
// antialiased when shrinking), HF's shortest-edge rule and centre crop, TinyLLaVA's optional
// pad-to-square, then rescale (in float64, stored as float32) and normalise (float32). Torch-free.
#include <array>
#include <cstdint>
#include <vector>

#include "model/config.h"
#include "common/image.h"

namespace socnav::model {

// PIL Image.resize(size, Image.BICUBIC) on an RGB image. Throws std::invalid_argument on an
// empty input or a non-positive size.
Image resize_bicubic(const Image& image, int width, int height);
// HF center_crop: top = (H - h) / 2, left = (W - w) / 2; pads with black when the crop is larger.
Image center_crop(const Image& image, int width, int height);
// TinyLLaVA expand2square: paste centred on a square of `fill`.
Image pad_to_square(const Image& image, std::array<std::uint8_t, 3> fill);

// Pixel values (3 x out_height x out_width floats, channel-major RGB) for one image.
// Throws InputError when the image is empty or its buffer size does not match width x height.
std::vector<float> preprocess_image(const Image& image, const ImageProcessorConfig& config);

}  // namespace socnav::model
