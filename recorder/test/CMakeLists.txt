# The MCAP format on its own (no DDS).
add_executable(mcap_tests mcap_test.cpp)
target_link_libraries(mcap_tests PRIVATE cinemesh_mcap cinemesh_test_scratch GTest::gtest_main cinemesh_warnings)
gtest_discover_tests(mcap_tests)

# The recorder on a DDS domain of its own (loopback configuration), and the CDR decoder.
add_executable(recorder_tests flight_recorder_test.cpp)
target_link_libraries(recorder_tests PRIVATE cinemesh_recorder cinemesh_test_scratch GTest::gtest_main cinemesh_warnings)
target_compile_definitions(recorder_tests PRIVATE CINEMESH_DDS_CONFIG="${CINEMESH_DDS_CONFIG}")
# One at a time: each takes a DDS domain no process is on yet, which two starting at once could share.
gtest_discover_tests(recorder_tests PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=file://${CINEMESH_DDS_CONFIG}"
                     RESOURCE_LOCK recorder_domain)
