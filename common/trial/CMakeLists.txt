# The in-process experiment runner: the world and each drone's detector, estimator and
# avoidance cores wired together without DDS, on simulated time; batches over a thread pool.
orcamesh_library(trial
  SOURCES src/pipeline_config.cpp src/pipeline.cpp src/runner.cpp src/experiment.cpp src/batch.cpp
          src/report.cpp src/drone_setup.cpp
  DEPS orcamesh::world orcamesh::vision orcamesh::estimation orcamesh::avoidance orcamesh::orca orcamesh::scoring
       orcamesh::config Threads::Threads opencv_core CLI11::CLI11)

orcamesh_test(trial_test
  SOURCES test/trial_test.cpp
  DEPS orcamesh::trial
  LABELS core
  TIMEOUT 600)
target_compile_definitions(trial_test PRIVATE
  ORCAMESH_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")

add_executable(orcamesh_experiments tools/orcamesh_experiments.cpp)
target_link_libraries(orcamesh_experiments PRIVATE orcamesh::trial CLI11::CLI11)
orcamesh_warnings(orcamesh_experiments)
target_compile_definitions(orcamesh_experiments PRIVATE
  ORCAMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

orcamesh_test(drone_setup_test
  SOURCES test/drone_setup_test.cpp
  DEPS orcamesh::trial
  LABELS core)
target_compile_definitions(drone_setup_test PRIVATE
  ORCAMESH_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
