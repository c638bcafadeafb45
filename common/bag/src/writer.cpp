#include "orcamesh/bag/writer.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "sqlite.hpp"

namespace orcamesh::bag {

namespace fs = std::filesystem;

struct BagWriter::Impl {
  struct Queued {
    std::size_t topic;
    std::int64_t timestamp_ns;
    std::vector<std::uint8_t> data;
  };

  std::string dir, file_name, db3;
  std::vector<TopicInfo> topics;
  std::vector<std::int64_t> topic_ids;  // topics.id per topic index
  std::map<std::string, MessageDefinition> definitions;  // by topic type
  std::map<std::string, std::string> custom_data;
  BagWriterParams params;
  std::unique_ptr<detail::Sqlite> db;

  mutable std::mutex mutex;  // queue, counters, closed
  std::condition_variable cv;
  std::vector<Queued> queue;
  std::size_t queued_bytes = 0;
  bool closed = false;
  BagCounters counters;
  std::int64_t first_ns = std::numeric_limits<std::int64_t>::max(), last_ns = std::numeric_limits<std::int64_t>::min();
  std::thread thread;

  void create_schema() {
    db->exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
    db->exec(
        "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);"
        "CREATE TABLE metadata(id INTEGER PRIMARY KEY, metadata_version INTEGER NOT NULL, metadata TEXT NOT NULL);"
        "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, serialization_format "
        "TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL, type_description_hash TEXT NOT NULL);"
        "CREATE TABLE message_definitions(id INTEGER PRIMARY KEY, topic_type TEXT NOT NULL, encoding TEXT NOT NULL, "
        "encoded_message_definition TEXT NOT NULL, type_description_hash TEXT NOT NULL);"
        "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, timestamp INTEGER NOT NULL, data "
        "BLOB NOT NULL);"
        "CREATE INDEX timestamp_idx ON messages (timestamp ASC);");
    detail::Statement(*db, "INSERT INTO schema (schema_version, ros_distro) VALUES (?, ?)")
        .bind(1, std::int64_t{kSchemaVersion})
        .bind(2, std::string(kRosDistro))
        .run();
    detail::Statement insert(*db,
                             "INSERT INTO topics (name, type, serialization_format, offered_qos_profiles, "
                             "type_description_hash) VALUES (?, ?, ?, ?, ?)");
    detail::Statement define(*db,
                             "INSERT INTO message_definitions (topic_type, encoding, encoded_message_definition, "
                             "type_description_hash) VALUES (?, ?, ?, ?)");
    std::set<std::string> defined;
    for (const TopicInfo& t : topics) {
      const MessageDefinition d = definition_of(t.type);
      insert.bind(1, t.name).bind(2, t.type).bind(3, std::string(kSerializationFormat)).bind(4, qos_profiles_yaml(t.qos))
          .bind(5, d.type_description_hash);
      insert.run();
      topic_ids.push_back(sqlite3_last_insert_rowid(db->get()));
      if (defined.insert(t.type).second) {
        define.bind(1, d.topic_type).bind(2, d.encoding).bind(3, d.encoded_message_definition).bind(4, d.type_description_hash);
        define.run();
      }
    }
  }

  // The caller's definition of `type`, or rosbag2's empty one.
  MessageDefinition definition_of(const std::string& type) const {
    const auto it = definitions.find(type);
    return it != definitions.end() ? it->second : MessageDefinition{type, "", "", ""};
  }

  // One transaction of everything queued; on failure its messages count as dropped.
  void commit(std::vector<Queued>& batch) {
    if (batch.empty()) return;
    try {
      db->exec("BEGIN");
      detail::Statement insert(*db, "INSERT INTO messages (topic_id, timestamp, data) VALUES (?, ?, ?)");
      for (const Queued& q : batch) {
        insert.bind(1, topic_ids[q.topic]).bind(2, q.timestamp_ns).bind(3, q.data);
        insert.run();
      }
      db->exec("COMMIT");
      std::lock_guard<std::mutex> lock(mutex);
      for (const Queued& q : batch) {
        ++counters.written[q.topic];
        first_ns = std::min(first_ns, q.timestamp_ns);
        last_ns = std::max(last_ns, q.timestamp_ns);
      }
    } catch (const std::exception& e) {
      sqlite3_exec(db->get(), "ROLLBACK", nullptr, nullptr, nullptr);
      std::lock_guard<std::mutex> lock(mutex);
      ++counters.transactions_failed;
      counters.last_error = e.what();
      for (const Queued& q : batch) ++counters.dropped[q.topic];
    }
    batch.clear();
  }

  void run() {
    const auto period = std::chrono::duration<double>(params.max_batch_delay_s);
    std::unique_lock<std::mutex> lock(mutex);
    for (;;) {
      cv.wait_for(lock, period, [this] { return closed; });
      std::vector<Queued> batch;
      batch.swap(queue);
      queued_bytes = 0;
      const bool last = closed;
      lock.unlock();
      commit(batch);
      if (last) return;
      lock.lock();
    }
  }

