# What the monitor computes, without DDS: per-topic rate/latency meters, who-reads-whom and the
# isolation check over a discovery snapshot.
orcamesh_library(observe SOURCES src/graph.cpp src/meter.cpp src/stalls.cpp src/writer_liveness.cpp DEPS Threads::Threads)
orcamesh_test(observe_graph_test SOURCES test/graph_test.cpp DEPS orcamesh::observe LABELS core)
orcamesh_test(observe_meter_test SOURCES test/meter_test.cpp DEPS orcamesh::observe LABELS core)
orcamesh_test(observe_stalls_test SOURCES test/stalls_test.cpp DEPS orcamesh::observe LABELS core)
orcamesh_test(observe_writer_liveness_test SOURCES test/writer_liveness_test.cpp DEPS orcamesh::observe LABELS core)
orcamesh_benchmark(observe_meter_bench SOURCES bench/meter_bench.cpp DEPS orcamesh::observe)

# The monitor's report (report.hpp): JSON (nlohmann) and its text, on the above.
if(NOT TARGET nlohmann_json::nlohmann_json)
  find_package(nlohmann_json 3 QUIET)
endif()
if(TARGET nlohmann_json::nlohmann_json)
  orcamesh_library(observe_report SOURCES src/report.cpp DEPS orcamesh::observe nlohmann_json::nlohmann_json)
  orcamesh_test(observe_report_test SOURCES test/report_test.cpp DEPS orcamesh::observe_report LABELS core)
endif()

# The live view's scene (live.hpp): truth, estimates, commands, decisions and alarms as the
# page's JSON, for orcamesh_liveview.
if(TARGET orcamesh_observe_report)
  orcamesh_library(observe_live SOURCES src/live.cpp
    DEPS orcamesh::observe_report orcamesh::estimation orcamesh::avoidance orcamesh::geometry)
  orcamesh_test(observe_live_test SOURCES test/live_test.cpp DEPS orcamesh::observe_live LABELS core)
endif()
