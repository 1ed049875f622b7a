# libFuzzer targets (issue 10): -DUAVM_FUZZ=ON with clang, e.g.
#   CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -G Ninja -DUAVM_FUZZ=ON \
#     -DUAVM_BUILD_TESTS=OFF -DUAVM_BUILD_BENCHMARKS=OFF
#   cmake --build build-fuzz --target uavm_fuzz_world_loader uavm_fuzz_lcm_decode uavm_fuzz_lcm_driver \
#     uavm_fuzz_lidar_detector uavm_fuzz_depth_detector uavm_fuzz_repl_frame uavm_fuzz_mission_host
#   build-fuzz/bin/uavm_fuzz_world_loader -max_total_time=60 tests/fuzz/corpus/world
#   tests/fuzz/long_run.sh lidar_detector 600      (a long run into a scratch corpus)
# Everything is built with AddressSanitizer and UndefinedBehaviorSanitizer (the top-level
# CMakeLists.txt); docs/fuzzing.md has the measured runs.
set(UAVM_FUZZ_TARGETS world_loader lcm_decode lcm_driver lidar_detector depth_detector repl_frame mission_host)
foreach(target ${UAVM_FUZZ_TARGETS})
  add_executable(uavm_fuzz_${target} ${target}_fuzz.cc)
  target_link_options(uavm_fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(uavm_fuzz_world_loader PRIVATE uavm_drivers_sim PkgConfig::LUA)
target_link_libraries(uavm_fuzz_lcm_decode PRIVATE uavm_drivers_lcm)
target_link_libraries(uavm_fuzz_lcm_driver PRIVATE uavm_drivers_lcm)
# Scans and depth images into the detectors and the pipeline; REPL frames; mission
# snippets through the host (fuzz_input.h: the shared number helpers).
target_link_libraries(uavm_fuzz_lidar_detector PRIVATE uavm_engine)
target_link_libraries(uavm_fuzz_depth_detector PRIVATE uavm_engine)
target_link_libraries(uavm_fuzz_repl_frame PRIVATE uavm_runtime PkgConfig::LUA)
target_link_libraries(uavm_fuzz_mission_host PRIVATE uavm_lua PkgConfig::LUA)
add_executable(uavm_fuzz_seeds seeds.cc)
target_link_libraries(uavm_fuzz_seeds PRIVATE uavm_lcm_types)

# A short run of each target (seconds) as a test of the fuzz build: the seeds and what the
# run finds go into the build tree, the repository's corpus is only read.
foreach(target ${UAVM_FUZZ_TARGETS})
  set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  if(target STREQUAL "world_loader")
    set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/world)
  endif()
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/corpus_${target})
  add_test(NAME fuzz_${target}_short
           COMMAND sh -c "mkdir -p '${scratch}' && exec \"$0\" -max_total_time=10 -timeout=10 -rss_limit_mb=3072 '${scratch}' '${seeds}'"
                   $<TARGET_FILE:uavm_fuzz_${target}>)
  set_tests_properties(fuzz_${target}_short PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION "Done [0-9]+ runs")
endforeach()
