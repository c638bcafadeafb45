#include "orcamesh/vision/frame_source.hpp"

#include <filesystem>
#include <stdexcept>
#include <utility>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace orcamesh::vision {

struct VideoFrameSource::Impl {
  cv::VideoCapture capture;
  bool is_file = false;
  double file_start_stamp_s = 0.0;
  Clock clock;
  cv::Mat raw;
};

VideoFrameSource::VideoFrameSource(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
VideoFrameSource::~VideoFrameSource() = default;
VideoFrameSource::VideoFrameSource(VideoFrameSource&&) noexcept = default;
VideoFrameSource& VideoFrameSource::operator=(VideoFrameSource&&) noexcept = default;

VideoFrameSource VideoFrameSource::open_device(int index, Clock clock, int width_px, int height_px) {
  if (index < 0) throw std::invalid_argument("VideoFrameSource: device index must be >= 0");
  if (!clock) throw std::invalid_argument("VideoFrameSource: a clock is required for a device");
  auto impl = std::make_unique<Impl>();
  if (!impl->capture.open(index)) {
    throw std::runtime_error("VideoFrameSource: cannot open camera device " + std::to_string(index));
  }
  if (width_px > 0) impl->capture.set(cv::CAP_PROP_FRAME_WIDTH, width_px);
  if (height_px > 0) impl->capture.set(cv::CAP_PROP_FRAME_HEIGHT, height_px);
  impl->clock = std::move(clock);
  return VideoFrameSource(std::move(impl));
}

VideoFrameSource VideoFrameSource::open_file(const std::string& path, double file_start_stamp_s) {
  auto impl = std::make_unique<Impl>();
  // A plain path that does not exist is refused before any backend is asked (GStreamer's
  // plugin scan, tried last by CAP_ANY, leaks memory that LeakSanitizer reports).
  if (path.find("://") == std::string::npos && !std::filesystem::exists(path)) {
    throw std::runtime_error("VideoFrameSource: no such video file '" + path + "'");
  }
  // FFmpeg first (files), then whatever backend OpenCV finds.
  if (!impl->capture.open(path, cv::CAP_FFMPEG) && !impl->capture.open(path, cv::CAP_ANY)) {
    throw std::runtime_error("VideoFrameSource: cannot open video '" + path + "'");
  }
  impl->is_file = true;
  impl->file_start_stamp_s = file_start_stamp_s;
  return VideoFrameSource(std::move(impl));
}

bool VideoFrameSource::read(GreyFrame& frame) {
  if (!impl_->capture.grab()) return false;
  const double stamp_s = impl_->is_file
                             ? impl_->file_start_stamp_s + impl_->capture.get(cv::CAP_PROP_POS_MSEC) / 1000.0
                             : impl_->clock();
  if (!impl_->capture.retrieve(impl_->raw) || impl_->raw.empty()) return false;
  switch (impl_->raw.channels()) {
    case 1: impl_->raw.copyTo(frame.image); break;
    case 3: cv::cvtColor(impl_->raw, frame.image, cv::COLOR_BGR2GRAY); break;
    case 4: cv::cvtColor(impl_->raw, frame.image, cv::COLOR_BGRA2GRAY); break;
    default: return false;
  }
  if (frame.image.depth() != CV_8U) frame.image.convertTo(frame.image, CV_8U);
  frame.stamp_s = stamp_s;
  return true;
}

int VideoFrameSource::width_px() const { return static_cast<int>(impl_->capture.get(cv::CAP_PROP_FRAME_WIDTH)); }
int VideoFrameSource::height_px() const { return static_cast<int>(impl_->capture.get(cv::CAP_PROP_FRAME_HEIGHT)); }

}  // namespace orcamesh::vision
