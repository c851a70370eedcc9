# tests/deploy/lan/: a LAN of network namespaces the tests build and remove themselves (netns.sh).
# They need root; without it (or without netns) they exit 77 and ctest reports them skipped.
foreach(t lan_test lan_loss_test rejoin_test perception_test training_test)
  add_test(NAME ${t} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/${t}.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})
  set_tests_properties(${t} PROPERTIES LABELS "integration;lan" TIMEOUT 400 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endforeach()

add_executable(security_probe security_probe.cpp)
target_link_libraries(security_probe PRIVATE swarm::cli)
swarm_warnings(security_probe)
add_test(NAME security_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/security_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})
set_tests_properties(security_test PROPERTIES LABELS "integration;lan" TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
add_test(NAME training_test_fast COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/training_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR} fast)
set_tests_properties(training_test_fast PROPERTIES LABELS "integration;lan" TIMEOUT 400 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)

add_executable(rtps_forge rtps_forge.cpp)
target_link_libraries(rtps_forge PRIVATE swarm::cli)
swarm_warnings(rtps_forge)
add_test(NAME forge_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/forge_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${PROJECT_SOURCE_DIR})
set_tests_properties(forge_test PROPERTIES LABELS "integration;lan" TIMEOUT 400 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
