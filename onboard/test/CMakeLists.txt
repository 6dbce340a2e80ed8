add_executable(onboard_tests arsdk_codec_test.cpp arsdk_session_test.cpp failsafe_test.cpp local_planner_test.cpp
                             return_to_launch_test.cpp rtp_h264_test.cpp tracker_test.cpp)
target_link_libraries(onboard_tests PRIVATE cinemesh_arsdk cinemesh_rtp cinemesh_flight cinemesh_local_planner cinemesh_tracker GTest::gtest_main
                                            cinemesh_warnings)
gtest_discover_tests(onboard_tests)
