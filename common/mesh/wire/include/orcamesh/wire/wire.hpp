#pragma once
// orcamesh::wire: every conversion between a message of idl/ and the core value it carries,
// encode and decode side by side, one header per message, each with a round-trip test
// (test/wire_test.cpp). No Fast DDS participant code: only the generated types. The world's
// messages (motion capture, the simulator's odometry and camera) are in orcamesh/wire/world.hpp
// (target orcamesh::wire_world), so that a drone service never links the simulated world.
//
//   message                      core value                               header
//   builtin_interfaces/Time      seconds (double)                         time.hpp
//   sensor_msgs/Image            grey cv::Mat (CV_8UC1)                   image.hpp
//   sensor_msgs/CameraInfo       vision::CameraModel                      camera_info.hpp
//   nav_msgs/Odometry            estimation::OdometrySample,              odometry.hpp
//                                avoidance::VelocitySample (own v_i)
//   geometry_msgs/TwistStamped   avoidance::VelocitySample (preferred,    twist.hpp
//                                commanded), estimation::CommandSample
//   orcamesh_msgs/Detections     vision::DetectionFrame + DetectionSource detections.hpp
//   orcamesh_msgs/RelativeStates estimation::Snapshot,                    relative_states.hpp
//                                avoidance::RelativeStates
//   orcamesh_msgs/AvoidanceStatus avoidance::Decision                     avoidance_status.hpp
//   orcamesh_msgs/MocapFrame     world::MocapFrame + names                world.hpp
//   (sim) nav_msgs/Odometry      world::OdometrySample (encode)           world.hpp
//
// Rules of every pair:
//   - encode_* is for a sender's own values: what does not fit the wire (a stamp outside
//     [0, 2^31) s, a name that is not a drone name, too many elements) is the sender's bug and
//     throws std::invalid_argument naming it. Only detections have a documented lossy case
//     (more than kMaxDetections).
//   - decode_* is for received samples: it never throws; a sample that cannot be converted
//     faithfully (malformed stamp, sizes, image layout, identity, mode) is refused with the
//     reason (Decoded<T>). Value ranges (finite numbers, unit quaternions, covariances) are
//     the mesh validator's (orcamesh/mesh/validate.hpp) and the cores' to refuse; the
//     validator runs first on every reader and uses the same bounds (bounds.hpp).
//   - decode(encode(x)) == x for every value the wire carries (each header lists what it does
//     not carry); stamps to the nanosecond, rotations to rounding.

#include "orcamesh/wire/avoidance_status.hpp"
#include "orcamesh/wire/bounds.hpp"
#include "orcamesh/wire/camera_info.hpp"
#include "orcamesh/wire/decoded.hpp"
#include "orcamesh/wire/detections.hpp"
#include "orcamesh/wire/image.hpp"
#include "orcamesh/wire/odometry.hpp"
#include "orcamesh/wire/relative_states.hpp"
#include "orcamesh/wire/time.hpp"
#include "orcamesh/wire/twist.hpp"
