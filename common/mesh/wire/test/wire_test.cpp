// orcamesh::wire: every on-board message's encode and decode, side by side. GIVEN a core value,
// WHEN it is encoded and decoded, THEN the same value comes back (decode(encode(x)) == x, stamps
// to the nanosecond, rotations to rounding); malformed, non-finite and oversized samples are
// refused by the mesh's validator and by the decoders, and nothing here throws on a receive
// path. No DDS traffic.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "orcamesh/avoidance/gaze.hpp"
#include "orcamesh/mesh/validate.hpp"
#include "orcamesh/wire/wire.hpp"
#include "sample_messages.hpp"

namespace wire = orcamesh::wire;
namespace mesh = orcamesh::mesh;
namespace vision = orcamesh::vision;
namespace est = orcamesh::estimation;
namespace av = orcamesh::avoidance;
using orcamesh::geometry::Quat;
using orcamesh::geometry::Vec3;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();
const mesh::ValidationContext kCtx{"drone1"};
// A wall-clock stamp (2023-11): a double holds 0.24 us here, so stamps compare within 1 us.
constexpr double kStamp_s = 1700000000.25;
constexpr double kStampTol_s = 1e-6;

void expect_near(const Vec3& a, const Vec3& b, double tol = 1e-12) {
  EXPECT_NEAR((a - b).norm(), 0.0, tol) << "a = " << a.transpose() << ", b = " << b.transpose();
}

// ---- time ------------------------------------------------------------------------------------
builtin_interfaces::msg::Time stamp(std::int32_t sec, std::uint32_t ns) {
  builtin_interfaces::msg::Time t;
  t.sec(sec);
  t.nanosec(ns);
  return t;
}

TEST(WireTime, SecondsRoundTripToTheNanosecondFromZeroToTheLastSecond) {
  for (const double t : {0.0, 1e-9, 12.25, 3.9999999999, 1000.123456789, 2147483647.5}) {
    const auto m = wire::from_seconds(t);
    EXPECT_LT(m.nanosec(), 1000000000u);
    EXPECT_NEAR(wire::to_seconds(m), t, 1e-9 + std::abs(t) * 1e-15) << t;
  }
  // At wall-clock seconds a double holds 0.24 us: the Time is back within 0.12 us, and
  // to_seconds of it is the same double again.
  const auto wall = stamp(1700000000, 123456789);
  const double d = wire::to_seconds(wall);
  const auto back = wire::from_seconds(d);
  EXPECT_EQ(back.sec(), wall.sec());
  EXPECT_NEAR(static_cast<double>(back.nanosec()), 123456789.0, 120.0);
  EXPECT_EQ(wire::to_seconds(back), d);
}

TEST(WireTime, LargestStamp_ConvertsWithoutOverflowAndIsRefusedBackWithoutThrowing) {
  const auto top = stamp(std::numeric_limits<std::int32_t>::max(), 999999999u);
  double s = 0.0;
  EXPECT_NO_THROW(s = wire::to_seconds(top));
  EXPECT_EQ(s, 2147483648.0);  // the nearest double
  EXPECT_EQ(wire::check_stamp(top), std::nullopt);  // a valid stamp
  EXPECT_FALSE(wire::try_from_seconds(s).has_value());
  EXPECT_THROW(wire::from_seconds(s), std::invalid_argument);
  const auto last = wire::from_seconds(2147483647.0);
  EXPECT_EQ(last.sec(), std::numeric_limits<std::int32_t>::max());
}

TEST(WireTime, NonFiniteNegativeOrHugeSeconds_TryFromSecondsIsEmptyAndFromSecondsThrows) {
  for (const double t : {kNaN, kInf, -kInf, -1e-9, -1.0, 2147483648.0, 1e300, -1e300}) {
    EXPECT_NO_THROW(EXPECT_FALSE(wire::try_from_seconds(t).has_value()) << t);
    EXPECT_THROW(wire::from_seconds(t), std::invalid_argument) << t;
  }
}

TEST(WireTime, MalformedStamps_ToSecondsIsDefinedButDecodeAndCheckRefuse) {
  for (const auto& t : {stamp(-1, 0), stamp(std::numeric_limits<std::int32_t>::min(), 0),
                        stamp(5, 1000000000u), stamp(5, std::numeric_limits<std::uint32_t>::max())}) {
    EXPECT_TRUE(std::isfinite(wire::to_seconds(t)));
    EXPECT_FALSE(wire::decode_stamp(t).has_value());
    EXPECT_NE(wire::check_stamp(t), std::nullopt);
  }
  EXPECT_EQ(wire::decode_stamp(stamp(7, 500000000u)), 7.5);
}

TEST(WireTime, StampAgainstTheReceiversClock_RefusedBeyondEitherBoundWithTheReason) {
  const double now = kStamp_s;
  const double ahead = 0.5, age = 1.0;  // the control path's (node::timing)
  EXPECT_EQ(wire::check_stamp_against_clock(wire::from_seconds(now), now, ahead, age), std::nullopt);
  EXPECT_EQ(wire::check_stamp_against_clock(wire::from_seconds(now + 0.4), now, ahead, age), std::nullopt);
  EXPECT_EQ(wire::check_stamp_against_clock(wire::from_seconds(now - 0.9), now, ahead, age), std::nullopt);
  const auto r1 = wire::check_stamp_against_clock(wire::from_seconds(now + 0.6), now, ahead, age);
  ASSERT_NE(r1, std::nullopt);
  EXPECT_NE(r1->find("ahead"), std::string::npos) << *r1;
  const auto r2 = wire::check_stamp_against_clock(wire::from_seconds(now - 1.1), now, ahead, age);
  ASSERT_NE(r2, std::nullopt);
  EXPECT_NE(r2->find("behind"), std::string::npos) << *r2;
  // Simulated time from 0 (another clock) against the wall clock, and malformed inputs.
  EXPECT_NE(wire::check_stamp_against_clock(wire::from_seconds(12.0), now, ahead, age), std::nullopt);
  EXPECT_NE(wire::check_stamp_against_clock(stamp(std::numeric_limits<std::int32_t>::max(), 999999999u), now, ahead, age),
            std::nullopt);
  EXPECT_NE(wire::check_stamp_against_clock(stamp(1, 2000000000u), 1.0, ahead, age), std::nullopt);
  EXPECT_NE(wire::check_stamp_against_clock(wire::from_seconds(now), kNaN, ahead, age), std::nullopt);
}

