#include "orcamesh/wire/image.hpp"

#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

#include "orcamesh/wire/time.hpp"

namespace orcamesh::wire {

int bytes_per_pixel(std::string_view encoding) {
  if (encoding == "mono8") return 1;
  if (encoding == "mono16") return 2;
  if (encoding == "rgb8" || encoding == "bgr8") return 3;
  if (encoding == "rgba8" || encoding == "bgra8") return 4;
  return 0;
}

Rejection check_image_layout(const sensor_msgs::msg::Image& m, const ImageBounds& bounds) {
  if (m.width() < 1 || m.height() < 1 || m.width() > bounds.max_width_px || m.height() > bounds.max_height_px) {
    return "image size " + std::to_string(m.width()) + "x" + std::to_string(m.height()) + " outside [1, " +
           std::to_string(bounds.max_width_px) + "] x [1, " + std::to_string(bounds.max_height_px) + "]";
  }
  const int bpp = bytes_per_pixel(m.encoding());
  if (bpp == 0) return "unknown encoding '" + m.encoding().substr(0, 32) + "'";
  if (m.is_bigendian() > 1) return "is_bigendian " + std::to_string(m.is_bigendian()) + " not 0 or 1";
  const std::uint64_t row_bytes = static_cast<std::uint64_t>(m.width()) * static_cast<std::uint64_t>(bpp);
  if (m.step() < row_bytes) {
    return "step " + std::to_string(m.step()) + " < width * bytes per pixel = " + std::to_string(row_bytes);
  }
  const std::uint32_t channel_bytes = m.encoding() == "mono16" ? 2u : 1u;
  if (m.step() % channel_bytes != 0) {
    return "step " + std::to_string(m.step()) + " not a multiple of the " + std::to_string(channel_bytes) +
           "-byte channel of " + m.encoding();
  }
  const std::uint64_t expected = static_cast<std::uint64_t>(m.step()) * m.height();
  if (expected > bounds.max_bytes) {
    return "image of " + std::to_string(expected) + " bytes above the bound of " + std::to_string(bounds.max_bytes);
  }
  if (m.data().size() != expected) {
    return "data size " + std::to_string(m.data().size()) + " != step * height = " + std::to_string(expected);
  }
  return std::nullopt;
}

void encode_image(const cv::Mat& grey, double stamp_s, std::string_view drone, sensor_msgs::msg::Image& out) {
  if (grey.empty() || grey.type() != CV_8UC1) {
    throw std::invalid_argument("encode_image: expected a non-empty CV_8UC1 image");
  }
  out.header().stamp(from_seconds(stamp_s));
  out.header().frame_id(camera_frame(drone));
  out.height(static_cast<std::uint32_t>(grey.rows));
  out.width(static_cast<std::uint32_t>(grey.cols));
  out.encoding("mono8");
  out.is_bigendian(0);
  out.step(static_cast<std::uint32_t>(grey.cols));
  const auto cols = static_cast<std::size_t>(grey.cols);
  if (grey.isContinuous()) {
    out.data().assign(grey.datastart, grey.datastart + cols * static_cast<std::size_t>(grey.rows));
    return;
  }
  out.data().resize(cols * static_cast<std::size_t>(grey.rows));
  for (int r = 0; r < grey.rows; ++r) std::memcpy(out.data().data() + cols * static_cast<std::size_t>(r), grey.ptr(r), cols);
}

sensor_msgs::msg::Image encode_image(const cv::Mat& grey, double stamp_s, std::string_view drone) {
  sensor_msgs::msg::Image out;
  encode_image(grey, stamp_s, drone, out);
  return out;
}

Decoded<cv::Mat> decode_grey(const sensor_msgs::msg::Image& m, cv::Mat& storage, const ImageBounds& bounds) {
  try {
    if (auto r = check_image_layout(m, bounds)) return Decoded<cv::Mat>::refused(*r);
    const int w = static_cast<int>(m.width()), h = static_cast<int>(m.height());
    const std::size_t step = m.step();
    // cv::Mat has no const view; the data is only read (see the header).
    auto* data = const_cast<std::uint8_t*>(m.data().data());
    const std::string& enc = m.encoding();
    if (enc == "mono8") return Decoded<cv::Mat>::ok(cv::Mat(h, w, CV_8UC1, data, step));
    if (enc == "mono16") {
      // Byte by byte, so the host's byte order never matters: big-endian has the high byte first.
      const bool big = m.is_bigendian() == 1;
      storage.create(h, w, CV_8UC1);
      for (int r = 0; r < h; ++r) {
        const std::uint8_t* in = data + static_cast<std::size_t>(r) * step;
        std::uint8_t* out = storage.ptr<std::uint8_t>(r);
        for (int c = 0; c < w; ++c, in += 2) {
          const unsigned v = big ? (unsigned{in[0]} << 8) | in[1] : (unsigned{in[1]} << 8) | in[0];
          out[c] = cv::saturate_cast<std::uint8_t>(v * (1.0 / 256.0));
        }
      }
      return Decoded<cv::Mat>::ok(storage);
    }
    int code = 0, type = 0;
    if (enc == "bgr8") code = cv::COLOR_BGR2GRAY, type = CV_8UC3;
    else if (enc == "rgb8") code = cv::COLOR_RGB2GRAY, type = CV_8UC3;
    else if (enc == "bgra8") code = cv::COLOR_BGRA2GRAY, type = CV_8UC4;
    else code = cv::COLOR_RGBA2GRAY, type = CV_8UC4;  // rgba8: the last one check_image_layout allows
    cv::cvtColor(cv::Mat(h, w, type, data, step), storage, code);
    return Decoded<cv::Mat>::ok(storage);
  } catch (const cv::Exception& e) {
    return Decoded<cv::Mat>::refused(std::string("OpenCV could not convert the image: ") + e.what());
  } catch (const std::exception& e) {
    return Decoded<cv::Mat>::refused(std::string("image not decoded: ") + e.what());
  }
}

}  // namespace orcamesh::wire
