# The programs: `uavm` (sim, run, replay, repl, attach, test), the `uavm` Lua module for
# stock lua5.4, and what wires drivers to the runtime for them.
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 2.1 REQUIRED)

# The version, for --version and the man page.
configure_file(${PROJECT_SOURCE_DIR}/cmake/version.h.in ${CMAKE_BINARY_DIR}/generated/programs/version.h @ONLY)

# A mission in the simulator (SimMission, its flight record, its summary scored from the
# truth): uavm sim / repl / test and uavm.Sim.
add_library(uavm_programs_sim STATIC sim_mission.cc sim_autopilot.cc sim_recorder.cc truth_scorer.cc explored_area.cc summary_json.cc data_paths.cc
            engine_config_apply.cc)
target_link_libraries(uavm_programs_sim PUBLIC uavm_runtime uavm_drivers_sim uavm_drivers_mavlink uavm_drivers_report nlohmann_json::nlohmann_json
                      ${CMAKE_DL_LIBS})
target_include_directories(uavm_programs_sim PUBLIC ${CMAKE_BINARY_DIR}/generated)
set_target_properties(uavm_programs_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)

# require "uavm" from stock lua5.4: LUA_CPATH="build/lib/?.so". No Lua library linked:
# the interpreter provides it. It finds the missions beside itself (data_paths.h).
add_library(uavm_module MODULE lua_module.cc lua_sim.cc)
target_link_libraries(uavm_module PRIVATE uavm_programs_sim)
set_target_properties(uavm_module PROPERTIES OUTPUT_NAME uavm PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_library(READLINE_LIBRARY readline REQUIRED)
add_library(uavm_programs STATIC repl_client.cc lcm_programs.cc sim_on_lcm.cc progress_line.cc mavlink_run.cc)
target_link_libraries(uavm_programs PUBLIC uavm_programs_sim uavm_drivers_lcm uavm_drivers_rplidar ${READLINE_LIBRARY})

# Campaigns: manifests, the local runner, batch scripts, the campaign report (uavm campaign).
add_library(uavm_campaign STATIC campaign/manifest.cc campaign/results.cc campaign/runner.cc
            campaign/batch_scripts.cc campaign/campaign_report.cc)
target_link_libraries(uavm_campaign PUBLIC uavm_drivers_sim nlohmann_json::nlohmann_json PRIVATE uavm_lua_headers)

# The `uavm` program: one file per command (commands/), CLI11 for the arguments.
add_executable(uavm uavm_main.cc
  commands/common.cc
  commands/sim_flight.cc
  commands/sim_command.cc
  commands/repl_command.cc
  commands/run_command.cc
  commands/attach_command.cc
  commands/test_command.cc
  commands/test_spec.cc
  commands/worldgen_command.cc
  commands/campaign_command.cc)
target_link_libraries(uavm PRIVATE uavm_programs uavm_campaign PkgConfig::LUA CLI11::CLI11)
