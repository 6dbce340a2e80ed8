# cinemesh_bebop_link: the drone's side of the ARSDK3 link (discovery + UDP), for the emulator and fake drones in tests.
add_library(cinemesh_bebop_link src/bebop_link_server.cpp)
target_include_directories(cinemesh_bebop_link PUBLIC include)
target_link_libraries(cinemesh_bebop_link
  PUBLIC cinemesh_arsdk cinemesh_net
  PRIVATE nlohmann_json::nlohmann_json cinemesh_warnings)
