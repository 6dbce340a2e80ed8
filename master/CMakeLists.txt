# cinemesh_planner: the master's centralized viewpoint planners.
add_library(cinemesh_planner
  src/cost_model.cpp
  src/cost_terms.cpp
  src/exact_planner.cpp
  src/greedy_planner.cpp
  src/lattice_dp.cpp
  src/plan.cpp
  src/planning_world.cpp
  src/reference_planner.cpp
  src/spherical_lattice.cpp)
target_include_directories(cinemesh_planner PUBLIC include)
# The director's shot types name the cells of the shot-change term.
target_link_libraries(cinemesh_planner PUBLIC cinemesh_common PRIVATE cinemesh_director cinemesh_warnings)
# The all-cells cost loops vectorize only when sqrt need not set errno and float
# operations may be executed unconditionally; nothing here reads errno or FP traps.
target_compile_options(cinemesh_planner PRIVATE -fno-math-errno -fno-trapping-math)

# cinemesh_fusion: the actor from the cameras' rays (triangulation, range from the ground or size) and her filter and forecast.
add_library(cinemesh_fusion src/actor_fusion.cpp)
target_include_directories(cinemesh_fusion PUBLIC include)
target_link_libraries(cinemesh_fusion PUBLIC cinemesh_common PRIVATE cinemesh_warnings)

# cinemesh_director: the live camera from the cameras' quality scores (paper, Sec. IV-C).
add_library(cinemesh_director src/director.cpp)
# The rules it follows are a scenario's (common/director_config.hpp, a plain struct).
target_include_directories(cinemesh_director PUBLIC include ${PROJECT_SOURCE_DIR}/common/include)
target_link_libraries(cinemesh_director PUBLIC Eigen3::Eigen PRIVATE cinemesh_warnings)

# cinemesh_mission: the mission controller (phases, preflight, the operator's commands).
add_library(cinemesh_mission src/mission_controller.cpp)
target_include_directories(cinemesh_mission PUBLIC include)
target_link_libraries(cinemesh_mission PUBLIC cinemesh_common PRIVATE fmt::fmt cinemesh_warnings)

if(CINEMESH_BUILD_TESTS)
  add_subdirectory(test)
endif()

# cinemesh-bench-planner: the planner benchmark (`cinemesh bench planner` runs it); it
# needs no DDS, so the cross builds run it under qemu too.
add_executable(cinemesh-bench-planner bench/planner_bench.cpp)
target_link_libraries(cinemesh-bench-planner PRIVATE cinemesh_planner cinemesh_version cinemesh_command_line fmt::fmt nlohmann_json::nlohmann_json cinemesh_warnings)
target_compile_definitions(cinemesh-bench-planner PRIVATE CINEMESH_TARGET_PROCESSOR="${CMAKE_SYSTEM_PROCESSOR}"
                                                          $<$<BOOL:${CMAKE_CROSSCOMPILING}>:CINEMESH_CROSSCOMPILED>)
install(TARGETS cinemesh-bench-planner RUNTIME DESTINATION bin)
if(CINEMESH_BUILD_TESTS)
  # A smoke run (cross builds: under qemu-user, whose figures it labels as emulated).
  add_test(NAME bench.planner.quick COMMAND cinemesh-bench-planner --quick --seeds 5)
  set_tests_properties(bench.planner.quick PROPERTIES LABELS bench TIMEOUT 300 PASS_REGULAR_EXPRESSION "greedy gap")
endif()

# cinemesh-master: the planner as a DDS node.
if(CINEMESH_WITH_NODES)
  add_executable(cinemesh-master node/master_main.cpp)
  target_link_libraries(cinemesh-master PRIVATE cinemesh_planner cinemesh_fusion cinemesh_director cinemesh_mission cinemesh_dds cinemesh_version cinemesh_command_line nlohmann_json::nlohmann_json spdlog::spdlog cinemesh_warnings)
  install(TARGETS cinemesh-master RUNTIME DESTINATION bin)
endif()
