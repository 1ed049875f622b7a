// box_bvh.cc — Median-split BVH build, slab-test traversal, prism-to-box distance.
#include "drivers/sim/box_bvh.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uavm::sim {

void BoxBvh::Build(const std::vector<Box>& boxes) {
  local_.clear();
  nodes_.clear();
  order_.clear();
  for (const Box& b : boxes) {
    Local l;
    l.center = b.center;
    l.half = 0.5 * b.size;
    l.c = std::cos(b.yaw);
    l.s = std::sin(b.yaw);
    const double ex = std::abs(l.c) * l.half.x() + std::abs(l.s) * l.half.y();
    const double ey = std::abs(l.s) * l.half.x() + std::abs(l.c) * l.half.y();
    l.lo = l.center - Eigen::Vector3d(ex, ey, l.half.z());
    l.hi = l.center + Eigen::Vector3d(ex, ey, l.half.z());
    local_.push_back(l);
  }
  for (int i = 0; i < static_cast<int>(local_.size()); ++i) order_.push_back(i);
  if (local_.empty()) return;
  nodes_.reserve(2 * local_.size());
  nodes_.push_back(Node());
  depth_ = 0;
  BuildNode(0, 0, static_cast<int>(order_.size()), 1);
}

// Fills node `index` for boxes order_[begin, end); an inner node's children are the pair
// of nodes at `first` and `first + 1`.
void BoxBvh::BuildNode(int index, int begin, int end, int depth) {
  depth_ = std::max(depth_, depth);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  Eigen::Vector3d c_lo = lo, c_hi = hi;
  for (int i = begin; i < end; ++i) {
    const Local& l = local_[order_[i]];
    lo = lo.cwiseMin(l.lo);
    hi = hi.cwiseMax(l.hi);
    c_lo = c_lo.cwiseMin(l.center);
    c_hi = c_hi.cwiseMax(l.center);
  }
  nodes_[index].lo = lo;
  nodes_[index].hi = hi;
  if (end - begin <= 2 || depth >= 60) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return;
  }
  int axis = 0;
  const Eigen::Vector3d extent = c_hi - c_lo;
  if (extent.y() > extent[axis]) axis = 1;
  if (extent.z() > extent[axis]) axis = 2;
  const int mid = (begin + end) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](int a, int b) { return local_[a].center[axis] < local_[b].center[axis]; });
  const int left = static_cast<int>(nodes_.size());
  nodes_.push_back(Node());
  nodes_.push_back(Node());
  nodes_[index].first = left;
  nodes_[index].count = 0;
  BuildNode(left, begin, mid, depth + 1);
  BuildNode(left + 1, mid, end, depth + 1);
}

namespace {

// Slab test of a ray against an axis-aligned box; returns the entry t (or +inf).
inline double SlabEnter(const Eigen::Vector3d& o, const Eigen::Vector3d& inv, const Eigen::Vector3d& lo,
                        const Eigen::Vector3d& hi, double t_max) {
  double t0 = 0.0, t1 = t_max;
  for (int a = 0; a < 3; ++a) {
    double ta = (lo[a] - o[a]) * inv[a], tb = (hi[a] - o[a]) * inv[a];
    if (ta > tb) std::swap(ta, tb);
    // NaN (0 * inf) when the ray lies in a slab plane: treat as inside that slab.
    if (!(ta <= t1 && tb >= t0)) {
      if (std::isnan(ta) || std::isnan(tb)) continue;
      return std::numeric_limits<double>::infinity();
    }
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1 ? t0 : std::numeric_limits<double>::infinity();
}

}  // namespace

bool BoxBvh::Raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_max, RayHit* hit) const {
  if (nodes_.empty()) return false;
  const Eigen::Vector3d inv(1.0 / dir.x(), 1.0 / dir.y(), 1.0 / dir.z());
  double best = t_max;
  int best_box = -1;
  std::array<int, 64> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (SlabEnter(origin, inv, n.lo, n.hi, best) == std::numeric_limits<double>::infinity()) continue;
    if (n.count == 0) {
      if (top + 2 > static_cast<int>(stack.size())) continue;
      // Visit the nearer child first so that `best` shrinks early.
      const Node& a = nodes_[n.first];
      const Node& b = nodes_[n.first + 1];
      const double ta = SlabEnter(origin, inv, a.lo, a.hi, best);
      const double tb = SlabEnter(origin, inv, b.lo, b.hi, best);
      if (ta <= tb) {
        if (tb < best) stack[top++] = n.first + 1;
        if (ta < best) stack[top++] = n.first;
      } else {
        if (ta < best) stack[top++] = n.first;
        if (tb < best) stack[top++] = n.first + 1;
      }
      continue;
    }
    for (int i = 0; i < n.count; ++i) {
      const int bi = order_[n.first + i];
      const double t = RayBox(bi, origin, dir, best);
      if (t < best) {
        best = t;
        best_box = bi;
      }
    }
  }
  if (best_box < 0) return false;
  hit->t = best;
  hit->box = best_box;
  return true;
}

