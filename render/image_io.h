#pragma once
// Writing frames: PNG (colour, 16-bit depth in mm, 16-bit instance ids), side-by-side
// composites, and MP4 video through OpenCV's VideoWriter.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/image.h"

namespace socnav::render {

// Each throws InputError naming the path when the file cannot be written.
void write_png(const std::string& path, const Image& image);
// Depth (H x W, m) as 16-bit PNG in millimetres; 0 where there is nothing (+inf) or beyond
// 65.535 m.
void write_depth_png(const std::string& path, const std::vector<float>& depth, int width,
                     int height);
// Instance ids (H x W) as a 16-bit single-channel PNG, values unchanged.
void write_ids_png(const std::string& path, const std::vector<std::uint16_t>& ids, int width,
                   int height);
// Reads a PNG back as RGB (tests, tools); throws InputError when it cannot.
Image read_png(const std::string& path);
// Reads a 16-bit single-channel PNG (depth in mm, ids) unchanged: (height x width) values.
std::vector<std::uint16_t> read_png16(const std::string& path, int& width, int& height);

// Frames of a video file (tests, tools): how many there are, and frame `index` as RGB.
// Throw InputError when the file cannot be read.
long count_video_frames(const std::string& path);
Image read_video_frame(const std::string& path, long index);

// `left` and `right` next to each other, vertically centred on a dark background.
Image side_by_side(const Image& left, const Image& right);

// An MP4 file (codec mp4v). Every frame must have the size of the first one.
class VideoWriter {
 public:
  VideoWriter(const std::string& path, double fps);
  ~VideoWriter();
  void add(const Image& frame);
  long frames() const { return frames_; }
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
  double fps_;
  long frames_ = 0;
};

}  // namespace socnav::render
