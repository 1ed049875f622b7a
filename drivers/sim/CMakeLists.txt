# The built-in simulator: worlds (Lua files), UAV dynamics, sensor models, collisions.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LUA REQUIRED IMPORTED_TARGET lua5.4)
add_library(uavm_sim STATIC
  world.cc
  world_loader.cc
  box_bvh.cc
  scene.cc
  sensors.cc
  uav_model.cc
  simulator.cc
)
target_link_libraries(uavm_sim PUBLIC uavm_engine PRIVATE PkgConfig::LUA)
