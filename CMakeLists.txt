cmake_minimum_required(VERSION 3.25)
project(cinemesh VERSION 0.1.0 DESCRIPTION "Multi-drone aerial cinematography" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Every executable of the project lands in <build dir>/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(CINEMESH_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(CINEMESH_BUILD_TESTS "Build the unit and system tests" ON)
option(CINEMESH_FUZZ "Build the libFuzzer targets (Clang, with CINEMESH_SANITIZE including fuzzer-no-link)" OFF)
set(CINEMESH_SANITIZE "" CACHE STRING "Sanitizers to build with: '', 'address;undefined' or 'thread'")
# What to build. all: everything (a desktop: the nodes, the HIL bench, the `cinemesh`
# command, every test). nodes: a companion computer's share (the libraries,
# cinemesh-master and cinemesh-onboard, the unit tests). libraries: the libraries that
# need neither DDS nor OpenCV (geometry, planners, fusion, director, local planner,
# tracker, ARSDK codec) and their unit tests: the cross builds' test set.
set(CINEMESH_BUILD all CACHE STRING "What to build: all, nodes or libraries")
set_property(CACHE CINEMESH_BUILD PROPERTY STRINGS all nodes libraries)
if(NOT CINEMESH_BUILD MATCHES "^(all|nodes|libraries)$")
  message(FATAL_ERROR "CINEMESH_BUILD is '${CINEMESH_BUILD}': it must be all, nodes or libraries")
endif()
if(CINEMESH_BUILD STREQUAL "libraries")
  set(CINEMESH_WITH_NODES OFF)
else()
  set(CINEMESH_WITH_NODES ON)
endif()
if(CINEMESH_BUILD STREQUAL "all")
  set(CINEMESH_WITH_BENCH ON)
else()
  set(CINEMESH_WITH_BENCH OFF)
endif()

# Warnings for the project's own targets; third-party headers come in as SYSTEM
# includes through their imported targets, so they stay quiet.
add_library(cinemesh_warnings INTERFACE)
target_compile_options(cinemesh_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wimplicit-fallthrough -Wcast-qual -Wformat=2
  $<$<COMPILE_LANGUAGE:CXX>:-Wnon-virtual-dtor -Woverloaded-virtual>
  $<$<BOOL:${CINEMESH_WARNINGS_AS_ERRORS}>:-Werror>)

if(CINEMESH_SANITIZE)
  list(JOIN CINEMESH_SANITIZE "," sanitizers)
  add_compile_options(-fsanitize=${sanitizers} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${sanitizers})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
if(CINEMESH_WITH_NODES)
  find_package(spdlog REQUIRED)
  find_package(CycloneDDS REQUIRED)
endif()
if(CINEMESH_WITH_BENCH)
  find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio objdetect dnn)
  find_package(ccd REQUIRED)
elseif(CINEMESH_WITH_NODES)
  include(cmake/opencv_modules.cmake)
endif()
if(CINEMESH_WITH_NODES)
  include(cmake/ffmpeg.cmake)
endif()

if(CINEMESH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # The tests' scratch files and folders, gone once a test passes (tests/scratch.hpp).
  add_library(cinemesh_test_scratch INTERFACE)
  target_include_directories(cinemesh_test_scratch INTERFACE ${PROJECT_SOURCE_DIR}/tests)
  if(CINEMESH_WITH_BENCH)
    find_package(PkgConfig REQUIRED)
    # An HTTP client that is not ours, for the ground station's tests of its server.
    pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
  endif()
endif()

add_subdirectory(common)
add_subdirectory(master)
if(CINEMESH_WITH_NODES)
  add_subdirectory(recorder)
endif()
add_subdirectory(onboard)
if(CINEMESH_WITH_NODES)
  add_subdirectory(cli)
  # What a node needs beside its executable: the shipped scenarios and DDS configurations.
  install(DIRECTORY scenarios config DESTINATION share/cinemesh)
  # The people labelled in OpenCV's vtest.avi, for `cinemesh bench detection`.
  install(FILES tests/data/vtest-people.json DESTINATION share/cinemesh)
endif()
if(CINEMESH_WITH_BENCH)
  add_subdirectory(hil)
  add_subdirectory(ground)
  if(CINEMESH_BUILD_TESTS)
    add_subdirectory(tests)
  endif()
endif()
if(CINEMESH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CINEMESH_FUZZ needs Clang (libFuzzer); use the asan preset")
  endif()
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
