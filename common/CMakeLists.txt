# cinemesh_common: geometry, image boxes, scenarios, actor scripts, occupancy and distance fields.
add_library(cinemesh_common
  src/actor_script.cpp
  src/image_box.cpp
  src/mission.cpp
  src/obstacles.cpp
  src/occupancy_grid.cpp
  src/scenario.cpp
  src/scenario_lookup.cpp
  src/shot_settings.cpp
  src/signed_distance_field.cpp
  src/yaml_fields.cpp)
target_include_directories(cinemesh_common PUBLIC include)
target_link_libraries(cinemesh_common
  PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp fmt::fmt cinemesh_warnings)
target_compile_definitions(cinemesh_common PRIVATE CINEMESH_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")

# cinemesh_version: the version and git commit of every program's --version (cmake/version.cmake).
include(${PROJECT_SOURCE_DIR}/cmake/version.cmake)

# cinemesh_command_line: every program's options, subcommands, --help and --version, over
# CLI11, which is header-only and costs 5-10 s in each file that includes it: compiled here once.
add_library(cinemesh_command_line src/command_line.cpp)
target_include_directories(cinemesh_command_line PUBLIC include)
target_link_libraries(cinemesh_command_line PRIVATE CLI11::CLI11 cinemesh_version cinemesh_warnings)

# cinemesh_net: IPv4 UDP/TCP sockets for the Bebop link (onboard) and its emulator (hil).
add_library(cinemesh_net src/net.cpp)
target_include_directories(cinemesh_net PUBLIC include)
target_link_libraries(cinemesh_net PRIVATE cinemesh_warnings)

# The DDS layer and the camera model: the nodes (and the bench) only.
if(CINEMESH_WITH_NODES)
  # cinemesh_dds: the DDS messages (idlc, C) and a small RAII layer over the Cyclone DDS C API.
  # idlc's generated .c is compiled once here, not in every consumer.
  idlc_generate(TARGET cinemesh_idl FILES idl/cinemesh_messages.idl)
  add_library(cinemesh_dds src/dds.cpp src/messages.cpp src/planner_watch.cpp src/tick_source.cpp src/topics.cpp)
  target_include_directories(cinemesh_dds PUBLIC include ${CMAKE_CURRENT_BINARY_DIR})
  target_link_libraries(cinemesh_dds PUBLIC CycloneDDS::ddsc Eigen3::Eigen cinemesh_common PRIVATE cinemesh_idl cinemesh_net cinemesh_warnings)
  set(CINEMESH_DDS_CONFIG "${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml" CACHE INTERNAL "")
  # DDS Security's plugins, which Debian ships beside libddsc (secure participants dlopen
  # them); a cross build names where the target's Debian keeps them.
  if(CMAKE_CROSSCOMPILING)
    set(CINEMESH_DDS_SECURITY_PLUGIN_DIR "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian" CACHE PATH
        "Folder of libdds_security_{auth,crypto,ac}.so on the target")
  else()
    find_path(CINEMESH_DDS_SECURITY_PLUGIN_DIR libdds_security_auth.so
              PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE} /usr/lib
              NO_CMAKE_FIND_ROOT_PATH DOC "Folder of libdds_security_{auth,crypto,ac}.so")
    if(NOT CINEMESH_DDS_SECURITY_PLUGIN_DIR)
      message(WARNING "DDS Security plugins not found: secure mode (--keys) will refuse to start")
      set(CINEMESH_DDS_SECURITY_PLUGIN_DIR "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian" CACHE PATH "" FORCE)
    endif()
  endif()
  target_compile_definitions(cinemesh_dds PRIVATE CINEMESH_DDS_SECURITY_PLUGIN_DIR="${CINEMESH_DDS_SECURITY_PLUGIN_DIR}")

  # cinemesh_camera: the camera's geometry (pinhole model, pose, projection, rays), shared by
  # the bench's renderer and the onboard detector.
  add_library(cinemesh_camera src/camera.cpp)
  target_include_directories(cinemesh_camera PUBLIC include)
  target_link_libraries(cinemesh_camera PUBLIC cinemesh_common opencv_core PRIVATE cinemesh_warnings)
endif()

if(CINEMESH_WITH_BENCH)
  # cinemesh_render: top-down pictures (OpenCV), kept apart so the lean libraries stay OpenCV-free.
  add_library(cinemesh_render src/topdown_canvas.cpp)
  target_include_directories(cinemesh_render PUBLIC include)
  target_link_libraries(cinemesh_render PUBLIC cinemesh_common opencv_core PRIVATE opencv_imgproc opencv_imgcodecs cinemesh_warnings)
endif()

if(CINEMESH_BUILD_TESTS)
  add_subdirectory(test)
endif()