// ---- image -----------------------------------------------------------------------------------
cv::Mat test_picture(int w, int h) {
  cv::Mat g(h, w, CV_8UC1);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) g.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>((7 * r + 13 * c) & 0xff);
  return g;
}

// An Image of `encoding` with the given row padding, filled from `fill(row, col, channel)`.
template <class Fill>
sensor_msgs::msg::Image raw_image(const std::string& encoding, std::uint32_t w, std::uint32_t h, std::uint32_t pad,
                                  std::uint8_t big_endian, Fill fill) {
  sensor_msgs::msg::Image m = orcamesh::mesh::testing::image("drone1", 1, w, h);
  const int bpp = wire::bytes_per_pixel(encoding);
  m.encoding(encoding);
  m.is_bigendian(big_endian);
  m.step(w * static_cast<std::uint32_t>(bpp) + pad);
  m.data().assign(static_cast<std::size_t>(m.step()) * h, 0xEE);  // padding bytes: 0xEE
  for (std::uint32_t r = 0; r < h; ++r)
    for (std::uint32_t c = 0; c < w; ++c)
      for (int k = 0; k < bpp; ++k) m.data()[r * m.step() + c * static_cast<std::uint32_t>(bpp) + static_cast<std::uint32_t>(k)] = fill(r, c, k);
  return m;
}

bool same_pixels(const cv::Mat& a, const cv::Mat& b) {
  return a.size == b.size && a.type() == b.type() && cv::countNonZero(a != b) == 0;
}

TEST(WireImage, Mono8RoundTrip_GivesTheSamePixelsAsAViewWithoutCopy) {
  const cv::Mat g = test_picture(64, 36);
  const sensor_msgs::msg::Image m = wire::encode_image(g, kStamp_s, "drone1");
  EXPECT_EQ(mesh::check(m, kCtx), std::nullopt);
  EXPECT_NEAR(wire::to_seconds(m.header().stamp()), kStamp_s, kStampTol_s);
  cv::Mat storage;
  const auto d = wire::decode_grey(m, storage);
  ASSERT_TRUE(d) << d.reason();
  EXPECT_TRUE(same_pixels(*d, g));
  EXPECT_EQ(d->data, m.data().data());  // a view of the message's bytes
  EXPECT_TRUE(storage.empty());
}

TEST(WireImage, EncodeOfARegionView_PacksTheRows) {
  const cv::Mat big = test_picture(80, 50);
  const cv::Mat roi = big(cv::Rect(5, 7, 33, 21));
  ASSERT_FALSE(roi.isContinuous());
  sensor_msgs::msg::Image m;
  wire::encode_image(roi, kStamp_s, "drone1", m);
  EXPECT_EQ(m.step(), 33u);
  EXPECT_EQ(m.data().size(), 33u * 21u);
  cv::Mat storage;
  const auto d = wire::decode_grey(m, storage);
  ASSERT_TRUE(d) << d.reason();
  EXPECT_TRUE(same_pixels(*d, roi));
}

TEST(WireImage, EncodeOfAnotherTypeOrAnEmptyImage_Throws) {
  EXPECT_THROW(wire::encode_image(cv::Mat(), kStamp_s, "drone1"), std::invalid_argument);
  EXPECT_THROW(wire::encode_image(cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(0)), kStamp_s, "drone1"), std::invalid_argument);
  EXPECT_THROW(wire::encode_image(test_picture(4, 4), kNaN, "drone1"), std::invalid_argument);
}

// The defect of issue 14: a mono16 image with an odd step passed the validator and made
// OpenCV throw in the detector.
TEST(WireImage, Mono16WithAnOddStep_RefusedByTheValidatorAndTheDecoderWithoutThrowing) {
  auto m = raw_image("mono16", 31, 9, 1, 0, [](auto, auto, int) { return std::uint8_t{0x40}; });
  ASSERT_EQ(m.step() % 2, 1u);
  EXPECT_NE(mesh::check(m, kCtx), std::nullopt);
  cv::Mat storage;
  wire::Decoded<cv::Mat> d = wire::Decoded<cv::Mat>::refused("not run");
  EXPECT_NO_THROW(d = wire::decode_grey(m, storage));
  EXPECT_FALSE(d);
  EXPECT_NE(d.reason().find("multiple"), std::string::npos) << d.reason();
}

TEST(WireImage, Mono16BigAndLittleEndian_DecodeToTheSameGreyOfTheHighByteRounded) {
  const std::uint32_t w = 17, h = 5;
  auto value = [](std::uint32_t r, std::uint32_t c) { return static_cast<std::uint16_t>(((r * 4099u + c * 257u) * 13u) & 0xffffu); };
  auto le = raw_image("mono16", w, h, 2, 0, [&](auto r, auto c, int k) {
    return static_cast<std::uint8_t>(k == 0 ? value(r, c) & 0xff : value(r, c) >> 8);
  });
  auto be = raw_image("mono16", w, h, 2, 1, [&](auto r, auto c, int k) {
    return static_cast<std::uint8_t>(k == 0 ? value(r, c) >> 8 : value(r, c) & 0xff);
  });
  EXPECT_EQ(mesh::check(le, kCtx), std::nullopt);
  EXPECT_EQ(mesh::check(be, kCtx), std::nullopt);
  cv::Mat s1, s2;
  const auto a = wire::decode_grey(le, s1);
  const auto b = wire::decode_grey(be, s2);
  ASSERT_TRUE(a) << a.reason();
  ASSERT_TRUE(b) << b.reason();
  EXPECT_TRUE(same_pixels(*a, *b));
  for (std::uint32_t r = 0; r < h; ++r) {
    for (std::uint32_t c = 0; c < w; ++c) {
      const double expected = std::min(255.0, std::nearbyint(value(r, c) / 256.0));
      EXPECT_EQ(a->at<std::uint8_t>(static_cast<int>(r), static_cast<int>(c)), expected) << r << "," << c;
    }
  }
  // Read as little-endian, the big-endian bytes would give another picture (the old defect).
  be.is_bigendian(0);
  cv::Mat s3;
  const auto wrong = wire::decode_grey(be, s3);
  ASSERT_TRUE(wrong);
  EXPECT_FALSE(same_pixels(*wrong, *a));
}

