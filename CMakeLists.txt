# uavm — a Lua-scriptable mission engine that guides a multirotor through a window
# into a building and along the walls of its rooms.
cmake_minimum_required(VERSION 3.16)
project(uavm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(UAVM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(UAVM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(UAVM_WERROR "Treat compiler warnings as errors" OFF)
option(UAVM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(UAVM_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; with ASan and UBSan)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(UAVM_WERROR)
  add_compile_options(-Werror)
endif()
if(UAVM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(UAVM_FUZZ)
  # Coverage for libFuzzer in every library; the fuzz targets link its main. (vptr: see
  # drivers/lcm/CMakeLists.txt, Debian's LCM headers.)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Lua: libraries use the headers only; programs link the library (PkgConfig::LUA). The
# `uavm` module loaded by stock lua5.4 must not bring a second Lua runtime of its own.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LUA REQUIRED IMPORTED_TARGET lua5.4)
add_library(uavm_lua_headers INTERFACE)
target_include_directories(uavm_lua_headers INTERFACE ${LUA_INCLUDE_DIRS})

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The layers, each depending only on those listed before it (docs/architecture.md;
# tests/architecture checks the includes): engine, drivers (engine only), the Lua layer
# (engine only), the runtime (Lua layer), the programs (everything).
find_package(Threads REQUIRED)
add_subdirectory(engine)
add_subdirectory(drivers)
add_subdirectory(bindings)
add_subdirectory(runtime)
add_subdirectory(programs)
add_subdirectory(examples)
# Install rules, the CMake package and pkg-config file, man pages; the .deb (cpack -G DEB).
include(cmake/UavmInstall.cmake)
include(cmake/UavmPackaging.cmake)
if(UAVM_BUILD_TESTS OR UAVM_BUILD_BENCHMARKS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(UAVM_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
