# Lua 5.4 bindings and the embedding host; the `uavm` program and the `uavm` Lua module.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LUA REQUIRED IMPORTED_TARGET lua5.4)
add_library(uavm_lua STATIC lua_sandbox.cc mission_host.cc mission_command.cc lua_uavm.cc)
find_package(Threads REQUIRED)
target_link_libraries(uavm_lua PUBLIC uavm_engine PkgConfig::LUA Threads::Threads)
set_target_properties(uavm_lua PROPERTIES POSITION_INDEPENDENT_CODE ON)

# require "uavm" from stock lua5.4: LUA_CPATH="build/lib/?.so"
add_library(uavm_module MODULE lua_uavm.cc)
target_link_libraries(uavm_module PRIVATE uavm_engine)
target_include_directories(uavm_module PRIVATE ${LUA_INCLUDE_DIRS})
set_target_properties(uavm_module PROPERTIES OUTPUT_NAME uavm PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

add_executable(uavm uavm_main.cc)
target_link_libraries(uavm PRIVATE uavm_lua uavm_sim)
target_compile_definitions(uavm PRIVATE UAVM_MISSIONS_DIR="${PROJECT_SOURCE_DIR}/missions")