TEST(WireImage, ColourEncodingsWithPaddedRows_DecodeToOpenCvsGrey) {
  const std::uint32_t w = 13, h = 6;
  auto channel = [](std::uint32_t r, std::uint32_t c, int k) { return static_cast<std::uint8_t>((r * 31 + c * 17 + static_cast<std::uint32_t>(k) * 71) & 0xff); };
  const auto rgb = raw_image("rgb8", w, h, 3, 0, channel);
  // The same colours in BGR order.
  const auto bgr = raw_image("bgr8", w, h, 5, 0, [&](auto r, auto c, int k) { return channel(r, c, 2 - k); });
  const auto rgba = raw_image("rgba8", w, h, 0, 0, [&](auto r, auto c, int k) { return k == 3 ? std::uint8_t{255} : channel(r, c, k); });
  const auto bgra = raw_image("bgra8", w, h, 4, 0, [&](auto r, auto c, int k) { return k == 3 ? std::uint8_t{9} : channel(r, c, 2 - k); });
  cv::Mat expected;
  cv::Mat packed(static_cast<int>(h), static_cast<int>(w), CV_8UC3);
  for (std::uint32_t r = 0; r < h; ++r)
    for (std::uint32_t c = 0; c < w; ++c)
      for (int k = 0; k < 3; ++k) packed.at<cv::Vec3b>(static_cast<int>(r), static_cast<int>(c))[k] = channel(r, c, k);
  cv::cvtColor(packed, expected, cv::COLOR_RGB2GRAY);
  for (const auto* m : {&rgb, &bgr, &rgba, &bgra}) {
    EXPECT_EQ(mesh::check(*m, kCtx), std::nullopt) << m->encoding();
    cv::Mat storage;
    const auto d = wire::decode_grey(*m, storage);
    ASSERT_TRUE(d) << m->encoding() << ": " << d.reason();
    EXPECT_TRUE(same_pixels(*d, expected)) << m->encoding();
  }
}

TEST(WireImage, OversizedOrInconsistentImages_RefusedByTheValidatorAndTheDecoder) {
  std::vector<sensor_msgs::msg::Image> bad;
  auto m = orcamesh::mesh::testing::image("drone1", 1, 64, 36);
  auto add = [&](auto change) {
    auto b = m;
    change(b);
    bad.push_back(b);
  };
  add([](auto& b) { b.data().pop_back(); });
  add([](auto& b) { b.step(b.width() - 1); });
  add([](auto& b) { b.encoding("yuv422"); });
  add([](auto& b) { b.is_bigendian(2); });
  add([](auto& b) { b.width(0); });
  // The size bound is checked before the data: no huge buffer is needed to see it refused.
  add([](auto& b) { b.width(4097); b.step(4097); });
  add([](auto& b) { b.width(16384); b.height(16384); b.step(16384 * 4); b.encoding("bgra8"); });
  add([](auto& b) { b.width(4096); b.height(4096); b.step(4096 * 4 + 64); b.encoding("bgra8"); });  // > 64 MiB
  add([](auto& b) { b.height(std::numeric_limits<std::uint32_t>::max()); });
  add([](auto& b) { b.step(std::numeric_limits<std::uint32_t>::max()); });
  for (const auto& b : bad) {
    EXPECT_NE(mesh::check(b, kCtx), std::nullopt) << b.width() << "x" << b.height() << " step " << b.step();
    cv::Mat storage;
    EXPECT_NO_THROW(EXPECT_FALSE(wire::decode_grey(b, storage)));
  }
}

// Every layout the validator accepts decodes, and every one it refuses the decoder refuses:
// encodings x widths x row paddings x byte orders.
TEST(WireImage, EveryLayoutTheValidatorAccepts_Decodes_AndNoOtherDoes) {
  int accepted = 0;
  for (const std::string enc : {"mono8", "mono16", "rgb8", "bgr8", "rgba8", "bgra8"}) {
    for (const std::uint32_t w : {1u, 2u, 7u, 16u}) {
      for (const std::int64_t pad : {-1, 0, 1, 2, 3, 64}) {
        for (const int endian : {0, 1, 2}) {
          auto m = raw_image(enc, w, 3, 0, static_cast<std::uint8_t>(endian), [](auto r, auto c, int k) { return static_cast<std::uint8_t>(r + c + static_cast<std::uint32_t>(k)); });
          m.step(static_cast<std::uint32_t>(static_cast<std::int64_t>(m.step()) + pad));
          m.data().resize(static_cast<std::size_t>(m.step()) * m.height(), 0);
          const bool valid = !mesh::check(m, kCtx).has_value();
          cv::Mat storage;
          wire::Decoded<cv::Mat> d = wire::Decoded<cv::Mat>::refused("not run");
          ASSERT_NO_THROW(d = wire::decode_grey(m, storage)) << enc << " w " << w << " step " << m.step();
          EXPECT_EQ(d.ok(), valid) << enc << " w " << w << " step " << m.step() << ": " << d.reason();
          if (d) {
            ++accepted;
            EXPECT_EQ(d->type(), CV_8UC1);
            EXPECT_EQ(d->cols, static_cast<int>(w));
            EXPECT_EQ(d->rows, 3);
          }
        }
      }
    }
  }
  EXPECT_GT(accepted, 100);
}

// ---- camera info -------------------------------------------------------------------------------
vision::CameraModel ardrone_camera() {
  return vision::CameraModel::from_horizontal_fov(640, 360, 92.0 * M_PI / 180.0);
}

TEST(WireCameraInfo, RoundTrip_GivesTheSameCameraAndTheValidatorAcceptsIt) {
  const vision::CameraModel c = ardrone_camera();
  const auto m = wire::encode_camera_info(c, kStamp_s, "drone1");
  EXPECT_EQ(mesh::check(m, kCtx), std::nullopt);
  const auto d = wire::decode_camera_info(m);
  ASSERT_TRUE(d) << d.reason();
  EXPECT_EQ(d->width_px, c.width_px);
  EXPECT_EQ(d->height_px, c.height_px);
  EXPECT_EQ(d->fx_px, c.fx_px);
  EXPECT_EQ(d->fy_px, c.fy_px);
  EXPECT_EQ(d->cx_px, c.cx_px);
  EXPECT_EQ(d->cy_px, c.cy_px);
}

TEST(WireCameraInfo, InvalidOrOversizedCameras_RefusedWithoutThrowing_AndEncodeThrows) {
  auto m = wire::encode_camera_info(ardrone_camera(), kStamp_s, "drone1");
  auto zero_f = m;
  zero_f.k()[0] = 0.0;
  auto huge = m;
  huge.width(100000);
  auto off_centre = m;
  off_centre.k()[2] = -3.0;
  for (const auto& b : {zero_f, huge, off_centre}) {
    EXPECT_NE(mesh::check(b, kCtx), std::nullopt);
    EXPECT_NO_THROW(EXPECT_FALSE(wire::decode_camera_info(b)));
  }
  EXPECT_THROW(wire::encode_camera_info(vision::CameraModel{}, kStamp_s, "drone1"), std::invalid_argument);
  // A calibrated camera's distortion is accepted and ignored (rectified images assumed).
  const auto plumb = wire::decode_camera_info(orcamesh::mesh::testing::camera_info("drone1", 1));
  EXPECT_TRUE(plumb) << plumb.reason();
}

