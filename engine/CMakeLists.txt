# The engine core: perception, estimation and planning. Eigen only: no Lua, no LCM, no I/O.
add_library(uavm_engine STATIC
  perception/laser_scan.cc
  perception/successive_edge_following.cc
  perception/iterative_end_point_fit.cc
  perception/lidar_window_detector.cc
  perception/sunlit_openings.cc
  perception/facade_lines.cc
  perception/depth_window_detector.cc
  perception/dark_gap_verifier.cc
  perception/opening_check.cc
  estimation/window_kalman_filter.cc
  estimation/window_estimator.cc
  estimation/median_filter.cc
  estimation/altitude_filter.cc
  planning/trajectory.cc
  planning/flythrough_goals.cc
  planning/wall_following.cc
  planning/bumper.cc
  planning/corridor_check.cc
  planning/occupancy_grid.cc
  planning/frontier_exploration.cc
  command/command_check.cc
  engine_pipeline.cc
  common/parameters.cc
  parameters.cc
  driver.cc
)
target_include_directories(uavm_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(uavm_engine PUBLIC Eigen3::Eigen)
set_target_properties(uavm_engine PROPERTIES POSITION_INDEPENDENT_CODE ON)
