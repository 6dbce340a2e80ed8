# The flight recorder: MCAP files (cinemesh_mcap: the format, no DDS), and
# cinemesh_recorder: recording every topic (`cinemesh record`), the report of a
# recording (`cinemesh report`) and its replay (`cinemesh replay`).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

add_library(cinemesh_mcap src/mcap.cpp)
target_include_directories(cinemesh_mcap PUBLIC include)
target_link_libraries(cinemesh_mcap PRIVATE PkgConfig::ZSTD cinemesh_warnings)

# The schemas' text: the messages' IDL, compiled in.
set(idl_file ${PROJECT_SOURCE_DIR}/common/idl/cinemesh_messages.idl)
file(READ ${idl_file} CINEMESH_IDL)
configure_file(src/message_idl.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/message_idl.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${idl_file})

add_library(cinemesh_recorder src/cdr.cpp src/flight_recorder.cpp src/flight_summary.cpp src/replay.cpp ${CMAKE_CURRENT_BINARY_DIR}/message_idl.cpp)
target_include_directories(cinemesh_recorder PUBLIC include)
target_link_libraries(cinemesh_recorder
  PUBLIC cinemesh_dds cinemesh_mcap nlohmann_json::nlohmann_json
  PRIVATE cinemesh_version spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json cinemesh_warnings)

if(CINEMESH_BUILD_TESTS)
  add_subdirectory(test)
endif()
