# Unit tests (GoogleTest) and benchmarks (Google Benchmark).
find_package(ZLIB REQUIRED)

add_library(uavm_test_support STATIC support/carmen_log.cc support/labelled_scans.cc)
target_link_libraries(uavm_test_support PUBLIC uavm_engine ZLIB::ZLIB)
target_compile_definitions(uavm_test_support PUBLIC
  UAVM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(UAVM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)

  # A test that may be skipped (exit 77, printing why): under CI=true a skip is a failure,
  # so a CI without a tool or the data is not green without the test (scripts/setup
  # installs what the tests need).
  set(UAVM_SKIP_GUARD [[ "$@"; rc=$?; if [ "$rc" = 77 ] && [ "${CI:-}" = true ]; then echo "FAIL: skipped under CI=true (see above; scripts/setup installs what the tests need)"; exit 1; fi; exit "$rc" ]])
  function(uavm_skippable_test name)
    add_test(NAME ${name} COMMAND sh -c "${UAVM_SKIP_GUARD}" sh ${ARGN})
    set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77)
  endfunction()
  # A test whose tool was not found when configuring: skipped elsewhere, failed under CI.
  function(uavm_missing_tool_test name why)
    uavm_skippable_test(${name} sh -c "echo 'SKIPPED: ${why}'\nexit 77")
  endfunction()

  # The layers: every include points down (docs/architecture.md), and the check can fail.
  add_test(NAME architecture_layers COMMAND ${PROJECT_SOURCE_DIR}/tests/architecture/check_layers.sh ${PROJECT_SOURCE_DIR})
  set_tests_properties(architecture_layers PROPERTIES PASS_REGULAR_EXPRESSION "layers ok")
  add_test(NAME architecture_layers_self_test COMMAND ${PROJECT_SOURCE_DIR}/tests/architecture/check_layers.sh --self-test)
  set_tests_properties(architecture_layers_self_test PROPERTIES PASS_REGULAR_EXPRESSION "layers self-test ok")
  add_executable(uavm_engine_tests
    engine/laser_scan_test.cc
    engine/edge_candidates_test.cc
    engine/lidar_window_detector_test.cc
    engine/depth_window_detector_test.cc
    engine/window_kalman_filter_test.cc
    engine/window_estimator_test.cc
    engine/altitude_filter_test.cc
    engine/trajectory_test.cc
    engine/wall_following_test.cc
    engine/bumper_test.cc
    engine/dark_gap_verifier_test.cc
    engine/real_scans_test.cc
    engine/detection_recall_test.cc
    engine/bad_input_test.cc
    engine/docs_test.cc
    engine/lua_api_docs_test.cc
    engine/parameters_test.cc
  )
  target_link_libraries(uavm_engine_tests PRIVATE uavm_engine uavm_drivers_synthetic uavm_test_support
                        GTest::gtest GTest::gtest_main)
  gtest_discover_tests(uavm_engine_tests DISCOVERY_TIMEOUT 60)
  # The real-scan test skips without its data: this one says whether the data is there
  # (and fails under CI=true when it is not).
  # (No semicolons in these scripts: CMake would split them into arguments; newlines.)
  uavm_skippable_test(real_scans_data_present sh -c [[
d="${UAVM_REAL_SCANS:-$0/../shared/data/real-scans}"
for f in intel.log.gz aces.log.gz csail.log.gz
do
  if [ ! -f "$d/$f" ]
  then
    echo "SKIPPED: $d/$f not found: the real-scan test ran on nothing (set UAVM_REAL_SCANS)"
    exit 77
  fi
done
echo "real scans at $d"
]] ${PROJECT_SOURCE_DIR})
  set_tests_properties(real_scans_data_present PROPERTIES PASS_REGULAR_EXPRESSION "real scans at")

  # Separate program: it replaces the global operator new to count allocations.
  add_executable(uavm_allocation_tests engine/allocation_test.cc)
  target_link_libraries(uavm_allocation_tests PRIVATE uavm_engine uavm_drivers_synthetic GTest::gtest GTest::gtest_main)
  if(NOT UAVM_SANITIZE)  # the sanitizers bring their own allocator
    gtest_discover_tests(uavm_allocation_tests DISCOVERY_TIMEOUT 60)
  endif()

  add_executable(uavm_bindings_tests bindings/mission_host_test.cc)
  target_link_libraries(uavm_bindings_tests PRIVATE uavm_lua PkgConfig::LUA GTest::gtest GTest::gtest_main)
  gtest_discover_tests(uavm_bindings_tests DISCOVERY_TIMEOUT 60)

  # The engine configuration (--config) and the docs generated from the parameter descriptions.
  add_executable(uavm_config_tests config/engine_config_test.cc config/config_behaviour_test.cc
                 engine/params_docs_test.cc support/params_doc.cc)
  target_link_libraries(uavm_config_tests PRIVATE uavm_programs_sim uavm_drivers_synthetic uavm_test_support
                        PkgConfig::LUA GTest::gtest GTest::gtest_main)
  gtest_discover_tests(uavm_config_tests DISCOVERY_TIMEOUT 60)

  add_executable(uavm_runtime_tests runtime/repl_test.cc runtime/engine_runner_test.cc runtime/hover_hold_test.cc)
  target_link_libraries(uavm_runtime_tests PRIVATE uavm_runtime uavm_drivers_synthetic PkgConfig::LUA GTest::gtest GTest::gtest_main)
  gtest_discover_tests(uavm_runtime_tests DISCOVERY_TIMEOUT 60)

  add_executable(uavm_lcm_tests lcm/lcm_driver_test.cc)
  target_link_libraries(uavm_lcm_tests PRIVATE uavm_drivers_lcm uavm_runtime PkgConfig::LUA GTest::gtest GTest::gtest_main)
  gtest_discover_tests(uavm_lcm_tests DISCOVERY_TIMEOUT 60)
  uavm_skippable_test(lcm_multiprocess_netns ${PROJECT_SOURCE_DIR}/tests/lcm/multiprocess_check.sh $<TARGET_FILE:uavm> ${PROJECT_SOURCE_DIR})
  set_tests_properties(lcm_multiprocess_netns PROPERTIES PASS_REGULAR_EXPRESSION "lcm multiprocess ok" TIMEOUT 300)

  add_executable(uavm_report_tests report/svg_test.cc)
  target_link_libraries(uavm_report_tests PRIVATE uavm_drivers_report GTest::gtest GTest::gtest_main)
  gtest_discover_tests(uavm_report_tests DISCOVERY_TIMEOUT 60)

  add_executable(uavm_sim_tests
    sim/world_loader_test.cc
    sim/world_generator_test.cc
    sim/sim_sensors_test.cc
    sim/sim_flight_test.cc
    sim/sim_estimation_test.cc
  )
  target_link_libraries(uavm_sim_tests PRIVATE uavm_drivers_sim uavm_test_support PkgConfig::LUA GTest::gtest GTest::gtest_main)
  gtest_discover_tests(uavm_sim_tests DISCOVERY_TIMEOUT 60)

  # Scripted test missions through `uavm sim`, checked on its JSON summary.
  set(MISSIONS ${PROJECT_SOURCE_DIR}/tests/missions)
  set(WORLDS ${PROJECT_SOURCE_DIR}/examples/worlds)
  function(uavm_mission_test name)
    cmake_parse_arguments(T "" "" "ARGS;CHECKS" ${ARGN})
    string(REPLACE ";" "|" args "${T_ARGS}")  # '|' separates the arguments on the way through
    add_test(NAME mission_${name}
             COMMAND ${CMAKE_COMMAND} -DUAVM=$<TARGET_FILE:uavm> "-DARGS=sim|${args}" ${T_CHECKS}
                     -P ${MISSIONS}/check_sim.cmake)
  endfunction()
  foreach(seed 1 2 3)
    uavm_mission_test(flythrough_mbzirc_seed${seed}
      ARGS ${PROJECT_SOURCE_DIR}/missions/search_and_flythrough.lua --world ${WORLDS}/mbzirc_building.lua --seed ${seed} --quiet
           --param x=-2.5 --param y=-12 --param z=2.2 --param heading=1.5708
      CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=in -DMAX_POSITION_M=0.1 -DMAX_YAW_RAD=0.0524 -DMAX_FALSE_SAFE=0)
    uavm_mission_test(flythrough_university_seed${seed}
      ARGS ${PROJECT_SOURCE_DIR}/missions/search_and_flythrough.lua --world ${WORLDS}/university_building.lua --seed ${seed} --quiet
           --param x=0 --param y=-5 --param z=3.7 --param heading=1.5708
      CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=in -DMAX_POSITION_M=0.1 -DMAX_YAW_RAD=0.0524 -DMAX_FALSE_SAFE=0)
  endforeach()
  foreach(seed 1 2)
    uavm_mission_test(wall_follow_room_seed${seed}
      ARGS ${PROJECT_SOURCE_DIR}/missions/wall_follow.lua --world ${PROJECT_SOURCE_DIR}/tests/worlds/room.lua
           --seed ${seed} --quiet
      CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=0)
  endforeach()
  uavm_mission_test(wall_follow_room_clockwise
    ARGS ${PROJECT_SOURCE_DIR}/missions/wall_follow.lua --world ${PROJECT_SOURCE_DIR}/tests/worlds/room.lua
         --param counter_clockwise=false --quiet
    CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=0)
  # The whole thesis task (issue 4's "done when": seeds 1-20 are run by hand, see the notes).
  foreach(seed 1 2 3)
    uavm_mission_test(enter_explore_exit_mbzirc_seed${seed}
      ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${WORLDS}/mbzirc_building.lua --seed ${seed} --quiet
      CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=in,out -DMAX_POSITION_M=0.1 -DMAX_YAW_RAD=0.0524 -DMAX_FALSE_SAFE=0)
  endforeach()
  foreach(mode realsense+lidar realsense+lidar+apriori)
    uavm_mission_test(enter_explore_exit_mbzirc_${mode}
      ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${WORLDS}/mbzirc_building.lua --mode ${mode} --quiet
      CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=in,out -DMAX_POSITION_M=0.1 -DMAX_YAW_RAD=0.0524 -DMAX_FALSE_SAFE=0)
  endforeach()
  foreach(seed 1 2)
    uavm_mission_test(enter_explore_exit_university_seed${seed}
      ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${WORLDS}/university_building.lua --seed ${seed} --quiet
           --param d_des=1.0 --param d_off=0.4 --param search_z=3.7
      CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=in,out -DMAX_POSITION_M=0.1 -DMAX_YAW_RAD=0.0524 -DMAX_FALSE_SAFE=0)
  endforeach()
  # The smoke-filled top floor of the MBZIRC building with lidar+apriori: the open
  # window looks like a black cover to the outdoor LiDAR mode until looked at indoors.
  foreach(seed 1 2)
    uavm_mission_test(smoke_floor_mbzirc_seed${seed}
      ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${WORLDS}/mbzirc_building.lua --seed ${seed}
           --param search_z=12.2 --quiet
      CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=in,out -DMAX_POSITION_M=0.1 -DMAX_YAW_RAD=0.0524 -DMAX_FALSE_SAFE=0)
  endforeach()
  uavm_mission_test(smoke_room_university
    ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${WORLDS}/university_building.lua
         --param d_des=1.0 --param d_off=0.4 --param search_z=1.3 --quiet
    CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=in,out -DMAX_POSITION_M=0.1 -DMAX_YAW_RAD=0.0524 -DMAX_FALSE_SAFE=0)
  foreach(seed 1 2)
    uavm_mission_test(enter_explore_exit_hut_seed${seed}
      ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${WORLDS}/desert_hut.lua --seed ${seed}
           --param d_search=3 --param search_z=1.0 --quiet
      CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=in,out -DMAX_POSITION_M=0.1 -DMAX_YAW_RAD=0.0524 -DMAX_FALSE_SAFE=0)
  endforeach()
  foreach(mode realsense+lidar realsense+lidar+apriori)
    uavm_mission_test(enter_explore_exit_university_${mode}
      ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${WORLDS}/university_building.lua --mode ${mode}
           --param d_des=1.0 --param d_off=0.4 --param search_z=3.7 --quiet
      CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=in,out -DMAX_POSITION_M=0.1 -DMAX_YAW_RAD=0.0524 -DMAX_FALSE_SAFE=0)
  endforeach()
  foreach(state approaching hover fly_through in_progress)
    uavm_mission_test(cancel_flythrough_in_${state}
      ARGS ${MISSIONS}/cancel_flythrough.lua --world ${WORLDS}/mbzirc_building.lua --param cancel_in=${state} --quiet
      CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=0)
  endforeach()
  uavm_mission_test(bumper_stops_a_flight_into_a_wall
    ARGS ${MISSIONS}/fly_into_wall.lua --world ${PROJECT_SOURCE_DIR}/tests/worlds/room.lua --quiet
    CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=0 -DMIN_TRAJECTORIES_CUT=50)
  uavm_mission_test(no_bumper_flight_into_a_wall_collides
    ARGS ${MISSIONS}/fly_into_wall.lua --world ${PROJECT_SOURCE_DIR}/tests/worlds/room.lua --no-bumper --quiet
    CHECKS -DEXPECT_SUCCESS=false -DEXPECT_COLLISION=true -DEXPECT_MESSAGE=flew)
  # Test missions written as users write them, run by `uavm test`.
  add_test(NAME uavm_test_missions
           COMMAND uavm test ${MISSIONS}/whole_mission_mbzirc_test.lua ${MISSIONS}/whole_mission_university_test.lua
                   ${MISSIONS}/wall_follow_room_test.lua ${MISSIONS}/error_midflight_test.lua
                   ${MISSIONS}/estimate_lost_flythrough.lua ${MISSIONS}/whole_mission_hut_test.lua
                   ${MISSIONS}/land_test.lua)
  set_tests_properties(uavm_test_missions PROPERTIES PASS_REGULAR_EXPRESSION "7 passed, 0 failed")
  # Missions that never finish: what each test is about is observed, not only that success
  # is false (it would be at the time limit whatever happened): the engine kept ticking to
  # the limit, counted the errors, and every tick after the first error was a hover that
  # held the UAV where it was.
  uavm_mission_test(enter_that_raised_runs_again
    ARGS ${MISSIONS}/enter_raises_once.lua --world ${WORLDS}/desert_hut.lua --time-limit 10 --quiet
    CHECKS -DEXPECT_SUCCESS=true "-DEXPECT_MESSAGE=^set up after 2 enters$" -DMIN_MISSION_ERRORS=1 -DEXPECT_PASSAGES=0)
  uavm_mission_test(error_midflight_hovers
    ARGS ${MISSIONS}/error_midflight.lua --world ${WORLDS}/desert_hut.lua --time-limit 10 --quiet
    CHECKS -DEXPECT_SUCCESS=false "-DEXPECT_MESSAGE=^time limit reached, the mission abandoned: mission abandoned after 250 failed ticks" -DMIN_SIM_TIME_S=10 -DMIN_MISSION_ERRORS=100
           -DEXPECT_HOVER_AFTER_ERROR=true -DMAX_DRIFT_M=1.0 -DEXPECT_PASSAGES=0)
  uavm_mission_test(endless_loop_stopped
    ARGS ${MISSIONS}/endless_loop.lua --world ${WORLDS}/desert_hut.lua --time-limit 4 --quiet
    CHECKS -DEXPECT_SUCCESS=false "-DEXPECT_MESSAGE=^time limit reached$" -DMIN_SIM_TIME_S=4 -DMIN_MISSION_ERRORS=50
           -DMAX_WALL_S=20 -DEXPECT_HOVER_AFTER_ERROR=true -DMAX_DRIFT_M=0.3)
  uavm_mission_test(memory_bomb_stopped
    ARGS ${MISSIONS}/memory_bomb.lua --world ${WORLDS}/desert_hut.lua --time-limit 4 --lua-memory-mb 16 --quiet
    CHECKS -DEXPECT_SUCCESS=false "-DEXPECT_MESSAGE=^time limit reached$" -DMIN_SIM_TIME_S=4 -DMIN_MISSION_ERRORS=50
           -DMAX_WALL_S=30 -DEXPECT_HOVER_AFTER_ERROR=true -DMAX_DRIFT_M=0.3)
  # The failsafe hover in strong gusts (0.8 m/s^2) 1.2 m before a wall: the hover holds the
  # point where it began, so the UAV is brought back after each gust (held wherever the last
  # gust left it, seeds 1-3 drifted 0.76-1.17 m in 60 s and hit the wall in each).
  foreach(seed 1 2 3)
    uavm_mission_test(failsafe_hover_holds_its_point_in_gusts_seed${seed}
      ARGS ${MISSIONS}/error_midflight.lua --world ${PROJECT_SOURCE_DIR}/tests/worlds/gusty_field.lua --seed ${seed}
           --time-limit 30 --quiet
      CHECKS -DEXPECT_SUCCESS=false -DMIN_MISSION_ERRORS=100 -DEXPECT_HOVER_AFTER_ERROR=true -DMAX_DRIFT_M=1.0
             -DMAX_HOVER_SPEED_MPS=0.6 -DEXPECT_PASSAGES=0)
  endforeach()
  # The estimate lost mid-flythrough: escaped back, and truly not through the window.
  uavm_mission_test(estimate_lost_flythrough_escapes
    ARGS ${MISSIONS}/estimate_lost_flythrough.lua --world ${WORLDS}/mbzirc_building.lua --time-limit 160 --quiet
    CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=0)
  # Buildings the shipped worlds do not cover, flown with default parameters
  # (tests/worlds/any_building/): the facade search rounds the corners to the open window
  # on the far facade; wind with gusts; a building with no open window ends with the
  # reason, not at the time limit.
  set(ANY ${PROJECT_SOURCE_DIR}/tests/worlds/any_building)
  uavm_mission_test(any_building_search_rounds_corners
    ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${ANY}/search_round_corners.lua --seed 1 --quiet
    CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=in,out)
  uavm_mission_test(any_building_windy
    ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${ANY}/windy.lua --seed 1 --quiet
    CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=in,out)
  # A cabinet 0.8 m behind the nearer of two open windows: that passage is blocked, and the
  # mission goes in (and out) through the other one.
  uavm_mission_test(any_building_blocked_window_takes_the_other
    ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${ANY}/blocked_window.lua --seed 1 --quiet
    CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=in,out -DMAX_FALSE_SAFE=0)
  uavm_mission_test(any_building_no_open_window_ends
    ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${ANY}/no_open_window.lua --seed 1 --quiet
    CHECKS -DEXPECT_SUCCESS=false "-DEXPECT_MESSAGE=^search: no open window found" -DEXPECT_PASSAGES=0)
  # Tests of those tests: each failure check forced true must fail the run (the first
  # cmd:finish of a tick stands, so a success after it cannot hide it).
  function(uavm_forced_copy name mission from message)
    add_test(NAME ${name}
             COMMAND ${CMAKE_COMMAND} -DUAVM=$<TARGET_FILE:uavm> -DMISSION=${MISSIONS}/${mission}
                     "-DFROM=${from}" "-DTO=if true then" -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${name}.lua
                     "-DARGS=sim|@MISSION@|${ARGN}" -DEXPECT_SUCCESS=false "-DEXPECT_MESSAGE=${message}"
                     -P ${MISSIONS}/forced_copy.cmake)
    set_tests_properties(${name} PROPERTIES TIMEOUT 300)
  endfunction()
  uavm_forced_copy(estimate_lost_forced_passed_blind estimate_lost_flythrough.lua
    "if flythrough.last_passed() then" "^passed the window blind$"
    --world|${WORLDS}/mbzirc_building.lua|--time-limit|160|--quiet)
  uavm_forced_copy(estimate_lost_forced_escaped_far estimate_lost_flythrough.lua
    "if d > 0.4 then" "^escaped to [0-9.]+ m from the hover point$"
    --world|${WORLDS}/mbzirc_building.lua|--time-limit|160|--quiet)
  uavm_forced_copy(cancel_forced_passed_after_cancel cancel_flythrough.lua
    "if flythrough.last_passed() then" "^passed the window after cancel$"
    --world|${WORLDS}/mbzirc_building.lua|--param|cancel_in=in_progress|--quiet)
  add_test(NAME uavm_attach_repl COMMAND ${MISSIONS}/attach_check.sh $<TARGET_FILE:uavm> ${PROJECT_SOURCE_DIR})
  set_tests_properties(uavm_attach_repl PROPERTIES PASS_REGULAR_EXPRESSION "attach ok" TIMEOUT 120)
  add_test(NAME uavm_hot_reload_midflight COMMAND ${MISSIONS}/hot_reload_check.sh $<TARGET_FILE:uavm> ${PROJECT_SOURCE_DIR})
  set_tests_properties(uavm_hot_reload_midflight PROPERTIES PASS_REGULAR_EXPRESSION "hot reload ok" TIMEOUT 120)
  # Mission reports: well-formed and self-contained; rendered by a real browser.
  add_executable(png_ink support/png_ink.cc)
  target_link_libraries(png_ink PRIVATE ZLIB::ZLIB)
  find_program(XMLLINT xmllint)
  if(XMLLINT)
    add_test(NAME report_files_well_formed
             COMMAND ${PROJECT_SOURCE_DIR}/tests/report/check_report.sh $<TARGET_FILE:uavm> ${PROJECT_SOURCE_DIR} $<TARGET_FILE:png_ink> files)
    set_tests_properties(report_files_well_formed PROPERTIES PASS_REGULAR_EXPRESSION "report files ok")
  else()
    uavm_missing_tool_test(report_files_well_formed "xmllint not found (scripts/setup installs libxml2-utils)")
  endif()
  uavm_skippable_test(report_renders_in_chromium
           ${PROJECT_SOURCE_DIR}/tests/report/check_report.sh $<TARGET_FILE:uavm> ${PROJECT_SOURCE_DIR} $<TARGET_FILE:png_ink> browser)
  set_tests_properties(report_renders_in_chromium PROPERTIES TIMEOUT 180)
  # --config: a bad file is bad input naming the file and the key; `uavm test` reads a
  # test's `config`; `uavm run` takes its a-priori windows and geofence from one, no world.
  set(CONFIGS ${PROJECT_SOURCE_DIR}/tests/config)
  add_test(NAME uavm_sim_bad_config
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:uavm>|sim|${PROJECT_SOURCE_DIR}/missions/wall_follow.lua|--world|${PROJECT_SOURCE_DIR}/tests/worlds/room.lua|--config|${CONFIGS}/bad_config.lua"
                   -DEXPECT_RC=2 "-DEXPECT_STDERR=bad_config.lua: pipeline.lidar.d_thr_sef: expected a number in \\(0, 5\\] m, got -1"
                   -P ${CONFIGS}/check_exit.cmake)
  set_tests_properties(uavm_sim_bad_config PROPERTIES PASS_REGULAR_EXPRESSION "exit ok")
  add_test(NAME uavm_test_config_key
           COMMAND uavm test ${CONFIGS}/default_config_test.lua ${CONFIGS}/bad_config_test.lua)
  set_tests_properties(uavm_test_config_key PROPERTIES
                       PASS_REGULAR_EXPRESSION "PASS [^\n]*default_config_test.lua.*FAIL [^\n]*bad_config_test.lua: [^\n]*bad_config.lua: pipeline.lidar.d_thr_sef.*1 passed, 1 failed")
  add_test(NAME uavm_run_config_without_world
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:uavm>|run|--lcm|memq://|--mission|${PROJECT_SOURCE_DIR}/missions/interactive.lua|--config|${CONFIGS}/run_without_world.lua|--time-limit|0.5|--quiet|--report|${CMAKE_CURRENT_BINARY_DIR}/run_without_world"
                   "-DEXPECT_STDOUT=\"finished\": false"
                   -DEXPECT_FILE=${CMAKE_CURRENT_BINARY_DIR}/run_without_world/config.lua
                   "-DEXPECT_FILE_MATCHES={ width = 1.8, height = 1.2, altitude = 4.5 }@@fence_max = {30, 40, 25},@@stale_odometry_s = 0.25,"
                   -P ${CONFIGS}/check_exit.cmake)
  set_tests_properties(uavm_run_config_without_world PROPERTIES PASS_REGULAR_EXPRESSION "exit ok" TIMEOUT 60)
  # Bad input: exit 2 and a message that names the file (a world that is not there, one
  # with a bad key).
  add_test(NAME uavm_bad_input_exit_code
           COMMAND ${CMAKE_COMMAND} -DUAVM=$<TARGET_FILE:uavm> -DEXPECT_EXIT=2 "-DEXPECT_STDERR=no_such_world\\.lua"
                   "-DARGS=sim|${PROJECT_SOURCE_DIR}/missions/search_and_flythrough.lua|--world|${WORLDS}/no_such_world.lua"
                   -P ${MISSIONS}/check_sim.cmake)
  file(READ ${WORLDS}/desert_hut.lua hut)
  string(REPLACE "  name = \"desert hut\"," "  name = \"desert hut\", colour = \"red\"," bad_world "${hut}")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/bad_world.lua "${bad_world}")
  add_test(NAME uavm_bad_world_names_key
           COMMAND ${CMAKE_COMMAND} -DUAVM=$<TARGET_FILE:uavm> -DEXPECT_EXIT=2 "-DEXPECT_STDERR=bad_world\\.lua.*colour"
                   "-DARGS=sim|${PROJECT_SOURCE_DIR}/missions/search_and_flythrough.lua|--world|${CMAKE_CURRENT_BINARY_DIR}/bad_world.lua"
                   -P ${MISSIONS}/check_sim.cmake)
  # The command line as a user meets it (tests/missions/cli_check.cmake).
  add_test(NAME uavm_command_line
           COMMAND ${CMAKE_COMMAND} -DUAVM=$<TARGET_FILE:uavm> -DSRC=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
                   -DTMP=${CMAKE_CURRENT_BINARY_DIR}/cli_check -P ${MISSIONS}/cli_check.cmake)
  set_tests_properties(uavm_command_line PROPERTIES TIMEOUT 300)
  # Strict test tables, truthful FAIL lines, and tests of the tests: copies of test
  # missions with their failure conditions forced must fail (tests/missions/test_checks.cmake).
  add_test(NAME uavm_test_tables_and_mutations
           COMMAND ${CMAKE_COMMAND} -DUAVM=$<TARGET_FILE:uavm> -DSRC=${PROJECT_SOURCE_DIR}
                   -DTMP=${CMAKE_CURRENT_BINARY_DIR}/test_checks -P ${MISSIONS}/test_checks.cmake)
  set_tests_properties(uavm_test_tables_and_mutations PROPERTIES TIMEOUT 300)
  # Installed into a temporary prefix from this build, used by a project of its own and
  # from another directory; the Debian packages (tests/install).
  add_test(NAME install_consumer
           COMMAND ${PROJECT_SOURCE_DIR}/tests/install/check_install.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${PROJECT_VERSION})
  set_tests_properties(install_consumer PROPERTIES PASS_REGULAR_EXPRESSION "install ok" TIMEOUT 600)
  add_test(NAME package_deb COMMAND ${PROJECT_SOURCE_DIR}/tests/install/check_package.sh ${CMAKE_BINARY_DIR} ${PROJECT_VERSION})
  set_tests_properties(package_deb PROPERTIES PASS_REGULAR_EXPRESSION "package ok" TIMEOUT 600)

  find_program(LUA54 lua5.4)
  if(LUA54 AND NOT UAVM_SANITIZE)  # a sanitised module cannot load into a plain lua5.4
    add_test(NAME lua_require_uavm COMMAND ${LUA54} ${PROJECT_SOURCE_DIR}/tests/lua/require_uavm.lua)
    set_tests_properties(lua_require_uavm PROPERTIES ENVIRONMENT "LUA_CPATH=${CMAKE_BINARY_DIR}/lib/?.so"
                         PASS_REGULAR_EXPRESSION "uavm [0-9.]+ ok")
    add_test(NAME lua_engine_objects COMMAND ${LUA54} ${PROJECT_SOURCE_DIR}/tests/lua/engine_objects.lua)
    set_tests_properties(lua_engine_objects PROPERTIES ENVIRONMENT "LUA_CPATH=${CMAKE_BINARY_DIR}/lib/?.so"
                         PASS_REGULAR_EXPRESSION "engine objects ok")
    add_test(NAME lua_sim COMMAND ${LUA54} ${PROJECT_SOURCE_DIR}/tests/lua/sim.lua ${PROJECT_SOURCE_DIR})
    set_tests_properties(lua_sim PROPERTIES ENVIRONMENT "LUA_CPATH=${CMAKE_BINARY_DIR}/lib/?.so"
                         PASS_REGULAR_EXPRESSION "sim ok")
  elseif(NOT LUA54)
    foreach(t lua_require_uavm lua_engine_objects lua_sim)
      uavm_missing_tool_test(${t} "lua5.4 not found (scripts/setup installs it)")
    endforeach()
  endif()

  add_test(NAME demo_synthetic_approach COMMAND uavm-demo --quiet)
  set_tests_properties(demo_synthetic_approach PROPERTIES PASS_REGULAR_EXPRESSION "\"success\": true")
  foreach(mode realsense+lidar realsense+lidar+apriori)
    add_test(NAME demo_synthetic_approach_${mode} COMMAND uavm-demo --quiet --mode ${mode})
    set_tests_properties(demo_synthetic_approach_${mode} PROPERTIES PASS_REGULAR_EXPRESSION "\"success\": true")
  endforeach()
