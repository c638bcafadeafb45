# deploy/slurm/ against a single-node Slurm (Debian's slurmctld, slurmd, munge) that the test
# starts in a loopback-only network namespace and stops; root (skipped, code 77, without it).
add_test(NAME slurm.array_of_shards_and_merge_on_a_single_node_cluster_equal_the_batch_run_whole
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_array_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm.array_of_shards_and_merge_on_a_single_node_cluster_equal_the_batch_run_whole
                     PROPERTIES LABELS "slurm" TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
