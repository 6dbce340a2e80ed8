# Whole-program tests: the `cinemesh` command as a user runs it.
add_executable(cli_tests cli_test.cpp)
target_link_libraries(cli_tests PRIVATE nlohmann_json::nlohmann_json opencv_videoio GTest::gtest_main cinemesh_warnings)
target_compile_definitions(cli_tests PRIVATE
  CINEMESH_BIN="$<TARGET_FILE:cinemesh>"
  CINEMESH_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios"
  CINEMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CINEMESH_PROJECT_VERSION="${PROJECT_VERSION}")
add_dependencies(cli_tests cinemesh cinemesh-bench-planner cinemesh-hil cinemesh-master cinemesh-onboard cinemesh-ground)
# Many of them fly (cinemesh run, fly, bench): none beside a wall-clock flight (below).
gtest_discover_tests(cli_tests PROPERTIES TIMEOUT 300 RESOURCE_GROUPS "flights:1")
# The docs against the tree and this build: every relative link resolves, every
# `cinemesh SUBCOMMAND` a README code block shows exists (scripts/check-docs).
add_test(NAME docs.check COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-docs $<TARGET_FILE:cinemesh>)

# The onboard Bebop link against the drone side the HIL bench serves, on loopback.
add_executable(bebop_link_tests bebop_link_test.cpp)
target_link_libraries(bebop_link_tests PRIVATE cinemesh_autopilot cinemesh_bebop_link GTest::gtest_main cinemesh_warnings)
gtest_discover_tests(bebop_link_tests PROPERTIES TIMEOUT 60)

# The onboard loop flying the emulator's flight model in-process, on a simulated clock.
add_executable(closed_loop_tests closed_loop_test.cpp)
target_link_libraries(closed_loop_tests PRIVATE cinemesh_flight cinemesh_hil GTest::gtest_main cinemesh_warnings)
gtest_discover_tests(closed_loop_tests)

# Actor detection and perception on the bench's rendered frames, against ground truth.
add_executable(detection_tests detection_test.cpp)
target_link_libraries(detection_tests PRIVATE cinemesh_video cinemesh_detection cinemesh_hil cinemesh_hil_flight GTest::gtest_main cinemesh_warnings)
gtest_discover_tests(detection_tests)

add_executable(person_detector_tests person_detector_test.cpp)
target_link_libraries(person_detector_tests PRIVATE cinemesh_detection opencv_imgproc cinemesh_test_scratch GTest::gtest_main cinemesh_warnings)
gtest_discover_tests(person_detector_tests)

# The Bebop 2's video path: H.264 over RTP from the emulator's encoder to the onboard decoder.
add_executable(video_tests video_test.cpp)
target_link_libraries(video_tests PRIVATE cinemesh_autopilot cinemesh_video cinemesh_detection cinemesh_hil opencv_imgproc fmt::fmt
                                          GTest::gtest_main cinemesh_warnings)
target_compile_definitions(video_tests PRIVATE CINEMESH_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios"
                                              CINEMESH_BIN="$<TARGET_FILE:cinemesh>")
gtest_discover_tests(video_tests PROPERTIES TIMEOUT 120)

# The distributed flight as a whole (each case runs `cinemesh run`).
add_executable(flight_suite_tests flight_suite_test.cpp)
target_link_libraries(flight_suite_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main cinemesh_warnings)
target_compile_definitions(flight_suite_tests PRIVATE
  CINEMESH_BIN="$<TARGET_FILE:cinemesh>")
