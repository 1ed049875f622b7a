# Mission reports: the flight record and its HTML page with SVG plots. Eigen only.
add_library(uavm_report STATIC svg.cc report_writer.cc)
target_include_directories(uavm_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(uavm_report PUBLIC Eigen3::Eigen)
set_target_properties(uavm_report PROPERTIES POSITION_INDEPENDENT_CODE ON)
