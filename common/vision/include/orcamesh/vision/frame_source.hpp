#pragma once
// Grey frames from a real camera or a video file through OpenCV's VideoCapture, so the
// detector runs without the simulator.
//
// Stamps: for a video file, the frame's position in the file (CAP_PROP_POS_MSEC / 1000) plus
// `file_start_stamp_s`; for a device, the value of the clock passed in (the caller's choice;
// the detector service passes its mesh clock), read right after the grab.

#include <functional>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace orcamesh::vision {

struct GreyFrame {
  cv::Mat image;  ///< CV_8UC1, owned by the frame
  double stamp_s = 0.0;
};

class VideoFrameSource {
 public:
  using Clock = std::function<double()>;

  /// Opens camera device `index` (>= 0). Throws std::runtime_error when it cannot be opened.
  static VideoFrameSource open_device(int index, Clock clock, int width_px = 0, int height_px = 0);
  /// Opens a video file (or any URL OpenCV understands). Throws std::runtime_error on failure.
  static VideoFrameSource open_file(const std::string& path, double file_start_stamp_s = 0.0);

  ~VideoFrameSource();
  VideoFrameSource(VideoFrameSource&&) noexcept;
  VideoFrameSource& operator=(VideoFrameSource&&) noexcept;

  /// Next frame converted to grey (BGR/BGRA/grey inputs); false at the end of a file or when the
  /// device stops delivering.
  bool read(GreyFrame& frame);

  int width_px() const;
  int height_px() const;

 private:
  struct Impl;
  explicit VideoFrameSource(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace orcamesh::vision
