# The ground station: its console state, request checks and HTTP server (cinemesh_ground,
# no DDS entities), the web console's files compiled in, and the node cinemesh-ground.
set(web_files ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html ${CMAKE_CURRENT_SOURCE_DIR}/web/console.js
              ${CMAKE_CURRENT_SOURCE_DIR}/web/console.css)
set(web_assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
add_custom_command(
  OUTPUT ${web_assets_cpp}
  COMMAND ${CMAKE_COMMAND} "-DOUTPUT=${web_assets_cpp}" "-DINPUTS=${web_files}" -P ${PROJECT_SOURCE_DIR}/cmake/embed_web_assets.cmake
  DEPENDS ${web_files} ${PROJECT_SOURCE_DIR}/cmake/embed_web_assets.cmake
  COMMENT "Embedding the web console's files"
  VERBATIM)

add_library(cinemesh_ground src/console.cpp src/http_server.cpp src/requests.cpp ${web_assets_cpp})
target_include_directories(cinemesh_ground PUBLIC include)
target_link_libraries(cinemesh_ground
  PUBLIC cinemesh_dds cinemesh_common nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt cinemesh_warnings)

add_executable(cinemesh-ground node/ground_main.cpp)
target_link_libraries(cinemesh-ground
  PRIVATE cinemesh_ground cinemesh_dds cinemesh_director cinemesh_version cinemesh_command_line spdlog::spdlog cinemesh_warnings)
install(TARGETS cinemesh-ground RUNTIME DESTINATION bin)

if(CINEMESH_BUILD_TESTS)
  add_subdirectory(test)
endif()