add_dependencies(flight_suite_tests cinemesh cinemesh-hil cinemesh-master cinemesh-onboard)
# The mesh: root and network namespaces (skipped, saying why, without them).
add_test(NAME mesh.namespaces COMMAND flight_suite_tests --gtest_filter=Mesh.NamespacesOverVethFlyTheLoopbackFlight)
add_test(NAME faults.partition COMMAND flight_suite_tests --gtest_filter=Mesh.APartitionedDroneIsFlownAroundThenRejoins)
add_test(NAME mesh.field COMMAND flight_suite_tests --gtest_filter=Mesh.AFieldRehearsalOverTheMesh*)
set_tests_properties(mesh.namespaces faults.partition mesh.field PROPERTIES LABELS mesh TIMEOUT 300)
# A secure flight (DDS Security on every node) against the same flight in the open.
add_test(NAME secure.flight COMMAND flight_suite_tests --gtest_filter=Secure.*)
set_tests_properties(secure.flight PROPERTIES LABELS faults TIMEOUT 300)
# Faults injected into the distributed flight (label `faults`: run by the dev preset, and
# with the scenario suite by the `suite` preset; they pass under the sanitizers too,
# which CI leaves out for time: docs/usage.md, building by hand).
add_test(NAME faults.kill-master COMMAND flight_suite_tests --gtest_filter=Faults.AStandbyPlannerTakesOverFromAKilledMaster)
add_test(NAME faults.kill-master-no-standby
         COMMAND flight_suite_tests --gtest_filter=Faults.WithoutStandbysAKilledMasterLeavesTheDronesToTheirFailsafes)
add_test(NAME faults.kill-restart-drone COMMAND flight_suite_tests --gtest_filter=Faults.AKilledDroneIsFlownAroundThenRejoinsWhenRestarted)
add_test(NAME faults.link-loss COMMAND flight_suite_tests --gtest_filter=Faults.TwentyPercentPacketLossForTheWholeFlight)
add_test(NAME faults.video-loss COMMAND flight_suite_tests --gtest_filter=Faults.TenPercentVideoLoss*)
add_test(NAME faults.freeze-telemetry COMMAND flight_suite_tests --gtest_filter=Faults.FrozenTelemetryIsALostLinkUntilItFlowsAgain)
set_tests_properties(faults.kill-master faults.kill-master-no-standby faults.freeze-telemetry faults.kill-restart-drone
                     faults.link-loss faults.video-loss PROPERTIES LABELS faults TIMEOUT 300)
# The mission as an operator commands it (cinemesh run --commands), and the preflight's no-go.
add_test(NAME mission.land-all COMMAND flight_suite_tests --gtest_filter=Mission.AnOperatorCommands*)
add_test(NAME mission.no-go COMMAND flight_suite_tests --gtest_filter=Mission.ALowBatteryOrNoFix*)
set_tests_properties(mission.no-go PROPERTIES LABELS faults TIMEOUT 300)
# Field rehearsals (cinemesh run --field): every node on the wall clock, so each takes its
# flight's real time, beside at most one lock-step flight (the resources, below): they time
# what the drones do. On 2026-12-17 (a build twice as slow) a flight beside one on CI's 2
# cores slowed a landing past its bound; beside a 3-drone lock-step flight of 2026-12-25,
# field.kill-master's standby took over 1.0 s after the kill (its bound: 3 s).
add_test(NAME field.rehearsal COMMAND flight_suite_tests --gtest_filter=Field.ARehearsal*)
add_test(NAME field.kill-master COMMAND flight_suite_tests --gtest_filter=Field.AKilledMaster*)
set_tests_properties(mission.land-all field.rehearsal field.kill-master PROPERTIES LABELS field TIMEOUT 300)
# The scenario suite: every scenario with 2, 3 and 5 drones, lock-step, against the
# targets (docs/targets.md). Label `suite`.
foreach(scenario open-field narrow-gap suburban forest soccer crossing crowd)
  foreach(drones 2 3 5)
    string(REPLACE "-" "_" case "${scenario}_${drones}")
    add_test(NAME suite.${scenario}.${drones} COMMAND flight_suite_tests --gtest_filter=Scenarios/FlightSuite.MeetsTheTargets/${case})
    # CI (the dev preset) flies one team per world, for its time: 3 drones (the camera
    # separation target), 2 in the bystander scenarios (the identity targets). The other
    # cases are the scale runs (label `scale`), which `ctest --preset suite` flies too.
    if(drones EQUAL 5 OR (drones EQUAL 3 AND scenario MATCHES "^(crossing|crowd)$")
       OR (drones EQUAL 2 AND NOT scenario MATCHES "^(crossing|crowd)$"))
      set(labels "suite;scale")
    else()
      set(labels suite)
    endif()
    set_tests_properties(suite.${scenario}.${drones} PROPERTIES LABELS "${labels}" TIMEOUT 600)
  endforeach()
