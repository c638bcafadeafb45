# orcamesh::bag: ROS 2 bags in rosbag2's sqlite3 storage format (rosbag2.hpp), DDS-free: the
# ground-truth logger writes one per run and the scoring reads it back (the CDR inside is the
# mesh layer's to encode and decode).
if(NOT TARGET SQLite::SQLite3)
  find_package(SQLite3 REQUIRED)
endif()
orcamesh_library(bag SOURCES src/metadata.cpp src/writer.cpp src/reader.cpp
  PRIVATE_DEPS SQLite::SQLite3 yaml-cpp Threads::Threads)
orcamesh_test(bag_test SOURCES test/bag_test.cpp DEPS orcamesh::bag SQLite::SQLite3 yaml-cpp LABELS core)
