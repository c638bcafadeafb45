#pragma once
// Stalls of the machine itself: wall-clock intervals in which a SCHED_FIFO 99 thread did not
// run (tests/pipeline/machine_stall_probe writes one "start_s end_s" line per stall, seconds
// of CLOCK_REALTIME, the clock of DDS source stamps and of the monitor's reception times).
// A virtual machine's host takes its cores away for 5 ms to seconds at a time; nothing on the
// stalled core runs, whatever its priority. The probe sees the stalls of the core it runs on:
// on the 2-core VM of this project, two probes pinned one per core found 60 % of their
// stalled time on both cores at once (0.82 s of 1.4 s in 20 s). A rate or a latency measured
// across such a stall says how the machine ran, not how the mesh did, and these let a
// measurement tell the two apart; check_rates bounds how much they may excuse.

#include <string>
#include <vector>

namespace orcamesh::observe {

struct Stall {
  double start_s = 0.0;  ///< wall clock, s
  double end_s = 0.0;    ///< wall clock, s; >= start_s
};

/// Reads a stall file. Throws std::runtime_error naming the file when it cannot be read, and
/// naming the line when a line is not two finite numbers "start end" with start <= end. A last
/// line without its newline is skipped: the probe may be writing it while this reads.
std::vector<Stall> read_stalls(const std::string& path);

/// Seconds of [from_s, to_s] covered by at least one stall (overlapping stalls count once).
double stalled_within(const std::vector<Stall>& stalls, double from_s, double to_s);

/// Whether any stall overlaps the open interval (from_s, to_s).
bool touched_by_stall(const std::vector<Stall>& stalls, double from_s, double to_s);

}  // namespace orcamesh::observe