  BagMetadata metadata() const {
    BagMetadata m;
    m.relative_file_paths = {file_name};
    m.custom_data = custom_data;
    for (std::size_t i = 0; i < topics.size(); ++i) {
      TopicCount c;
      c.topic = topics[i];
      c.type_description_hash = definition_of(topics[i].type).type_description_hash;
      c.message_count = counters.written[i];
      m.message_count += c.message_count;
      m.topics.push_back(std::move(c));
    }
    if (m.message_count > 0) {
      m.starting_time_ns = first_ns;
      m.duration_ns = last_ns - first_ns;
    }
    return m;
  }

  void write_metadata() {
    const BagMetadata m = metadata();
    detail::Statement(*db, "INSERT INTO metadata (metadata_version, metadata) VALUES (?, ?)")
        .bind(1, std::int64_t{m.version})
        .bind(2, metadata_table_yaml(m))
        .run();
    // A plain rollback-journal file at rest: readers may open it read-only without -wal/-shm.
    db->exec("PRAGMA journal_mode=DELETE;");
    const fs::path tmp = fs::path(dir) / "metadata.yaml.tmp";
    {
      std::ofstream out(tmp);
      out << metadata_yaml(m);
      if (!out.flush()) throw std::runtime_error("bag: cannot write " + tmp.string());
    }
    fs::rename(tmp, fs::path(dir) / "metadata.yaml");
  }
};

BagWriter::BagWriter(const std::string& dir, std::vector<TopicInfo> topics, std::map<std::string, std::string> custom_data,
                     const std::vector<MessageDefinition>& definitions, BagWriterParams params)
    : impl_(std::make_unique<Impl>()) {
  if (params.max_queued_bytes < 1) throw std::invalid_argument("BagWriterParams.max_queued_bytes must be >= 1");
  if (!(params.max_batch_delay_s > 0.0) || !std::isfinite(params.max_batch_delay_s)) {
    throw std::invalid_argument("BagWriterParams.max_batch_delay_s must be finite and > 0");
  }
  Impl& m = *impl_;
  m.dir = dir;
  m.topics = std::move(topics);
  m.custom_data = std::move(custom_data);
  m.params = params;
  for (const MessageDefinition& d : definitions) {
    if (!m.definitions.emplace(d.topic_type, d).second) {
      throw std::invalid_argument("bag: two message definitions of " + d.topic_type);
    }
  }
  m.counters.written.assign(m.topics.size(), 0);
  m.counters.dropped.assign(m.topics.size(), 0);
  const fs::path d(dir);
  if (::mkdir(dir.c_str(), 0755) != 0) {
    throw std::runtime_error("bag: cannot create folder " + dir + " (it must not exist; its parent must): " +
                             std::strerror(errno));
  }
  m.file_name = d.filename().string() + "_0.db3";
  m.db3 = (d / m.file_name).string();
  try {
    m.db = std::make_unique<detail::Sqlite>(m.db3, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_EXCLUSIVE);
    m.create_schema();
  } catch (...) {
    m.db.reset();
    std::error_code ec;
    fs::remove_all(d, ec);
    throw;
  }
  m.thread = std::thread([this] { impl_->run(); });
}

BagWriter::~BagWriter() { close(); }

const std::string& BagWriter::dir() const { return impl_->dir; }
const std::string& BagWriter::db3_path() const { return impl_->db3; }
const std::vector<TopicInfo>& BagWriter::topics() const { return impl_->topics; }

bool BagWriter::write(std::size_t topic_index, std::int64_t timestamp_ns, std::vector<std::uint8_t> cdr) {
  Impl& m = *impl_;
  if (topic_index >= m.topics.size()) throw std::out_of_range("BagWriter::write: topic index " + std::to_string(topic_index));
  std::lock_guard<std::mutex> lock(m.mutex);
  if (m.closed || m.queued_bytes + cdr.size() > m.params.max_queued_bytes) {
    ++m.counters.dropped[topic_index];
    return false;
  }
  m.queued_bytes += cdr.size();
  m.queue.push_back({topic_index, timestamp_ns, std::move(cdr)});
  return true;
}

BagCounters BagWriter::close() {
  Impl& m = *impl_;
  {
    std::lock_guard<std::mutex> lock(m.mutex);
    if (m.closed) return m.counters;
    m.closed = true;
  }
  m.cv.notify_all();
  if (m.thread.joinable()) m.thread.join();
  try {
    m.write_metadata();
    std::lock_guard<std::mutex> lock(m.mutex);
    m.counters.metadata_written = true;
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(m.mutex);
    m.counters.last_error = e.what();
  }
  m.db.reset();
  std::lock_guard<std::mutex> lock(m.mutex);
  return m.counters;
}

BagCounters BagWriter::counters() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->counters;
}

}  // namespace orcamesh::bag
