#pragma once
// The ground-truth log of one run: an SQLite database written by a background thread from a
// bounded queue, and read back into a scoring::TrialRecord so a logged mesh run is scored by
// the same functions as an in-process trial. No DDS: the groundtruth_logger service converts
// each received sample into a row and push()es it from its reader callbacks.
//
// ## Never blocking the caller
// push() takes a mutex for a vector push_back and returns; when the queue holds
// queue_capacity rows the row is dropped and counted per table (a slow or stuck disk costs
// rows, never a DDS callback). The writer thread takes the whole queue at once and writes it
// in one transaction (WAL journal, synchronous=NORMAL: a crash of the logger loses at most the
// last transaction; a crash of any other process costs nothing). The table `drops` holds the
// running counts and is rewritten with every transaction and at close().
//
// ## Losing nothing it reports as kept
// A transaction that fails (disk full, a lock held longer than the busy timeout, an I/O error)
// is rolled back and its rows are counted per table as dropped (TableStats::write_failed); the
// next batch starts a fresh transaction, so the writer recovers as soon as the disk does.
// close() writes the final counts and closed_unix_s in one transaction, retried
// (WriterParams::close_attempts); when every attempt fails, WriterCounters says so
// (closing_row_written false, last_error). The file then holds every committed transaction.
// Each file is created with O_EXCL: an existing file is never reused, and the unique-name
// constructor never fails on a name taken by a run started in the same second.
//
// ## Schema (SI units; vectors as x, y, z columns; stamps are the samples' own stamps, s)
//   run(key TEXT PRIMARY KEY, value TEXT)
//       scenario, seed, versions, notes, started_unix_s, closed_unix_s
//   drone(name TEXT PRIMARY KEY, contact_radius_xy_m REAL, contact_half_height_m REAL)
//   mocap(stamp_s, drone, px, py, pz, vx, vy, vz, qw, qx, qy, qz)          world/mocap
//   detection(stamp_s, drone, tag_id, target, u_px, v_px, distance_m, decision_margin)
//   relative_state(stamp_s, drone, target, px, py, pz, vx, vy, vz, measured, age_s)
//       drone = the observer i, target = j; p = p_j - p_i, v = v_j - v_i, i's world-aligned
//       axes; measured = the message's `tracked` (updated by a measurement at its stamp)
//   velocity(stamp_s, drone, kind, vx, vy, vz, yaw_rate_radps)     kind: 'preferred' | 'command'
//       yaw_rate_radps: a command's yaw rate about world z (twist.angular.z, rad/s; 0 without
//       active yaw); 0 on preferred rows. A column added after the others: a file written
//       before it has none (a reader checks pragma_table_info, as load_drops does for
//       write_failed, and reads 0)
//   avoidance(stamp_s, drone, mode, mode_reason, pref_x, pref_y, pref_z, cmd_x, cmd_y, cmd_z,
//             feasible, largest_violation_mps)
//   correction(stamp_s, drone, target, ux, uy, uz, push_x, push_y, push_z, in_vo, active,
//              point_x, point_y, point_z, normal_x, normal_y, normal_z)
//       one per neighbour of each avoidance status; push and in_vo as scoring::Correction
//       (in_vo from the status: u points out of the obstacle, u · n > 0, exactly when the
//       relative velocity is inside it — see orca::Constraint)
//   event(stamp_s, drone, topic, kind, detail)     deadline misses, liveliness changes, ...
//   drops(table_name TEXT PRIMARY KEY, accepted INTEGER, dropped INTEGER, written INTEGER,
//         write_failed INTEGER)                  as TableStats

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "orcamesh/scoring/series.hpp"