// ---- odometry ----------------------------------------------------------------------------------
TEST(WireOdometry, RoundTrip_GivesTheSameVelocityAndAttitude_AsTheAvoidanceSeesItToo) {
  const Quat q = (Eigen::AngleAxisd(0.7, Vec3::UnitZ()) * Eigen::AngleAxisd(0.1, Vec3::UnitY()) *
                  Eigen::AngleAxisd(-0.05, Vec3::UnitX())).normalized();
  const est::OdometrySample s{kStamp_s, Vec3(1.5, -0.4, 0.2), q};
  const auto m = wire::encode_odometry(s, "drone1");
  EXPECT_EQ(mesh::check(m, kCtx), std::nullopt);
  const auto d = wire::decode_odometry(m);
  ASSERT_TRUE(d) << d.reason();
  EXPECT_NEAR(d->stamp_s, s.stamp_s, kStampTol_s);
  expect_near(d->v_world_mps, s.v_world_mps);
  EXPECT_NEAR(d->q_world_body.angularDistance(s.q_world_body), 0.0, 1e-12);
  const auto v = wire::decode_own_velocity(m);
  ASSERT_TRUE(v) << v.reason();
  EXPECT_EQ(v->stamp_s, d->stamp_s);
  expect_near(v->v_world_mps, s.v_world_mps);
}

TEST(WireOdometry, NonFiniteOrNonUnitSamples_RefusedByTheValidator_MalformedStampByTheDecoder) {
  auto m = wire::encode_odometry({kStamp_s, Vec3(1, 0, 0), Quat::Identity()}, "drone1");
  auto nan = m;
  nan.twist().twist().linear().y(kNaN);
  auto skew = m;
  skew.pose().pose().orientation().w(0.5);
  EXPECT_NE(mesh::check(nan, kCtx), std::nullopt);
  EXPECT_NE(mesh::check(skew, kCtx), std::nullopt);
  auto bad_stamp = m;
  bad_stamp.header().stamp().nanosec(1000000000u);
  EXPECT_NE(mesh::check(bad_stamp, kCtx), std::nullopt);
  EXPECT_FALSE(wire::decode_odometry(bad_stamp));
  EXPECT_FALSE(wire::decode_own_velocity(bad_stamp));
  EXPECT_THROW(wire::encode_odometry({kInf, Vec3::Zero(), Quat::Identity()}, "drone1"), std::invalid_argument);
}

// ---- velocities --------------------------------------------------------------------------------
TEST(WireTwist, PreferredAndCommandedVelocities_RoundTrip) {
  const av::VelocitySample v{kStamp_s, Vec3(0.8, -1.25, 0.125)};
  const auto m = wire::encode_velocity(v);
  EXPECT_EQ(mesh::check(m, kCtx), std::nullopt);
  EXPECT_EQ(m.header().frame_id(), "world");
  const auto d = wire::decode_velocity(m);
  ASSERT_TRUE(d) << d.reason();
  EXPECT_NEAR(d->stamp_s, v.stamp_s, kStampTol_s);
  EXPECT_EQ(d->v_world_mps, v.v_world_mps);
  const est::CommandSample c{kStamp_s, Vec3(-0.5, 0.0, 0.3)};
  const auto cm = wire::encode_command(c);
  const auto dc = wire::decode_command(cm);
  ASSERT_TRUE(dc) << dc.reason();
  EXPECT_NEAR(dc->stamp_s, c.stamp_s, kStampTol_s);
  EXPECT_EQ(dc->v_world_mps, c.v_world_mps);
  // The same wire: a command decodes as a velocity sample too.
  EXPECT_EQ(wire::decode_velocity(cm)->v_world_mps, c.v_world_mps);
}

TEST(WireTwist, TheYawRateRidesInAngularZ_WithZeroForAPlainVelocity) {
  const auto plain = wire::encode_velocity({kStamp_s, Vec3(1, 0, 0)});
  EXPECT_EQ(plain.twist().angular().z(), 0.0);
  ASSERT_TRUE(wire::decode_yaw_rate(plain));
  EXPECT_EQ(*wire::decode_yaw_rate(plain), 0.0);
  auto m = wire::encode_velocity({kStamp_s, Vec3(1, 0, 0)}, -0.75);
  EXPECT_EQ(mesh::check(m, kCtx), std::nullopt);
  const auto r = wire::decode_yaw_rate(m);
  ASSERT_TRUE(r) << r.reason();
  EXPECT_EQ(*r, -0.75);
  EXPECT_EQ(wire::decode_velocity(m)->v_world_mps, Vec3(1, 0, 0));  // the velocity reads as before
  m.twist().angular().x(0.1);
  EXPECT_FALSE(wire::decode_yaw_rate(m));
  m.twist().angular().x(0.0);
  m.twist().angular().z(kNaN);
  EXPECT_FALSE(wire::decode_yaw_rate(m));
  // Bounded by the largest yaw-rate command: at the bound taken, beyond it refused.
  m.twist().angular().z(-orcamesh::avoidance::kMaxYawRateCommand_radps);
  EXPECT_TRUE(wire::decode_yaw_rate(m));
  m.twist().angular().z(std::nextafter(orcamesh::avoidance::kMaxYawRateCommand_radps, 1e300));
  EXPECT_FALSE(wire::decode_yaw_rate(m));
  m.twist().angular().z(1e300);
  EXPECT_FALSE(wire::decode_yaw_rate(m));
}

TEST(WireTwist, NonFiniteVelocity_RefusedByTheValidator_MalformedStampByTheDecoder) {
  auto m = wire::encode_velocity({kStamp_s, Vec3(1, 0, 0)});
  auto inf = m;
  inf.twist().linear().z(kInf);
  EXPECT_NE(mesh::check(inf, kCtx), std::nullopt);
  auto neg = m;
  neg.header().stamp().sec(-3);
  EXPECT_NE(mesh::check(neg, kCtx), std::nullopt);
  EXPECT_FALSE(wire::decode_velocity(neg));
  EXPECT_FALSE(wire::decode_command(neg));
  EXPECT_THROW(wire::encode_velocity({kNaN, Vec3::Zero()}), std::invalid_argument);
}

