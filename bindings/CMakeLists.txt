# The Lua layer: the sandbox, the mission host (ctx, cmd), the `uavm` library and the
# engine objects. The engine and liblua's headers only: programs link Lua itself.
add_library(uavm_lua STATIC lua_sandbox.cc mission_host.cc lua_uavm.cc lua_engine_objects.cc engine_config.cc explorer_worker.cc
            lua_exploration.cc)
target_link_libraries(uavm_lua PUBLIC uavm_engine uavm_lua_headers Threads::Threads)
set_target_properties(uavm_lua PROPERTIES POSITION_INDEPENDENT_CODE ON)
