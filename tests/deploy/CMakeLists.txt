# Deployment files: every compose file validated offline (docker-compose config, no engine),
# and read by orcamesh_launch to the same services and commands.
add_test(NAME deploy.compose_files_validate_offline_and_match_the_launcher
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compose_config_test.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:orcamesh_launch>)
set_tests_properties(deploy.compose_files_validate_offline_and_match_the_launcher
                     PROPERTIES LABELS "deploy" TIMEOUT 240)

# The security material of a container deployment: readable by the image's group, not its CA key.
add_test(NAME deploy.pki_group_lets_the_containers_user_start_a_secured_service_and_nobody_else
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pki_group_test.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:avoidance_service>)
set_tests_properties(deploy.pki_group_lets_the_containers_user_start_a_secured_service_and_nobody_else
                     PROPERTIES LABELS "deploy" TIMEOUT 120 SKIP_RETURN_CODE 77)