// ---- detections --------------------------------------------------------------------------------
vision::TagDetection tag(int id, const std::string& drone, double x, double margin) {
  vision::TagDetection d;
  d.tag_id = id;
  d.drone = drone;
  d.centre_px = Eigen::Vector2d(x, 180.25);
  for (std::size_t k = 0; k < 4; ++k) d.corners_px[k] = Eigen::Vector2d(x - 10.0 + 20.0 * (k == 1 || k == 2), 170.0 + 20.0 * (k >= 2));
  d.decision_margin = margin;
  d.hamming = id % 3;
  d.distance_m = 2.0 + 0.1 * id;
  return d;
}

const wire::DetectionSource kSource{"drone1", "tag36h11", 640, 360};

void expect_same(const vision::DetectionFrame& a, const vision::DetectionFrame& b) {
  EXPECT_NEAR(a.stamp_s, b.stamp_s, kStampTol_s);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.search, b.search);
  EXPECT_EQ(a.windows_searched, b.windows_searched);
  EXPECT_EQ(a.pixels_searched, b.pixels_searched);
  EXPECT_EQ(a.dropped_low_margin, b.dropped_low_margin);
  EXPECT_EQ(a.dropped_unmapped, b.dropped_unmapped);
  EXPECT_EQ(a.camera, b.camera);
  EXPECT_EQ(a.image_contrast, b.image_contrast);
  EXPECT_EQ(a.camera_blind, b.camera_blind);
  ASSERT_EQ(a.detections.size(), b.detections.size());
  for (std::size_t i = 0; i < a.detections.size(); ++i) {
    const auto& x = a.detections[i];
    const auto& y = b.detections[i];
    EXPECT_EQ(x.tag_id, y.tag_id);
    EXPECT_EQ(x.drone, y.drone);
    EXPECT_EQ(x.centre_px, y.centre_px);
    for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(x.corners_px[k], y.corners_px[k]);
    EXPECT_EQ(x.decision_margin, y.decision_margin);
    EXPECT_EQ(x.hamming, y.hamming);
    EXPECT_EQ(x.tag_size_m, y.tag_size_m);
    EXPECT_EQ(x.edge_px, y.edge_px);
    EXPECT_EQ(x.distance_m, y.distance_m);
  }
}

TEST(WireDetections, RoundTrip_EachDetectionCarriesItsDrone) {
  vision::DetectionFrame f;
  f.stamp_s = kStamp_s;
  f.detections = {tag(2, "drone2", 300.5, 60.0), tag(3, "drone2", 350.0, 45.5), tag(9, "", 100.0, 30.0),
                  tag(5, "drone3", 500.0, 80.0)};
  const auto m = wire::encode_detections(f, kSource);
  EXPECT_EQ(mesh::check(m, kCtx), std::nullopt);
  EXPECT_EQ(m.detections()[0].other_drone(), "drone2");
  EXPECT_EQ(m.detections()[2].other_drone(), "");
  const auto d = wire::decode_detections(m);
  ASSERT_TRUE(d) << d.reason();
  expect_same(d->frame, f);
  EXPECT_EQ(d->source.observer, kSource.observer);
  EXPECT_EQ(d->source.family, kSource.family);
  EXPECT_EQ(d->source.image_width_px, kSource.image_width_px);
  EXPECT_EQ(d->source.image_height_px, kSource.image_height_px);
  // An empty frame is news too ("nobody in view"); its family is not on the wire.
  vision::DetectionFrame empty;
  empty.stamp_s = kStamp_s + 1.0 / 30.0;
  const auto e = wire::decode_detections(wire::encode_detections(empty, kSource));
  ASSERT_TRUE(e) << e.reason();
  expect_same(e->frame, empty);
  EXPECT_EQ(e->source.family, "");
}

TEST(WireDetections, TheRigCameraThatTookTheFrame_RoundTripsAndABadOneIsRefused) {
  vision::DetectionFrame f;
  f.stamp_s = kStamp_s;
  f.camera = 2;
  f.detections = {tag(2, "drone2", 300.5, 60.0)};
  auto m = wire::encode_detections(f, kSource);
  EXPECT_EQ(m.camera(), 2u);
  const auto d = wire::decode_detections(m);
  ASSERT_TRUE(d) << d.reason();
  expect_same(d->frame, f);
  m.camera(8);
  EXPECT_FALSE(wire::decode_detections(m));
  f.camera = -1;
  EXPECT_THROW(wire::encode_detections(f, kSource), std::invalid_argument);
}

TEST(WireDetections, TheCamerasHealth_RoundTripsAndAContrastOutsideItsRangeIsRefused) {
  vision::DetectionFrame f;
  f.stamp_s = kStamp_s;
  f.camera = 1;
  f.image_contrast = 6.5;  // a float holds it exactly
  f.camera_blind = true;
  auto m = wire::encode_detections(f, kSource);
  EXPECT_EQ(mesh::check(m, kCtx), std::nullopt);
  EXPECT_EQ(m.image_contrast(), 6.5F);
  EXPECT_TRUE(m.camera_blind());
  const auto d = wire::decode_detections(m);
  ASSERT_TRUE(d) << d.reason();
  expect_same(d->frame, f);
  for (const float bad : {-1.0F, 255.5F, std::numeric_limits<float>::quiet_NaN(),
                          std::numeric_limits<float>::infinity()}) {
    m.image_contrast(bad);
    EXPECT_NE(mesh::check(m, kCtx), std::nullopt) << bad;
    EXPECT_NO_THROW(EXPECT_FALSE(wire::decode_detections(m)) << bad);
  }
  for (const double bad : {-0.5, 256.0, kNaN}) {
    f.image_contrast = bad;
    EXPECT_THROW(wire::encode_detections(f, kSource), std::invalid_argument) << bad;
  }
  // A blind frame saw nothing: one with detections is refused, and a sender's bug.
  m.image_contrast(6.5F);
  {
    vision::DetectionFrame seen;
    seen.stamp_s = kStamp_s;
    seen.detections = {tag(2, "drone2", 300.5, 60.0)};
    m.detections().push_back(wire::encode_detections(seen, kSource).detections()[0]);
  }
  EXPECT_NE(mesh::check(m, kCtx), std::nullopt);
  EXPECT_NO_THROW(EXPECT_FALSE(wire::decode_detections(m)));
  f.image_contrast = 6.5;
  f.detections = {tag(2, "drone2", 300.5, 60.0)};
  EXPECT_THROW(wire::encode_detections(f, kSource), std::invalid_argument);
}

