#pragma once
// Stalls of the machine itself: wall-clock intervals in which a SCHED_FIFO 99 thread did not
// run (tests/pipeline/machine_stall_probe writes one "start_s end_s" line per stall, seconds
// of CLOCK_REALTIME, the clock of DDS source stamps and of the monitor's reception times).
// On a virtual machine whose host takes its cores away for 5 ms to seconds at a time, every
// process stops together; a rate or a latency measured across such a stall says how the
// machine ran, not how the mesh did, and these let a measurement tell the two apart.

#include <string>
#include <vector>

namespace orcamesh::observe {

struct Stall {
  double start_s = 0.0;  ///< wall clock, s
  double end_s = 0.0;    ///< wall clock, s; >= start_s
};

/// Reads a stall file. Throws std::runtime_error naming the file when it cannot be read, and
/// naming the line when a line is not two finite numbers "start end" with start <= end.
std::vector<Stall> read_stalls(const std::string& path);

/// Seconds of [from_s, to_s] covered by at least one stall (overlapping stalls count once).
double stalled_within(const std::vector<Stall>& stalls, double from_s, double to_s);

/// Whether any stall overlaps the open interval (from_s, to_s).
bool touched_by_stall(const std::vector<Stall>& stalls, double from_s, double to_s);

}  // namespace orcamesh::observe
