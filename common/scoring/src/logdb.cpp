#include "orcamesh/scoring/logdb.hpp"

#include <sqlite3.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace orcamesh::scoring::logdb {
namespace {

constexpr const char* kNames[kTables] = {"mocap", "detection", "relative_state", "velocity",
                                         "avoidance", "correction", "event"};

constexpr const char* kSchema = R"sql(
PRAGMA journal_mode=WAL;
PRAGMA synchronous=NORMAL;
CREATE TABLE run(key TEXT PRIMARY KEY, value TEXT);
CREATE TABLE drone(name TEXT PRIMARY KEY, contact_radius_xy_m REAL, contact_half_height_m REAL);
CREATE TABLE mocap(stamp_s REAL, drone TEXT, px REAL, py REAL, pz REAL, vx REAL, vy REAL, vz REAL,
                   qw REAL, qx REAL, qy REAL, qz REAL);
CREATE TABLE detection(stamp_s REAL, drone TEXT, tag_id INTEGER, target TEXT, u_px REAL, v_px REAL,
                       distance_m REAL, decision_margin REAL);
CREATE TABLE relative_state(stamp_s REAL, drone TEXT, target TEXT, px REAL, py REAL, pz REAL,
                            vx REAL, vy REAL, vz REAL, measured INTEGER, age_s REAL);
CREATE TABLE velocity(stamp_s REAL, drone TEXT, kind TEXT, vx REAL, vy REAL, vz REAL);
CREATE TABLE avoidance(stamp_s REAL, drone TEXT, mode INTEGER, mode_reason TEXT, pref_x REAL, pref_y REAL,
                       pref_z REAL, cmd_x REAL, cmd_y REAL, cmd_z REAL, feasible INTEGER,
                       largest_violation_mps REAL);
CREATE TABLE correction(stamp_s REAL, drone TEXT, target TEXT, ux REAL, uy REAL, uz REAL, push_x REAL,
                        push_y REAL, push_z REAL, in_vo INTEGER, active INTEGER, point_x REAL, point_y REAL,
                        point_z REAL, normal_x REAL, normal_y REAL, normal_z REAL);
CREATE TABLE event(stamp_s REAL, drone TEXT, topic TEXT, kind TEXT, detail TEXT);
CREATE TABLE drops(table_name TEXT PRIMARY KEY, accepted INTEGER, dropped INTEGER, written INTEGER);
)sql";

constexpr const char* kInsert[kTables] = {
    "INSERT INTO mocap VALUES(?,?,?,?,?,?,?,?,?,?,?,?)",
    "INSERT INTO detection VALUES(?,?,?,?,?,?,?,?)",
    "INSERT INTO relative_state VALUES(?,?,?,?,?,?,?,?,?,?,?)",
    "INSERT INTO velocity VALUES(?,?,?,?,?,?)",
    "INSERT INTO avoidance VALUES(?,?,?,?,?,?,?,?,?,?,?,?)",
    "INSERT INTO correction VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
    "INSERT INTO event VALUES(?,?,?,?,?)",
};

