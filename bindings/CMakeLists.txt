# Lua 5.4 bindings and the embedding host; the `uavm` program and the `uavm` Lua module.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LUA REQUIRED IMPORTED_TARGET lua5.4)
add_library(uavm_lua STATIC lua_sandbox.cc mission_host.cc mission_command.cc lua_uavm.cc engine_loop.cc
            repl_evaluator.cc repl_server.cc tick_clock.cc)
find_package(Threads REQUIRED)
target_link_libraries(uavm_lua PUBLIC uavm_engine PkgConfig::LUA Threads::Threads)
set_target_properties(uavm_lua PROPERTIES POSITION_INDEPENDENT_CODE ON)

# require "uavm" from stock lua5.4: LUA_CPATH="build/lib/?.so"
add_library(uavm_module MODULE lua_uavm.cc)
target_link_libraries(uavm_module PRIVATE uavm_engine)
target_include_directories(uavm_module PRIVATE ${LUA_INCLUDE_DIRS})
set_target_properties(uavm_module PROPERTIES OUTPUT_NAME uavm PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# The simulator driving the engine loop: uavm sim / repl / test and the Lua uavm.Sim.
add_library(uavm_sim_mission STATIC sim_mission.cc)
target_link_libraries(uavm_sim_mission PUBLIC uavm_lua uavm_sim)
set_target_properties(uavm_sim_mission PROPERTIES POSITION_INDEPENDENT_CODE ON)

find_library(READLINE_LIBRARY readline REQUIRED)
add_library(uavm_repl_client STATIC repl_client.cc)
target_link_libraries(uavm_repl_client PUBLIC uavm_lua ${READLINE_LIBRARY})

add_executable(uavm uavm_main.cc)
target_link_libraries(uavm PRIVATE uavm_sim_mission uavm_repl_client)
target_compile_definitions(uavm PRIVATE UAVM_MISSIONS_DIR="${PROJECT_SOURCE_DIR}/missions")
