// flight_record.h — What a mission report is made of: the flight as recorded, and the world.
//
// Plain data, filled by whoever flew the mission (SimMission's recorder in the simulator;
// a replay of a log) and drawn by WriteReport. Times in seconds from the start, lengths in
// metres, angles in radians, world frame (x east, y north, z up).
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace uavm::report {

// An oriented box seen from above (and its height range), for the map.
struct MapBox {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d size = Eigen::Vector2d::Ones();  // along its yaw, across
  double yaw = 0.0;
  double z_min = 0.0, z_max = 0.0;
};

struct MapWindow {
  std::string name, state;  // "open", "closed", "covered"
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double yaw = 0.0, width = 0.0, height = 0.0;
};

struct PathSample {
  double t = 0.0;
  Eigen::Vector3d truth = Eigen::Vector3d::Zero();     // where the UAV was
  Eigen::Vector3d estimate = Eigen::Vector3d::Zero();  // where it thought it was
  int state = 0;                                       // index into FlightRecord::states
  // For the CSV export (flight.csv): heading, the tracker's reference at that moment (NaN
  // when hovering), what was commanded, the altitude filter's output.
  double yaw = std::numeric_limits<double>::quiet_NaN();
  Eigen::Vector3d reference = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  std::string command;                                 // "trajectory", "hover", "none"
  double altitude = std::numeric_limits<double>::quiet_NaN();
};

struct EstimateSample {
  double t = 0.0;
  int id = -1;
  std::array<double, 6> x{};    // cx, cy, cz, phi, w, h
  std::array<double, 6> var{};  // the covariance's diagonal
  bool safe = false;
};

struct FinalEstimate {
  int id = -1;
  std::array<double, 6> x{};
  Eigen::Matrix2d p_xy = Eigen::Matrix2d::Identity();  // covariance of the centre in the plane
  bool safe = false, best = false;
};

struct DetectionSample {
  double t = 0.0;
  enum Source { kLidar, kDepth } source = kLidar;
  double cx = 0, cy = 0, cz = 0, phi = 0, w = 0, h = 0;
  bool has_z = false, has_h = false;   // LiDAR detections see neither
  std::array<bool, 4> valid{};         // depth: top, left, right, bottom edges seen
};

struct AltitudeSample {
  double t = 0.0;
  double lower = 0.0, upper = 0.0;  // rangefinder readings [m], NaN = none
  double output = 0.0;              // the altitude filter's output
  double truth = 0.0;               // true altitude
};

struct Event {
  double t = 0.0;
  std::string kind;  // passage, collision, error, refused, cut, reload, log, finish, operator
  std::string text;
  Eigen::Vector3d where = Eigen::Vector3d::Zero();
};

// A window the mission flew through: the estimate it committed to and the true window
// (index into FlightRecord::windows, -1 when none is near).
struct UsedWindow {
  int estimate = -1;
  int window = -1;
};

// The exploration's occupancy map as the mission logged it (logged_map.h), in the
// mission's own frame: `rows` of `width` characters, the northmost first, each a square of
// `cell` metres ('#' occupied, '.' free, ' ' unknown), the south-west corner of the
// southmost row at (x0, y0). width 0: none was logged.
struct LoggedMap {
  double x0 = 0.0, y0 = 0.0, cell = 0.2;
  int width = 0, height = 0;
  std::vector<std::string> rows;
  double t = 0.0;  // [s] when it was logged
};

struct FlightRecord {
  std::string title;                                   // e.g. the mission in the world
  std::vector<std::pair<std::string, std::string>> summary;  // the JSON summary's fields, as text
  // The world.
  std::vector<MapBox> walls, obstacles, smoke;
  std::vector<MapWindow> windows;
  // The flight.
  std::vector<std::string> states;                     // mission states by index
  std::vector<PathSample> path;
  std::vector<std::pair<double, std::string>> lidar_mode;  // changes: time, mode
  std::vector<Eigen::Vector2f> returns;                // accumulated LiDAR returns, thinned
  std::vector<EstimateSample> estimates;
  std::vector<FinalEstimate> final_estimates;
  std::vector<DetectionSample> detections;
  std::vector<AltitudeSample> altitude;
  std::vector<Event> events;
  std::vector<UsedWindow> used;                        // the windows flown through, in order
  LoggedMap exploration_map;                           // the last one the mission logged
};

}  // namespace uavm::report
