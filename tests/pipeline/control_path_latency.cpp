// control_path_latency: the control-path latency of running drones, measured from outside.
//
// For each drone it reads rt/<d>/camera/camera_info, rt/<d>/detections, rt/<d>/relative_states
// and rt/<d>/cmd_velocity (an observer: it writes nothing) and follows each camera frame:
//   image stamp S    detections header.stamp (the detector copies the image's stamp); the sim
//                    writes camera_info (latched) with every 30th frame, with that frame's stamp,
//                    right after the image, so for those frames its DDS source time is when the
//                    image was published: the "image published" figures are over those frames
//                    only (no_camera_info counts the others)
//   relative_states  the estimator's update for that frame: the first one written after the
//                    detections were (the estimator works through its inbox in order; its
//                    stamp is the filter time, which is the newest odometry when that is newer
//                    than the frame, so the stamp alone does not identify it; the number whose
//                    stamp is exactly S is printed)
//   cmd_velocity     the first one written after that relative_states sample: the avoidance
//                    decides on every relative_states sample, in arrival order
// Times are the writers' DDS source time stamps (this host's wall clock, so one host only),
// not this process' reception time, so the observer's own scheduling does not count:
//   image stamp -> detections / relative_states / cmd_velocity written
//   image published (camera_info written) -> detections written  (image transport + detector)
//   image published -> cmd_velocity written
//   detections written -> cmd_velocity written                    (estimator + ORCA + 2 hops)
// The image-stamp figures equal the image-published ones plus the simulator's render time as
// long as the simulator keeps real time; after a slip (it never catches up) its stamps lag the
// wall clock and only the image-published figures mean anything.
//
//   control_path_latency --observe drone1 --observe drone2 --duration 12 [--warmup 3] [mesh options]
// Prints, per drone and for all drones together, median and 99th percentile of each latency
// in ms, and exits 1 when no frame could be followed to a command. With --stalls FILE (the
// machine_stall_probe's record of when the machine itself stopped), it also prints image
// stamp -> cmd_velocity over the frames that no machine stall overlapped, and how many did.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "orcamesh/mesh/mesh.hpp"
#include "orcamesh/observe/stalls.hpp"

namespace mesh = orcamesh::mesh;
namespace observe = orcamesh::observe;

