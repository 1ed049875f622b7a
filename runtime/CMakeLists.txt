# The runtime: the engine loop (pipeline, mission, command check, bumper), the 50 Hz
# runner that ticks any driver, the tick clock, the REPL's evaluator and attach server.
add_library(uavm_runtime STATIC engine_loop.cc depth_worker.cc engine_runner.cc tick_clock.cc repl_evaluator.cc repl_server.cc)
target_link_libraries(uavm_runtime PUBLIC uavm_lua Threads::Threads)
set_target_properties(uavm_runtime PROPERTIES POSITION_INDEPENDENT_CODE ON)
