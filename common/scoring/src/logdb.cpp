#include "orcamesh/scoring/logdb.hpp"

#include <fcntl.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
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
CREATE TABLE velocity(stamp_s REAL, drone TEXT, kind TEXT, vx REAL, vy REAL, vz REAL, yaw_rate_radps REAL);
CREATE TABLE avoidance(stamp_s REAL, drone TEXT, mode INTEGER, mode_reason TEXT, pref_x REAL, pref_y REAL,
                       pref_z REAL, cmd_x REAL, cmd_y REAL, cmd_z REAL, feasible INTEGER,
                       largest_violation_mps REAL);
CREATE TABLE correction(stamp_s REAL, drone TEXT, target TEXT, ux REAL, uy REAL, uz REAL, push_x REAL,
                        push_y REAL, push_z REAL, in_vo INTEGER, active INTEGER, point_x REAL, point_y REAL,
                        point_z REAL, normal_x REAL, normal_y REAL, normal_z REAL);
CREATE TABLE event(stamp_s REAL, drone TEXT, topic TEXT, kind TEXT, detail TEXT);
CREATE TABLE drops(table_name TEXT PRIMARY KEY, accepted INTEGER, dropped INTEGER, written INTEGER,
                   write_failed INTEGER);
)sql";

constexpr const char* kInsert[kTables] = {
    "INSERT INTO mocap VALUES(?,?,?,?,?,?,?,?,?,?,?,?)",
    "INSERT INTO detection VALUES(?,?,?,?,?,?,?,?)",
    "INSERT INTO relative_state VALUES(?,?,?,?,?,?,?,?,?,?,?)",
    "INSERT INTO velocity VALUES(?,?,?,?,?,?,?)",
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
  ~Db() { close(); }
  void close() {
    if (db != nullptr) sqlite3_close(db);  // every statement is finalized: never SQLITE_BUSY
    db = nullptr;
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
  st.num(r.stamp_s).text(r.drone).text(r.kind == VelocityRow::Kind::Preferred ? "preferred" : "command").vec(r.v_mps).num(
      r.yaw_rate_radps);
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

// Runs body inside BEGIN IMMEDIATE ... COMMIT (IMMEDIATE: the write lock is taken first, so
// a lock held elsewhere is waited for by the busy timeout, never met halfway through). On any
// failure the transaction is rolled back, so the next one starts clean; returns the error.
template <class Body>
std::optional<std::string> transaction(const Db& db, Body&& body) {
  try {
    // A ROLLBACK that failed last time leaves the transaction open: never build on it.
    if (sqlite3_get_autocommit(db.db) == 0) db.exec("ROLLBACK");
    db.exec("BEGIN IMMEDIATE");
    body();  // its statements are finalized when it returns or throws
    db.exec("COMMIT");
    return std::nullopt;
  } catch (const std::exception& e) {
    // SQLite may have rolled back already (SQLITE_FULL, SQLITE_IOERR, ...); if not, do it.
    if (sqlite3_get_autocommit(db.db) == 0) sqlite3_exec(db.db, "ROLLBACK", nullptr, nullptr, nullptr);
    return std::string(e.what());
  }
}

void write_drops(const Db& db, const std::array<TableStats, kTables>& snap) {
  Stmt drops(db, "INSERT OR REPLACE INTO drops VALUES(?,?,?,?,?)");
  for (std::size_t k = 0; k < kTables; ++k) {
    drops.text(kNames[k])
        .integer(static_cast<long long>(snap[k].accepted))
        .integer(static_cast<long long>(snap[k].dropped))
        .integer(static_cast<long long>(snap[k].written))
        .integer(static_cast<long long>(snap[k].write_failed));
    drops.run(db);
  }
}

// Creates `path` exclusively (O_EXCL: atomic, so two writers never share a file). Returns
// false when it exists; throws on any other error.
bool create_exclusive(const std::string& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    if (errno == EEXIST) return false;
    throw std::runtime_error("logdb " + path + ": cannot create: " + std::strerror(errno));
  }
  ::close(fd);
  return true;
}

void remove_database_files(const std::string& path, bool with_database) {
  std::error_code ec;
  if (with_database) std::filesystem::remove(path, ec);
  for (const char* suffix : {"-wal", "-shm", "-journal"}) std::filesystem::remove(path + suffix, ec);
}

// <dir>/<prefix><UTC yyyymmddTHHMMSS.mmm>Z_<pid>[_<n>].db, created exclusively.
std::string create_unique(const UniqueFileIn& where) {
  const auto now = std::chrono::system_clock::now();
  const std::time_t secs = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm utc{};
  gmtime_r(&secs, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%S", &utc);
  char frac[8];
  std::snprintf(frac, sizeof frac, ".%03dZ", static_cast<int>(ms));
  const std::string base = (std::filesystem::path(where.dir) /
                            (where.prefix + stamp + frac + "_" + std::to_string(::getpid())))
                               .string();
  for (int n = 1; n <= 10000; ++n) {
    std::string path = base;
    if (n > 1) path.append(1, '_').append(std::to_string(n));
    path.append(".db");
    if (create_exclusive(path)) return path;
  }
  throw std::runtime_error("logdb " + base + "*.db: 10000 names taken");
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
  if (!std::isfinite(busy_timeout_s) || busy_timeout_s < 0.0 || busy_timeout_s > 600.0) {
    throw std::invalid_argument("WriterParams.busy_timeout_s: must be finite, 0 to 600");
  }
  if (close_attempts < 1) throw std::invalid_argument("WriterParams.close_attempts: must be >= 1");
  if (!std::isfinite(close_retry_delay_s) || close_retry_delay_s < 0.0) {
    throw std::invalid_argument("WriterParams.close_retry_delay_s: must be finite and >= 0");
  }
}

std::vector<std::pair<std::string, double>> counter_fields(const WriterCounters& c) {
  std::vector<std::pair<std::string, double>> f;
  auto add = [&f](std::string key, double v) { f.emplace_back(std::move(key), v); };
  for (std::size_t k = 0; k < kTables; ++k) {
    const TableStats& t = c.tables[k];
    const std::string name = kNames[k];
    add(name + "_accepted", static_cast<double>(t.accepted));
    add(name + "_written", static_cast<double>(t.written));
    add(name + "_dropped", static_cast<double>(t.dropped));
    add(name + "_write_failed", static_cast<double>(t.write_failed));
  }
  add("transactions_committed", static_cast<double>(c.transactions_committed));
  add("transactions_failed", static_cast<double>(c.transactions_failed));
  add("closed", c.closed ? 1.0 : 0.0);
  add("closing_row_written", c.closing_row_written ? 1.0 : 0.0);
  add("close_attempts", c.close_attempts);
  return f;
}

struct LogWriter::Impl {
  Db db;
  WriterParams params;
  mutable std::mutex mutex;  // queue, counters, closing
  std::condition_variable wake;
  std::vector<Row> queue;
  WriterCounters counters;
  bool closing = false;
  std::mutex close_mutex;  // held through close(): a second call waits, then returns its result
  std::optional<WriterCounters> closed_result;
  std::thread thread;

  // `path` was just created (empty) by us: writes the schema and metadata, starts the writer.
  // On failure removes the file and throws.
  void start(const std::string& path, const RunMetadata& meta) {
    db.path = path;
    try {
      remove_database_files(path, false);  // a -wal or -shm of this name is a deleted run's
      open(meta);
    } catch (...) {
      db.close();
      remove_database_files(path, true);
      throw;
    }
    queue.reserve(1024);
    thread = std::thread([this] { loop(); });
  }

  void open(const RunMetadata& meta) {
    const std::string& path = db.path;
    if (sqlite3_open_v2(path.c_str(), &db.db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_FULLMUTEX, nullptr) != SQLITE_OK) {
      db.fail("open");
    }
    sqlite3_busy_timeout(db.db, static_cast<int>(std::lround(params.busy_timeout_s * 1000.0)));
    db.exec(kSchema);
    const auto err = transaction(db, [&] {
      Stmt run(db, "INSERT INTO run VALUES(?,?)");
      const std::pair<const char*, std::string> kv[] = {{"scenario", meta.scenario},
                                                        {"seed", std::to_string(meta.seed)},
                                                        {"versions", meta.versions},
                                                        {"notes", meta.notes},
                                                        {"started_unix_s", std::to_string(unix_now())}};
      for (const auto& [k, v] : kv) {
        run.text(k).text(v);
        run.run(db);
      }
      Stmt drone(db, "INSERT INTO drone VALUES(?,?,?)");
      for (const auto& [name, shape] : meta.drones) {
        drone.text(name).num(shape.radius_xy_m).num(shape.half_height_m);
        drone.run(db);
      }
      write_drops(db, counters.tables);
    });
    if (err) throw std::runtime_error(*err);
  }

  // The current counts with `extra` rows of each table counted as written (what the file will
  // say if the transaction being built commits).
  std::array<TableStats, kTables> snapshot(const std::array<std::uint64_t, kTables>& extra) const {
    std::lock_guard<std::mutex> lock(mutex);
    std::array<TableStats, kTables> snap = counters.tables;
    for (std::size_t k = 0; k < kTables; ++k) snap[k].written += extra[k];
    return snap;
  }

  // Records the outcome of one transaction holding n[k] rows of table k.
  void account(const std::optional<std::string>& err, const std::array<std::uint64_t, kTables>& n) {
    std::lock_guard<std::mutex> lock(mutex);
    if (!err) {
      ++counters.transactions_committed;
      for (std::size_t k = 0; k < kTables; ++k) counters.tables[k].written += n[k];
    } else {
      ++counters.transactions_failed;
      counters.last_error = *err;
      for (std::size_t k = 0; k < kTables; ++k) {
        counters.tables[k].write_failed += n[k];
        counters.tables[k].dropped += n[k];
      }
    }
  }

  void write_batch(std::vector<Row>& batch) {
    std::array<std::uint64_t, kTables> n{};
    for (const Row& r : batch) ++n[r.index()];
    const auto err = transaction(db, [&] {
      if (params.in_transaction) params.in_transaction();
      std::vector<std::unique_ptr<Stmt>> st;
      for (std::size_t k = 0; k < kTables; ++k) st.push_back(std::make_unique<Stmt>(db, kInsert[k]));
      for (Row& r : batch) {
        const std::size_t k = r.index();
        std::visit([&](const auto& row) { bind(*st[k], row); }, r);
        st[k]->run(db);
      }
      write_drops(db, snapshot(n));
    });
    account(err, n);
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
        // Outside the transaction (bad_alloc): the batch is lost all the same. Count it.
        std::array<std::uint64_t, kTables> n{};
        for (const Row& r : batch) ++n[r.index()];
        account(std::string(e.what()), n);
        batch.clear();
      }
      if (last) {
        std::lock_guard<std::mutex> lock(mutex);
        if (queue.empty()) return;
      }
    }
  }

  // The final counts and closed_unix_s in one transaction, retried; then the file is closed.
  void write_closing_row() {
    for (int attempt = 1; attempt <= params.close_attempts; ++attempt) {
      if (attempt > 1) std::this_thread::sleep_for(std::chrono::duration<double>(params.close_retry_delay_s));
      std::optional<std::string> err;
      try {
        err = transaction(db, [&] {
          if (params.in_transaction) params.in_transaction();
          write_drops(db, snapshot({}));
          Stmt run(db, "INSERT OR REPLACE INTO run VALUES(?,?)");
          run.text("closed_unix_s").text(std::to_string(unix_now()));
          run.run(db);
        });
      } catch (const std::exception& e) {
        err = e.what();
      }
      account(err, {});
      {
        std::lock_guard<std::mutex> lock(mutex);
        counters.close_attempts = attempt;
        counters.closing_row_written = !err;
      }
      if (!err) break;
    }
    db.close();  // checkpoints the WAL into the file when the disk has room (else the WAL stays)
  }
};

