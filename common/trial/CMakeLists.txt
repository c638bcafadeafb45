# The in-process experiment runner: the world and each drone's detector, estimator and
# avoidance cores wired together without DDS, on simulated time; batches over a thread pool.
# An experiment's trial k becomes the plain scenario file the mesh's processes read
# (write_trial_scenario; orcamesh_experiments --write-trial K --out FILE).
orcamesh_library(trial
  SOURCES src/delivery.cpp src/pipeline.cpp src/runner.cpp src/experiment.cpp src/digest.cpp src/batch.cpp src/report.cpp
          src/shard.cpp
  DEPS orcamesh::drone orcamesh::node orcamesh::world orcamesh::vision orcamesh::estimation orcamesh::avoidance orcamesh::orca
       orcamesh::scoring orcamesh::config Threads::Threads opencv_core CLI11::CLI11)

orcamesh_test(trial_test
  SOURCES test/trial_test.cpp test/trial_scenario_file_test.cpp test/shard_test.cpp test/rig_trial_test.cpp
          test/suite_grid_test.cpp
  DEPS orcamesh::trial
  LABELS core
  TIMEOUT 600)
if(TARGET trial_test)
  target_compile_definitions(trial_test PRIVATE
    ORCAMESH_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
  target_include_directories(trial_test PRIVATE ${PROJECT_SOURCE_DIR}/common/drone/test)  # expect_same_params.hpp
endif()

# A batch flown through the mesh, read back from the ground-truth logger's databases
# (deploy/run-experiment-mesh.sh) and scored like an in-process batch; needs SQLite.
if(TARGET orcamesh::scoring_db)
  orcamesh_library(trial_logs SOURCES src/mesh_logs.cpp DEPS orcamesh::trial orcamesh::scoring_db)
  orcamesh_test(mesh_logs_test SOURCES test/mesh_logs_test.cpp DEPS orcamesh::trial_logs LABELS core)
  target_compile_definitions(mesh_logs_test PRIVATE ORCAMESH_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
endif()

# What each sensing option (camera rig, active yaw) costs a drone on board, in process.
add_executable(orcamesh_sensing_cpu bench/sensing_cpu.cpp)
target_link_libraries(orcamesh_sensing_cpu PRIVATE orcamesh::trial CLI11::CLI11)
orcamesh_warnings(orcamesh_sensing_cpu)

add_executable(orcamesh_experiments tools/orcamesh_experiments.cpp)
target_link_libraries(orcamesh_experiments PRIVATE orcamesh::trial CLI11::CLI11)
if(TARGET orcamesh::trial_logs)
  target_link_libraries(orcamesh_experiments PRIVATE orcamesh::trial_logs)
  target_compile_definitions(orcamesh_experiments PRIVATE ORCAMESH_HAVE_MESH_LOGS=1)
endif()
orcamesh_warnings(orcamesh_experiments)
target_compile_definitions(orcamesh_experiments PRIVATE
  ORCAMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Diagnostic: an experiment's trials with true relative states (no camera): avoidance and dynamics alone.
add_executable(orcamesh_truth_avoidance tools/truth_avoidance.cpp)
target_link_libraries(orcamesh_truth_avoidance PRIVATE orcamesh::trial CLI11::CLI11)
orcamesh_warnings(orcamesh_truth_avoidance)
add_executable(orcamesh_trace_contacts tools/trace_contacts.cpp)
target_link_libraries(orcamesh_trace_contacts PRIVATE orcamesh::trial CLI11::CLI11)
orcamesh_warnings(orcamesh_trace_contacts)
orcamesh_offline_tool(orcamesh_sensing_cpu orcamesh_experiments orcamesh_truth_avoidance orcamesh_trace_contacts)
