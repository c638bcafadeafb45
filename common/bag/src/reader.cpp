#include "orcamesh/bag/reader.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "sqlite.hpp"

namespace orcamesh::bag {

namespace fs = std::filesystem;

namespace {
std::map<std::int64_t, TopicInfo> read_topics(const detail::Sqlite& db) {
  std::map<std::int64_t, TopicInfo> out;
  detail::Statement q(db, "SELECT id, name, type, offered_qos_profiles FROM topics ORDER BY id");
  while (q.step()) out[q.integer(0)] = TopicInfo{q.text(1), q.text(2), parse_qos_profiles_yaml(q.text(3))};
  return out;
}
}  // namespace

BagReader::BagReader(const std::string& dir) : dir_(dir) {
  const fs::path meta = fs::path(dir) / "metadata.yaml";
  std::ifstream in(meta);
  if (!in) throw std::runtime_error("bag: " + meta.string() + " cannot be read (not a rosbag2 bag folder?)");
  std::stringstream ss;
  ss << in.rdbuf();
  metadata_ = parse_metadata_yaml(ss.str());
  if (metadata_.storage_identifier != kStorageIdentifier) {
    throw std::runtime_error("bag: " + meta.string() + ": storage_identifier '" + metadata_.storage_identifier +
                             "', only sqlite3 is read");
  }
  for (const std::string& f : metadata_.relative_file_paths) {
    if (!fs::exists(fs::path(dir) / f)) throw std::runtime_error("bag: " + (fs::path(dir) / f).string() + " is missing");
  }
}

std::vector<TopicInfo> BagReader::topics() const {
  std::vector<TopicInfo> out;
  for (const std::string& f : metadata_.relative_file_paths) {
    detail::Sqlite db((fs::path(dir_) / f).string(), SQLITE_OPEN_READONLY);
    for (auto& [id, t] : read_topics(db)) out.push_back(std::move(t));
  }
  return out;
}

std::vector<MessageDefinition> BagReader::message_definitions() const {
  std::vector<MessageDefinition> out;
  for (const std::string& f : metadata_.relative_file_paths) {
    detail::Sqlite db((fs::path(dir_) / f).string(), SQLITE_OPEN_READONLY);
    detail::Statement q(db,
                        "SELECT topic_type, encoding, encoded_message_definition, type_description_hash FROM "
                        "message_definitions ORDER BY id");
    while (q.step()) out.push_back({q.text(0), q.text(1), q.text(2), q.text(3)});
  }
  return out;
}

void BagReader::for_each_message(const std::function<void(const BagMessage&)>& fn) const {
  for (const std::string& f : metadata_.relative_file_paths) {
    detail::Sqlite db((fs::path(dir_) / f).string(), SQLITE_OPEN_READONLY);
    const auto topics = read_topics(db);
    detail::Statement q(db, "SELECT topic_id, timestamp, data FROM messages ORDER BY id");
    BagMessage m;
    while (q.step()) {
      const auto it = topics.find(q.integer(0));
      if (it == topics.end()) {
        throw std::runtime_error("bag: " + db.path() + ": a message of unknown topic id " + std::to_string(q.integer(0)));
      }
      m.topic = &it->second;
      m.timestamp_ns = q.integer(1);
      m.data = q.blob(2);
      fn(m);
    }
  }
}

}  // namespace orcamesh::bag
