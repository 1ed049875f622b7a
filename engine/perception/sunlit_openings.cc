// sunlit_openings.cc — Windows in a sunlit facade, from the indoor mode's room returns
// and the outdoor mode's facade line (LidarWindowDetector::DetectInSunlitFacade).
//
// Outside in the sun the indoor (sensitivity) mode returns nothing from the sunlit wall,
// and a smoke plume before the facade hides the wall from the outdoor (stability) mode:
// neither sees both jambs of a window. But the indoor mode sees the room through the
// opening (under a roof, in the shade) and the reveals the lintel shades, and the outdoor
// mode sees the wall beside the plume, whose line runs on behind it. Where the beams that
// see the room give way to beams without return is a jamb's outer edge — the ray grazing
// it, or the end of the reveal visible beyond it, both on the facade line.
#include <algorithm>
#include <cmath>

#include "engine/perception/lidar_window_detector.h"

namespace uavm {

void LidarWindowDetector::DetectInSunlitFacade(const std::vector<AprioriWindow>& apriori,
                                               const LidarScanContext& ctx, const std::vector<FacadeLine>& facade,
                                               std::vector<LidarWindowDetection>* out) {
  if (!params_.sun_openings || scan_.size() == 0 || !ctx.uav.IsFinite() || apriori.empty() || ctx.inside) return;
  sun_beams_.resize(static_cast<std::size_t>(scan_.size()));
  for (const FacadeLine& line : facade) SunlitOpeningsOnLine(apriori, ctx, line, facade, out);
}

bool LidarWindowDetector::BlindToFacade(const LidarScanContext& ctx, const FacadeLine& line, double d0) const {
  // Of the beams meeting the line where the outdoor mode saw the wall (at any range the
  // mode sees white at, up to grazing incidence): those returning nothing, and those
  // returning from the wall's face. Deeper returns (recesses, windows) and those in front
  // (something before the wall) say nothing about the wall.
  const Eigen::Vector2d o = ctx.uav.position.head<2>();
  const Eigen::Vector2d inward = -line.outward;
  const double cos_max = std::cos(params_.sun_blind_incidence);
  int silent = 0, face = 0;
  for (int i = 0; i < scan_.size(); ++i) {
    const double b = ctx.uav.yaw + scan_.Bearing(i);
    const Eigen::Vector2d u(std::cos(b), std::sin(b));
    const double c = u.dot(inward);
    if (!(c > cos_max)) continue;
    const double t = d0 / c;
    if (t > params_.sun_blind_range) continue;
    const double s = line.direction.dot(o + t * u - line.point);
    if (s < 0.0 || s > line.length) continue;
    if (!scan_.HasReturn(i)) {
      ++silent;
      continue;
    }
    const double depth = scan_.ranges[static_cast<std::size_t>(i)] * c - d0;
    if (std::abs(depth) < params_.sun_face_tolerance * (1.0 + t)) ++face;
  }
  return silent >= params_.sun_min_blind_beams && face <= params_.sun_max_face_fraction * (silent + face);
}

bool LidarWindowDetector::OnAnotherWall(const Eigen::Vector3d& uav, const Eigen::Vector2d& point_body, double yaw,
                                        const FacadeLine& line, const std::vector<FacadeLine>& facade) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector2d p(uav.x() + c * point_body.x() - s * point_body.y(),
                          uav.y() + s * point_body.x() + c * point_body.y());
  for (const FacadeLine& other : facade) {
    if (&other == &line || !other.confirmed || !(std::abs(other.z - uav.z()) < params_.h_tol)) continue;
    const double along = other.direction.dot(p - other.point);
    if (along < -params_.sun_d_front || along > other.length + params_.sun_d_front) continue;
    const double depth = -other.outward.dot(p - other.point);  // behind its face
    if (depth >= -params_.sun_d_front && depth < params_.sun_d_through) return true;
  }
  return false;
}

