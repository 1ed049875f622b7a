# Lua 5.4 bindings and the embedding host; the `uavm` program and the `uavm` Lua module.
find_package(Threads REQUIRED)
add_library(uavm_lua STATIC lua_sandbox.cc mission_host.cc mission_command.cc lua_uavm.cc lua_engine_objects.cc
            engine_loop.cc repl_evaluator.cc repl_server.cc tick_clock.cc)
target_link_libraries(uavm_lua PUBLIC uavm_engine uavm_lua_headers Threads::Threads)
set_target_properties(uavm_lua PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The simulator driving the engine loop: uavm sim / repl / test and the Lua uavm.Sim.
add_library(uavm_sim_mission STATIC sim_mission.cc sim_recorder.cc)
target_link_libraries(uavm_sim_mission PUBLIC uavm_lua uavm_sim uavm_report)
set_target_properties(uavm_sim_mission PROPERTIES POSITION_INDEPENDENT_CODE ON)

# require "uavm" from stock lua5.4: LUA_CPATH="build/lib/?.so". No Lua library linked:
# the interpreter provides it.
add_library(uavm_module MODULE lua_module.cc lua_sim.cc)
target_link_libraries(uavm_module PRIVATE uavm_sim_mission)
target_compile_definitions(uavm_module PRIVATE UAVM_MISSIONS_DIR="${PROJECT_SOURCE_DIR}/missions")
set_target_properties(uavm_module PROPERTIES OUTPUT_NAME uavm PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_library(READLINE_LIBRARY readline REQUIRED)
add_library(uavm_repl_client STATIC repl_client.cc)
target_link_libraries(uavm_repl_client PUBLIC uavm_lua ${READLINE_LIBRARY})

add_executable(uavm uavm_main.cc)
target_link_libraries(uavm PRIVATE uavm_sim_mission uavm_repl_client uavm_lcm PkgConfig::LUA)
target_compile_definitions(uavm PRIVATE UAVM_MISSIONS_DIR="${PROJECT_SOURCE_DIR}/missions")
