add_executable(common_tests
  actor_script_test.cpp
  occupancy_grid_test.cpp
  scenario_test.cpp
  signed_distance_field_test.cpp)
target_link_libraries(common_tests PRIVATE cinemesh_common GTest::gtest_main cinemesh_warnings)
target_compile_definitions(common_tests PRIVATE CINEMESH_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(common_tests)
