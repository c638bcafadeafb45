#pragma once
// Values handed to services: endpoint events, per-endpoint counters, sample metadata.
// Plain value types, no Fast DDS.

#include <array>
#include <cstdint>
#include <functional>
#include <string>

namespace orcamesh::mesh {

/// A requested (reader) or offered (writer) deadline was missed: no sample within the period.
/// Fires about once per missed period while data is missing.
struct DeadlineMissed {
  std::uint64_t total_count = 0;  ///< misses since the endpoint was created
  std::int32_t count_change = 0;  ///< misses since the previous event
};

/// Reader side: the number of live matched writers changed (a writer appeared, died or left).
/// Writer side: the writer itself failed to assert its liveliness (alive_count stays 0).
struct LivelinessChanged {
  std::int32_t alive_count = 0;       ///< writers currently alive
  std::int32_t not_alive_count = 0;   ///< matched writers whose lease expired
  std::int32_t alive_change = 0;      ///< change of alive_count since the previous event
  std::int32_t not_alive_change = 0;  ///< change of not_alive_count since the previous event
};

/// The number of matched remote endpoints changed.
struct MatchChanged {
  std::int32_t current_count = 0;
  std::int32_t current_count_change = 0;
};

/// Callbacks run on a Fast DDS thread. They must only hand over (set a flag, push into a
/// queue, notify) and return: no blocking, no mesh calls other than Writer/Reader::stats()
/// and Writer::write(). Any may be empty.
struct EndpointEvents {
  std::function<void(const DeadlineMissed&)> on_deadline_missed;
  std::function<void(const LivelinessChanged&)> on_liveliness_changed;
  std::function<void(const MatchChanged&)> on_matched;
};

/// Counters of one endpoint since its creation (a consistent-enough snapshot: each counter is
/// read atomically, not all together).
struct EndpointStats {
  std::string topic;  ///< full DDS topic name, e.g. "rt/drone1/odometry"
  std::string type;   ///< DDS type name, e.g. "nav_msgs::msg::dds_::Odometry_"
  bool is_writer = false;
  std::uint64_t sent = 0;               ///< writer: samples written successfully
  std::uint64_t write_failures = 0;     ///< writer: write() calls DDS refused
  std::uint64_t received = 0;           ///< reader: samples taken (valid + rejected)
  std::uint64_t rejected = 0;           ///< reader: samples the validation hook dropped
  std::uint64_t deadline_misses = 0;    ///< offered (writer) / requested (reader) misses
  std::uint64_t liveliness_losses = 0;  ///< writer: liveliness lost; reader: writers lost
  std::uint64_t incompatible_qos = 0;   ///< remote endpoints refused for incompatible QoS
  std::uint64_t samples_lost = 0;       ///< reader: samples DDS reports lost (best effort gaps)
  std::int32_t matched = 0;             ///< currently matched remote endpoints
  std::string last_rejection;           ///< reason of the last rejected sample ("" if none)
};

/// Metadata of one delivered sample.
struct SampleMeta {
  double source_time_s = 0.0;     ///< writer's wall clock when written (DDS source timestamp)
  double reception_time_s = 0.0;  ///< this reader's wall clock at reception
  std::array<std::uint8_t, 16> writer_guid{};  ///< the writer that sent it (RTPS GUID bytes)
};

/// "01.0f.ab...|0.0.1.3" style text of a GUID (prefix | entity id), for logs.
std::string guid_to_string(const std::array<std::uint8_t, 16>& guid);

}  // namespace orcamesh::mesh
