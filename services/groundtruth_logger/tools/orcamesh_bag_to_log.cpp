// orcamesh_bag_to_log: the ground-truth logger's database from its ROS 2 bag (bag_replay.hpp):
// every message decoded from its CDR and turned into rows by the logger's own code, so that
//   orcamesh_bag_to_log BAG --db run.db && orcamesh_score_log run.db
// scores the flight as the logger's database does.
//
//   orcamesh_bag_to_log BAG [--db OUT.db]     default OUT: <BAG>.db beside the folder
// stdout: `bag_to_log: BAG -> OUT: messages=N decoded=N undecodable=N unknown_topic=N
// reencoded_differently=N refused=N rows=N` (refused: decoded samples the logger writes no row
// for, ReplayCounts::refused), then one line per topic `bag_to_log: topic NAME decoded=N`.
// Exit 0; 1 when the bag cannot be read, a message does not decode, or a row could not be written.

#include <cstdio>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>

#include "orcamesh/bag/reader.hpp"
#include "orcamesh/groundtruth_logger/bag_replay.hpp"
#include "orcamesh/groundtruth_logger/bag_topics.hpp"

namespace gtl = orcamesh::groundtruth_logger;
namespace logdb = orcamesh::scoring::logdb;

int main(int argc, char** argv) {
  CLI::App app{"The ground-truth logger's database from the ROS 2 bag it wrote beside it (score it with orcamesh_score_log)"};
  std::string bag_dir, db;
  app.add_option("bag", bag_dir, "the bag's folder (metadata.yaml and its .db3)")->required();
  app.add_option("--db", db, "database to create (must not exist; default <bag>.db)");
  CLI11_PARSE(app, argc, argv);
  try {
    while (bag_dir.size() > 1 && bag_dir.back() == '/') bag_dir.pop_back();
    if (db.empty()) db = bag_dir + ".db";
    const orcamesh::bag::BagReader bag(bag_dir);
    const gtl::Recording recording = gtl::recording_of(bag.metadata().custom_data);
    logdb::WriterParams wp;
    wp.queue_capacity = 1u << 26;  // a replay is faster than any disk: keep every row
    logdb::LogWriter log(db, recording.meta, wp);
    const gtl::ReplayCounts c = gtl::replay_bag(bag, recording, log);
    const logdb::WriterCounters w = log.close();
    std::uint64_t rows = 0, lost = 0;
    for (const auto& t : w.tables) {
      rows += t.written;
      lost += t.dropped;
    }
    std::printf("bag_to_log: %s -> %s: messages=%llu decoded=%llu undecodable=%llu unknown_topic=%llu "
                "reencoded_differently=%llu refused=%llu rows=%llu\n",
                bag_dir.c_str(), db.c_str(), static_cast<unsigned long long>(c.messages),
                static_cast<unsigned long long>(c.decoded), static_cast<unsigned long long>(c.undecodable),
                static_cast<unsigned long long>(c.unknown_topic), static_cast<unsigned long long>(c.reencoded_differently),
                static_cast<unsigned long long>(c.refused), static_cast<unsigned long long>(rows));
    for (const auto& [topic, n] : c.per_topic) {
      std::printf("bag_to_log: topic %s decoded=%llu\n", topic.c_str(), static_cast<unsigned long long>(n));
    }
    if (c.undecodable > 0 || lost > 0 || !w.closing_row_written) {
      std::fprintf(stderr, "orcamesh_bag_to_log: %llu undecodable messages, %llu rows lost%s\n",
                   static_cast<unsigned long long>(c.undecodable), static_cast<unsigned long long>(lost),
                   w.closing_row_written ? "" : ", closing row not written");
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orcamesh_bag_to_log: %s\n", e.what());
    return 1;
  }
}
