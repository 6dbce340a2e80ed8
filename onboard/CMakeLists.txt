# cinemesh_arsdk: the Bebop 2's ARSDK3 frame and command codec (shared with the HIL emulator).
add_library(cinemesh_arsdk src/arsdk_codec.cpp src/arsdk_session.cpp)
target_include_directories(cinemesh_arsdk PUBLIC include)
target_link_libraries(cinemesh_arsdk PRIVATE cinemesh_warnings)

# cinemesh_rtp: the Bebop 2's video stream as bytes: RTP/RTCP, H.264 packetizer and depacketizer (RFC 6184).
add_library(cinemesh_rtp src/rtp_h264.cpp)
target_include_directories(cinemesh_rtp PUBLIC include)
target_link_libraries(cinemesh_rtp PRIVATE cinemesh_warnings)

# cinemesh_autopilot: the Autopilot interface and the Bebop 2 over ARSDK3 (TCP discovery, UDP link, RTP video).
add_library(cinemesh_autopilot src/bebop_autopilot.cpp src/video_receiver.cpp)
target_include_directories(cinemesh_autopilot PUBLIC include)
target_link_libraries(cinemesh_autopilot
  PUBLIC cinemesh_arsdk cinemesh_rtp cinemesh_net cinemesh_common
  PRIVATE nlohmann_json::nlohmann_json cinemesh_warnings)

# cinemesh_tracker: trajectory sampling and the 50 Hz PID tracker producing PCMD.
add_library(cinemesh_tracker src/tracker.cpp)
target_include_directories(cinemesh_tracker PUBLIC include)
target_link_libraries(cinemesh_tracker PUBLIC cinemesh_common PRIVATE cinemesh_warnings)

# cinemesh_local_planner: the covariant gradient descent trajectory optimizer.
add_library(cinemesh_local_planner src/local_planner.cpp)
target_include_directories(cinemesh_local_planner PUBLIC include)
target_link_libraries(cinemesh_local_planner PUBLIC cinemesh_common PRIVATE cinemesh_warnings)

# cinemesh_flight: the onboard loop (state estimate, 5 Hz local replanning, 50 Hz tracking, failsafes) as a library.
add_library(cinemesh_flight src/flight_controller.cpp src/failsafe.cpp)
target_include_directories(cinemesh_flight PUBLIC include)
target_link_libraries(cinemesh_flight PUBLIC cinemesh_local_planner cinemesh_tracker cinemesh_arsdk PRIVATE cinemesh_warnings)

if(CINEMESH_BUILD_TESTS)
  add_subdirectory(test)
endif()

# The detector (OpenCV) and the node: not in the libraries-only build.
if(CINEMESH_WITH_NODES)
  # cinemesh_detection: people in a camera frame (HOG, Haar or an ONNX network), tracked
  # from frame to frame, the actor among them, and the scoring of a detector against labels.
  add_library(cinemesh_detection src/person_detector.cpp src/person_tracker.cpp src/detection_score.cpp)
  target_include_directories(cinemesh_detection PUBLIC include)
  target_link_libraries(cinemesh_detection PUBLIC cinemesh_camera opencv_core
                        PRIVATE opencv_imgproc opencv_objdetect opencv_dnn Threads::Threads cinemesh_warnings)

  # cinemesh_shot_view: a drone's camera as a shot for the director, from the drone's own estimates.
  add_library(cinemesh_shot_view src/shot_view.cpp)
  target_include_directories(cinemesh_shot_view PUBLIC include)
  target_link_libraries(cinemesh_shot_view PUBLIC cinemesh_camera cinemesh_director cinemesh_tracker PRIVATE cinemesh_warnings)
  if(CINEMESH_BUILD_TESTS)
    add_executable(shot_view_tests test/shot_view_test.cpp)
    target_link_libraries(shot_view_tests PRIVATE cinemesh_shot_view GTest::gtest_main cinemesh_warnings)
    gtest_discover_tests(shot_view_tests)
  endif()

  # cinemesh_video: H.264 access units to BGR images (libavcodec, libswscale) and the camera feed perception takes.
  add_library(cinemesh_video src/camera_feed.cpp src/h264_decoder.cpp)
  target_include_directories(cinemesh_video PUBLIC include)
  target_link_libraries(cinemesh_video PUBLIC cinemesh_rtp opencv_core PRIVATE ffmpeg::avcodec ffmpeg::swscale cinemesh_warnings)

  # cinemesh-onboard: one drone's process (local planner, tracker, Bebop link) as a DDS node.
  add_executable(cinemesh-onboard node/onboard_main.cpp)
  target_link_libraries(cinemesh-onboard PRIVATE cinemesh_flight cinemesh_autopilot cinemesh_detection cinemesh_shot_view cinemesh_video opencv_imgcodecs cinemesh_dds cinemesh_command_line spdlog::spdlog
                                                 nlohmann_json::nlohmann_json cinemesh_version cinemesh_warnings)
  install(TARGETS cinemesh-onboard RUNTIME DESTINATION bin)
endif()