LogWriter::LogWriter(const std::string& path, const RunMetadata& meta, WriterParams params)
    : impl_(std::make_unique<Impl>()) {
  params.validate();
  impl_->params = std::move(params);
  impl_->db.path = path;
  if (!create_exclusive(path)) {
    throw std::runtime_error("logdb " + path + ": exists (one database per run; choose a new file)");
  }
  impl_->start(path, meta);
}

LogWriter::LogWriter(const UniqueFileIn& where, const RunMetadata& meta, WriterParams params)
    : impl_(std::make_unique<Impl>()) {
  params.validate();
  impl_->params = std::move(params);
  impl_->start(create_unique(where), meta);
}

LogWriter::~LogWriter() { close(); }

const std::string& LogWriter::path() const { return impl_->db.path; }

bool LogWriter::push(Row row) {
  const std::size_t k = row.index();
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    if (impl_->closing || impl_->queue.size() >= impl_->params.queue_capacity) {
      ++impl_->counters.tables[k].dropped;
      return false;
    }
    ++impl_->counters.tables[k].accepted;
    impl_->queue.push_back(std::move(row));
    if (impl_->queue.size() != 4096) return true;
  }
  impl_->wake.notify_one();  // a large batch is waiting: do not wait for the timer
  return true;
}

WriterCounters LogWriter::close() {
  std::lock_guard<std::mutex> close_lock(impl_->close_mutex);
  if (impl_->closed_result) return *impl_->closed_result;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->closing = true;
  }
  impl_->wake.notify_all();
  if (impl_->thread.joinable()) impl_->thread.join();
  impl_->write_closing_row();
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->counters.closed = true;
  impl_->closed_result = impl_->counters;
  return impl_->counters;
}

