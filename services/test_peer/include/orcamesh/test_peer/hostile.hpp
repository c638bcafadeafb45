#pragma once
// What a hostile or broken peer sends a service (issue 14's per-service tests), and the
// genuine samples of a drone's peers, written once for every service's DDS test.
//
// Hostile stamps: one {INT32_MAX, 999999999} (2^31 s, the largest stamp the validator admits)
// and a burst stamped 60 s ahead (a writer on another clock, or a malicious one). Hostile
// images: each refused by the image validator (an odd step of mono16, a width beyond the 4096
// px bound, a size beyond the 64 MiB bound) or by the detector (a valid image of another size
// than its camera's).

#include <string>
#include <vector>

#include "orcamesh/mesh/messages.hpp"

namespace orcamesh::test_peer {

/// {INT32_MAX, 999999999}.
builtin_interfaces::msg::Time max_stamp();
/// max_stamp(), then `burst` stamps 60 s + 10 ms * k ahead of now_s (k = 0..burst-1).
std::vector<builtin_interfaces::msg::Time> hostile_stamps(double now_s, int burst);

/// Images the validator refuses, each for one reason (odd mono16 step, width, bytes), stamped now_s.
std::vector<sensor_msgs::msg::Image> invalid_images(const std::string& drone, double now_s);
/// A valid mono8 image of width x height (grey), stamped stamp_s.
sensor_msgs::msg::Image grey_image(const std::string& drone, double stamp_s, int width_px, int height_px);
/// A 640x360 mono8 image with tag36h11 id 4 (drone2's front tag) rendered 60 px wide near the
/// centre, stamped stamp_s: the detector finds exactly that tag in it.
sensor_msgs::msg::Image tag_image(const std::string& drone, double stamp_s);

/// A valid 640x360 pinhole camera_info (no distortion) stamped stamp_s.
sensor_msgs::msg::CameraInfo camera_info(const std::string& drone, double stamp_s);

/// Level hovering odometry of `drone` stamped stamp_s (velocity v_x_mps along x).
nav_msgs::msg::Odometry hover_odometry(const std::string& drone, double stamp_s, double v_x_mps = 0.0);
/// One detection of drone2's tag 4 straight ahead of `drone`'s 640x360 camera at 3 m, as the
/// detector writes it (its other_drone named).
orcamesh_msgs::msg::Detections tag_detections(const std::string& drone, double stamp_s);
/// A motion-capture frame (source "test_peer") of drone1 and drone2 at rest, level, 2 m up.
orcamesh_msgs::msg::MocapFrame mocap_frame(double stamp_s);
/// A preferred / commanded velocity in the world frame.
geometry_msgs::msg::TwistStamped velocity(double stamp_s, double vx, double vy, double vz);

}  // namespace orcamesh::test_peer
