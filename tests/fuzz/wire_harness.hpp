#pragma once
// What every message harness does with its bytes, in the order a service's reader does it:
//   1. the bytes are a serialized payload (4-byte CDR encapsulation + body), deserialized by
//      the type support every Reader and Writer registers (mesh::CheckedPubSubType of the
//      generated PubSubType, orcamesh/mesh/type_support.hpp);
//   2. the mesh's validator, mesh::check(sample, ctx), with the topic's namespace "drone1";
//   3. only then the wire decode into core values and the node the service feeds them to
//      (fuzz_<message>.cpp, mirroring services/<x>/<x>_main.cpp).
// A decode that refuses a sample the validator passed is reported as a bug (wire.hpp: "a
// decode refuses nothing the validator accepts"), except where a header documents it.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>

#include <fastrtps/rtps/common/SerializedPayload.h>

#include "orcamesh/drone/node_params.hpp"
#include "orcamesh/drone/pipeline_params.hpp"
#include "orcamesh/mesh/type_support.hpp"
#include "orcamesh/mesh/validate.hpp"
#include "orcamesh/world/scenario.hpp"

namespace orcamesh::fuzz {

/// The namespace of the topic every message harness reads (the seeds are drone1's).
inline const mesh::ValidationContext& context() {
  static const mesh::ValidationContext ctx{"drone1"};
  return ctx;
}

/// The sample as a reader receives it from `data`, or std::nullopt when the type support
/// refuses the bytes (the reader never sees such a sample).
template <class PubSubType>
std::optional<typename PubSubType::type> receive(const std::uint8_t* data, std::size_t size) {
  static mesh::CheckedPubSubType<PubSubType> type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  typename PubSubType::type sample;
  if (!type.deserialize(&payload, &sample)) return std::nullopt;
  return sample;
}

/// The sample when it passed the mesh's validator (what reaches a service's callback).
template <class PubSubType>
std::optional<typename PubSubType::type> receive_valid(const std::uint8_t* data, std::size_t size) {
  auto sample = receive<PubSubType>(data, size);
  if (!sample || mesh::check(*sample, context())) return std::nullopt;
  return sample;
}

/// Aborts (a finding) when `decoded` refused a sample that the validator had accepted.
template <class D>
void expect_decoded(const D& decoded, const char* what) {
  if (!decoded) {
    std::fprintf(stderr, "%s refused a sample the validator accepted: %s\n", what, decoded.reason().c_str());
    std::abort();
  }
}

/// drone1's node parameters in the head-on scenario with the default pipeline, as the drone
/// services build them (drone::make_node_params of the scenario's on-board setup).
inline const drone::NodeParams& node_params() {
  static const drone::NodeParams p = [] {
    const world::Scenario s = world::head_on_scenario(1);
    return drone::make_node_params(drone::make_pipeline_params(s, 0, drone::PipelineConfig{}),
                                   node::StatesOn::kInputs, s.camera.rate_hz);
  }();
  return p;
}

}  // namespace orcamesh::fuzz
