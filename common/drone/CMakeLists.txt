# The on-board setup of one drone: the pipeline settings (`pipeline:` section), every core's
# parameters derived from the scenario (make_pipeline_params) and the plain scenario file the
# drone services read (load_drone_setup), and the parameters of its three nodes
# (make_node_params: what the services and the in-process runner both construct). Depends on the on-board cores and the scenario
# description only: no renderer, no dynamics, no trial runner, no scoring (tests/link checks
# that the services stay so).
orcamesh_library(drone
  SOURCES src/pipeline_config.cpp src/pipeline_params.cpp src/drone_setup.cpp src/node_params.cpp
  DEPS orcamesh::world_scenario orcamesh::node orcamesh::vision orcamesh::estimation orcamesh::avoidance orcamesh::geometry
       orcamesh::config
  PRIVATE_DEPS CLI11::CLI11)

orcamesh_test(drone_test
  SOURCES test/pipeline_config_test.cpp test/drone_setup_test.cpp test/rig_params_test.cpp
  DEPS orcamesh::drone
  LABELS core)
if(TARGET drone_test)
  target_compile_definitions(drone_test PRIVATE ORCAMESH_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
endif()