endforeach()
add_test(NAME suite.soccer.cameras COMMAND flight_suite_tests --gtest_filter=Perception.TheFootballerOnTheCamerasIsFilmedWithoutTheOtherDrones)
set_tests_properties(suite.soccer.cameras PROPERTIES LABELS suite TIMEOUT 600)
# Flights share a resource of two slots (tests/flights.resources.json, named by the dev
# and suite test presets): each takes one, so two fly at once. A flight on the wall clock
# (the field rehearsals) also takes the one slot of `wall_clock`: it flies beside at most
# one lock-step flight (about 1.4 cores) or a unit test, never beside another flight on
# the wall clock nor two lock-step ones. The flights in network namespaces take the one
# slot of `namespaces`: each checks that no namespace of the mesh is left behind at its end.
foreach(flight secure.flight faults.kill-master faults.kill-master-no-standby faults.kill-restart-drone faults.link-loss
               faults.video-loss faults.freeze-telemetry mission.no-go suite.soccer.cameras)
  set_tests_properties(${flight} PROPERTIES RESOURCE_GROUPS "flights:1")
endforeach()
foreach(scenario open-field narrow-gap suburban forest soccer crossing crowd)
  foreach(drones 2 3 5)
    set_tests_properties(suite.${scenario}.${drones} PROPERTIES RESOURCE_GROUPS "flights:1")
  endforeach()
endforeach()
set_tests_properties(mission.land-all field.rehearsal field.kill-master PROPERTIES RESOURCE_GROUPS "flights:1,wall_clock:1")
set_tests_properties(mesh.field PROPERTIES RESOURCE_GROUPS "flights:1,wall_clock:1,namespaces:1")
set_tests_properties(mesh.namespaces faults.partition PROPERTIES RESOURCE_GROUPS "flights:1,namespaces:1")
# What each flight costs [s of one core, measured 2026-12-23]: ctest -j starts the
# costliest first, so that on a fresh clone (no timing of an earlier run) two long
# flights do not end the run alone. The wall-clock flights go first of all (their cost
# raised by 100): each flies beside the lock-step flights and unit tests.
foreach(flight_cost IN ITEMS field.rehearsal:149 mesh.field:145 field.kill-master:136 mission.land-all:128
                             faults.partition:114 mesh.namespaces:113 suite.soccer.3:57 suite.soccer.cameras:52 suite.forest.3:49 secure.flight:43
                             suite.open-field.3:39 faults.link-loss:36 suite.suburban.3:34 faults.kill-restart-drone:33
                             faults.kill-master:28 suite.narrow-gap.3:26 suite.crowd.2:26 mission.no-go:23
                             faults.video-loss:22 faults.kill-master-no-standby:20 suite.crossing.2:19
                             faults.freeze-telemetry:15)
  string(REPLACE ":" ";" flight_cost "${flight_cost}")
  list(GET flight_cost 0 flight)
  list(GET flight_cost 1 cost)
  set_tests_properties(${flight} PROPERTIES COST ${cost})
endforeach()

# A cross build's nodes (under qemu-user) fly the bench (label `cross`: scripts/test
# aarch64-nodes runs it after the cross build, naming it in CINEMESH_CROSS_NODES).
add_test(NAME cross.flight COMMAND flight_suite_tests --gtest_filter=Cross.*)
set_tests_properties(cross.flight PROPERTIES LABELS cross TIMEOUT 600 SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
                                             RESOURCE_GROUPS "flights:1")

# cinemesh-ground as a process, many HTTP clients at once while the team publishes.
add_executable(ground_station_tests ground_station_test.cpp)
target_link_libraries(ground_station_tests PRIVATE cinemesh_ground PkgConfig::HTTPLIB GTest::gtest_main cinemesh_warnings)
target_include_directories(ground_station_tests PRIVATE ${PROJECT_SOURCE_DIR}/ground/test)
target_compile_definitions(ground_station_tests PRIVATE
  CINEMESH_BIN="$<TARGET_FILE:cinemesh>"
  CINEMESH_GROUND="$<TARGET_FILE:cinemesh-ground>"
  CINEMESH_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios"
  CINEMESH_DDS_CONFIG="${CINEMESH_DDS_CONFIG}")
add_dependencies(ground_station_tests cinemesh-ground)
gtest_discover_tests(ground_station_tests PROPERTIES TIMEOUT 120)

