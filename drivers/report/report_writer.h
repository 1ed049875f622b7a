// report_writer.h — A mission report: report.html and one SVG per plot, from a FlightRecord.
//
// report.html is self-contained (the SVGs inlined, the styles in a <style> element, no
// scripts, fonts or links to anything outside it): it opens from a USB stick on a field
// laptop. It starts with the summary table, then
//   map.svg          top-down: walls and openings (open / covered / closed), obstacles,
//                    smoke, the accumulated LiDAR returns, the path coloured by mission
//                    state with start, end and collisions, the final estimates with 3-sigma
//                    ellipses (safe solid, best thick) beside the true windows (Figs. 5.2, 6.7)
//   window.svg       the same around the window flown through
//   estimates.svg    cx, cy, cz, phi, w, h of that window's estimate over time with 2-sigma
//                    bands, the truth, and the LiDAR and depth detections near it (Fig. 6.2)
//   valid_edges.svg  which edges the depth detections saw, and the LiDAR detections (Fig. 6.3)
//   altitude.svg     lower and upper rangefinders, the altitude filter, the true altitude,
//                    window passages (Fig. 5.3)
//   timeline.svg     mission states, LiDAR mode, and the events (errors, refused and cut
//                    commands, reloads, passages, collisions)
// followed by the table of events. Beside it, flight.csv: the flight record at 10 Hz for
// one's own plots (FlightCsv). Long flights are decimated per plot (an hour's report
// stays a few MB).
#pragma once

#include <string>

#include "drivers/report/flight_record.h"

namespace uavm::report {

// Writes the report into `dir` (created if missing). False with the reason on an I/O error.
bool WriteReport(const FlightRecord& record, const std::string& dir, std::string* error);

// The path samples as CSV with a header line: t [s]; x, y, z [m] (the truth); yaw [rad];
// estimate_x/y/z [m] (where the UAV thought it was); reference_x/y/z [m] (the first point
// of the commanded trajectory, empty when hovering); command (trajectory, hover, none);
// state (the mission's M.state(), quoted); altitude [m] (the altitude filter's output);
// lidar_mode (stability, sensitivity). Empty fields: not known.
std::string FlightCsv(const FlightRecord& record);

}  // namespace uavm::report
