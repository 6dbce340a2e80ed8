# The `cinemesh` command: every user-facing subcommand.
add_executable(cinemesh
  bebop_command.cpp
  bench_command.cpp
  bench_hil.cpp
  bench_local_planner.cpp
  fly_command.cpp
  keys_command.cpp
  mesh_network.cpp
  main.cpp
  plan_command.cpp
  run_command.cpp
  subprocess.cpp)
target_link_libraries(cinemesh PRIVATE
  cinemesh_planner cinemesh_dds cinemesh_detection cinemesh_autopilot cinemesh_hil cinemesh_hil_flight cinemesh_net cinemesh_local_planner cinemesh_tracker cinemesh_render CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog cinemesh_warnings)
target_compile_definitions(cinemesh PRIVATE
  CINEMESH_VERSION="${PROJECT_VERSION}")

# The launcher writes the loopback (or the mesh's) DDS configuration into every run's folder.
file(READ ${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml CINEMESH_DDS_XML)
file(READ ${PROJECT_SOURCE_DIR}/config/cyclonedds-mesh.xml CINEMESH_MESH_DDS_XML)
configure_file(dds_config.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/dds_config.hpp @ONLY)
target_include_directories(cinemesh PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
# `cinemesh run` starts these from its own folder.
add_dependencies(cinemesh cinemesh-hil cinemesh-master cinemesh-onboard cinemesh-bench-planner)
