# Mission reports: the flight record, its recorder, and the HTML page with SVG plots.
add_library(uavm_drivers_report STATIC svg.cc report_writer.cc flight_recorder.cc logged_map.cc)
target_include_directories(uavm_drivers_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(uavm_drivers_report PUBLIC uavm_engine)
set_target_properties(uavm_drivers_report PROPERTIES POSITION_INDEPENDENT_CODE ON)