namespace orcamesh::scoring::logdb {

using geometry::Quat;

struct RunMetadata {
  std::string scenario;
  std::uint64_t seed = 0;
  std::string versions;  ///< e.g. "orcamesh 0.1.0 (git abc123)"
  std::string notes;
  std::vector<std::pair<std::string, Ellipsoid>> drones;  ///< name, contact ellipsoid
};

struct MocapRow {
  double stamp_s = 0.0;
  std::string drone;
  Vec3 p_world_m = Vec3::Zero();
  Vec3 v_world_mps = Vec3::Zero();
  Quat q_world_body = Quat::Identity();
};
struct DetectionRow {
  double stamp_s = 0.0;
  std::string drone, target;
  int tag_id = -1;
  double u_px = 0.0, v_px = 0.0, distance_m = 0.0, decision_margin = 0.0;
};
struct RelativeStateRow {
  double stamp_s = 0.0;
  std::string drone, target;
  Vec3 p_rel_m = Vec3::Zero();
  Vec3 v_rel_mps = Vec3::Zero();
  bool measured = false;
  double age_s = 0.0;
};
struct VelocityRow {
  enum class Kind { Preferred, Command };
  double stamp_s = 0.0;
  std::string drone;
  Kind kind = Kind::Command;
  Vec3 v_mps = Vec3::Zero();
  double yaw_rate_radps = 0.0;  ///< a command's yaw rate about world z, rad/s; 0: none (and preferred rows)
};
struct AvoidanceRow {
  double stamp_s = 0.0;
  std::string drone;
  int mode = 0;
  std::string mode_reason;
  Vec3 v_preferred_mps = Vec3::Zero();
  Vec3 v_command_mps = Vec3::Zero();
  bool feasible = true;
  double largest_violation_mps = 0.0;
};
struct CorrectionRow {
  double stamp_s = 0.0;
  std::string drone, target;
  Vec3 u_mps = Vec3::Zero();
  Vec3 push_mps = Vec3::Zero();
  bool in_velocity_obstacle = false;
  bool active = false;
  Vec3 plane_point_mps = Vec3::Zero();
  Vec3 plane_normal = Vec3::UnitX();
};
struct EventRow {
  double stamp_s = 0.0;
  std::string drone, topic, kind, detail;
};

using Row = std::variant<MocapRow, DetectionRow, RelativeStateRow, VelocityRow, AvoidanceRow, CorrectionRow, EventRow>;
inline constexpr std::size_t kTables = std::variant_size_v<Row>;
/// Table name of variant alternative k ("mocap", "detection", ...).
const char* table_name(std::size_t k);

/// A CorrectionRow from one neighbour of an avoidance status (push and in_vo computed as the
/// header says).
CorrectionRow correction_row(double stamp_s, const std::string& drone, const std::string& target, const Vec3& u_mps,
                             const Vec3& plane_point_mps, const Vec3& plane_normal, bool active,
                             const Vec3& v_preferred_mps);

struct WriterParams {
  std::size_t queue_capacity = 200000;  ///< rows waiting for the disk, >= 1
  double max_batch_delay_s = 0.2;       ///< the writer commits at least this often (wall), > 0
  /// How long a transaction waits for a lock held by another connection (sqlite3_busy_timeout),
  /// s, finite, 0 to 600. In WAL mode readers never block the writer: this covers a second
  /// writer (the sqlite3 shell) and another process's checkpoint. Only the writer thread waits
  /// (push() never does); at 5 s a 200000-row queue outlasts the wait at any rate the mesh makes.
  double busy_timeout_s = 5.0;
  /// Attempts at close() to write the final counts and closed_unix_s, >= 1, and the pause
  /// between two attempts, s, finite, >= 0 (a full disk may get room back meanwhile).
  int close_attempts = 5;
  double close_retry_delay_s = 0.5;
  /// Test hook: called inside each transaction, after BEGIN and before the rows (by the writer
  /// thread; at close() by the closing thread), e.g. to simulate a slow disk. An exception from
  /// it fails that transaction as a disk error would. Empty by default.
  std::function<void()> in_transaction;
  void validate() const;
};

/// Rows of one table.
///   accepted:     push() returned true (the row was queued)
///   written:      committed to the file
///   dropped:      lost: refused by push() (queue full, or after close) + write_failed
///   write_failed: accepted, then lost with a transaction that failed and was rolled back
/// After close(): accepted == written + write_failed (nothing accepted is left unaccounted).
struct TableStats {
  std::uint64_t accepted = 0, dropped = 0, written = 0, write_failed = 0;
};

/// The writer's account of a run: the logger's final counters line (counter_fields()).
struct WriterCounters {
  std::array<TableStats, kTables> tables{};  ///< index = variant alternative
  std::uint64_t transactions_committed = 0;
  std::uint64_t transactions_failed = 0;  ///< rolled back; their rows are in write_failed
  bool closed = false;                    ///< close() has finished
  bool closing_row_written = false;       ///< closed_unix_s and the final counts are in the file
  int close_attempts = 0;                 ///< transactions close() tried, 0 before close()
  std::string last_error;                 ///< SQLite's message of the last failure; "" if none
};
/// The counters as (key, value) fields for the project's counters line
/// (orcamesh/node/counters.hpp), in this order, booleans as 0/1; last_error is text and not
/// among them:
///   <table>_accepted <table>_written <table>_dropped <table>_write_failed   each table, schema order
///   transactions_committed transactions_failed closed closing_row_written close_attempts
std::vector<std::pair<std::string, double>> counter_fields(const WriterCounters& c);

/// Where the unique-name constructor creates its file:
/// <dir>/<prefix><UTC yyyymmddTHHMMSS.mmm>Z_<pid>[_<n>].db, n = 2, 3, ... when taken.
struct UniqueFileIn {
  std::string dir = ".";
  std::string prefix = "groundtruth_";
};

/// Owns the database file and the writer thread. Thread-safe: push() from any thread.
class LogWriter {
 public:
  /// Creates `path` (O_EXCL; throws std::runtime_error naming it when it exists or cannot be
  /// created: one database per run), writes the schema and the run metadata, starts the writer.
  /// On failure nothing is left behind.
  LogWriter(const std::string& path, const RunMetadata& meta, WriterParams params = {});
  /// As above in a new file named as UniqueFileIn says (never fails on a taken name).
  LogWriter(const UniqueFileIn& where, const RunMetadata& meta, WriterParams params = {});
  ~LogWriter();
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  /// The database file.
  const std::string& path() const;
  /// Queues a row; false when the queue is full (the row is dropped and counted). Non-finite
  /// numbers are stored as NULL. Never waits for the disk. After close(): false, counted.
  bool push(Row row);
  /// Writes what is queued, then the final counts and the close time (retried as
  /// WriterParams says), closes the file. Never throws: the outcome is in the counters.
  /// Idempotent: a second call returns the first call's counters.
  WriterCounters close();
  /// Now (live; refused pushes after close() keep counting).
  WriterCounters counters() const;
  /// Per table (index = variant alternative); counters().tables.
  std::array<TableStats, kTables> stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Reads a run back: drones with their shapes and truth, estimates, corrections, commands.
/// Throws std::runtime_error naming the file when it cannot be read.
TrialRecord load_trial_record(const std::string& path);
/// The run table as key/value pairs.
std::vector<std::pair<std::string, std::string>> load_run_metadata(const std::string& path);
/// The drops table (write_failed is 0 in a file written before that column existed).
std::vector<std::pair<std::string, TableStats>> load_drops(const std::string& path);

}  // namespace orcamesh::scoring::logdb
