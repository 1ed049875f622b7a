# MAVLink 2 bridge to PX4 / ArduPilot: framing, messages, frames, transports, the bridge
# core and a PX4-like autopilot endpoint. Depends on the engine only (Eigen, POSIX).
add_library(uavm_drivers_mavlink STATIC
  crc.cc
  codec.cc
  framing.cc
  frames.cc
  modes.cc
  transport.cc
  udp_transport.cc
  serial_transport.cc
  raw_tty.cc
  bridge_core.cc
  autopilot_endpoint.cc
  mavlink_driver.cc
)
target_link_libraries(uavm_drivers_mavlink PUBLIC uavm_engine)
set_target_properties(uavm_drivers_mavlink PROPERTIES POSITION_INDEPENDENT_CODE ON)
