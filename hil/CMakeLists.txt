# cinemesh_bebop_link: the drone's side of the ARSDK3 link (discovery + UDP), for the emulator and fake drones in tests.
add_library(cinemesh_bebop_link src/bebop_link_server.cpp)
target_include_directories(cinemesh_bebop_link PUBLIC include)
target_link_libraries(cinemesh_bebop_link
  PUBLIC cinemesh_arsdk cinemesh_net
  PRIVATE nlohmann_json::nlohmann_json cinemesh_warnings)

# cinemesh_hil: the HIL bench (Bebop emulator, world, cameras, metrics).
add_library(cinemesh_hil src/bebop_emulator.cpp src/bench.cpp src/camera_renderer.cpp src/film.cpp src/forecast_judge.cpp
                        src/ground_truth.cpp src/h264_encoder.cpp src/person_figure.cpp)
target_include_directories(cinemesh_hil PUBLIC include)
target_link_libraries(cinemesh_hil
  PUBLIC cinemesh_bebop_link cinemesh_rtp cinemesh_camera cinemesh_common cinemesh_detection cinemesh_director cinemesh_fusion opencv_core opencv_videoio nlohmann_json::nlohmann_json
  PRIVATE cinemesh_render ccd opencv_imgproc opencv_imgcodecs ffmpeg::avcodec ffmpeg::swscale fmt::fmt cinemesh_warnings)

# cinemesh_hil_flight: the whole stack in one process on the bench's clock (deterministic).
add_library(cinemesh_hil_flight src/actor_perception.cpp src/in_process_flight.cpp)
target_include_directories(cinemesh_hil_flight PUBLIC include)
target_link_libraries(cinemesh_hil_flight PUBLIC cinemesh_hil cinemesh_flight cinemesh_fusion cinemesh_shot_view PRIVATE cinemesh_planner cinemesh_mission cinemesh_warnings)

if(CINEMESH_BUILD_TESTS)
  add_subdirectory(test)
endif()

# cinemesh-hil: the bench as a DDS node (emulators on loopback, clock, judge, outputs).
add_executable(cinemesh-hil node/hil_main.cpp)
target_link_libraries(cinemesh-hil PRIVATE cinemesh_hil cinemesh_tracker cinemesh_dds cinemesh_version cinemesh_command_line spdlog::spdlog nlohmann_json::nlohmann_json cinemesh_warnings)