TEST(WireDetections, TagOfTheObserversOwnDrone_IsSentWithoutIdentity) {
  vision::DetectionFrame f;
  f.stamp_s = kStamp_s;
  f.detections = {tag(0, "drone1", 320.0, 50.0)};  // drone1's own tag, in a mirror
  const auto m = wire::encode_detections(f, kSource);
  EXPECT_EQ(m.detections()[0].other_drone(), "");
  EXPECT_EQ(mesh::check(m, kCtx), std::nullopt);
}

TEST(WireDetections, MoreThanTheBound_TheHighestMarginsAreSentInTheirOrder) {
  vision::DetectionFrame f;
  f.stamp_s = kStamp_s;
  for (int i = 0; i < 70; ++i) f.detections.push_back(tag(i, "drone2", 10.0 + i, i == 3 ? 0.5 : 100.0 - i));
  const auto m = wire::encode_detections(f, kSource);
  ASSERT_EQ(m.detections().size(), wire::kMaxDetections);
  EXPECT_EQ(mesh::check(m, kCtx), std::nullopt);
  // Dropped: id 3 (margin 0.5) and the lowest of the rest, ids 65..69.
  std::vector<int> ids;
  for (const auto& t : m.detections()) ids.push_back(t.tag_id());
  std::vector<int> expected;
  for (int i = 0; i < 65; ++i)
    if (i != 3) expected.push_back(i);
  EXPECT_EQ(ids, expected);
}

TEST(WireDetections, SendersBugs_Throw) {
  vision::DetectionFrame f;
  f.stamp_s = kStamp_s;
  EXPECT_THROW(wire::encode_detections(f, {"Drone 1", "tag36h11", 640, 360}), std::invalid_argument);
  EXPECT_THROW(wire::encode_detections(f, {"drone1", "", 640, 360}), std::invalid_argument);
  EXPECT_THROW(wire::encode_detections(f, {"drone1", "tag36h11", 0, 360}), std::invalid_argument);
  auto bad = f;
  bad.status = vision::FrameStatus::kBadImage;
  EXPECT_THROW(wire::encode_detections(bad, kSource), std::invalid_argument);
  bad = f;
  bad.detections = {tag(2, "Drone2", 1.0, 50.0)};
  EXPECT_THROW(wire::encode_detections(bad, kSource), std::invalid_argument);
  bad = f;
  bad.stamp_s = -1.0;
  EXPECT_THROW(wire::encode_detections(bad, kSource), std::invalid_argument);
}

TEST(WireDetections, BadIdentityOversizeOrNaN_RefusedByTheValidator_AndTheDecoderAgreesOnIdentity) {
  const auto good = orcamesh::mesh::testing::detections("drone1", 1, 2);
  ASSERT_EQ(mesh::check(good, kCtx), std::nullopt);
  std::vector<std::pair<std::string, orcamesh_msgs::msg::Detections>> bad;
  auto add = [&](const std::string& what, auto change, bool decoder_refuses) {
    auto b = good;
    change(b);
    bad.emplace_back(what, b);
    EXPECT_NE(mesh::check(b, kCtx), std::nullopt) << what;
    wire::Decoded<wire::DetectionsSample> d = wire::Decoded<wire::DetectionsSample>::refused("not run");
    EXPECT_NO_THROW(d = wire::decode_detections(b)) << what;
    if (decoder_refuses) {
      EXPECT_FALSE(d) << what;
    }
  };
  add("other_drone is the observer", [](auto& b) { b.detections()[1].other_drone("drone1"); }, true);
  add("other_drone invalid", [](auto& b) { b.detections()[0].other_drone("Drone 2"); }, true);
  add("other_drone too long", [](auto& b) { b.detections()[0].other_drone(std::string(33, 'd')); }, true);
  add("families differ", [](auto& b) { b.detections()[1].family("tag25h9"); }, true);
  add("negative tag id", [](auto& b) { b.detections()[1].tag_id(-4); }, true);
  add("too many", [](auto& b) { b.detections().resize(wire::kMaxDetections + 1, b.detections()[0]); }, true);
  add("image too large", [](auto& b) { b.image_width_px(5000); }, true);
  add("stamp", [](auto& b) { b.header().stamp().nanosec(1500000000u); }, true);
  add("NaN pixel", [](auto& b) { b.detections()[0].corners()[2].y_px(kNaN); }, false);
  add("zero range", [](auto& b) { b.detections()[0].distance_m(0.0); }, false);
  add("family too long", [](auto& b) { for (auto& t : b.detections()) t.family(std::string(40, 't')); }, false);
  add("observer too long", [](auto& b) { b.drone(std::string(33, 'x')); }, false);
  // A name of exactly 32 characters is fine.
  auto long_ok = good;
  for (auto& t : long_ok.detections()) t.other_drone(std::string(32, 'd'));
  EXPECT_EQ(mesh::check(long_ok, kCtx), std::nullopt);
  EXPECT_TRUE(wire::decode_detections(long_ok));
}

// ---- relative states ---------------------------------------------------------------------------
est::RelativeState track(const std::string& drone, double x, est::TrackStatus status, double born_s) {
  est::RelativeState t;
  t.drone = drone;
  t.p_rel_world_m = Vec3(x, 0.25, -0.5);
  t.v_rel_world_mps = Vec3(-1.0, 0.125, 0.0);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) t.covariance(i, j) = i == j ? 0.1 * (i + 1) : 0.01 * (i + j);
  t.status = status;
  t.age_s = status == est::TrackStatus::kTracked ? 0.0 : 0.4;
  t.born_s = born_s;
  return t;
}

