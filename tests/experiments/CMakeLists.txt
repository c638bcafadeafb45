# Experiment batches split into shards and merged (common/trial shard.hpp): the same report as
# the batch run whole, for each kind of experiment; and refusals of bad shards. 18 small trials.
add_test(NAME experiments.shards_merged_give_the_report_of_the_batch_run_whole
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/shard_merge_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(experiments.shards_merged_give_the_report_of_the_batch_run_whole
                     PROPERTIES LABELS "experiments" TIMEOUT 600)
