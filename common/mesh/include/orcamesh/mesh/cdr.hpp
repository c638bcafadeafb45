#pragma once
// A sample as the bytes DDS puts on the wire, and back: the generated type support's CDR with its
// 4-byte encapsulation header (plain CDR, XCDR1, in the machine's byte order: 00 01 00 00 little
// endian), which is what a ROS 2 bag stores per message (orcamesh::bag). Encode and decode side
// by side; PubSubType is a fastddsgen type support, e.g. geometry_msgs::msg::TwistStampedPubSubType.

#include <cstdint>
#include <cstring>
#include <vector>

#include "orcamesh/mesh/type_support.hpp"

namespace orcamesh::mesh {

/// The sample's serialized form. Throws std::runtime_error when the type support refuses it
/// (e.g. a bounded string beyond its bound).
template <class PubSubType>
std::vector<std::uint8_t> to_cdr(const typename PubSubType::type& sample) {
  PubSubType ts;
  auto* data = const_cast<typename PubSubType::type*>(&sample);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(ts.getSerializedSizeProvider(data)());
  if (!ts.serialize(data, &payload)) throw std::runtime_error("to_cdr: the type support refused the sample");
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

/// Decodes `bytes` into `out`: false (and `out` a default sample) for bytes that are not a sample
/// of this type (CheckedPubSubType's rule: never throws, never leaves a half-read sample).
template <class PubSubType>
bool from_cdr(const std::vector<std::uint8_t>& bytes, typename PubSubType::type& out) {
  CheckedPubSubType<PubSubType> ts;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  if (!bytes.empty()) std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  return ts.deserialize(&payload, &out);
}

}  // namespace orcamesh::mesh