struct Db {
  sqlite3* db = nullptr;
  std::string path;
  Db() = default;
  Db(Db&& o) noexcept : db(o.db), path(std::move(o.path)) { o.db = nullptr; }
  Db& operator=(Db&&) = delete;
  Db(const Db&) = delete;
  ~Db() {
    if (db != nullptr) sqlite3_close(db);
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("logdb " + path + ": " + what + ": " + (db ? sqlite3_errmsg(db) : "no database"));
  }
  void exec(const char* sql) const {
    char* err = nullptr;
    if (sqlite3_exec(db, sql, nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string msg = err ? err : "?";
      sqlite3_free(err);
      throw std::runtime_error("logdb " + path + ": " + msg);
    }
  }
};

struct Stmt {
  sqlite3_stmt* s = nullptr;
  int i = 0;
  Stmt(const Db& db, const char* sql) {
    if (sqlite3_prepare_v2(db.db, sql, -1, &s, nullptr) != SQLITE_OK) db.fail(std::string("prepare ") + sql);
  }
  ~Stmt() { sqlite3_finalize(s); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  Stmt& num(double v) {
    ++i;
    if (std::isfinite(v)) {
      sqlite3_bind_double(s, i, v);
    } else {
      sqlite3_bind_null(s, i);
    }
    return *this;
  }
  Stmt& integer(long long v) {
    sqlite3_bind_int64(s, ++i, v);
    return *this;
  }
  Stmt& text(const std::string& v) {
    sqlite3_bind_text(s, ++i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& vec(const Vec3& v) { return num(v.x()).num(v.y()).num(v.z()); }
  void run(const Db& db) {
    if (sqlite3_step(s) != SQLITE_DONE) db.fail("insert");
    sqlite3_reset(s);
    sqlite3_clear_bindings(s);
    i = 0;
  }
  // Reading.
  bool next() { return sqlite3_step(s) == SQLITE_ROW; }
  double col(int c) const {
    return sqlite3_column_type(s, c) == SQLITE_NULL ? std::nan("") : sqlite3_column_double(s, c);
  }
  long long col_int(int c) const { return sqlite3_column_int64(s, c); }
  std::string col_text(int c) const {
    const unsigned char* t = sqlite3_column_text(s, c);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  Vec3 col_vec(int c) const { return Vec3(col(c), col(c + 1), col(c + 2)); }
};

void bind(Stmt& st, const MocapRow& r) {
  st.num(r.stamp_s).text(r.drone).vec(r.p_world_m).vec(r.v_world_mps);
  st.num(r.q_world_body.w()).num(r.q_world_body.x()).num(r.q_world_body.y()).num(r.q_world_body.z());
}
void bind(Stmt& st, const DetectionRow& r) {
  st.num(r.stamp_s).text(r.drone).integer(r.tag_id).text(r.target).num(r.u_px).num(r.v_px).num(r.distance_m).num(
      r.decision_margin);
}
void bind(Stmt& st, const RelativeStateRow& r) {
  st.num(r.stamp_s).text(r.drone).text(r.target).vec(r.p_rel_m).vec(r.v_rel_mps).integer(r.measured ? 1 : 0).num(
      r.age_s);
}
void bind(Stmt& st, const VelocityRow& r) {
  st.num(r.stamp_s).text(r.drone).text(r.kind == VelocityRow::Kind::Preferred ? "preferred" : "command").vec(r.v_mps);
}
void bind(Stmt& st, const AvoidanceRow& r) {
  st.num(r.stamp_s).text(r.drone).integer(r.mode).text(r.mode_reason).vec(r.v_preferred_mps).vec(r.v_command_mps);
  st.integer(r.feasible ? 1 : 0).num(r.largest_violation_mps);
}
void bind(Stmt& st, const CorrectionRow& r) {
  st.num(r.stamp_s).text(r.drone).text(r.target).vec(r.u_mps).vec(r.push_mps);
  st.integer(r.in_velocity_obstacle ? 1 : 0).integer(r.active ? 1 : 0).vec(r.plane_point_mps).vec(r.plane_normal);
}
void bind(Stmt& st, const EventRow& r) { st.num(r.stamp_s).text(r.drone).text(r.topic).text(r.kind).text(r.detail); }

double unix_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

Db open_read(const std::string& path) {
  Db db;
  db.path = path;
  if (sqlite3_open_v2(path.c_str(), &db.db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) db.fail("open");
  return db;
}

}  // namespace

const char* table_name(std::size_t k) { return k < kTables ? kNames[k] : "?"; }

CorrectionRow correction_row(double stamp_s, const std::string& drone, const std::string& target, const Vec3& u_mps,
                             const Vec3& plane_point_mps, const Vec3& plane_normal, bool active,
                             const Vec3& v_preferred_mps) {
  CorrectionRow r;
  r.stamp_s = stamp_s;
  r.drone = drone;
  r.target = target;
  r.u_mps = u_mps;
  r.plane_point_mps = plane_point_mps;
  r.plane_normal = plane_normal;
  r.active = active;
  r.push_mps = correction_push(plane_point_mps, plane_normal, v_preferred_mps);
  r.in_velocity_obstacle = u_mps.dot(plane_normal) > 0.0;
  return r;
}

void WriterParams::validate() const {
  if (queue_capacity < 1) throw std::invalid_argument("WriterParams.queue_capacity: must be >= 1");
  if (!std::isfinite(max_batch_delay_s) || max_batch_delay_s <= 0.0) {
    throw std::invalid_argument("WriterParams.max_batch_delay_s: must be finite and > 0");
  }
}

struct LogWriter::Impl {
  Db db;
  WriterParams params;
  mutable std::mutex mutex;
  std::condition_variable wake;
  std::vector<Row> queue;
  std::array<TableStats, kTables> stats{};
  bool closing = false;
  bool closed = false;
  std::thread thread;
  std::string error;  // first write error of the writer thread

  void write_batch(std::vector<Row>& batch) {
    if (params.before_transaction) params.before_transaction();
    std::array<std::uint64_t, kTables> written{};
    db.exec("BEGIN");
    {
      std::vector<std::unique_ptr<Stmt>> st;
      for (std::size_t k = 0; k < kTables; ++k) st.push_back(std::make_unique<Stmt>(db, kInsert[k]));
      for (Row& r : batch) {
        const std::size_t k = r.index();
        std::visit([&](const auto& row) { bind(*st[k], row); }, r);
        st[k]->run(db);
        ++written[k];
      }
      std::array<TableStats, kTables> snap;
      {
        std::lock_guard<std::mutex> lock(mutex);
        for (std::size_t k = 0; k < kTables; ++k) stats[k].written += written[k];
        snap = stats;
      }
      Stmt drops(db, "INSERT OR REPLACE INTO drops VALUES(?,?,?,?)");
      for (std::size_t k = 0; k < kTables; ++k) {
        drops.text(kNames[k])
            .integer(static_cast<long long>(snap[k].accepted))
            .integer(static_cast<long long>(snap[k].dropped))
            .integer(static_cast<long long>(snap[k].written));
        drops.run(db);
      }
    }
    db.exec("COMMIT");
    batch.clear();
  }

  void loop() {
    std::vector<Row> batch;
    for (;;) {
      bool last = false;
      {
        std::unique_lock<std::mutex> lock(mutex);
        wake.wait_for(lock, std::chrono::duration<double>(params.max_batch_delay_s),
                      [&] { return closing || queue.size() >= 4096; });
        batch.swap(queue);
        last = closing;
      }
      try {
        write_batch(batch);  // also when empty: keeps the drops table current
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mutex);
        if (error.empty()) error = e.what();
        batch.clear();
      }
      if (last) {
        std::lock_guard<std::mutex> lock(mutex);
        if (queue.empty()) return;
      }
    }
  }
};

LogWriter::LogWriter(const std::string& path, const RunMetadata& meta, WriterParams params)
    : impl_(std::make_unique<Impl>()) {
  params.validate();
  impl_->params = std::move(params);
  impl_->db.path = path;
  if (std::filesystem::exists(path)) {
    throw std::runtime_error("logdb " + path + ": exists (one database per run; choose a new file)");
  }
  if (sqlite3_open_v2(path.c_str(), &impl_->db.db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    impl_->db.fail("create");
  }
  impl_->db.exec(kSchema);
  {
    impl_->db.exec("BEGIN");
    Stmt run(impl_->db, "INSERT INTO run VALUES(?,?)");
    const std::pair<const char*, std::string> kv[] = {{"scenario", meta.scenario},
                                                      {"seed", std::to_string(meta.seed)},
                                                      {"versions", meta.versions},
                                                      {"notes", meta.notes},
                                                      {"started_unix_s", std::to_string(unix_now())}};
    for (const auto& [k, v] : kv) {
      run.text(k).text(v);
      run.run(impl_->db);
    }
    Stmt drone(impl_->db, "INSERT INTO drone VALUES(?,?,?)");
    for (const auto& [name, shape] : meta.drones) {
      drone.text(name).num(shape.radius_xy_m).num(shape.half_height_m);
      drone.run(impl_->db);
    }
    impl_->db.exec("COMMIT");
  }
  impl_->queue.reserve(1024);
  impl_->thread = std::thread([this] { impl_->loop(); });
}

LogWriter::~LogWriter() {
  try {
    close();
  } catch (...) {
  }
}

bool LogWriter::push(Row row) {
  const std::size_t k = row.index();
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    if (impl_->closing || impl_->queue.size() >= impl_->params.queue_capacity) {
      ++impl_->stats[k].dropped;
      return false;
    }
    ++impl_->stats[k].accepted;
    impl_->queue.push_back(std::move(row));
    if (impl_->queue.size() != 4096) return true;
  }
  impl_->wake.notify_one();  // a large batch is waiting: do not wait for the timer
  return true;
}

void LogWriter::close() {
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    if (impl_->closed) return;
    impl_->closed = true;
    impl_->closing = true;
  }
  impl_->wake.notify_all();
  if (impl_->thread.joinable()) impl_->thread.join();
  Stmt run(impl_->db, "INSERT OR REPLACE INTO run VALUES(?,?)");
  run.text("closed_unix_s").text(std::to_string(unix_now()));
  run.run(impl_->db);
  if (!impl_->error.empty()) throw std::runtime_error(impl_->error);
}

std::array<TableStats, kTables> LogWriter::stats() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->stats;
}

std::vector<std::pair<std::string, std::string>> load_run_metadata(const std::string& path) {
  const Db db = open_read(path);
  std::vector<std::pair<std::string, std::string>> out;
  Stmt q(db, "SELECT key, value FROM run ORDER BY key");
  while (q.next()) out.emplace_back(q.col_text(0), q.col_text(1));
  return out;
}

std::vector<std::pair<std::string, TableStats>> load_drops(const std::string& path) {
  const Db db = open_read(path);
  std::vector<std::pair<std::string, TableStats>> out;
  Stmt q(db, "SELECT table_name, accepted, dropped, written FROM drops ORDER BY table_name");
  while (q.next()) {
    TableStats s;
    s.accepted = static_cast<std::uint64_t>(q.col_int(1));
    s.dropped = static_cast<std::uint64_t>(q.col_int(2));
    s.written = static_cast<std::uint64_t>(q.col_int(3));
    out.emplace_back(q.col_text(0), s);
  }
  return out;
}

TrialRecord load_trial_record(const std::string& path) {
  const Db db = open_read(path);
  TrialRecord rec;
  {
    Stmt q(db, "SELECT key, value FROM run");
    while (q.next()) {
      if (q.col_text(0) == "scenario") rec.scenario = q.col_text(1);
      if (q.col_text(0) == "seed") rec.seed = std::stoull(q.col_text(1));
    }
  }
  std::map<std::string, std::size_t> index;
  auto drone = [&](const std::string& name) -> DroneRecord& {
    auto it = index.find(name);
    if (it == index.end()) {
      it = index.emplace(name, rec.drones.size()).first;
      rec.drones.push_back({});
      rec.drones.back().name = name;
    }
    return rec.drones[it->second];
  };
  {
    Stmt q(db, "SELECT name, contact_radius_xy_m, contact_half_height_m FROM drone ORDER BY rowid");
    while (q.next()) drone(q.col_text(0)).shape = Ellipsoid{q.col(1), q.col(2)};
  }
  {
    std::map<std::string, std::vector<TruthSample>> truth;
    Stmt q(db, "SELECT stamp_s, drone, px, py, pz, vx, vy, vz FROM mocap ORDER BY rowid");
    while (q.next()) truth[q.col_text(1)].push_back({q.col(0), q.col_vec(2), q.col_vec(5)});
    for (auto& [name, s] : truth) drone(name).truth = Trajectory(std::move(s));
  }
  {
    Stmt q(db, "SELECT stamp_s, drone, target, px, py, pz, vx, vy, vz, measured FROM relative_state ORDER BY rowid");
    while (q.next()) {
      drone(q.col_text(1)).estimates.push_back({q.col(0), q.col_text(2), q.col_vec(3), q.col_vec(6), q.col_int(9) != 0});
    }
  }
  {
    Stmt q(db, "SELECT stamp_s, drone, target, ux, uy, uz, push_x, push_y, push_z, in_vo FROM correction ORDER BY rowid");
    while (q.next()) {
      drone(q.col_text(1)).corrections.push_back(
          {q.col(0), q.col_text(2), q.col_vec(3), q.col_vec(6), q.col_int(9) != 0});
    }
  }
  {
    Stmt q(db, "SELECT stamp_s, drone, pref_x, pref_y, pref_z, cmd_x, cmd_y, cmd_z FROM avoidance ORDER BY rowid");
    while (q.next()) drone(q.col_text(1)).commands.push_back({q.col(0), q.col_vec(2), q.col_vec(5)});
  }
  return rec;
}

}  // namespace orcamesh::scoring::logdb
