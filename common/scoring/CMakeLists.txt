orcamesh_library(scoring SOURCES src/series.cpp src/scoring.cpp DEPS orcamesh::geometry)
orcamesh_test(scoring_test SOURCES test/series_test.cpp test/scoring_test.cpp DEPS orcamesh::scoring LABELS core)

# The ground-truth log (SQLite): written by services/groundtruth_logger, read back for scoring.
if(NOT TARGET SQLite::SQLite3)
  find_package(SQLite3 QUIET)
endif()
if(TARGET SQLite::SQLite3)
  orcamesh_library(scoring_db SOURCES src/logdb.cpp DEPS orcamesh::scoring PRIVATE_DEPS SQLite::SQLite3 Threads::Threads)
  orcamesh_test(scoring_db_test SOURCES test/logdb_test.cpp DEPS orcamesh::scoring_db SQLite::SQLite3 LABELS core)
  # On a real full disk: needs root (mounts a 256 KiB tmpfs in a private mount namespace);
  # without it the tests fail with the reason, they do not skip.
  orcamesh_test(scoring_db_disk_full_test SOURCES test/logdb_disk_full_test.cpp
                DEPS orcamesh::scoring_db SQLite::SQLite3 LABELS core)
  add_executable(orcamesh_score_log tools/orcamesh_score_log.cpp)
  target_link_libraries(orcamesh_score_log PRIVATE orcamesh::scoring_db CLI11::CLI11)
  orcamesh_warnings(orcamesh_score_log)
endif()
