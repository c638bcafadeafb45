#pragma once
// What the ground-truth logger records, DDS-free (target orcamesh::logger_recording): the run's
// metadata and drones from the options and the scenario, the owner of every tag, and the
// logger's counters line. orcamesh_groundtruth_logger's shell and recorder.hpp use it.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "orcamesh/scoring/logdb.hpp"

namespace orcamesh::groundtruth_logger {

struct RecordingOptions {
  std::string scenario_path;        ///< a plain scenario file; empty: none (then drones are required)
  std::vector<std::string> drones;  ///< the drones to record; empty: the scenario's
  std::uint64_t seed = 0;           ///< the run's seed; 0: the scenario's
  std::string notes;                ///< free text stored with the run
};

struct Recording {
  scoring::logdb::RunMetadata meta;   ///< drones with their contact ellipsoids (the scenario's, or the default body's)
  std::vector<std::string> drones;    ///< the drones whose topics are read, in the options' (or scenario's) order
  std::map<int, std::string> tag_to_drone;  ///< every tag of the scenario and its drone (empty without one)
  /// The names of the cameras of the scenario's rig (`rig:`, world/rig.hpp), in rig order;
  /// empty without a `rig:` (every drone carries only the forward camera, camera 0). Camera 0
  /// is on camera/image and camera/camera_info, camera k >= 1 on camera/<name>/image and
  /// camera/<name>/camera_info (mesh::topics::rig_camera_image, rig_camera_info).
  std::vector<std::string> rig_cameras;
};

/// The recording of `o`: with a scenario, its drones named in o.drones (all when empty), its
/// seed unless o.seed is set, every drone's tags (default_tags(i) when it lists none) and its
/// rig's camera names; without one, o.drones with the default body's contact ellipsoid. Throws
/// std::invalid_argument when no drone is named, and what load_scenario_file throws.
Recording make_recording(const RecordingOptions& o);

/// The logger's counters line (node::CountersLine, counters.hpp) of the writer's counters and
/// the samples its readers refused (Recorder::rejected_samples):
///   counters groundtruth_logger <ns>: mocap_accepted=N ... (logdb::counter_fields) rejected_samples=N
std::string counters_line(const std::string& ns, const scoring::logdb::WriterCounters& c,
                          std::uint64_t rejected_samples);

/// The detection's drone: `named` (the detector's other_drone) when set, else the owner of
/// tag_id in tag_to_drone, else empty.
std::string detection_target(const std::string& named, int tag_id, const std::map<int, std::string>& tag_to_drone);

}  // namespace orcamesh::groundtruth_logger
