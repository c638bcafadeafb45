#include "orcamesh/groundtruth_logger/recording.hpp"

#include <algorithm>
#include <stdexcept>

#include "orcamesh/node/counters.hpp"
#include "orcamesh/world/scenario.hpp"

namespace orcamesh::groundtruth_logger {

Recording make_recording(const RecordingOptions& o) {
  Recording r;
  r.meta.scenario = o.scenario_path;
  r.meta.seed = o.seed;
  r.meta.notes = o.notes;
  r.meta.versions = "orcamesh groundtruth_logger";
  r.drones = o.drones;
  if (!o.scenario_path.empty()) {
    // The same plain scenario file the sim and the pilots fly (a mesh trial's carries its seed).
    const world::Scenario sc = world::load_scenario_file(o.scenario_path);
    if (o.seed == 0) r.meta.seed = sc.seed;
    for (std::size_t i = 0; i < sc.drones.size(); ++i) {
      const auto& d = sc.drones[i];
      if (o.drones.empty() || std::find(o.drones.begin(), o.drones.end(), d.name) != o.drones.end()) {
        r.meta.drones.emplace_back(d.name, sc.body.contact);
      }
      for (const auto& t : d.tags.empty() ? world::default_tags(i) : d.tags) r.tag_to_drone[t.id] = d.name;
    }
    if (r.drones.empty()) {
      for (const auto& [name, shape] : r.meta.drones) r.drones.push_back(name);
    }
    for (const world::RigCamera& c : sc.rig) r.rig_cameras.push_back(c.name);
  } else {
    for (const std::string& d : o.drones) r.meta.drones.emplace_back(d, world::BodyParams{}.contact);
  }
  if (r.drones.empty()) throw std::invalid_argument("--drones or --scenario must name at least one drone");
  return r;
}

std::string counters_line(const std::string& ns, const scoring::logdb::WriterCounters& c,
                          std::uint64_t rejected_samples) {
  node::CountersLine line;
  line.service = "groundtruth_logger";
  line.drone = ns;
  for (auto& [key, value] : scoring::logdb::counter_fields(c)) line.add(std::move(key), value);
  line.add("rejected_samples", static_cast<double>(rejected_samples));
  return node::format_counters_line(line);
}

std::string detection_target(const std::string& named, int tag_id, const std::map<int, std::string>& tag_to_drone) {
  if (!named.empty()) return named;
  const auto it = tag_to_drone.find(tag_id);
  return it == tag_to_drone.end() ? std::string() : it->second;
}

}  // namespace orcamesh::groundtruth_logger