endif()

if(UAVM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(uavm_engine_bench bench/engine_bench.cc)
  target_link_libraries(uavm_engine_bench PRIVATE uavm_engine uavm_drivers_synthetic uavm_test_support
                        benchmark::benchmark)
  add_executable(uavm_lua_bench bench/lua_bench.cc)
  target_link_libraries(uavm_lua_bench PRIVATE uavm_lua uavm_test_support PkgConfig::LUA benchmark::benchmark)
  add_executable(uavm_lcm_bench bench/lcm_bench.cc)
  target_link_libraries(uavm_lcm_bench PRIVATE uavm_drivers_lcm uavm_runtime PkgConfig::LUA benchmark::benchmark)
  add_executable(uavm_mission_bench bench/mission_bench.cc)
  target_link_libraries(uavm_mission_bench PRIVATE uavm_programs_sim uavm_test_support PkgConfig::LUA benchmark::benchmark)
  add_executable(uavm_sim_bench bench/sim_bench.cc)
  target_link_libraries(uavm_sim_bench PRIVATE uavm_drivers_sim uavm_test_support PkgConfig::LUA benchmark::benchmark)
endif()

# MAVLink bridge (drivers/mavlink) and RPLIDAR driver (drivers/rplidar): unit tests, the
# node-mavlink cross-check, the RPLIDAR device emulator on a pseudo-terminal.
if(UAVM_BUILD_TESTS)
  add_executable(uavm_mavlink_tests
    mavlink/crc_extra_test.cc
    mavlink/framing_test.cc
    mavlink/frames_test.cc
    mavlink/bridge_test.cc
    mavlink/transport_test.cc
  )
  target_link_libraries(uavm_mavlink_tests PRIVATE uavm_drivers_mavlink GTest::gtest GTest::gtest_main)
  gtest_discover_tests(uavm_mavlink_tests DISCOVERY_TIMEOUT 60)
  add_executable(uavm_mavlink_crosscheck mavlink/crosscheck_tool.cc)
  target_link_libraries(uavm_mavlink_crosscheck PRIVATE uavm_drivers_mavlink)
  add_test(NAME mavlink_node_crosscheck
           COMMAND ${PROJECT_SOURCE_DIR}/tests/mavlink/node_crosscheck.sh $<TARGET_FILE:uavm_mavlink_crosscheck>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/node_crosscheck)
  set_tests_properties(mavlink_node_crosscheck PROPERTIES PASS_REGULAR_EXPRESSION "node cross-check ok"
                       SKIP_RETURN_CODE 77 TIMEOUT 400)

  add_executable(uavm_rplidar_tests rplidar/rplidar_emulator.cc rplidar/rplidar_test.cc rplidar/rplidar_real_scans_test.cc)
  target_link_libraries(uavm_rplidar_tests PRIVATE uavm_drivers_rplidar uavm_test_support GTest::gtest GTest::gtest_main)
  gtest_discover_tests(uavm_rplidar_tests DISCOVERY_TIMEOUT 60)
endif()
if(UAVM_BUILD_BENCHMARKS)
  add_executable(uavm_mavlink_bench mavlink/mavlink_bench.cc rplidar/rplidar_emulator.cc)
  target_link_libraries(uavm_mavlink_bench PRIVATE uavm_drivers_mavlink uavm_drivers_rplidar benchmark::benchmark)
endif()

# campaign (branch campaign): uavm campaign — manifests, keys, shards and Wilson intervals
# (uavm_campaign_tests); the small campaign flown with -j 2, resumed, sharded and gathered;
# through GNU parallel; through a single-node Slurm; its report in headless Chromium
# (tests/campaign/check_campaign.sh).
if(UAVM_BUILD_TESTS)
  add_executable(uavm_campaign_tests campaign/manifest_test.cc)
  target_link_libraries(uavm_campaign_tests PRIVATE uavm_campaign PkgConfig::LUA GTest::gtest GTest::gtest_main)
  gtest_discover_tests(uavm_campaign_tests DISCOVERY_TIMEOUT 60)
  set(CAMPAIGN_CHECK ${PROJECT_SOURCE_DIR}/tests/campaign/check_campaign.sh $<TARGET_FILE:uavm> ${PROJECT_SOURCE_DIR}
      $<TARGET_FILE:png_ink>)
  add_test(NAME campaign_local COMMAND ${CAMPAIGN_CHECK} local)
  set_tests_properties(campaign_local PROPERTIES PASS_REGULAR_EXPRESSION "campaign local ok" TIMEOUT 300)
  uavm_skippable_test(campaign_gnu_parallel ${CAMPAIGN_CHECK} parallel)
  set_tests_properties(campaign_gnu_parallel PROPERTIES TIMEOUT 300)
  # Slurm: a missing tool (77) fails under CI=true like every skip; daemons that cannot
  # start on this machine (78: no root, a container without munge) are a skip everywhere.
  set(UAVM_SLURM_GUARD [[ "$@"; rc=$?; if [ "$rc" = 78 ]; then exit 77; fi; if [ "$rc" = 77 ] && [ "${CI:-}" = true ]; then echo "FAIL: skipped under CI=true (scripts/setup installs slurm-wlm and munge)"; exit 1; fi; exit "$rc" ]])
  add_test(NAME campaign_slurm COMMAND sh -c "${UAVM_SLURM_GUARD}" sh ${CAMPAIGN_CHECK} slurm)
  set_tests_properties(campaign_slurm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 400 RUN_SERIAL TRUE)
  uavm_skippable_test(campaign_report_renders_in_chromium ${CAMPAIGN_CHECK} browser)
  set_tests_properties(campaign_report_renders_in_chromium PROPERTIES TIMEOUT 300)
endif()

# firsthour (issue 16): operator requests in every mission, fail-fast, the REPL's operator
# globals, the flight's CSV, the report's legend and titles, the docs' missions flown.
if(UAVM_BUILD_TESTS)
  add_executable(uavm_firsthour_tests firsthour/operator_test.cc)
  target_link_libraries(uavm_firsthour_tests PRIVATE uavm_programs_sim PkgConfig::LUA GTest::gtest GTest::gtest_main)
  target_compile_definitions(uavm_firsthour_tests PRIVATE UAVM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(uavm_firsthour_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  add_test(NAME firsthour_report_points
           COMMAND ${PROJECT_SOURCE_DIR}/tests/firsthour/check_report_firsthour.sh $<TARGET_FILE:uavm>
                   ${PROJECT_SOURCE_DIR} $<TARGET_FILE:png_ink>)
  set_tests_properties(firsthour_report_points PROPERTIES PASS_REGULAR_EXPRESSION "report points ok" TIMEOUT 240)
  add_test(NAME firsthour_fail_fast
           COMMAND ${PROJECT_SOURCE_DIR}/tests/firsthour/fail_fast_check.sh $<TARGET_FILE:uavm> ${PROJECT_SOURCE_DIR})
  set_tests_properties(firsthour_fail_fast PROPERTIES PASS_REGULAR_EXPRESSION "fail-fast ok" TIMEOUT 120)
  # lcm-spy and scripts: the Java and Python message types, the launcher (skipped without a JDK).
  uavm_skippable_test(firsthour_lcm_types ${PROJECT_SOURCE_DIR}/tests/firsthour/check_lcm_types.sh ${CMAKE_BINARY_DIR}
                      ${PROJECT_SOURCE_DIR})
  set_tests_properties(firsthour_lcm_types PROPERTIES TIMEOUT 120)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    # The docs' examples as written: docs/first-mission.md and lua-api.md's first mission
    # flown, docs/repl.md's walkthrough replayed against `uavm repl`.
    add_test(NAME firsthour_docs_missions
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/firsthour/docs_check.py $<TARGET_FILE:uavm>
                     ${PROJECT_SOURCE_DIR} missions)
    set_tests_properties(firsthour_docs_missions PROPERTIES PASS_REGULAR_EXPRESSION "docs missions ok" TIMEOUT 300)
    add_test(NAME firsthour_docs_repl
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/firsthour/docs_check.py $<TARGET_FILE:uavm>
                     ${PROJECT_SOURCE_DIR} repl)
    set_tests_properties(firsthour_docs_repl PROPERTIES PASS_REGULAR_EXPRESSION "repl walkthrough ok" TIMEOUT 300)
  else()
    uavm_missing_tool_test(firsthour_docs_missions "python3 not found")
    uavm_missing_tool_test(firsthour_docs_repl "python3 not found")
  endif()
endif()

# hardening-io (issue 10, causes 5-8): hostile LCM input, commands, worlds.
if(UAVM_BUILD_TESTS)
  add_executable(uavm_lcm_attack_tests lcm/lcm_attack_test.cc)
  target_link_libraries(uavm_lcm_attack_tests PRIVATE uavm_drivers_lcm uavm_runtime PkgConfig::LUA GTest::gtest GTest::gtest_main)
  target_compile_definitions(uavm_lcm_attack_tests PRIVATE UAVM_BINARY="$<TARGET_FILE:uavm>")
  add_dependencies(uavm_lcm_attack_tests uavm)
  gtest_discover_tests(uavm_lcm_attack_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
  uavm_skippable_test(lcm_live_attack_netns ${PROJECT_SOURCE_DIR}/tests/lcm/live_attack_check.sh $<TARGET_FILE:uavm>
                      $<TARGET_FILE:uavm_lcm_attack_tests> ${PROJECT_SOURCE_DIR})
  set_tests_properties(lcm_live_attack_netns PROPERTIES PASS_REGULAR_EXPRESSION "live attack ok" TIMEOUT 90)
  add_executable(uavm_command_attack_tests engine/command_attack_test.cc)
  target_link_libraries(uavm_command_attack_tests PRIVATE uavm_runtime uavm_drivers_synthetic PkgConfig::LUA
                        GTest::gtest GTest::gtest_main)
  gtest_discover_tests(uavm_command_attack_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
  add_executable(uavm_world_attack_tests sim/world_attack_test.cc)
  target_link_libraries(uavm_world_attack_tests PRIVATE uavm_drivers_sim PkgConfig::LUA GTest::gtest GTest::gtest_main)
  gtest_discover_tests(uavm_world_attack_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
  uavm_mission_test(attack_tiny_dt_and_reference_into_the_floor
    ARGS ${MISSIONS}/attack_tiny_dt_and_ground.lua --world ${PROJECT_SOURCE_DIR}/tests/worlds/room.lua --quiet
    CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=0)
  set_tests_properties(mission_attack_tiny_dt_and_reference_into_the_floor PROPERTIES TIMEOUT 120)
  uavm_mission_test(attack_absurd_world_size_is_refused
    ARGS ${MISSIONS}/attack_tiny_dt_and_ground.lua --world ${PROJECT_SOURCE_DIR}/tests/worlds/absurd_wall_size.lua --quiet
    CHECKS -DEXPECT_EXIT=2 "-DEXPECT_STDERR=absurd_wall_size.lua: walls.1..size.1.: expected a number in .0, 1000. m, got 1e.09")
  set_tests_properties(mission_attack_absurd_world_size_is_refused PROPERTIES TIMEOUT 60)
endif()

# hardening-lua: the attack suite (tests/attacks, issue 10 causes 1-4). Each hostile
# mission is flown in the simulator; the engine must end as documented (exit 0/1/2, never
# a signal), within the TIMEOUT (no hang), hovering from the failing tick on, with the
# error naming the attack's file and line. Plus the REPL, world and sandbox attacks in C++.
if(UAVM_BUILD_TESTS)
  set(ATTACKS ${PROJECT_SOURCE_DIR}/tests/attacks)
  function(uavm_attack_test name)
    cmake_parse_arguments(T "" "TIME_LIMIT" "CHECKS" ${ARGN})
    if(NOT T_TIME_LIMIT)
      set(T_TIME_LIMIT 5)
    endif()
    add_test(NAME attack_${name}
             COMMAND ${CMAKE_COMMAND} -DUAVM=$<TARGET_FILE:uavm>
                     "-DARGS=sim|${ATTACKS}/${name}.lua|--world|${PROJECT_SOURCE_DIR}/examples/worlds/desert_hut.lua|--seed|1|--time-limit|${T_TIME_LIMIT}|--lua-memory-mb|16|--quiet"
                     ${T_CHECKS} -P ${ATTACKS}/check_attack.cmake)
    set_tests_properties(attack_${name} PROPERTIES TIMEOUT 60)
  endfunction()
  # Cause 1: the host's own reads and writes of script tables.
  uavm_attack_test(ctx_index_raises CHECKS -DMAX_MISSION_ERRORS=0)
  uavm_attack_test(ctx_index_loops CHECKS -DMAX_MISSION_ERRORS=0 -DMAX_WALL_S=20)
  uavm_attack_test(mission_table_index
    CHECKS -DMIN_MISSION_ERRORS=50 -DEXPECT_HOVER_AFTER_ERROR=true "-DEXPECT_STDERR=mission_table_index.lua:8: mission table read: tick")
  # Cause 2: escapes from the CPU budget.
  foreach(a pcall_runaway xpcall_handler_loops sort_hostile)
    uavm_attack_test(${a}
      CHECKS -DMIN_MISSION_ERRORS=50 -DEXPECT_HOVER_AFTER_ERROR=true "-DEXPECT_STDERR=${a}.lua:[0-9]+: CPU budget of")
  endforeach()
  uavm_attack_test(pattern_backtracking
    CHECKS -DMIN_MISSION_ERRORS=50 -DEXPECT_HOVER_AFTER_ERROR=true -DMAX_WALL_S=20
           "-DEXPECT_STDERR=pattern_backtracking.lua:8: string.find: the pattern could take")
  uavm_attack_test(rep_and_move
    CHECKS -DMIN_MISSION_ERRORS=50 -DEXPECT_HOVER_AFTER_ERROR=true -DMAX_WALL_S=20
           "-DEXPECT_STDERR=rep_and_move.lua:12: table.move: [0-9]+ elements, more than [0-9]+ .the memory cap")
  uavm_attack_test(gc_finalizer_loops
    CHECKS -DMIN_MISSION_ERRORS=50 -DEXPECT_HOVER_AFTER_ERROR=true -DMAX_WALL_S=20
           "-DEXPECT_STDERR=gc_finalizer_loops.lua:7: setmetatable: __gc is not allowed")
  # Cause 3: one memory budget, bounded sizes.
  uavm_attack_test(scan_bomb
    CHECKS -DMIN_MISSION_ERRORS=50 -DEXPECT_HOVER_AFTER_ERROR=true -DMAX_WALL_S=20
           "-DEXPECT_STDERR=scan_bomb.lua:11: memory cap reached \\(16777216 bytes\\): a uavm.Scan's beams")
  uavm_attack_test(log_bomb CHECKS -DMIN_MISSION_ERRORS=50 -DEXPECT_HOVER_AFTER_ERROR=true -DMAX_WALL_S=20)
  uavm_attack_test(estimator_size
    CHECKS -DMIN_MISSION_ERRORS=50 -DEXPECT_HOVER_AFTER_ERROR=true
           "-DEXPECT_STDERR=estimator_size.lua:6: .*max_queued: expected an integer in \\[1, 4096\\]")
  # Cause 4: metatables and __gc out of the script's reach.
  uavm_attack_test(gc_reachable
    CHECKS -DMIN_MISSION_ERRORS=50 -DEXPECT_HOVER_AFTER_ERROR=true "-DEXPECT_STDERR=gc_reachable.lua:1[24]: attempt to call a nil value")
  uavm_attack_test(shared_metatable
    CHECKS -DMIN_MISSION_ERRORS=50 -DEXPECT_HOVER_AFTER_ERROR=true "-DEXPECT_STDERR=shared_metatable.lua:8: attempt to index a string")
  add_executable(uavm_attack_tests attacks/attacks_test.cc)
  target_link_libraries(uavm_attack_tests PRIVATE uavm_runtime uavm_drivers_sim PkgConfig::LUA GTest::gtest GTest::gtest_main)
  gtest_discover_tests(uavm_attack_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
  # The last resort: a mission failing tick after tick is abandoned, the engine hovers on.
  uavm_attack_test(keeps_failing TIME_LIMIT 8
    CHECKS -DEXPECT_ABANDONED=true -DEXPECT_HOVER_AFTER_ERROR=true -DMIN_MISSION_ERRORS=250 -DMAX_MISSION_ERRORS=250)
endif()

# autopilot (branch autopilot): the MAVLink driver flown in the simulator behind the PX4-like
# autopilot endpoint (heartbeat loss, leaving OFFBOARD, the whole mission), `uavm sim
# --autopilot mavlink` against the direct flight, and the scan-to-set-point latency.
if(UAVM_BUILD_TESTS)
  add_executable(uavm_autopilot_tests mavlink/sim_autopilot_test.cc)
  target_link_libraries(uavm_autopilot_tests PRIVATE uavm_programs_sim uavm_test_support PkgConfig::LUA GTest::gtest GTest::gtest_main)
  gtest_discover_tests(uavm_autopilot_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  add_test(NAME autopilot_mavlink_sim_seed1
           COMMAND ${PROJECT_SOURCE_DIR}/tests/mavlink/sim_autopilot_compare.sh $<TARGET_FILE:uavm> ${PROJECT_SOURCE_DIR} 1)
  set_tests_properties(autopilot_mavlink_sim_seed1 PROPERTIES PASS_REGULAR_EXPRESSION "same outcome through the MAVLink bridge"
                       TIMEOUT 300)
  add_executable(uavm_mavlink_endpoint mavlink/endpoint_tool.cc)
  target_link_libraries(uavm_mavlink_endpoint PRIVATE uavm_drivers_mavlink)
  add_test(NAME autopilot_mavlink_run
           COMMAND ${PROJECT_SOURCE_DIR}/tests/mavlink/run_autopilot_check.sh $<TARGET_FILE:uavm>
                   $<TARGET_FILE:uavm_mavlink_endpoint> ${PROJECT_SOURCE_DIR})
  set_tests_properties(autopilot_mavlink_run PROPERTIES PASS_REGULAR_EXPRESSION "uavm run --autopilot mavlink ok" TIMEOUT 60)
endif()
if(UAVM_BUILD_BENCHMARKS)
  add_executable(uavm_autopilot_bench bench/mavlink_latency_bench.cc)
  target_link_libraries(uavm_autopilot_bench PRIVATE uavm_programs_sim uavm_test_support PkgConfig::LUA benchmark::benchmark)
endif()

# explore (branch explore, issue 12): the occupancy grid and the frontier explorer on
# synthetic floor plans, and the exploration missions on their own worlds.
if(UAVM_BUILD_TESTS)
  add_executable(uavm_exploration_tests engine/frontier_exploration_test.cc)
  target_link_libraries(uavm_exploration_tests PRIVATE uavm_engine GTest::gtest GTest::gtest_main)
  gtest_discover_tests(uavm_exploration_tests DISCOVERY_TIMEOUT 60)
endif()
# explore: the whole mission on the exploration worlds (start outside, one open window):
# in, explored until no reachable frontier is left, out through the same window, home.
if(UAVM_BUILD_TESTS)
  foreach(world l_room column_hall two_rooms)
    foreach(seed 1 2)
      uavm_mission_test(explore_${world}_seed${seed}
        ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${PROJECT_SOURCE_DIR}/tests/worlds/explore_${world}.lua
             --seed ${seed} --quiet
        CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=in,out -DMAX_POSITION_M=0.1 -DMAX_YAW_RAD=0.0524
               "-DEXPECT_MESSAGE=explored \\(explored: no reachable frontier left\\), left, returned and landed")
    endforeach()
  endforeach()
  # explore.lua on its own, starting inside the test room (window and cupboard).
  uavm_mission_test(explore_room_standalone
    ARGS ${PROJECT_SOURCE_DIR}/missions/explore.lua --world ${PROJECT_SOURCE_DIR}/tests/worlds/room.lua --quiet
    CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=0 "-DEXPECT_MESSAGE=explored: no reachable frontier left")
endif()
# explore: the coverage measurement of docs/performance.md ("Exploration"); not a test.
if(UAVM_BUILD_TESTS)
  add_executable(uavm_explore_coverage bench/explore_coverage.cc)
  target_link_libraries(uavm_explore_coverage PRIVATE uavm_programs_sim uavm_test_support PkgConfig::LUA)
endif()
# explore: the explorer's cost per call (docs/performance.md, "Exploration").
if(UAVM_BUILD_BENCHMARKS)
  add_executable(uavm_exploration_bench bench/exploration_bench.cc)
  target_link_libraries(uavm_exploration_bench PRIVATE uavm_engine benchmark::benchmark)
endif()

# safe-estimates (branch safe-estimates, issue 11): a SAFE estimate is an open window the
# UAV can fly through, and no flythrough collides with what is in the window.
if(UAVM_BUILD_TESTS)
  add_executable(uavm_safe_estimates_tests engine/safe_estimates_test.cc)
  target_link_libraries(uavm_safe_estimates_tests PRIVATE uavm_engine GTest::gtest GTest::gtest_main)
  gtest_discover_tests(uavm_safe_estimates_tests DISCOVERY_TIMEOUT 60)
  set(SAFE_WORLDS ${PROJECT_SOURCE_DIR}/tests/worlds)
  # A divided window (two 1 m sashes, a 0.1 m mullion) nearest the start, a proper 2 m
  # window 5.5 m away: the mission takes the proper one (scored within 0.2 m), no collision.
  foreach(seed 1 2 3 4 5)
    uavm_mission_test(safe_divided_window_beside_a_proper_one_seed${seed}
      ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${SAFE_WORLDS}/divided_window.lua
           --seed ${seed} --param d_des=1.0 --param d_off=0.4 --quiet
      CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=in,out -DMAX_POSITION_M=0.2 -DMAX_YAW_RAD=0.0524
             -DMAX_FALSE_SAFE=0)
  endforeach()
  # Only the divided window: no passage, no collision, a message saying why.
  foreach(seed 1 2)
    uavm_mission_test(safe_divided_window_only_seed${seed}
      ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${SAFE_WORLDS}/divided_window_only.lua
           --seed ${seed} --param d_des=1.0 --param d_off=0.4 --quiet
      CHECKS -DEXPECT_SUCCESS=false -DEXPECT_PASSAGES=0 -DEXPECT_MESSAGE=no.open.window -DMAX_FALSE_SAFE=0)
  endforeach()
  # The flythrough alone, the bumper off: it flies through the proper window, not into the
  # mullion (before issue 11 it took the divided window for the best one and collided).
  uavm_mission_test(safe_divided_window_flythrough_no_bumper_no_collision
    ARGS ${PROJECT_SOURCE_DIR}/missions/flythrough.lua --world ${SAFE_WORLDS}/divided_window.lua --no-bumper
         --time-limit 200 --quiet
    CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=in -DMAX_POSITION_M=0.2 -DMAX_FALSE_SAFE=0)
  # The corridor check on its own: with the opening check's cuts off (the divided window is
  # then a SAFE estimate on the mullion) and the bumper off, the flythrough sees the mullion
  # in its corridor and gives up ("passage blocked"): no collision.
  uavm_mission_test(safe_corridor_check_stops_a_flythrough_into_a_mullion
    ARGS ${PROJECT_SOURCE_DIR}/missions/flythrough.lua --world ${SAFE_WORLDS}/divided_window.lua --no-bumper
         --config ${PROJECT_SOURCE_DIR}/tests/config/no_opening_cuts.lua --time-limit 200 --quiet
    CHECKS -DEXPECT_SUCCESS=false -DEXPECT_PASSAGES=0 -DEXPECT_MESSAGE=time.limit)
  # false_safe_estimates = 0 in every shipped world and mode (a few seeds each; the table
  # over 10 seeds is in docs/performance.md, "Safe estimates").
  foreach(mode lidar+apriori realsense+lidar realsense+lidar+apriori)
    foreach(seed 4 5)
      uavm_mission_test(safe_estimates_mbzirc_${mode}_seed${seed}
        ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${WORLDS}/mbzirc_building.lua
             --mode ${mode} --seed ${seed} --quiet
        CHECKS -DMAX_FALSE_SAFE=0)
      uavm_mission_test(safe_estimates_university_${mode}_seed${seed}
        ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${WORLDS}/university_building.lua
             --mode ${mode} --seed ${seed} --param d_des=1.0 --param d_off=0.4 --param search_z=3.7 --quiet
        CHECKS -DMAX_FALSE_SAFE=0)
      uavm_mission_test(safe_estimates_hut_${mode}_seed${seed}
        ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${WORLDS}/desert_hut.lua
             --mode ${mode} --seed ${seed} --param d_search=3 --param search_z=1.0 --quiet
        CHECKS -DMAX_FALSE_SAFE=0)
    endforeach()
  endforeach()
endif()

# worldgen-check (issue 13): seeds 1-1000 of every class loaded from their Lua text and
# checked for their class's promise, and docs/worlds.md's class statistics, are the GoogleTests
# WorldGenerator.EveryClassThousandSeeds and WorldGenerator.ClassStatisticsInDocsAreCurrent
# (uavm_sim_tests); here the command that prints the statistics, on a small range.
if(UAVM_BUILD_TESTS)
  add_test(NAME worldgen_stats_divided_small_range
           COMMAND $<TARGET_FILE:uavm> worldgen --stats --seeds 1-20 --class divided)
  # Every divided world has a divided window and a flyable one, and none failed to load.
  set_tests_properties(worldgen_stats_divided_small_range PROPERTIES
    PASS_REGULAR_EXPRESSION "\\| divided \\| 20 \\| 0 \\|.*\\| divided \\| [0-9]+ \\| [0-9]+ \\| [0-9]+ \\| [0-9]+ \\| [0-9]+ \\| [0-9]+ \\| [0-9]+ \\| 20 \\| [0-9]+ \\| [0-9]+ \\| 20 \\|"
    TIMEOUT 60)
  add_test(NAME worldgen_stats_interior_small_range
           COMMAND $<TARGET_FILE:uavm> worldgen --stats --seeds 1-10 --class interior)
  # Interior walls in all 10, and doorways counted.
  set_tests_properties(worldgen_stats_interior_small_range PROPERTIES
    PASS_REGULAR_EXPRESSION "\\| interior \\| 10 \\| 0 \\| [0-9]+ / [0-9]+ / [0-9]+ \\| [0-9]+ / [0-9]+ / [0-9]+ \\| 10 \\| [0-9]+ \\| [1-9][0-9]* \\|"
    TIMEOUT 60)
  add_test(NAME worldgen_stats_refuses_a_bad_range
           COMMAND $<TARGET_FILE:uavm> worldgen --stats --seeds 5-1)
  set_tests_properties(worldgen_stats_refuses_a_bad_range PROPERTIES PASS_REGULAR_EXPRESSION "needs --seeds A-B" TIMEOUT 60)
endif()

# lua-detector: uavm.LidarDetector:detect with the flight's arguments gives the pipeline's detections.
if(UAVM_BUILD_TESTS)
  add_executable(uavm_lua_detector_tests bindings/lua_detector_flight_test.cc)
  target_link_libraries(uavm_lua_detector_tests PRIVATE uavm_lua PkgConfig::LUA GTest::gtest GTest::gtest_main)
  gtest_discover_tests(uavm_lua_detector_tests DISCOVERY_TIMEOUT 60)
  find_program(LUA54 lua5.4)
  if(LUA54 AND NOT UAVM_SANITIZE)
    add_test(NAME lua_lidar_detector_flight COMMAND ${LUA54} ${PROJECT_SOURCE_DIR}/tests/lua/lidar_detector_flight.lua)
    set_tests_properties(lua_lidar_detector_flight PROPERTIES ENVIRONMENT "LUA_CPATH=${CMAKE_BINARY_DIR}/lib/?.so"
                         PASS_REGULAR_EXPRESSION "lidar detector flight ok")
  endif()
endif()

# campaign-fix (issue 12): failures of the generated-building campaign, each flown on the
# generated building it was seen on (`uavm worldgen` writes it first: the generator is
# deterministic per class and seed).
if(UAVM_BUILD_TESTS)
  set(GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated_worlds)
  file(MAKE_DIRECTORY ${GEN_DIR})
  foreach(world l_shape:10 simple:24 corner:17 windy:84 annex:62 no_open:2 multi_floor:3 interior:52 multi_floor:28 windy:38 interior:42 windy:11)
    string(REPLACE ":" ";" cs ${world})
    list(GET cs 0 class)
    list(GET cs 1 seed)
    add_test(NAME worldgen_${class}_${seed}
             COMMAND $<TARGET_FILE:uavm> worldgen --class ${class} --seed ${seed}
                     --out ${GEN_DIR}/${class}-${seed}.lua)
    set_tests_properties(worldgen_${class}_${seed} PROPERTIES FIXTURES_SETUP gen_${class}_${seed})
  endforeach()
  # l_shape 10: exploring, the UAV flew out through open windows the search had not seen
  # (and the altitude filter took a lintel reading for a 1.4 m fall); it notices the lost
  # ceiling, flies back in the way it came, walls the opening off and leaves by its own
  # (an excursion through each of two such windows).
  uavm_mission_test(generated_l_shape_10_back_in_through_an_unknown_opening
    ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${GEN_DIR}/l_shape-10.lua --seed 1 --quiet
    CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=in,out,in,out,in,out -DUNPLANNED_PASSAGES=w2_f0_1,w1_f0_1
           -DMAX_FALSE_SAFE=0)
  set_tests_properties(mission_generated_l_shape_10_back_in_through_an_unknown_opening PROPERTIES
                       FIXTURES_REQUIRED gen_l_shape_10)
  # simple 24: the localisation's height is 0.2 m below the truth at home; the landing was
  # refused as "below the ground" for 470 s. It lands on what the lower rangefinder sees.
  uavm_mission_test(generated_simple_24_lands_with_a_height_error
    ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${GEN_DIR}/simple-24.lua --seed 1 --quiet
    CHECKS -DEXPECT_SUCCESS=true "-DEXPECT_MESSAGE=returned and landed$" -DEXPECT_PASSAGES=in,out)
  set_tests_properties(mission_generated_simple_24_lands_with_a_height_error PROPERTIES
                       FIXTURES_REQUIRED gen_simple_24)
  # corner 17: the corner window's first pair, measured wide, fitted the a-priori window
  # 0.65 m higher; flown at its altitude, into the real one's lintel. The estimate keeps
  # the opening common to both.
  uavm_mission_test(generated_corner_17_flies_the_opening_common_to_the_windows_it_may_be
    ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${GEN_DIR}/corner-17.lua --seed 1 --quiet
    CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=in,out -DMAX_FALSE_SAFE=0)
  # windy 84: exploring 0.21 m above the sill of a 0.8 m window the map did not know, in
  # gusts, the UAV hit it; annex 62: 0.66 m inside a low window's lintel. Exploring clear
  # of the known sills and lintels, the windows walled 0.6 m deep.
  uavm_mission_test(generated_windy_84_explores_clear_of_sills_and_lintels
    ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${GEN_DIR}/windy-84.lua --seed 1 --quiet
    CHECKS -DEXPECT_SUCCESS=true -DUNPLANNED_PASSAGES=w4_f0_3 -DMAX_FALSE_SAFE=0)
  uavm_mission_test(generated_annex_62_keeps_off_the_entry_windows_lintel
    ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${GEN_DIR}/annex-62.lua --seed 1 --quiet
    CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=in,out)
  # no_open 2: six search altitudes; the last round left too little time to fly home.
  uavm_mission_test(generated_no_open_2_searches_only_while_there_is_time_to_fly_home
    ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${GEN_DIR}/no_open-2.lua --seed 1 --quiet
    CHECKS -DEXPECT_SUCCESS=false "-DEXPECT_MESSAGE=^search: no open window found .*no time left for another round")
  # multi_floor 3: held by the bumper in a 1.32 m window's opening, straddling the sill, the
  # lower rangefinder alternated between the ground, the sill and the floor inside; a reading
  # back at the edge median's level was taken as flight and the altitude jumped 4.4 m (then
  # the landing was refused and the UAV hit the walls leaving). A step larger than
  # delta_step is an edge too.
  uavm_mission_test(generated_multi_floor_3_holds_its_height_straddling_the_sill
    ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${GEN_DIR}/multi_floor-3.lua --seed 1 --quiet
    CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=in,out -DMAX_FALSE_SAFE=0)
  # interior 52: the only open window (2.5 m) given up twice, "passage blocked", for a
  # return 2 m inside and 0.48 m from the line; the goal behind comes nearer.
  uavm_mission_test(generated_interior_52_brings_the_goal_behind_the_window_nearer
    ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${GEN_DIR}/interior-52.lua --seed 1 --quiet
    CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=in,out)
  # multi_floor 28: in the opening on the way out, a new estimate of the window facing the
  # other way took the goal behind it back into the room; the passage keeps its normal.
  uavm_mission_test(generated_multi_floor_28_keeps_the_windows_normal_through_the_passage
    ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${GEN_DIR}/multi_floor-28.lua --seed 1 --quiet
    CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=in,out)
  # windy 38: the open window fits two a-priori windows of its width (2.51, 2.54 m) whose
  # openings share 0.72 m, too little to be passable whichever it is; never safe, the
  # building was searched round in vain. A probe from in front tells them apart.
  uavm_mission_test(generated_windy_38_probes_which_of_two_windows_it_is
    ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${GEN_DIR}/windy-38.lua --seed 1 --quiet
    CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=in,out -DMAX_FALSE_SAFE=0)
  # interior 42: in through a 0.85 m window into a room explored by turning, on to its
  # centre at the window's height, into a 0.72 m table. It climbs first.
  uavm_mission_test(generated_interior_42_climbs_before_turning_in_a_narrow_room
    ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${GEN_DIR}/interior-42.lua --seed 1 --quiet
    CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=in,out)
  # windy 11: exploring in gusts (sigma 0.78 m/s^2), out through two windows of the far facade
  # and back in; held by the bumper 0.48 m from a pier on the way back in, each hover tick
  # held wherever the gusts had left the UAV, and it was blown into the pier. A hover holds
  # its point (EngineLoop::LatchHover).
  uavm_mission_test(generated_windy_11_holds_its_hover_point_in_gusts
    ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${GEN_DIR}/windy-11.lua --seed 1 --quiet
    CHECKS -DEXPECT_SUCCESS=true -DUNPLANNED_PASSAGES=w3_f0_1,w3_f0_3 -DMAX_FALSE_SAFE=0)
  foreach(t multi_floor_3_holds_its_height_straddling_the_sill:multi_floor_3
            windy_11_holds_its_hover_point_in_gusts:windy_11
            interior_42_climbs_before_turning_in_a_narrow_room:interior_42
            windy_38_probes_which_of_two_windows_it_is:windy_38
            multi_floor_28_keeps_the_windows_normal_through_the_passage:multi_floor_28
            interior_52_brings_the_goal_behind_the_window_nearer:interior_52
            corner_17_flies_the_opening_common_to_the_windows_it_may_be:corner_17
            windy_84_explores_clear_of_sills_and_lintels:windy_84
            annex_62_keeps_off_the_entry_windows_lintel:annex_62
            no_open_2_searches_only_while_there_is_time_to_fly_home:no_open_2)
    string(REPLACE ":" ";" tf ${t})
    list(GET tf 0 name)
    list(GET tf 1 fixture)
    set_tests_properties(mission_generated_${name} PROPERTIES FIXTURES_REQUIRED gen_${fixture})
  endforeach()
endif()

# explorer-worker (issue 10): the frontier explorer's mapping and plans on a worker thread
# (bindings/explorer_worker.h): the jobs equal the synchronous calls, in Lua too; threads
# bounded, memory charged, the budget still stops a planning loop; the mission flies
# identically twice.
if(UAVM_BUILD_TESTS)
  add_executable(uavm_explorer_worker_tests bindings/explorer_worker_test.cc)
  target_link_libraries(uavm_explorer_worker_tests PRIVATE uavm_programs_sim PkgConfig::LUA GTest::gtest GTest::gtest_main)
  target_compile_definitions(uavm_explorer_worker_tests PRIVATE UAVM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(uavm_explorer_worker_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
endif()

# smoke-outside (issue 12): the only open window behind a smoke plume outside, a black
# cover beside it; flown to the end with default parameters, no collision, the cover never
# SAFE (tests/worlds/smoke_outside.lua). Before the search looked in the indoor mode long
# enough (enter_explore_exit's dark_look_max) and the flythrough switched modes when the
# target went unseen (flythrough's mode_switch), it ended "no open window found".
if(UAVM_BUILD_TESTS)
  foreach(seed 1 2 3)
    uavm_mission_test(smoke_outside_seed${seed}
      ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${PROJECT_SOURCE_DIR}/tests/worlds/smoke_outside.lua
           --seed ${seed} --quiet
      CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=in,out -DMAX_FALSE_SAFE=0)
  endforeach()
endif()

# fuzz-long (issue 10): a short run of every libFuzzer target (tests/fuzz) in the test suite.
# The targets need clang-14 and libfuzzer-14-dev (scripts/setup) and a build of their own
# (every library with ASan, UBSan and coverage): fuzz_build configures and builds it in
# fuzz/ of this build tree, at -O1 with assertions (Eigen's index checks) and without debug
# information (build type Fuzz; what it costs: docs/fuzzing.md, "Fuzzing in the test suite"); each fuzz_TARGET_short then runs its target for a few
# seconds from the repository's seeds (only read; what the run finds stays in the build
# tree) and fails on a crash, a leak, a timeout or a failed invariant. Without clang-14 or
# libFuzzer the runs are skipped saying so, and fail under CI=true.
if(UAVM_BUILD_TESTS)
  find_program(UAVM_CLANG14 clang-14)
  find_program(UAVM_CLANGXX14 clang++-14)
  file(GLOB UAVM_LIBFUZZER_RT /usr/lib/llvm-14/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a)
  set(UAVM_FUZZ_SHORT_TARGETS world_loader lcm_decode lcm_driver lidar_detector depth_detector repl_frame mission_host)
  if(UAVM_CLANG14 AND UAVM_CLANGXX14 AND UAVM_LIBFUZZER_RT)
    set(fuzz_dir ${CMAKE_BINARY_DIR}/fuzz)
    set(fuzz_bins "")
    foreach(target ${UAVM_FUZZ_SHORT_TARGETS})
      list(APPEND fuzz_bins uavm_fuzz_${target})
    endforeach()
    string(REPLACE ";" " " fuzz_bins "${fuzz_bins}")
    add_test(NAME fuzz_build
             COMMAND sh -c "CC='${UAVM_CLANG14}' CXX='${UAVM_CLANGXX14}' cmake -S '${PROJECT_SOURCE_DIR}' -B '${fuzz_dir}' -G Ninja -DCMAKE_BUILD_TYPE=Fuzz -DCMAKE_C_FLAGS_FUZZ=-O1 -DCMAKE_CXX_FLAGS_FUZZ=-O1 -DUAVM_FUZZ=ON -DUAVM_BUILD_TESTS=OFF -DUAVM_BUILD_BENCHMARKS=OFF >/dev/null && cmake --build '${fuzz_dir}' --target ${fuzz_bins} && echo 'fuzz build ok'")
    set_tests_properties(fuzz_build PROPERTIES FIXTURES_SETUP uavm_fuzz_bins PASS_REGULAR_EXPRESSION "fuzz build ok"
                         TIMEOUT 1500 RUN_SERIAL TRUE)
    foreach(target ${UAVM_FUZZ_SHORT_TARGETS})
      set(seeds ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/${target})
      if(target STREQUAL "world_loader")
        set(seeds ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/world)
      endif()
      set(scratch ${fuzz_dir}/short_${target})
      # libFuzzer exits 1 (or dies) on a crash, a leak, a timeout or an invariant's trap,
      # and prints "Done N runs" only when it ran out its time: both are checked.
      add_test(NAME fuzz_${target}_short
               COMMAND sh -c "mkdir -p '${scratch}/corpus' && '${fuzz_dir}/bin/uavm_fuzz_${target}' -max_total_time=5 -timeout=10 -rss_limit_mb=2048 -artifact_prefix='${scratch}/' '${scratch}/corpus' '${seeds}' && echo 'fuzz run clean'")
      set_tests_properties(fuzz_${target}_short PROPERTIES FIXTURES_REQUIRED uavm_fuzz_bins TIMEOUT 120
                           PASS_REGULAR_EXPRESSION "Done [0-9]+ runs.*fuzz run clean")
    endforeach()
  else()
    uavm_missing_tool_test(fuzz_short_runs "clang-14, clang++-14 or libFuzzer (libfuzzer-14-dev) not found: the libFuzzer targets of tests/fuzz are not built or run (scripts/setup installs them)")
  endif()
endif()
# fuzz-long: the LiDAR detector on scans with about as many edges as beams (the per-beam
# segment lookups and Alg. 4's shortcuts give what the searches gave); the engine crashes
# the long fuzz runs found.
if(UAVM_BUILD_TESTS)
  target_sources(uavm_engine_tests PRIVATE engine/noisy_scan_test.cc engine/fuzz_regressions_test.cc)
endif()
# fuzz-long: the Lua layer's leaks the long fuzz runs found.
if(UAVM_BUILD_TESTS)
  add_executable(uavm_fuzz_regression_lua_tests bindings/fuzz_regressions_lua_test.cc)
  target_link_libraries(uavm_fuzz_regression_lua_tests PRIVATE uavm_lua PkgConfig::LUA GTest::gtest GTest::gtest_main)
  gtest_discover_tests(uavm_fuzz_regression_lua_tests DISCOVERY_TIMEOUT 60)
endif()
# explored-area (issue 12): the rooms, reachable and explored area of a flight from the
# simulator's truth (programs/explored_area.h) on a hand-made world, and the MBZIRC figure.
if(UAVM_BUILD_TESTS)
  add_executable(uavm_explored_area_tests sim/explored_area_test.cc)
  target_link_libraries(uavm_explored_area_tests PRIVATE uavm_programs_sim PkgConfig::LUA GTest::gtest GTest::gtest_main)
  target_compile_definitions(uavm_explored_area_tests PRIVATE UAVM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(uavm_explored_area_tests DISCOVERY_TIMEOUT 60)
endif()
# explored-area (issue 12): the exploration's map read back from the mission log and drawn
# under the truth in the report's map.
if(UAVM_BUILD_TESTS)
  target_sources(uavm_report_tests PRIVATE report/logged_map_test.cc)
endif()
# hardening-3: openings found closed (a surface across a dark gap or an estimate, seen by a
# scan that sees black) refused by the command check; the bumper's one memory of both
# LiDAR modes' latest scans.
if(UAVM_BUILD_TESTS)
  target_sources(uavm_engine_tests PRIVATE engine/closed_opening_test.cc)
endif()
if(UAVM_BUILD_TESTS)
  # A mission ordering a line through a window it looked at once in the sensitivity mode
  # and found covered (tests/attacks/line_through_cover.lua): refused, the UAV hovers in
  # front of it, no collision (before: flown into the cover, 1 collision).
  foreach(seed 1 2)
    uavm_mission_test(attack_line_through_a_covered_window_seed${seed}
      ARGS ${PROJECT_SOURCE_DIR}/tests/attacks/line_through_cover.lua --world ${PROJECT_SOURCE_DIR}/examples/worlds/mbzirc_building.lua
           --seed ${seed} --time-limit 60 --quiet
      CHECKS -DEXPECT_SUCCESS=true "-DEXPECT_MESSAGE=held in front of the covered window" -DEXPECT_PASSAGES=0)
    set_tests_properties(mission_attack_line_through_a_covered_window_seed${seed} PROPERTIES TIMEOUT 120)
  endforeach()
endif()
# smoke-sun (issue 12): a window behind a smoke plume on a sunlit facade, from the two LiDAR
# modes together (FacadeLines + LidarWindowDetector::DetectInSunlitFacade), never a covered
# or closed one.
if(UAVM_BUILD_TESTS)
  target_sources(uavm_engine_tests PRIVATE engine/sunlit_openings_test.cc)
endif()
# smoke-sun: generated buildings whose only open window is behind a smoke plume on a sunlit
# facade (smoke 22: smoke inside and outside; 41: outside), where before neither LiDAR
# mode alone saw both jambs ("search: no open window found"). In, out, no collision, no
# false SAFE estimate.
if(UAVM_BUILD_TESTS)
  set(SUN_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated_worlds)
  file(MAKE_DIRECTORY ${SUN_GEN_DIR})
  foreach(seed 22 41)
    add_test(NAME worldgen_smoke_sun_${seed}
             COMMAND $<TARGET_FILE:uavm> worldgen --class smoke --seed ${seed} --out ${SUN_GEN_DIR}/smoke-${seed}.lua)
    set_tests_properties(worldgen_smoke_sun_${seed} PROPERTIES FIXTURES_SETUP gen_smoke_sun_${seed})
    uavm_mission_test(generated_smoke_${seed}_sunlit_plume_window_from_both_lidar_modes
      ARGS ${PROJECT_SOURCE_DIR}/missions/enter_explore_exit.lua --world ${SUN_GEN_DIR}/smoke-${seed}.lua --seed 1 --quiet
      CHECKS -DEXPECT_SUCCESS=true -DEXPECT_PASSAGES=in,out -DMAX_FALSE_SAFE=0)
    set_tests_properties(mission_generated_smoke_${seed}_sunlit_plume_window_from_both_lidar_modes PROPERTIES
                         FIXTURES_REQUIRED gen_smoke_sun_${seed} TIMEOUT 300)
  endforeach()
endif()
# fsafe-campaign: the scorer counts a SAFE estimate of a passable part of an open window
# (an obstacle behind the rest of it) as in that window.
if(UAVM_BUILD_TESTS)
  target_sources(uavm_explored_area_tests PRIVATE sim/truth_scorer_test.cc)
endif()
