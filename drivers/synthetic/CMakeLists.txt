add_library(uavm_synthetic STATIC planar_scene.cc depth_scene.cc)
target_link_libraries(uavm_synthetic PUBLIC uavm_engine)
