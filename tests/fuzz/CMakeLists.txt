# libFuzzer targets (Clang; the `asan` preset builds them): the scenario loader, the DDS message
# validators, the ARSDK3 codec, the RTP video receive path, the web console's requests and
# a recording's MCAP and CDR. Each runs as a ctest
# (label `fuzz`) for a bounded time from its seed corpus; a crash, an abort or a
# sanitizer report fails it.
set(CINEMESH_FUZZ_SECONDS 10 CACHE STRING "How long each fuzz test runs [s]")

function(cinemesh_fuzz_target name)
  cmake_parse_arguments(FUZZ "" "" "LIBRARIES;SEEDS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${FUZZ_LIBRARIES} cinemesh_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  # New inputs go to a scratch corpus in the build tree; the seeds are read only.
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  file(MAKE_DIRECTORY ${corpus})
  add_test(NAME fuzz.${name} COMMAND ${name} -max_total_time=${CINEMESH_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
                                     -print_final_stats=1 ${corpus} ${FUZZ_SEEDS})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 300)
endfunction()

cinemesh_fuzz_target(scenario_fuzz LIBRARIES cinemesh_common SEEDS ${PROJECT_SOURCE_DIR}/scenarios)
cinemesh_fuzz_target(messages_fuzz LIBRARIES cinemesh_dds)
cinemesh_fuzz_target(arsdk_fuzz LIBRARIES cinemesh_arsdk)
cinemesh_fuzz_target(requests_fuzz LIBRARIES cinemesh_ground SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/request-seeds)
cinemesh_fuzz_target(rtp_fuzz LIBRARIES cinemesh_rtp cinemesh_video SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/rtp-seeds)
cinemesh_fuzz_target(recording_fuzz LIBRARIES cinemesh_recorder SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/recording-seeds)
