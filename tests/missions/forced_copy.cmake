# forced_copy.cmake — A test of a test: writes a copy of a test mission with one failure
# condition forced true and flies it through check_sim.cmake, which must then see the
# failure (EXPECT_SUCCESS=false, EXPECT_MESSAGE naming it). Were a later cmd:finish able to
# overwrite the first, or the condition dead, the copy would still report success.
#   cmake -DUAVM=<uavm> -DMISSION=m.lua -DFROM="if d > 0.4 then" -DTO="if true then"
#         -DOUT=forced.lua -DARGS="sim|@MISSION@|--world|w.lua" -DEXPECT_SUCCESS=false
#         -DEXPECT_MESSAGE=regex -P forced_copy.cmake
cmake_minimum_required(VERSION 3.16)
file(READ "${MISSION}" text)
string(FIND "${text}" "${FROM}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "${MISSION} changed: no '${FROM}' to force")
endif()
string(REPLACE "${FROM}" "${TO}" forced "${text}")
file(WRITE "${OUT}" "${forced}")
string(REPLACE "@MISSION@" "${OUT}" ARGS "${ARGS}")
include(${CMAKE_CURRENT_LIST_DIR}/check_sim.cmake)
