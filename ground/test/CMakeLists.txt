# The console's requests and state on plain values (no DDS), its HTTP server on loopback.
add_executable(ground_tests requests_test.cpp console_test.cpp http_server_test.cpp)
target_link_libraries(ground_tests PRIVATE cinemesh_ground GTest::gtest_main cinemesh_warnings)
target_compile_definitions(ground_tests PRIVATE CINEMESH_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
gtest_discover_tests(ground_tests)
