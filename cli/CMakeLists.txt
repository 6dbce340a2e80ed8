# The `cinemesh` command. A companion computer's build (CINEMESH_BUILD=nodes) has the
# commands a field day needs there (bebop: the pre-flight check, mission, keys, bench planner);
# the desktop's (all) adds the bench's: run, fly, plan, bebop-emulator, bench hil and
# bench local-planner.
add_executable(cinemesh
  bebop_command.cpp
  bench_command.cpp
  keys_command.cpp
  main.cpp
  mission_command.cpp
  record_command.cpp
  replay_command.cpp
  subprocess.cpp)
target_link_libraries(cinemesh PRIVATE
  cinemesh_autopilot cinemesh_video cinemesh_dds cinemesh_recorder cinemesh_version cinemesh_command_line fmt::fmt nlohmann_json::nlohmann_json spdlog::spdlog
  cinemesh_warnings)
# `cinemesh bench planner` runs it from its own folder.
add_dependencies(cinemesh cinemesh-bench-planner)
install(TARGETS cinemesh RUNTIME DESTINATION bin)

if(CINEMESH_WITH_BENCH)
  target_sources(cinemesh PRIVATE
    bebop_emulator_command.cpp
    bench_detection.cpp
    bench_hil.cpp
    bench_local_planner.cpp
    bench_video.cpp
    detect_command.cpp
    fly_command.cpp
    mesh_network.cpp
    output_folder.cpp
    plan_command.cpp
    report_command.cpp
    report_sections.cpp
    run_command.cpp)
  target_link_libraries(cinemesh PRIVATE
    cinemesh_planner cinemesh_detection cinemesh_hil cinemesh_hil_flight cinemesh_net cinemesh_local_planner
    cinemesh_tracker cinemesh_render cinemesh_director opencv_objdetect opencv_videoio)
  target_compile_definitions(cinemesh PRIVATE CINEMESH_WITH_BENCH
                             CINEMESH_VTEST_LABELS="${PROJECT_SOURCE_DIR}/tests/data/vtest-people.json")

  # The launcher writes the loopback (or the mesh's) DDS configuration into every run's folder.
  file(READ ${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml CINEMESH_DDS_XML)
  file(READ ${PROJECT_SOURCE_DIR}/config/cyclonedds-mesh.xml CINEMESH_MESH_DDS_XML)
  configure_file(dds_config.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/dds_config.hpp @ONLY)
  # file(READ) is no dependency: an edited configuration must reconfigure.
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
               ${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml ${PROJECT_SOURCE_DIR}/config/cyclonedds-mesh.xml)
  target_include_directories(cinemesh PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
  # `cinemesh run` starts these from its own folder.
  add_dependencies(cinemesh cinemesh-hil cinemesh-master cinemesh-onboard)
endif()
