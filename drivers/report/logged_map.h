// logged_map.h — The exploration's occupancy map, read back from the mission log.
//
// missions/explore.lua (`log_map`, on by default; enter_explore_exit.lua through it)
// writes the map it built into the mission log when the exploration ends:
//
//   map: W x H cells of R m from (X0, Y0), 2 cells a character, north up
//   map| ..####  ..      one line per two rows of cells, the northmost first
//
// (each line as the log has it, after its "[   52.76] " time stamp), each character
// standing for 2 x 2 cells: '#' if any is occupied, else '.' if any is
// free, else ' ' (unknown). The report draws it under the truth (map.svg), so that what
// the mission knew is seen beside what was there. The log is the one way the map leaves
// the mission that every way of flying shares (the simulator, a replay, a live run); its
// frame is the mission's, the localisation's, not the truth's.
#pragma once

#include <string>
#include <vector>

#include "drivers/report/flight_record.h"

namespace uavm::report {

// The last complete map in `events` (kind "log"), or one with width 0 when there is none.
LoggedMap LoggedMapFromEvents(const std::vector<Event>& events);

}  // namespace uavm::report
