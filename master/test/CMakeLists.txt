add_executable(planner_tests
  cost_terms_test.cpp
  lattice_dp_test.cpp
  planner_test.cpp
  spherical_lattice_test.cpp)
target_link_libraries(planner_tests PRIVATE cinemesh_planner cinemesh_director GTest::gtest_main cinemesh_warnings)
target_compile_definitions(planner_tests PRIVATE CINEMESH_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(planner_tests)

# The actor's fusion and forecast, and the director, on synthetic inputs.
add_executable(fusion_director_tests actor_fusion_test.cpp director_test.cpp)
target_link_libraries(fusion_director_tests PRIVATE cinemesh_fusion cinemesh_director GTest::gtest_main cinemesh_warnings)
target_compile_definitions(fusion_director_tests PRIVATE CINEMESH_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(fusion_director_tests)

# The mission controller on plain drone reports.
add_executable(mission_tests mission_controller_test.cpp)
target_link_libraries(mission_tests PRIVATE cinemesh_mission GTest::gtest_main cinemesh_warnings)
gtest_discover_tests(mission_tests)