TEST(WireRelativeStates, EstimatorsSnapshot_RoundTripsAndTheAvoidanceReadsTheSameStates) {
  est::Snapshot s;
  s.stamp_s = kStamp_s;
  s.tracks = {track("drone2", 4.0, est::TrackStatus::kTracked, kStamp_s - 3.5),
              track("drone3", -2.0, est::TrackStatus::kCoasting, kStamp_s - 0.75)};
  s.blind_cameras = 0b101;
  const auto m = wire::encode_relative_states(s, "drone1", {{"drone2", 7}});
  EXPECT_EQ(mesh::check(m, kCtx), std::nullopt);
  EXPECT_EQ(m.blind_cameras(), 0b101u);
  EXPECT_EQ(m.states()[0].other_tag_id(), 7);
  EXPECT_EQ(m.states()[1].other_tag_id(), -1);
  EXPECT_NEAR(m.states()[0].track_duration_s(), 3.5, 1e-6);
  const auto d = wire::decode_snapshot(m);
  ASSERT_TRUE(d) << d.reason();
  EXPECT_NEAR(d->stamp_s, s.stamp_s, kStampTol_s);
  EXPECT_EQ(d->blind_cameras, 0b101u);
  ASSERT_EQ(d->tracks.size(), s.tracks.size());
  for (std::size_t i = 0; i < s.tracks.size(); ++i) {
    EXPECT_EQ(d->tracks[i].drone, s.tracks[i].drone);
    EXPECT_EQ(d->tracks[i].p_rel_world_m, s.tracks[i].p_rel_world_m);
    EXPECT_EQ(d->tracks[i].v_rel_world_mps, s.tracks[i].v_rel_world_mps);
    EXPECT_EQ(d->tracks[i].covariance, s.tracks[i].covariance);
    EXPECT_EQ(d->tracks[i].status, s.tracks[i].status);
    EXPECT_EQ(d->tracks[i].age_s, s.tracks[i].age_s);
    EXPECT_NEAR(d->tracks[i].born_s, s.tracks[i].born_s, kStampTol_s);
  }
  const auto a = wire::decode_relative_states(m);
  ASSERT_TRUE(a) << a.reason();
  EXPECT_EQ(a->blind_cameras, 0b101u);
  ASSERT_EQ(a->tracks.size(), 2u);
  EXPECT_FALSE(a->tracks[0].coasting);
  EXPECT_TRUE(a->tracks[1].coasting);
  EXPECT_EQ(a->tracks[1].p_rel_world_m, s.tracks[1].p_rel_world_m);
  EXPECT_EQ(a->tracks[1].covariance, s.tracks[1].covariance);
}

TEST(WireRelativeStates, AvoidancesType_RoundTrips) {
  av::RelativeStates s;
  s.stamp_s = kStamp_s;
  av::RelativeTrack t;
  t.drone = "drone2";
  t.p_rel_world_m = Vec3(3.0, 1.0, 0.0);
  t.v_rel_world_mps = Vec3(-0.5, 0.0, 0.0);
  t.covariance = av::Mat6::Identity() * 0.2;
  t.coasting = true;
  t.age_s = 0.25;
  s.tracks = {t, t};
  s.tracks[1].drone = "";  // only the tag known
  s.tracks[1].coasting = false;
  s.blind_cameras = 0b10000000;  // camera 7, the last a rig may have
  const auto m = wire::encode_relative_states(s, "drone1");
  EXPECT_EQ(mesh::check(m, kCtx), std::nullopt);
  const auto d = wire::decode_relative_states(m);
  ASSERT_TRUE(d) << d.reason();
  EXPECT_NEAR(d->stamp_s, s.stamp_s, kStampTol_s);
  EXPECT_EQ(d->blind_cameras, s.blind_cameras);
  ASSERT_EQ(d->tracks.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(d->tracks[i].drone, s.tracks[i].drone);
    EXPECT_EQ(d->tracks[i].p_rel_world_m, s.tracks[i].p_rel_world_m);
    EXPECT_EQ(d->tracks[i].v_rel_world_mps, s.tracks[i].v_rel_world_mps);
    EXPECT_EQ(d->tracks[i].covariance, s.tracks[i].covariance);
    EXPECT_EQ(d->tracks[i].coasting, s.tracks[i].coasting);
    EXPECT_EQ(d->tracks[i].age_s, s.tracks[i].age_s);
  }
}

TEST(WireRelativeStates, OversizedSelfNamedOrNaNStates_Refused_AndEncodeThrowsOnItsOwnBugs) {
  const auto good = orcamesh::mesh::testing::relative_states("drone1", 1);
  ASSERT_EQ(mesh::check(good, kCtx), std::nullopt);
  auto self = good;
  self.states()[0].other_drone("drone1");
  auto many = good;
  many.states().resize(wire::kMaxStates + 1, good.states()[0]);
  auto nan = good;
  nan.states()[0].v_rel_world().x(kNaN);
  auto tag = good;
  tag.states()[0].other_tag_id(-2);
  auto ninth = good;
  ninth.blind_cameras(1U << 8);  // a camera no rig has
  for (const auto* b : {&self, &many, &nan, &tag, &ninth}) EXPECT_NE(mesh::check(*b, kCtx), std::nullopt);
  EXPECT_NO_THROW(EXPECT_FALSE(wire::decode_relative_states(ninth)));
  EXPECT_NO_THROW(EXPECT_FALSE(wire::decode_snapshot(ninth)));
  EXPECT_NO_THROW(EXPECT_FALSE(wire::decode_relative_states(self)));
  EXPECT_NO_THROW(EXPECT_FALSE(wire::decode_snapshot(many)));
  est::Snapshot s;
  s.stamp_s = kStamp_s;
  s.tracks = {track("drone1", 1.0, est::TrackStatus::kTracked, kStamp_s)};
  EXPECT_THROW(wire::encode_relative_states(s, "drone1"), std::invalid_argument);
  s.tracks.assign(wire::kMaxStates + 1, track("drone2", 1.0, est::TrackStatus::kTracked, kStamp_s));
  EXPECT_THROW(wire::encode_relative_states(s, "drone1"), std::invalid_argument);
  s.tracks.clear();
  s.blind_cameras = 1U << 8;
  EXPECT_THROW(wire::encode_relative_states(s, "drone1"), std::invalid_argument);
}

// ---- avoidance status --------------------------------------------------------------------------
av::Decision decision(av::Mode mode, int neighbours) {
  av::Decision d;
  d.stamp_s = kStamp_s;
  d.mode = mode;
  d.preferred_velocity_mps = Vec3(1.0, 0.0, 0.0);
  d.cmd_velocity_mps = mode == av::Mode::kAvoiding ? Vec3(0.875, 0.25, 0.0) : Vec3::Zero();
  d.feasible = neighbours < 2;
  d.largest_violation_mps = neighbours < 2 ? 0.0 : 0.125;
  for (int i = 0; i < neighbours; ++i) {
    av::NeighborStatus n;
    n.drone = "drone" + std::to_string(i + 2);
    n.constraint.u_mps = Vec3(-0.125, 0.25 * i, 0.0);
    n.constraint.plane.point_mps = Vec3(0.875, 0.25, 0.0);
    n.constraint.plane.normal = Vec3(0.0, 0.6, 0.8);
    n.constraint.active = i == 0;
    n.constraint.violation_mps = 0.0625 * i - 0.03125;  // <= 0: satisfied by a margin
    d.neighbors.push_back(n);
  }
  return d;
}