double BoxBvh::RayBox(int b, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_max) const {
  const Local& l = local_[b];
  // The ray in the box's own frame: rotate by -yaw about the vertical.
  const Eigen::Vector3d d0 = origin - l.center;
  const Eigen::Vector3d o_l(l.c * d0.x() + l.s * d0.y(), -l.s * d0.x() + l.c * d0.y(), d0.z());
  const Eigen::Vector3d d_l(l.c * dir.x() + l.s * dir.y(), -l.s * dir.x() + l.c * dir.y(), dir.z());
  const Eigen::Vector3d inv_l(1.0 / d_l.x(), 1.0 / d_l.y(), 1.0 / d_l.z());
  return SlabEnter(o_l, inv_l, -l.half, l.half, t_max);
}

bool BoxBvh::Above(int b, const Eigen::Vector3d& p) const {
  const Local& l = local_[b];
  const Eigen::Vector3d d0 = p - l.center;
  if (d0.z() >= l.half.z()) return false;
  const double x = l.c * d0.x() + l.s * d0.y(), y = -l.s * d0.x() + l.c * d0.y();
  return std::abs(x) <= l.half.x() && std::abs(y) <= l.half.y();
}

void BoxBvh::BoxCorners(int b, Eigen::Vector3d out[8]) const {
  const Local& l = local_[b];
  for (int k = 0; k < 8; ++k) {
    const double x = (k & 1 ? 1 : -1) * l.half.x(), y = (k & 2 ? 1 : -1) * l.half.y(), z = (k & 4 ? 1 : -1) * l.half.z();
    out[k] = l.center + Eigen::Vector3d(l.c * x - l.s * y, l.s * x + l.c * y, z);
  }
}

namespace {

double SegmentDistance2D(const Eigen::Vector2d& p0, const Eigen::Vector2d& p1, const Eigen::Vector2d& q0,
                         const Eigen::Vector2d& q1) {
  auto point_seg = [](const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const Eigen::Vector2d e = b - a;
    const double k = std::clamp((p - a).dot(e) / std::max(e.squaredNorm(), 1e-18), 0.0, 1.0);
    return (a + k * e - p).norm();
  };
  return std::min({point_seg(p0, q0, q1), point_seg(p1, q0, q1), point_seg(q0, p0, p1), point_seg(q1, p0, p1)});
}

// Corners of a yawed rectangle.
std::array<Eigen::Vector2d, 4> Corners(const Eigen::Vector2d& c, double hx, double hy, double cs, double sn) {
  const Eigen::Vector2d ax(cs, sn), ay(-sn, cs);
  return {c + hx * ax + hy * ay, c - hx * ax + hy * ay, c - hx * ax - hy * ay, c + hx * ax - hy * ay};
}

bool Separated(const std::array<Eigen::Vector2d, 4>& a, const std::array<Eigen::Vector2d, 4>& b) {
  // Separating axis test over the four edge normals of two rectangles.
  for (const auto* poly : {&a, &b}) {
    for (int i = 0; i < 2; ++i) {
      const Eigen::Vector2d e = (*poly)[i + 1] - (*poly)[i];
      const Eigen::Vector2d axis(-e.y(), e.x());
      double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
      for (const auto& p : a) {
        amin = std::min(amin, axis.dot(p));
        amax = std::max(amax, axis.dot(p));
      }
      for (const auto& p : b) {
        bmin = std::min(bmin, axis.dot(p));
        bmax = std::max(bmax, axis.dot(p));
      }
      if (amax < bmin || bmax < amin) return true;
    }
  }
  return false;
}

}  // namespace

double BoxBvh::Distance(int b, const Eigen::Vector3d& center, const Eigen::Vector3d& half, double yaw) const {
  const Local& l = local_[b];
  const double dz = std::max(0.0, std::abs(center.z() - l.center.z()) - half.z() - l.half.z());
  const auto ra = Corners(center.head<2>(), half.x(), half.y(), std::cos(yaw), std::sin(yaw));
  const auto rb = Corners(l.center.head<2>(), l.half.x(), l.half.y(), l.c, l.s);
  double dxy = 0.0;
  if (Separated(ra, rb)) {
    dxy = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) dxy = std::min(dxy, SegmentDistance2D(ra[i], ra[(i + 1) % 4], rb[j], rb[(j + 1) % 4]));
  }
  return std::sqrt(dxy * dxy + dz * dz);
}

}  // namespace uavm::sim
