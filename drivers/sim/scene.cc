// scene.cc — Ray casts against solids and ground, smoke integration, clearance queries.
#include "drivers/sim/scene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace uavm::sim {

namespace {

// The roof grid's bounds: cells and (cell, box) entries. Worlds of any extent get a grid
// of at most a few megabytes; the cell grows from 2 m until both fit.
constexpr double kMaxRoofCells = 1 << 18;
constexpr double kMaxRoofEntries = 1 << 22;

double RoofCell(const std::vector<std::array<double, 4>>& boxes2d, double x_extent, double y_extent) {
  double cell = 2.0;
  for (int k = 0; k < 200; ++k, cell *= 2.0) {
    const double cells = (std::ceil(x_extent / cell) + 1) * (std::ceil(y_extent / cell) + 1);
    if (!(cells <= kMaxRoofCells)) continue;
    double entries = 0;
    for (const auto& a : boxes2d) entries += (std::ceil((a[1] - a[0]) / cell) + 1) * (std::ceil((a[3] - a[2]) / cell) + 1);
    if (entries <= kMaxRoofEntries) return cell;
  }
  return cell;
}

}  // namespace

Scene::Scene(const World& world) : world_(world), compiled_(Compile(world)) {
  bvh_.Build(compiled_.solids);
  for (const SmokeVolume& v : compiled_.smoke)
    smoke_.push_back({v.box.center, 0.5 * v.box.size, std::cos(v.box.yaw), std::sin(v.box.yaw), v.density});
  // The roof grid over the solids' footprints.
  if (!compiled_.solids.empty()) {
    double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
    Eigen::Vector3d corners[8];
    std::vector<std::array<double, 4>> boxes2d;  // footprint AABB per solid
    for (int b = 0; b < bvh_.size(); ++b) {
      bvh_.BoxCorners(b, corners);
      std::array<double, 4> a{1e300, -1e300, 1e300, -1e300};
      for (const auto& c : corners) {
        a[0] = std::min(a[0], c.x());
        a[1] = std::max(a[1], c.x());
        a[2] = std::min(a[2], c.y());
        a[3] = std::max(a[3], c.y());
      }
      boxes2d.push_back(a);
      x_lo = std::min(x_lo, a[0]);
      x_hi = std::max(x_hi, a[1]);
      y_lo = std::min(y_lo, a[2]);
      y_hi = std::max(y_hi, a[3]);
    }
    roof_.x0 = x_lo;
    roof_.y0 = y_lo;
    roof_.cell = RoofCell(boxes2d, x_hi - x_lo, y_hi - y_lo);
    roof_.nx = std::max(1, static_cast<int>(std::ceil((x_hi - x_lo) / roof_.cell)));
    roof_.ny = std::max(1, static_cast<int>(std::ceil((y_hi - y_lo) / roof_.cell)));
    roof_.boxes.assign(static_cast<std::size_t>(roof_.nx) * roof_.ny, {});
    for (int b = 0; b < static_cast<int>(boxes2d.size()); ++b) {
      const auto& a = boxes2d[b];
      const int i0 = std::clamp(static_cast<int>((a[0] - x_lo) / roof_.cell), 0, roof_.nx - 1);
      const int i1 = std::clamp(static_cast<int>((a[1] - x_lo) / roof_.cell), 0, roof_.nx - 1);
      const int j0 = std::clamp(static_cast<int>((a[2] - y_lo) / roof_.cell), 0, roof_.ny - 1);
      const int j1 = std::clamp(static_cast<int>((a[3] - y_lo) / roof_.cell), 0, roof_.ny - 1);
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) roof_.boxes[static_cast<std::size_t>(j) * roof_.nx + i].push_back(b);
    }
    // Largest footprints first: a point under a slab or roof is answered by the first test.
    for (auto& list : roof_.boxes) {
      std::sort(list.begin(), list.end(), [&](int a, int b) {
        const auto area = [&](int k) { return (boxes2d[k][1] - boxes2d[k][0]) * (boxes2d[k][3] - boxes2d[k][2]); };
        return area(a) > area(b);
      });
    }
    roof_.cover_top.assign(roof_.boxes.size(), -std::numeric_limits<double>::infinity());
    for (int j = 0; j < roof_.ny; ++j) {
      for (int i = 0; i < roof_.nx; ++i) {
        const std::size_t k = static_cast<std::size_t>(j) * roof_.nx + i;
        for (int b : roof_.boxes[k]) {
          bvh_.BoxCorners(b, corners);
          double top = -1e300;
          for (const auto& c : corners) top = std::max(top, c.z());
          bool covers = true;  // all four cell corners in the (convex) footprint
          for (int c = 0; c < 4 && covers; ++c) {
            const Eigen::Vector3d q(x_lo + (i + (c & 1)) * roof_.cell, y_lo + (j + (c >> 1)) * roof_.cell, -1e300);
            covers = bvh_.Above(b, q);
          }
          if (covers) roof_.cover_top[k] = std::max(roof_.cover_top[k], top);
        }
      }
    }
  }
}