namespace {

using DetT = orcamesh_msgs::msg::DetectionsPubSubType;
using InfoT = sensor_msgs::msg::CameraInfoPubSubType;
using RelT = orcamesh_msgs::msg::RelativeStatesPubSubType;
using TwistT = geometry_msgs::msg::TwistStampedPubSubType;

struct Stamped {
  double stamp_s;   // header stamp
  double written_s; // DDS source time stamp (writer's wall clock)
};

struct Streams {
  std::mutex m;
  std::vector<Stamped> info, detections, relative, cmd;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

struct Result {
  std::vector<double> det_ms, rel_ms, cmd_ms, pub_det_ms, pub_cmd_ms, det_cmd_ms;
  std::vector<double> cmd_clear_ms;  // image stamp -> cmd of the frames no machine stall touched
  std::size_t frames = 0, unpaired_rel = 0, unpaired_cmd = 0, rel_stamp_equal = 0, no_info = 0, in_stall = 0;
};

const Stamped* first_written_after(const std::vector<Stamped>& v, double t) {
  auto it = std::lower_bound(v.begin(), v.end(), t, [](const Stamped& a, double x) { return a.written_s < x; });
  return it == v.end() ? nullptr : &*it;
}

Result pair_up(Streams& s, double from_s, const std::vector<observe::Stall>& stalls) {
  std::lock_guard<std::mutex> lock(s.m);
  Result r;
  auto by_written = [](const Stamped& a, const Stamped& b) { return a.written_s < b.written_s; };
  std::sort(s.relative.begin(), s.relative.end(), by_written);
  std::sort(s.cmd.begin(), s.cmd.end(), by_written);
  std::map<double, double> info_written;  // stamp -> written
  for (const Stamped& x : s.info) info_written.emplace(x.stamp_s, x.written_s);
  for (const Stamped& d : s.detections) {
    if (d.written_s < from_s) continue;
    ++r.frames;
    const Stamped* rel = first_written_after(s.relative, d.written_s);
    if (rel == nullptr || rel->written_s - d.written_s > 0.1) {
      ++r.unpaired_rel;
      continue;
    }
    if (rel->stamp_s == d.stamp_s) ++r.rel_stamp_equal;
    const Stamped* cmd = first_written_after(s.cmd, rel->written_s);
    if (cmd == nullptr || cmd->written_s - rel->written_s > 0.1) {
      ++r.unpaired_cmd;
      continue;
    }
    r.det_ms.push_back(1e3 * (d.written_s - d.stamp_s));
    r.rel_ms.push_back(1e3 * (rel->written_s - d.stamp_s));
    r.cmd_ms.push_back(1e3 * (cmd->written_s - d.stamp_s));
    if (touched_by_stall(stalls, d.stamp_s, cmd->written_s)) {
      ++r.in_stall;
    } else {
      r.cmd_clear_ms.push_back(1e3 * (cmd->written_s - d.stamp_s));
    }
    r.det_cmd_ms.push_back(1e3 * (cmd->written_s - d.written_s));
    if (auto it = info_written.find(d.stamp_s); it != info_written.end()) {
      r.pub_det_ms.push_back(1e3 * (d.written_s - it->second));
      r.pub_cmd_ms.push_back(1e3 * (cmd->written_s - it->second));
    } else {
      ++r.no_info;
    }
  }
  return r;
}

void print(const std::string& who, const Result& r, bool with_stalls) {
  std::printf("%s: frames=%zu followed_to_cmd=%zu no_relative_states=%zu no_cmd=%zu relative_states_stamp_equal_image=%zu "
              "no_camera_info=%zu",
              who.c_str(), r.frames, r.cmd_ms.size(), r.unpaired_rel, r.unpaired_cmd, r.rel_stamp_equal, r.no_info);
  if (with_stalls) std::printf(" frames_in_machine_stalls=%zu", r.in_stall);
  std::printf("\n");
  auto line = [&](const char* what, const std::vector<double>& v) {
    std::printf("%s: %-38s n=%zu median_ms=%.2f p99_ms=%.2f max_ms=%.2f\n", who.c_str(), what, v.size(),
                percentile(v, 0.5), percentile(v, 0.99), v.empty() ? NAN : *std::max_element(v.begin(), v.end()));
  };
  line("image_stamp->detections_written", r.det_ms);
  line("image_stamp->relative_states_written", r.rel_ms);
  line("image_stamp->cmd_velocity_written", r.cmd_ms);
  line("image_published->detections_written", r.pub_det_ms);
  line("image_published->cmd_velocity_written", r.pub_cmd_ms);
  line("detections_written->cmd_velocity_written", r.det_cmd_ms);
  if (with_stalls) line("image_stamp->cmd_velocity_outside_stalls", r.cmd_clear_ms);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"control_path_latency: image stamp -> published command latency of running drones (observer)"};
  std::vector<std::string> drones;
  double duration_s = 12.0, warmup_s = 3.0;
  app.add_option("--observe", drones, "drone to observe (repeat)")->required();
  app.add_option("--duration", duration_s, "seconds to observe, the warm-up included")->check(CLI::Range(0.5, 3600.0));
  app.add_option("--warmup", warmup_s, "ignore frames of the first S seconds")->check(CLI::Range(0.0, 3600.0));
  std::string stalls_path;
  app.add_option("--stalls", stalls_path,
                 "stalls of the machine (machine_stall_probe --out, read at the end): also give image stamp -> "
                 "cmd_velocity over the frames whose [stamp, cmd written] no stall overlaps, and count the others");
  mesh::MeshOptions mesh_options;
  mesh_options.add_to(app);
  CLI11_PARSE(app, argc, argv);
  try {
    auto& stop = mesh::ShutdownSignal::install();
    mesh::MeshConfig cfg = mesh_options.resolve();
    cfg.drone = std::string(mesh::topics::world);
    mesh::Participant participant(cfg, "latency_bench");
    std::map<std::string, Streams> streams;
    for (const std::string& d : drones) streams[d];
    std::vector<mesh::Reader<InfoT>> info_readers;
    std::vector<mesh::Reader<DetT>> det_readers;
    std::vector<mesh::Reader<RelT>> rel_readers;
    std::vector<mesh::Reader<TwistT>> cmd_readers;
    for (const std::string& d : drones) {
      Streams* s = &streams[d];
      mesh::ReaderHandlers<sensor_msgs::msg::CameraInfo> hi;
      hi.on_sample = [s](const sensor_msgs::msg::CameraInfo& m, const mesh::SampleMeta& meta) {
        std::lock_guard<std::mutex> lock(s->m);
        s->info.push_back({mesh::to_seconds(m.header().stamp()), meta.source_time_s});
      };
      info_readers.push_back(participant.make_reader<InfoT>(mesh::topics::camera_info, mesh::QosKind::status,
                                                            std::move(hi), {}, d));
      mesh::ReaderHandlers<orcamesh_msgs::msg::Detections> hd;
      hd.on_sample = [s](const orcamesh_msgs::msg::Detections& m, const mesh::SampleMeta& meta) {
        std::lock_guard<std::mutex> lock(s->m);
        s->detections.push_back({mesh::to_seconds(m.header().stamp()), meta.source_time_s});
      };
      det_readers.push_back(participant.make_reader<DetT>(mesh::topics::detections, mesh::QosKind::control,
                                                          std::move(hd), {}, d));
      mesh::ReaderHandlers<orcamesh_msgs::msg::RelativeStates> hr;
      hr.on_sample = [s](const orcamesh_msgs::msg::RelativeStates& m, const mesh::SampleMeta& meta) {
        std::lock_guard<std::mutex> lock(s->m);
        s->relative.push_back({mesh::to_seconds(m.header().stamp()), meta.source_time_s});
      };
      rel_readers.push_back(participant.make_reader<RelT>(mesh::topics::relative_states, mesh::QosKind::control,
                                                          std::move(hr), {}, d));
      mesh::ReaderHandlers<geometry_msgs::msg::TwistStamped> hc;
      hc.on_sample = [s](const geometry_msgs::msg::TwistStamped& m, const mesh::SampleMeta& meta) {
        std::lock_guard<std::mutex> lock(s->m);
        s->cmd.push_back({mesh::to_seconds(m.header().stamp()), meta.source_time_s});
      };
      cmd_readers.push_back(participant.make_reader<TwistT>(mesh::topics::cmd_velocity, mesh::QosKind::control,
                                                            std::move(hc), {}, d));
    }
    const double from_s = mesh::wall_now_s() + warmup_s;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(duration_s);
    while (!stop.requested() && std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    // Readers closed first: no handler runs while the streams are paired.
    info_readers.clear();
    det_readers.clear();
    rel_readers.clear();
    cmd_readers.clear();
    const std::vector<observe::Stall> stalls =
        stalls_path.empty() ? std::vector<observe::Stall>{} : observe::read_stalls(stalls_path);
    const bool with_stalls = !stalls_path.empty();
    if (with_stalls) std::printf("machine stalls read: %zu\n", stalls.size());
    Result all;
    for (const std::string& d : drones) {
      const Result r = pair_up(streams[d], from_s, stalls);
      print(d, r, with_stalls);
      all.in_stall += r.in_stall;
      all.cmd_clear_ms.insert(all.cmd_clear_ms.end(), r.cmd_clear_ms.begin(), r.cmd_clear_ms.end());
      all.frames += r.frames;
      all.unpaired_rel += r.unpaired_rel;
      all.unpaired_cmd += r.unpaired_cmd;
      all.rel_stamp_equal += r.rel_stamp_equal;
      all.no_info += r.no_info;
      all.pub_det_ms.insert(all.pub_det_ms.end(), r.pub_det_ms.begin(), r.pub_det_ms.end());
      all.pub_cmd_ms.insert(all.pub_cmd_ms.end(), r.pub_cmd_ms.begin(), r.pub_cmd_ms.end());
      all.det_cmd_ms.insert(all.det_cmd_ms.end(), r.det_cmd_ms.begin(), r.det_cmd_ms.end());
      all.det_ms.insert(all.det_ms.end(), r.det_ms.begin(), r.det_ms.end());
      all.rel_ms.insert(all.rel_ms.end(), r.rel_ms.begin(), r.rel_ms.end());
      all.cmd_ms.insert(all.cmd_ms.end(), r.cmd_ms.begin(), r.cmd_ms.end());
    }
    print("all", all, with_stalls);
    return all.cmd_ms.empty() ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "control_path_latency: %s\n", e.what());
    return 1;
  }
}
