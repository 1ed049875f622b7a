# libFuzzer targets (issue 10): -DUAVM_FUZZ=ON with clang, e.g.
#   CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -G Ninja -DUAVM_FUZZ=ON \
#     -DUAVM_BUILD_TESTS=OFF -DUAVM_BUILD_BENCHMARKS=OFF
#   cmake --build build-fuzz --target uavm_fuzz_world_loader uavm_fuzz_lcm_decode uavm_fuzz_lcm_driver
#   build-fuzz/bin/uavm_fuzz_world_loader -max_total_time=60 tests/fuzz/corpus/world
# Everything is built with AddressSanitizer and UndefinedBehaviorSanitizer (the top-level
# CMakeLists.txt); docs/fuzzing.md has the measured runs.
foreach(target world_loader lcm_decode lcm_driver)
  add_executable(uavm_fuzz_${target} ${target}_fuzz.cc)
  target_link_options(uavm_fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(uavm_fuzz_world_loader PRIVATE uavm_drivers_sim PkgConfig::LUA)
target_link_libraries(uavm_fuzz_lcm_decode PRIVATE uavm_drivers_lcm)
target_link_libraries(uavm_fuzz_lcm_driver PRIVATE uavm_drivers_lcm)
add_executable(uavm_fuzz_seeds seeds.cc)
target_link_libraries(uavm_fuzz_seeds PRIVATE uavm_lcm_types)
