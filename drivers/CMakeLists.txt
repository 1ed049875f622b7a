# Where data comes from. synthetic/: analytic scans and depth images for tests and demos.
add_subdirectory(synthetic)
