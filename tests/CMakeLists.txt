# Whole-program tests: the `cinemesh` command as a user runs it.
add_executable(cli_tests cli_test.cpp)
target_link_libraries(cli_tests PRIVATE nlohmann_json::nlohmann_json opencv_videoio GTest::gtest_main cinemesh_warnings)
target_compile_definitions(cli_tests PRIVATE
  CINEMESH_BIN="$<TARGET_FILE:cinemesh>"
  CINEMESH_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(cli_tests cinemesh)
gtest_discover_tests(cli_tests PROPERTIES TIMEOUT 300)

# The onboard Bebop link against the drone side the HIL bench serves, on loopback.
add_executable(bebop_link_tests bebop_link_test.cpp)
target_link_libraries(bebop_link_tests PRIVATE cinemesh_autopilot cinemesh_bebop_link GTest::gtest_main cinemesh_warnings)
gtest_discover_tests(bebop_link_tests PROPERTIES TIMEOUT 60)

# The onboard loop flying the emulator's flight model in-process, on a simulated clock.
add_executable(closed_loop_tests closed_loop_test.cpp)
target_link_libraries(closed_loop_tests PRIVATE cinemesh_flight cinemesh_hil GTest::gtest_main cinemesh_warnings)
gtest_discover_tests(closed_loop_tests)