bool Scene::AnythingAbove(const Eigen::Vector3d& p) const {
  if (roof_.nx == 0) return false;
  const int i = static_cast<int>(std::floor((p.x() - roof_.x0) / roof_.cell));
  const int j = static_cast<int>(std::floor((p.y() - roof_.y0) / roof_.cell));
  if (i < 0 || j < 0 || i >= roof_.nx || j >= roof_.ny) return false;
  const std::size_t k = static_cast<std::size_t>(j) * roof_.nx + i;
  if (p.z() < roof_.cover_top[k]) return true;
  for (int b : roof_.boxes[k]) {
    if (bvh_.Above(b, p)) return true;
  }
  return false;
}

namespace {

// The ground plane, if it is nearer than `best` along the ray.
bool GroundHit(const World& world, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double* best,
               SceneHit* hit) {
  if (!world.ground || dir.z() >= -1e-12) return false;
  const double t = (world.ground_z - origin.z()) / dir.z();
  if (!(t >= 0.0 && t < *best)) return false;
  *best = t;
  hit->surface = world.ground_surface;
  hit->sunlit = false;
  hit->ground = true;
  hit->solid = -1;
  return true;
}

}  // namespace

bool Scene::Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_range, SceneHit* hit) const {
  double best = max_range;
  bool found = false;
  RayHit rh;
  if (bvh_.Raycast(origin, dir, max_range, &rh)) {
    best = rh.t;
    const Box& b = compiled_.solids[rh.box];
    hit->surface = b.surface;
    hit->sunlit = b.sunlit;
    hit->ground = false;
    hit->solid = rh.box;
    found = true;
  }
  found = GroundHit(world_, origin, dir, &best, hit) || found;
  if (found) hit->range = best;
  return found;
}

bool Scene::CastAmong(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_range, const int* solids,
                      int count, SceneHit* hit) const {
  double best = max_range;
  int best_box = -1;
  for (int i = 0; i < count; ++i) {
    const double t = bvh_.RayBox(solids[i], origin, dir, best);
    if (t < best) {
      best = t;
      best_box = solids[i];
    }
  }
  bool found = false;
  if (best_box >= 0) {
    const Box& b = compiled_.solids[best_box];
    hit->surface = b.surface;
    hit->sunlit = b.sunlit;
    hit->ground = false;
    hit->solid = best_box;
    found = true;
  }
  found = GroundHit(world_, origin, dir, &best, hit) || found;
  if (found) hit->range = best;
  return found;
}

bool Scene::Sunlit(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, const SceneHit& hit) const {
  if (hit.sunlit) return true;
  if (!world_.sun) return false;
  // Step back off the surface towards the sensor, then look straight up.
  return !AnythingAbove(origin + (hit.range - 0.05) * dir);
}

SmokeAlongRay Scene::Smoke(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double range) const {
  SmokeAlongRay s;
  s.first_entry = std::numeric_limits<double>::infinity();
  for (const SmokeLocal& v : smoke_) {
    const double c = v.c, sn = v.s;
    const Eigen::Vector3d d0 = origin - v.center;
    const Eigen::Vector3d o(c * d0.x() + sn * d0.y(), -sn * d0.x() + c * d0.y(), d0.z());
    const Eigen::Vector3d d(c * dir.x() + sn * dir.y(), -sn * dir.x() + c * dir.y(), dir.z());
    const Eigen::Vector3d& h = v.half;
    double t0 = 0.0, t1 = range;
    bool miss = false;
    for (int a = 0; a < 3 && !miss; ++a) {
      if (std::abs(d[a]) < 1e-12) {
        miss = std::abs(o[a]) > h[a];
        continue;
      }
      double ta = (-h[a] - o[a]) / d[a], tb = (h[a] - o[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      miss = t0 > t1;
    }
    if (miss || t1 <= t0) continue;
    s.optical_depth += v.density * (t1 - t0);
    if (t0 < s.first_entry) {
      s.first_entry = t0;
      s.first_exit = t1;
      s.first_density = v.density;
    }
  }
  if (!std::isfinite(s.first_entry)) s.first_entry = s.first_exit = 0.0;
  return s;
}

double Scene::Clearance(const Eigen::Vector3d& center, const Eigen::Vector3d& half, double yaw, double search) const {
  double best = search;
  if (world_.ground) best = std::min(best, std::max(0.0, center.z() - half.z() - world_.ground_z));
  const double r = std::hypot(half.x(), half.y()) + search;
  const Eigen::Vector3d lo = center - Eigen::Vector3d(r, r, half.z() + search);
  const Eigen::Vector3d hi = center + Eigen::Vector3d(r, r, half.z() + search);
  bvh_.Overlapping(lo, hi, [&](int b) { best = std::min(best, bvh_.Distance(b, center, half, yaw)); });
  return best;
}

}  // namespace uavm::sim
