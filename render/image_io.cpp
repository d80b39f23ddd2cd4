#include "render/image_io.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "common/input_error.h"
#include "common/outside_file.h"

namespace socnav::render {
namespace {

cv::Mat to_bgr(const Image& image) {
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

Image from_bgr(const cv::Mat& bgr) {
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  Image image;
  image.width = rgb.cols;
  image.height = rgb.rows;
  image.rgb.assign(rgb.data, rgb.data + rgb.total() * 3);
  return image;
}

void write(const std::string& path, const cv::Mat& mat) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, mat);
  } catch (const cv::Exception& e) {
    throw InputError({path}, std::string("cannot write image: ") + e.what());
  }
  if (!ok) throw InputError({path}, "cannot write image (does the folder exist?)");
}

}  // namespace

void write_png(const std::string& path, const Image& image) {
  if (image.empty()) throw InputError({path}, "no image to write");
  write(path, to_bgr(image));
}

void write_depth_png(const std::string& path, const std::vector<float>& depth, int width,
                     int height) {
  cv::Mat mm(height, width, CV_16UC1);
  for (int y = 0; y < height; ++y) {
    auto* row = mm.ptr<std::uint16_t>(y);
    for (int x = 0; x < width; ++x) {
      float d = depth[static_cast<size_t>(y) * width + x];
      row[x] = std::isfinite(d) && d * 1000.0f < 65535.5f
                   ? static_cast<std::uint16_t>(std::lround(d * 1000.0f))
                   : 0;
    }
  }
  write(path, mm);
}

void write_ids_png(const std::string& path, const std::vector<std::uint16_t>& ids, int width,
                   int height) {
  cv::Mat mat(height, width, CV_16UC1, const_cast<std::uint16_t*>(ids.data()));
  write(path, mat);
}

// The one reader for outside files (regular files only, size-capped), then decode from memory.
static cv::Mat decode_file(const std::string& path, int flags) {
  const std::string bytes = read_outside_file(path);
  const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8UC1,
                    const_cast<char*>(bytes.data()));
  return bytes.empty() ? cv::Mat() : cv::imdecode(raw, flags);
}

Image read_png(const std::string& path) {
  cv::Mat bgr = decode_file(path, cv::IMREAD_COLOR);
  if (bgr.empty()) throw InputError({path}, "cannot read image");
  return from_bgr(bgr);
}

std::vector<std::uint16_t> read_png16(const std::string& path, int& width, int& height) {
  cv::Mat mat = decode_file(path, cv::IMREAD_UNCHANGED);
  if (mat.empty()) throw InputError({path}, "cannot read image");
  if (mat.type() != CV_16UC1) throw InputError({path}, "expected a 16-bit single-channel PNG");
  width = mat.cols;
  height = mat.rows;
  std::vector<std::uint16_t> out(static_cast<size_t>(width) * height);
  for (int y = 0; y < height; ++y)
    std::memcpy(&out[static_cast<size_t>(y) * width], mat.ptr<std::uint16_t>(y),
                static_cast<size_t>(width) * sizeof(std::uint16_t));
  return out;
}

namespace {

cv::VideoCapture open_video(const std::string& path) {
  // Regular files only: FFmpeg would block on a FIFO. (Not read into memory: videos are large.)
  std::error_code ec;
  const auto type = std::filesystem::status(path, ec).type();
  if (type == std::filesystem::file_type::not_found) throw InputError({path}, "no such file");
  if (ec) throw InputError({path}, "cannot open: " + ec.message());
  if (type != std::filesystem::file_type::regular)
    throw InputError({path}, "is not a regular file (a folder, FIFO, socket or device?)");
  cv::VideoCapture capture(path, cv::CAP_FFMPEG);
  if (!capture.isOpened()) throw InputError({path}, "cannot read video");
  return capture;
}

}  // namespace

long count_video_frames(const std::string& path) {
  cv::VideoCapture capture = open_video(path);
  long n = 0;
  cv::Mat frame;
  while (capture.read(frame)) ++n;
  return n;
}

Image read_video_frame(const std::string& path, long index) {
  cv::VideoCapture capture = open_video(path);
  cv::Mat frame;
  for (long i = 0; i <= index; ++i)
    if (!capture.read(frame)) throw InputError({path}, "video has no frame " + std::to_string(index));
  return from_bgr(frame);
}

Image side_by_side(const Image& left, const Image& right) {
  Image out;
  out.width = left.width + right.width;
  out.height = std::max(left.height, right.height);
  out.rgb.assign(static_cast<size_t>(out.width) * out.height * 3, 24);
  auto paste = [&](const Image& img, int x0) {
    const int y0 = (out.height - img.height) / 2;
    for (int y = 0; y < img.height; ++y)
      std::memcpy(&out.rgb[(static_cast<size_t>(y0 + y) * out.width + x0) * 3],
                  &img.rgb[static_cast<size_t>(y) * img.width * 3], static_cast<size_t>(img.width) * 3);
  };
  paste(left, 0);
  paste(right, left.width);
  return out;
}

struct VideoWriter::Impl {
  cv::VideoWriter writer;
  int width = 0, height = 0;
};

VideoWriter::VideoWriter(const std::string& path, double fps)
    : impl_(std::make_unique<Impl>()), path_(path), fps_(fps) {}

VideoWriter::~VideoWriter() {
  try {
    close();
  } catch (...) {
  }
}

void VideoWriter::add(const Image& frame) {
  if (!impl_->writer.isOpened()) {
    impl_->width = frame.width;
    impl_->height = frame.height;
    impl_->writer.open(path_, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps_,
                       cv::Size(frame.width, frame.height));
    if (!impl_->writer.isOpened())
      throw InputError({path_}, "cannot open video for writing (OpenCV without FFmpeg?)");
  }
  if (frame.width != impl_->width || frame.height != impl_->height)
    throw std::invalid_argument("video frames must all have the same size");
  impl_->writer.write(to_bgr(frame));
  ++frames_;
}

void VideoWriter::close() {
  if (impl_ && impl_->writer.isOpened()) impl_->writer.release();
}

}  // namespace socnav::render
