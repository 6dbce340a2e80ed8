add_executable(hil_tests bebop_emulator_test.cpp bench_test.cpp camera_renderer_test.cpp film_test.cpp ground_truth_test.cpp)
target_link_libraries(hil_tests PRIVATE cinemesh_hil cinemesh_hil_flight cinemesh_autopilot nlohmann_json::nlohmann_json opencv_imgcodecs cinemesh_test_scratch GTest::gtest_main cinemesh_warnings)
gtest_discover_tests(hil_tests PROPERTIES TIMEOUT 60)
target_compile_definitions(hil_tests PRIVATE CINEMESH_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")

# The person figure against OpenCV's HOG people detector: an executable of its own, so that
# it builds without the rest of the bench's tests.
add_executable(person_figure_tests person_figure_test.cpp)
target_link_libraries(person_figure_tests PRIVATE cinemesh_hil opencv_imgproc opencv_objdetect GTest::gtest_main cinemesh_warnings)
gtest_discover_tests(person_figure_tests PROPERTIES TIMEOUT 60)
