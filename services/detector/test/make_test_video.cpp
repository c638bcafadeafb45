// Writes the detector's test video: N frames of 640x360 at 30 fps (MJPG, OpenCV's built-in
// codec); even frames show tag36h11 id 4 (drone2's front tag) with a 60 px edge, odd frames
// are empty, so the detector must publish both kinds.
#include <cstdio>
#include <string>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "orcamesh/vision/tag_render.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: make_test_video OUT.avi FRAMES\n");
    return 2;
  }
  const int frames = std::stoi(argv[2]);
  cv::VideoWriter writer(argv[1], cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 30.0, cv::Size(640, 360), true);
  if (!writer.isOpened()) {
    std::fprintf(stderr, "make_test_video: cannot write %s\n", argv[1]);
    return 1;
  }
  for (int i = 0; i < frames; ++i) {
    cv::Mat grey(360, 640, CV_8UC1, cv::Scalar(128));
    if (i % 2 == 0) {
      orcamesh::vision::render_tag(grey, "tag36h11", 4,
                                   {Eigen::Vector2d(290, 150), Eigen::Vector2d(350, 150), Eigen::Vector2d(350, 210),
                                    Eigen::Vector2d(290, 210)});
    }
    cv::Mat bgr;
    cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
    writer.write(bgr);
  }
  return 0;
}