WriterCounters LogWriter::counters() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->counters;
}

std::array<TableStats, kTables> LogWriter::stats() const { return counters().tables; }

std::vector<std::pair<std::string, std::string>> load_run_metadata(const std::string& path) {
  const Db db = open_read(path);
  std::vector<std::pair<std::string, std::string>> out;
  Stmt q(db, "SELECT key, value FROM run ORDER BY key");
  while (q.next()) out.emplace_back(q.col_text(0), q.col_text(1));
  return out;
}

std::vector<std::pair<std::string, TableStats>> load_drops(const std::string& path) {
  const Db db = open_read(path);
  bool has_write_failed = false;
  {
    Stmt cols(db, "SELECT name FROM pragma_table_info('drops')");
    while (cols.next()) has_write_failed = has_write_failed || cols.col_text(0) == "write_failed";
  }
  std::vector<std::pair<std::string, TableStats>> out;
  Stmt q(db, has_write_failed
                 ? "SELECT table_name, accepted, dropped, written, write_failed FROM drops ORDER BY table_name"
                 : "SELECT table_name, accepted, dropped, written, 0 FROM drops ORDER BY table_name");
  while (q.next()) {
    TableStats s;
    s.accepted = static_cast<std::uint64_t>(q.col_int(1));
    s.dropped = static_cast<std::uint64_t>(q.col_int(2));
    s.written = static_cast<std::uint64_t>(q.col_int(3));
    s.write_failed = static_cast<std::uint64_t>(q.col_int(4));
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
