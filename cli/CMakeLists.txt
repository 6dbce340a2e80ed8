# The `cinemesh` command: every user-facing subcommand.
add_executable(cinemesh
  bebop_command.cpp
  bench_command.cpp
  bench_hil.cpp
  bench_local_planner.cpp
  fly_command.cpp
  main.cpp
  plan_command.cpp
  scenario_lookup.cpp)
target_link_libraries(cinemesh PRIVATE
  cinemesh_planner cinemesh_autopilot cinemesh_hil cinemesh_hil_flight cinemesh_local_planner cinemesh_tracker cinemesh_render CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog cinemesh_warnings)
target_compile_definitions(cinemesh PRIVATE
  CINEMESH_VERSION="${PROJECT_VERSION}"
  CINEMESH_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