TEST(WireAvoidanceStatus, EveryModeRoundTrips) {
  namespace C = orcamesh_msgs::msg::AvoidanceStatus_Constants;
  const std::vector<std::pair<av::Decision, std::uint8_t>> cases = {
      {decision(av::Mode::kAvoiding, 2), C::MODE_NORMAL},
      {decision(av::Mode::kAvoiding, 0), C::MODE_PASSTHROUGH},
      {decision(av::Mode::kHoverNoPreferred, 0), C::MODE_HOVER_FAILSAFE},
      {decision(av::Mode::kHoverNoOdometry, 0), C::MODE_HOVER_FAILSAFE},
      {decision(av::Mode::kHoverStaleRelative, 0), C::MODE_HOVER_FAILSAFE},
      {decision(av::Mode::kHoverSolverRefused, 0), C::MODE_HOVER_FAILSAFE}};
  for (const auto& [x, byte] : cases) {
    const auto m = wire::encode_status(x, "drone1");
    EXPECT_EQ(mesh::check(m, kCtx), std::nullopt) << av::to_string(x.mode);
    EXPECT_EQ(m.mode(), byte) << av::to_string(x.mode);
    const auto d = wire::decode_status(m);
    ASSERT_TRUE(d) << d.reason();
    EXPECT_NEAR(d->stamp_s, x.stamp_s, kStampTol_s);
    EXPECT_EQ(d->mode, x.mode);
    EXPECT_EQ(d->cmd_velocity_mps, x.cmd_velocity_mps);
    EXPECT_EQ(d->preferred_velocity_mps, x.preferred_velocity_mps);
    EXPECT_EQ(d->feasible, x.feasible);
    EXPECT_EQ(d->largest_violation_mps, x.largest_violation_mps);
    ASSERT_EQ(d->neighbors.size(), x.neighbors.size());
    for (std::size_t i = 0; i < x.neighbors.size(); ++i) {
      const auto& a = d->neighbors[i];
      const auto& b = x.neighbors[i];
      EXPECT_EQ(a.drone, b.drone);
      EXPECT_EQ(a.coasting, b.coasting);
      EXPECT_EQ(a.constraint.u_mps, b.constraint.u_mps);
      EXPECT_EQ(a.constraint.plane.point_mps, b.constraint.plane.point_mps);
      EXPECT_EQ(a.constraint.plane.normal, b.constraint.plane.normal);
      EXPECT_EQ(a.constraint.active, b.constraint.active);
      EXPECT_EQ(a.constraint.violation_mps, b.constraint.violation_mps);
    }
  }
}

TEST(WireAvoidanceStatus, UnknownReasonMismatchedModeOversizeOrNaN_Refused) {
  const auto good = wire::encode_status(decision(av::Mode::kAvoiding, 1), "drone1");
  auto reason = good;
  reason.mode_reason("preferred_velocity deadline missed");
  EXPECT_EQ(mesh::check(reason, kCtx), std::nullopt);  // observers may read free text...
  EXPECT_FALSE(wire::decode_status(reason));            // ...but it names no avoidance mode
  auto mismatch = good;
  mismatch.mode(orcamesh_msgs::msg::AvoidanceStatus_Constants::MODE_HOVER_FAILSAFE);
  EXPECT_FALSE(wire::decode_status(mismatch));
  auto many = good;
  many.neighbours().resize(wire::kMaxNeighbours + 1, good.neighbours()[0]);
  auto self = good;
  self.neighbours()[0].other_drone("drone1");
  auto nan = good;
  nan.neighbours()[0].u().x(kNaN);
  auto long_reason = good;
  long_reason.mode_reason(std::string(129, 'r'));
  for (const auto* b : {&many, &self, &nan, &long_reason}) EXPECT_NE(mesh::check(*b, kCtx), std::nullopt);
  EXPECT_NO_THROW(EXPECT_FALSE(wire::decode_status(many)));
  auto d = decision(av::Mode::kAvoiding, 0);
  d.neighbors.resize(wire::kMaxNeighbours + 1, decision(av::Mode::kAvoiding, 1).neighbors[0]);
  EXPECT_THROW(wire::encode_status(d, "drone1"), std::invalid_argument);
}

// ---- validator and decoders agree on the mesh tests' samples -----------------------------------
TEST(WireAndValidator, EverySampleMessageTheValidatorAccepts_Decodes) {
  namespace t = orcamesh::mesh::testing;
  for (const std::string drone : {"drone1", "drone2"}) {
    const mesh::ValidationContext ctx{drone};
    const auto img = t::image(drone, 3);
    ASSERT_EQ(mesh::check(img, ctx), std::nullopt);
    cv::Mat storage;
    EXPECT_TRUE(wire::decode_grey(img, storage));
    ASSERT_EQ(mesh::check(t::camera_info(drone, 3), ctx), std::nullopt);
    EXPECT_TRUE(wire::decode_camera_info(t::camera_info(drone, 3)));
    ASSERT_EQ(mesh::check(t::odometry(drone, 3), ctx), std::nullopt);
    EXPECT_TRUE(wire::decode_odometry(t::odometry(drone, 3)));
    for (int n : {0, 1, 3}) {
      ASSERT_EQ(mesh::check(t::detections(drone, 3, n), ctx), std::nullopt);
      const auto d = wire::decode_detections(t::detections(drone, 3, n));
      ASSERT_TRUE(d) << d.reason();
      for (const auto& x : d->frame.detections) EXPECT_FALSE(x.drone.empty());
    }
    ASSERT_EQ(mesh::check(t::relative_states(drone, 3), ctx), std::nullopt);
    EXPECT_TRUE(wire::decode_relative_states(t::relative_states(drone, 3)));
    EXPECT_TRUE(wire::decode_snapshot(t::relative_states(drone, 3)));
    ASSERT_EQ(mesh::check(t::twist(3), ctx), std::nullopt);
    EXPECT_TRUE(wire::decode_velocity(t::twist(3)));
    ASSERT_EQ(mesh::check(t::avoidance_status(drone, 3), ctx), std::nullopt);
    const auto s = wire::decode_status(t::avoidance_status(drone, 3));
    EXPECT_TRUE(s) << s.reason();
  }
}

}  // namespace
