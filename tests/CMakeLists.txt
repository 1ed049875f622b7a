# Unit tests (GoogleTest) and benchmarks (Google Benchmark).
find_package(ZLIB REQUIRED)

add_library(uavm_test_support STATIC support/carmen_log.cc)
target_link_libraries(uavm_test_support PUBLIC uavm_engine ZLIB::ZLIB)
target_compile_definitions(uavm_test_support PUBLIC
  UAVM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(UAVM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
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
    engine/real_scans_test.cc
    engine/bad_input_test.cc
    engine/docs_test.cc
  )
  target_link_libraries(uavm_engine_tests PRIVATE uavm_engine uavm_synthetic uavm_test_support
                        GTest::gtest GTest::gtest_main)
  gtest_discover_tests(uavm_engine_tests DISCOVERY_TIMEOUT 60)

  # Separate program: it replaces the global operator new to count allocations.
  add_executable(uavm_allocation_tests engine/allocation_test.cc)
  target_link_libraries(uavm_allocation_tests PRIVATE uavm_engine uavm_synthetic GTest::gtest GTest::gtest_main)
  if(NOT UAVM_SANITIZE)  # the sanitizers bring their own allocator
    gtest_discover_tests(uavm_allocation_tests DISCOVERY_TIMEOUT 60)
  endif()

  add_executable(uavm_sim_tests
    sim/world_loader_test.cc
    sim/sim_sensors_test.cc
    sim/sim_flight_test.cc
    sim/sim_estimation_test.cc
  )
  target_link_libraries(uavm_sim_tests PRIVATE uavm_sim uavm_test_support GTest::gtest GTest::gtest_main)
  gtest_discover_tests(uavm_sim_tests DISCOVERY_TIMEOUT 60)

  add_test(NAME demo_synthetic_approach COMMAND uavm-demo --quiet)
  set_tests_properties(demo_synthetic_approach PROPERTIES PASS_REGULAR_EXPRESSION "\"success\": true")
endif()

if(UAVM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(uavm_engine_bench bench/engine_bench.cc)
  target_link_libraries(uavm_engine_bench PRIVATE uavm_engine uavm_synthetic uavm_test_support
                        benchmark::benchmark)
  add_executable(uavm_sim_bench bench/sim_bench.cc)
  target_link_libraries(uavm_sim_bench PRIVATE uavm_sim uavm_test_support benchmark::benchmark)
endif()
