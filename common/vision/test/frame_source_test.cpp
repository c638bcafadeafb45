#include "orcamesh/vision/frame_source.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "orcamesh/vision/tag_detector.hpp"
#include "orcamesh/vision/tag_render.hpp"

namespace orcamesh::vision {
namespace {

TEST(VideoFrameSource, GivenAColourVideoFileThenFramesComeBackGreyWithStampsFromTheFileAndTagsAreDetected) {
  // GIVEN an MJPG video (OpenCV's built-in codec) of 6 BGR frames at 30 fps showing a tag
  const std::string path =
      (std::filesystem::temp_directory_path() / ("orcamesh_frame_source_" + std::to_string(::getpid()) + ".avi"))
          .string();
  {
    cv::VideoWriter writer(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30.0, cv::Size(640, 360), true);
    ASSERT_TRUE(writer.isOpened()) << "no MJPG writer in this OpenCV build";
    for (int i = 0; i < 6; ++i) {
      cv::Mat grey(360, 640, CV_8UC1, cv::Scalar(120));
      const double x = 200.0 + 10.0 * i;
      render_tag(grey, "tag36h11", 9,
                 {Eigen::Vector2d(x, 100), Eigen::Vector2d(x + 90, 100), Eigen::Vector2d(x + 90, 190),
                  Eigen::Vector2d(x, 190)});
      cv::Mat bgr;
      cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
      writer.write(bgr);
    }
  }
  // WHEN it is read through the frame source
  VideoFrameSource source = VideoFrameSource::open_file(path, 100.0);
  TagDetectorParams p;
  p.camera = CameraModel::from_horizontal_fov(640, 360, 1.6);
  TagDetector detector(p);
  GreyFrame frame;
  int n = 0;
  double previous = -1.0;
  while (source.read(frame)) {
    // THEN every frame is grey, 640x360, stamped start + position in the file, with the tag
    EXPECT_EQ(frame.image.type(), CV_8UC1);
    EXPECT_EQ(frame.image.cols, 640);
    EXPECT_EQ(frame.image.rows, 360);
    EXPECT_GE(frame.stamp_s, 100.0);
    if (previous >= 0.0) {
      EXPECT_NEAR(frame.stamp_s - previous, 1.0 / 30.0, 2e-3);
    }
    previous = frame.stamp_s;
    const DetectionFrame f = detector.detect(frame.image, frame.stamp_s);
    ASSERT_EQ(f.detections.size(), 1u) << "frame " << n;
    EXPECT_EQ(f.detections[0].tag_id, 9);
    EXPECT_NEAR(f.detections[0].centre_px.x(), 245.0 + 10.0 * n, 1.0);
    ++n;
  }
  EXPECT_EQ(n, 6);
  std::filesystem::remove(path);
}

TEST(VideoFrameSource, GivenAMissingFileOrBadDeviceArgumentsThenOpeningThrows) {
  EXPECT_THROW(VideoFrameSource::open_file("/nonexistent/orcamesh.avi"), std::runtime_error);
  EXPECT_THROW(VideoFrameSource::open_device(-1, [] { return 0.0; }), std::invalid_argument);
  EXPECT_THROW(VideoFrameSource::open_device(0, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace orcamesh::vision
