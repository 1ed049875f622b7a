// box_bvh.h — A bounding volume hierarchy over oriented boxes, for ray casts and proximity.
//
// The simulator casts ~14k LiDAR rays and ~200k depth rays per simulated second; a BVH
// keeps each ray to a few box tests instead of one per box of the world. Built once per
// world; queries do not allocate.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "drivers/sim/world.h"

namespace uavm::sim {

struct RayHit {
  double t = 0.0;  // along the ray, in units of its direction vector
  int box = -1;
};

class BoxBvh {
 public:
  void Build(const std::vector<Box>& boxes);

  // Nearest box hit by origin + t * dir for t in [0, t_max]. A ray starting inside a box
  // hits it at t = 0.
  bool Raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_max, RayHit* hit) const;

  // Calls visit(box_index) for every box whose bounding box overlaps [lo, hi].
  template <typename Visit>
  void Overlapping(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, Visit visit) const {
    if (nodes_.empty()) return;
    std::array<int, 64> stack;
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      if ((n.hi.array() < lo.array()).any() || (n.lo.array() > hi.array()).any()) continue;
      if (n.count > 0) {
        for (int i = 0; i < n.count; ++i) {
          const int b = order_[n.first + i];
          const Local& l = local_[b];
          if ((l.hi.array() < lo.array()).any() || (l.lo.array() > hi.array()).any()) continue;
          visit(b);
        }
      } else if (top + 2 <= static_cast<int>(stack.size())) {
        stack[top++] = n.first;
        stack[top++] = n.first + 1;
      }
    }
  }

  // Entry distance of the ray into box b, or +inf if it misses it before t_max.
  double RayBox(int b, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_max) const;
  // Whether box b is straight above p (p in its footprint, below its top): the vertical
  // ray of RayBox without the slab arithmetic (the sunlight test asks it per return).
  bool Above(int b, const Eigen::Vector3d& p) const;
  // The 8 corners of box b.
  void BoxCorners(int b, Eigen::Vector3d out[8]) const;

  int size() const { return static_cast<int>(local_.size()); }
  int depth() const { return depth_; }

  // Exact distance between a vertical prism (a yawed box) and box b; 0 when they touch.
  double Distance(int b, const Eigen::Vector3d& center, const Eigen::Vector3d& half, double yaw) const;

 private:
  struct Node {
    Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
    int first = 0;  // leaf: first index into order_; inner: index of the left child
    int count = 0;  // leaf: number of boxes; inner: 0
  };
  struct Local {  // a box prepared for tests
    Eigen::Vector3d center = Eigen::Vector3d::Zero(), half = Eigen::Vector3d::Zero();
    Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
    double c = 1.0, s = 0.0;  // cos, sin of yaw
  };
  void BuildNode(int index, int begin, int end, int depth);

  std::vector<Node> nodes_;
  std::vector<int> order_;
  std::vector<Local> local_;
  int depth_ = 0;
};

}  // namespace uavm::sim
