# Where data comes from. synthetic/: analytic scans and depth images for unit tests;
# sim/: the built-in simulator.
add_subdirectory(synthetic)
add_subdirectory(sim)
