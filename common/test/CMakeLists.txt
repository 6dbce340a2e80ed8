add_executable(common_tests
  actor_script_test.cpp
  command_line_test.cpp
  image_box_test.cpp
  occupancy_grid_test.cpp
  scenario_test.cpp
  signed_distance_field_test.cpp
  version_test.cpp)
target_link_libraries(common_tests PRIVATE cinemesh_common cinemesh_command_line cinemesh_version cinemesh_test_scratch GTest::gtest_main cinemesh_warnings)
target_compile_definitions(common_tests PRIVATE CINEMESH_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(common_tests)

if(CINEMESH_WITH_NODES)
  # The DDS layer, on loopback only (config/cyclonedds-loopback.xml).
  add_executable(dds_tests dds_test.cpp messages_test.cpp planner_watch_test.cpp)
  target_link_libraries(dds_tests PRIVATE cinemesh_dds GTest::gtest_main cinemesh_warnings)
  target_compile_definitions(dds_tests PRIVATE CINEMESH_DDS_CONFIG="${CINEMESH_DDS_CONFIG}")
  gtest_discover_tests(dds_tests PROPERTIES TIMEOUT 60 ENVIRONMENT "CYCLONEDDS_URI=file://${CINEMESH_DDS_CONFIG}")
endif()