# The ground station in headless Chromium (playwright-core from tests/ground/node_modules,
# which scripts/install-deps installs with npm ci) against a paced lock-step flight.
find_program(CINEMESH_NODE node)
# And a recorded flight replayed into it (`cinemesh replay`): the page shows it, pauses and steps it.
if(CINEMESH_NODE)
  add_test(NAME ground.browser
           COMMAND ${CINEMESH_NODE} ${PROJECT_SOURCE_DIR}/tests/ground/console.test.mjs --cinemesh $<TARGET_FILE:cinemesh>
                   --out ${CMAKE_BINARY_DIR}/ground-browser)
  add_test(NAME ground.replay
           COMMAND ${CINEMESH_NODE} ${PROJECT_SOURCE_DIR}/tests/ground/replay.test.mjs --cinemesh $<TARGET_FILE:cinemesh>
                   --out ${CMAKE_BINARY_DIR}/ground-replay)
  add_test(NAME ground.selection
           COMMAND ${CINEMESH_NODE} ${PROJECT_SOURCE_DIR}/tests/ground/selection.test.mjs --cinemesh $<TARGET_FILE:cinemesh>
                   --out ${CMAKE_BINARY_DIR}/ground-selection)
else()
  add_test(NAME ground.browser COMMAND sh -c "echo 'ground.browser needs Node.js: bash scripts/install-deps' >&2; exit 1")
  add_test(NAME ground.replay COMMAND sh -c "echo 'ground.replay needs Node.js: bash scripts/install-deps' >&2; exit 1")
  add_test(NAME ground.selection COMMAND sh -c "echo 'ground.selection needs Node.js: bash scripts/install-deps' >&2; exit 1")
endif()
set_tests_properties(ground.browser PROPERTIES LABELS browser TIMEOUT 180 RESOURCE_GROUPS "flights:1" COST 18)
set_tests_properties(ground.replay PROPERTIES LABELS browser TIMEOUT 180 RESOURCE_GROUPS "flights:1" COST 12)
set_tests_properties(ground.selection PROPERTIES LABELS browser TIMEOUT 240 RESOURCE_GROUPS "flights:1" COST 20)

# A recorded flight read by npm's @mcap/core and Foxglove's OMG IDL reader (tests/recorder/node_modules,
# installed by scripts/install-deps with npm ci): schemas, counts against what the nodes sent, CDR.
if(CINEMESH_NODE)
  add_test(NAME recorder.mcap_js
           COMMAND ${CINEMESH_NODE} ${PROJECT_SOURCE_DIR}/tests/recorder/recording.test.mjs --cinemesh $<TARGET_FILE:cinemesh>
                   --out ${CMAKE_BINARY_DIR}/recorder-js)
else()
  add_test(NAME recorder.mcap_js COMMAND sh -c "echo 'recorder.mcap_js needs Node.js: bash scripts/install-deps' >&2; exit 1")
endif()
set_tests_properties(recorder.mcap_js PROPERTIES LABELS recorder TIMEOUT 240 RESOURCE_GROUPS "flights:1" COST 20)

# DDS Security: secure nodes talk; intruders and overreaching drones are refused (loopback only).
add_executable(security_peer security_peer.cpp)
target_link_libraries(security_peer PRIVATE cinemesh_dds cinemesh_command_line cinemesh_warnings)
add_executable(security_tests security_test.cpp)
target_link_libraries(security_tests PRIVATE cinemesh_dds GTest::gtest_main cinemesh_warnings)
target_compile_definitions(security_tests PRIVATE
  CINEMESH_BIN="$<TARGET_FILE:cinemesh>"
  CINEMESH_SECURITY_PEER="$<TARGET_FILE:security_peer>"
  CINEMESH_SECURITY_KEYS="${CMAKE_BINARY_DIR}/security-keys"
  CINEMESH_DDS_CONFIG="${CINEMESH_DDS_CONFIG}")
add_dependencies(security_tests cinemesh security_peer)
# Label `security`: left out of the tsan preset (its threads are the plugins' and OpenSSL's,
# which TSan does not see; and 3 processes a case are slow under it).
gtest_discover_tests(security_tests PROPERTIES TIMEOUT 120 LABELS security ENVIRONMENT "CYCLONEDDS_URI=file://${CINEMESH_DDS_CONFIG}")