void LidarWindowDetector::SunlitOpeningsOnLine(const std::vector<AprioriWindow>& apriori,
                                               const LidarScanContext& ctx, const FacadeLine& line,
                                               const std::vector<FacadeLine>& facade,
                                               std::vector<LidarWindowDetection>* out) {
  const double u_z = ctx.uav.position.z();
  if (!line.confirmed || !(std::abs(line.z - u_z) < params_.h_tol)) return;
  const Eigen::Vector2d o = ctx.uav.position.head<2>();
  const Eigen::Vector2d inward = -line.outward;
  // The UAV on the side of the wall the outdoor mode saw it from, in front of it.
  const double d0 = inward.dot(line.point - o);
  if (!(d0 > params_.sun_min_distance)) return;
  // How far along the line an opening may lie: sun_reach beyond the wall seen, but not
  // past a corner — another wall the outdoor mode saw, crossing the line near its end.
  double lo = std::max(-params_.sun_reach, line.open_before), hi = std::min(line.length + params_.sun_reach, line.open_after);
  for (const FacadeLine& other : facade) {
    if (&other == &line || !other.confirmed || !(std::abs(other.z - u_z) < params_.h_tol)) continue;
    const double cross = line.direction.x() * other.direction.y() - line.direction.y() * other.direction.x();
    if (std::abs(cross) < std::sin(params_.max_misalignment)) continue;  // parallel enough: no corner
    const Eigen::Vector2d w = other.point - line.point;
    const double s_x = (w.x() * other.direction.y() - w.y() * other.direction.x()) / cross;  // along line
    const double t_x = (w.x() * line.direction.y() - w.y() * line.direction.x()) / cross;    // along other
    if (t_x < -params_.sun_corner_margin || t_x > other.length + params_.sun_corner_margin) continue;
    if (s_x >= line.length - params_.sun_corner_margin) hi = std::min(hi, s_x);
    if (s_x <= params_.sun_corner_margin) lo = std::max(lo, s_x);
  }
  const int n = scan_.size();
  const double cos_max = std::cos(params_.sun_max_incidence);
  const double inc = scan_.angle_increment;
  // World bearing of a beam, and where a ray of bearing b meets the line.
  auto ray = [&](double b) { return Eigen::Vector2d(std::cos(ctx.uav.yaw + b), std::sin(ctx.uav.yaw + b)); };
  int off_beam = -1;
  for (int i = 0; i < n; ++i) {
    SunBeam st = SunBeam::kOff;
    const Eigen::Vector2d u = ray(scan_.Bearing(i));
    const double c = u.dot(inward);
    if (c > cos_max) {
      const double t = d0 / c;  // range to the line
      const double s = line.direction.dot(o + t * u - line.point);
      if (t <= params_.black_range && s > lo && s < hi) {
        if (!scan_.HasReturn(i)) {
          st = SunBeam::kSilent;
        } else {
          const double depth = scan_.ranges[static_cast<std::size_t>(i)] * c - d0;  // perpendicular, behind the line
          st = depth >= params_.sun_d_through ? SunBeam::kThrough
               : depth >= -params_.sun_d_front ? SunBeam::kAtLine
                                                : SunBeam::kFront;
          // A return on another wall the outdoor mode saw (its face, or a cover or shutter
          // in its recess) is no room: beyond a building's corner, the facade line runs
          // on past the side wall's covered windows.
          if (st == SunBeam::kThrough && OnAnotherWall(ctx.uav.position, scan_.points[static_cast<std::size_t>(i)],
                                                       ctx.uav.yaw, line, facade))
            st = SunBeam::kAtLine;
        }
      }
    }
    if (st == SunBeam::kOff && off_beam < 0) off_beam = i;
    sun_beams_[static_cast<std::size_t>(i)] = st;
  }
  // Silence says "a wall" only where the mode is blind to this facade: where the outdoor
  // mode saw the wall (the line's seen extent), the beams must return nothing, or this
  // is no sunlit wall (in the shade, or without sun, the indoor mode sees the facade, and
  // a beam without return looks past a corner into open space).
  if (!BlindToFacade(ctx, line, d0)) return;
  // The beams that meet the line span less than half a turn: walk from one that does not,
  // so that a run never wraps round the walk's ends (an open scan starts at its first beam).
  if (off_beam < 0) return;
  const int start = scan_.circular ? off_beam : 0;
  const double var_max = params_.max_edge_spacing * params_.max_edge_spacing / 12.0;
  double widest = 0.0;
  for (const AprioriWindow& w : apriori) widest = std::max(widest, w.width);
  auto at = [&](int j) { return sun_beams_[static_cast<std::size_t>((start + j) % n)]; };

  // The runs of beams with a return along the line (walk order), and whether a stretch of
  // beams without return that is a wall bounds them: sun_min_silent beams, sun_min_wall
  // along the line. Shorter stretches are dropouts within the run (a smoke-filled room
  // loses a third of the indoor mode's returns, a few in a row now and then).
  auto along = [&](int j) {
    const Eigen::Vector2d u = ray(scan_.Bearing(start + j));
    return line.direction.dot(o + (d0 / std::max(u.dot(inward), 1e-9)) * u - line.point);
  };
  sun_runs_.clear();
  int silent = 0, silent_first = 0;  // beams without return just walked, the first of them
  auto wall = [&](int j) {
    return silent >= params_.sun_min_silent && std::abs(along(j) - along(silent_first)) >= params_.sun_min_wall;
  };
  bool open = false;
  SunRun run;
  auto close_run = [&](bool bounded_after) {
    open = false;
    run.bounded_after = bounded_after;
    sun_runs_.push_back(run);
  };
  for (int j = 0; j < n; ++j) {
    const SunBeam st = at(j);
    if (st == SunBeam::kOff) {
      if (open) close_run(false);  // the line's view ends: the jamb is not known
      silent = 0;
      continue;
    }
    if (st == SunBeam::kSilent) {
      if (silent++ == 0) silent_first = j;
      if (open && wall(j)) close_run(true);
      continue;
    }
    if (!open) {
      open = true;
      run = SunRun{};
      run.bounded_before = j > 0 && wall(j - 1);
      run.first = j;
    }
    run.last = j;
    silent = 0;
    if (st == SunBeam::kThrough) ++run.through;
    else if (st == SunBeam::kAtLine) ++run.at_line;
    else ++run.front;
  }
  if (open) close_run(false);

  // An opening from the beams first..last (walk order) with these counts; true if reported.
  auto opening = [&](int first, int last, int through, int at_line, int front) {
    if (front > 0) return false;
    if (!(through >= 3 && through >= params_.sun_f_through * (through + at_line))) return false;
    // The jambs: half a beam beyond the run's end beams, on the line.
    const int i1 = (start + first) % n, i2 = (start + last) % n;
    const Eigen::Vector2d u1 = ray(scan_.Bearing(start + first) - 0.5 * inc);
    const Eigen::Vector2d u2 = ray(scan_.Bearing(start + last) + 0.5 * inc);
    const double c1 = u1.dot(inward), c2 = u2.dot(inward);
    if (!(c1 > cos_max && c2 > cos_max)) return false;
    const double t1 = d0 / c1, t2 = d0 / c2;
    if (t1 > params_.black_range || t2 > params_.black_range) return false;
    const Eigen::Vector2d p1 = o + t1 * u1, p2 = o + t2 * u2;
    // Beam spacing on the wall at each jamb: r dtheta over the sine between beam and wall.
    const double s1 = t1 * inc / c1, s2 = t2 * inc / c2;
    double match_err = 0.0;
    bool ambiguous = false;
    const int match = MatchApriori(apriori, u_z, (p1 - p2).norm(), &match_err, &ambiguous);
    if (match < 0) return false;
    if ((last - first + 2) * inc + 1e-9 < params_.fov_min) return false;  // line 8
    const Eigen::Vector2d mid = 0.5 * (p1 + p2);
    // Not where the outdoor mode saw through the line, wider than a window: no wall there
    // (the mouth of a U-shaped building, past a corner, spanned by collinear walls' line).
    {
      const double a1 = line.direction.dot(p1 - line.point), a2 = line.direction.dot(p2 - line.point);
      if (line.SeenThrough(std::min(a1, a2), std::max(a1, a2))) return false;
    }
    if (ctx.building_direction) {  // line 12
      const Eigen::Vector2d bd(std::cos(*ctx.building_direction), std::sin(*ctx.building_direction));
      if ((mid - o).dot(bd) < 0.0) return false;
    }
    LidarWindowDetection det;
    // e1, e2 ordered so that (e1 - e2) turned by +90 deg points away from the UAV.
    const Eigen::Vector2d d = p1 - p2;
    const bool p1_first = Eigen::Vector2d(-d.y(), d.x()).dot(mid - o) > 0.0;
    det.e1 = p1_first ? p1 : p2;
    det.e2 = p1_first ? p2 : p1;
    det.beam1 = p1_first ? i1 : i2;
    det.beam2 = p1_first ? i2 : i1;
    det.edge_var1 = (p1_first ? s1 * s1 : s2 * s2) / 12.0;
    det.edge_var2 = (p1_first ? s2 * s2 : s1 * s1) / 12.0;
    if (det.edge_var1 > var_max || det.edge_var2 > var_max) return false;
    det.scan_z = u_z;
    det.inside = false;
    det.apriori_index = match;
    det.z = apriori[static_cast<std::size_t>(match)].altitude;
    det.altitude_ambiguous = ambiguous;
    for (const LidarWindowDetection& e : *out)
      if ((0.5 * (e.e1 + e.e2) - mid).norm() < params_.d_duplicate) return false;
    out->push_back(det);
    return true;
  };

  // An opening is a run bounded by silence, or consecutive runs whose silent gaps lie
  // within the view of the room: a room's far side may return nothing too (a black cover
  // beyond black_range, a window onto the sunlit outside), between room returns on both
  // sides. A sunlit pier between two windows seen obliquely shows its reveal (a return at
  // the line) beside the gap; a gap flanked by room returns is taken as the room's.
  const std::size_t runs = sun_runs_.size();
  for (std::size_t i = 0; i < runs; ++i) {
    if (!sun_runs_[i].bounded_before) continue;
    int through = 0, at_line = 0, front = 0;
    for (std::size_t j = i; j < runs; ++j) {
      const SunRun& r = sun_runs_[j];
      if (j > i && !(sun_runs_[j - 1].bounded_after && at(sun_runs_[j - 1].last) == SunBeam::kThrough &&
                     at(r.first) == SunBeam::kThrough))
        break;
      through += r.through;
      at_line += r.at_line;
      front += r.front;
      // Wider than any a-priori window: no union of more runs fits.
      const Eigen::Vector2d u1 = ray(scan_.Bearing(start + sun_runs_[i].first)), u2 = ray(scan_.Bearing(start + r.last));
      const double c1 = u1.dot(inward), c2 = u2.dot(inward);
      if (c1 > 0.0 && c2 > 0.0 && ((d0 / c1) * u1 - (d0 / c2) * u2).norm() > widest + params_.w_tol) break;
      if (!r.bounded_after) continue;
      if (opening(sun_runs_[i].first, r.last, through, at_line, front)) {
        i = j;
        break;
      }
    }
  }
}

}  // namespace uavm
