#pragma once
// Every generated message type and type support of idl/ (fastddsgen, ROS 2 naming).
// Message types are in <package>::msg, type supports are <Type>PubSubType next to them.

#include "builtin_interfaces/msg/TimePubSubTypes.h"
#include "geometry_msgs/msg/TwistStampedPubSubTypes.h"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "orcamesh_msgs/msg/AvoidanceStatusPubSubTypes.h"
#include "orcamesh_msgs/msg/DetectionsPubSubTypes.h"
#include "orcamesh_msgs/msg/MeshStatsPubSubTypes.h"
#include "orcamesh_msgs/msg/MocapFramePubSubTypes.h"
#include "orcamesh_msgs/msg/RelativeStatesPubSubTypes.h"
#include "sensor_msgs/msg/CameraInfoPubSubTypes.h"
#include "sensor_msgs/msg/ImagePubSubTypes.h"
