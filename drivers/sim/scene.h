// scene.h — The compiled world with its BVH: ray casts, smoke along rays, clearance.
//
// Every sensor model and the collision check go through a Scene, so that all of them
// see the same geometry: solids in a BVH, an optional infinite ground plane, and smoke
// volumes (few, tested directly).
#pragma once

#include <Eigen/Core>

#include "drivers/sim/box_bvh.h"
#include "drivers/sim/world.h"

namespace uavm::sim {

struct SceneHit {
  double range = 0.0;  // [m] along a unit direction
  Surface surface = Surface::kWhite;
  bool sunlit = false;
  bool ground = false;
  int solid = -1;      // index into CompiledWorld::solids, -1 for the ground
};

// The smoke a ray crosses: total optical depth and where it first enters smoke.
struct SmokeAlongRay {
  double optical_depth = 0.0;  // sum of density * length
  double first_entry = 0.0;    // [m] where the ray enters its first smoke volume
  double first_exit = 0.0;     // [m] and leaves it
  double first_density = 0.0;  // [1/m] of that volume
};

class Scene {
 public:
  explicit Scene(const World& world);

  // Nearest solid (or ground) along origin + r * dir, dir a unit vector, r <= max_range.
  bool Cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_range, SceneHit* hit) const;

  // The same against the listed solids only (and the ground): for callers that have
  // culled the solids a batch of coplanar rays can meet.
  bool CastAmong(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double max_range, const int* solids,
                 int count, SceneHit* hit) const;

  // Whether a surface point seen along `dir` is in direct sunlight: the world has sun and
  // nothing lies above the point (a box marked sunlit always is).
  bool Sunlit(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, const SceneHit& hit) const;

  // Smoke along origin + r * dir for r in [0, range].
  SmokeAlongRay Smoke(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double range) const;

  // Distance from a vertical prism (centre, half extents, yaw) to the nearest solid or
  // the ground, exact up to `search` metres (farther is reported as `search`).
  double Clearance(const Eigen::Vector3d& center, const Eigen::Vector3d& half, double yaw, double search) const;

  const CompiledWorld& compiled() const { return compiled_; }
  const World& world() const { return world_; }
  const BoxBvh& bvh() const { return bvh_; }

 private:
  // Solids by 2D cell, for "is anything above this point" (the sunlight test): a vertical
  // ray needs no BVH walk, only the few boxes whose footprint covers its cell.
  struct RoofGrid {
    double x0 = 0.0, y0 = 0.0, cell = 2.0;
    int nx = 0, ny = 0;
    std::vector<std::vector<int>> boxes;
    // Per cell: the highest top of a box whose footprint covers the whole cell (-inf for
    // none). A point below it has something above for certain: indoors (under a slab)
    // the sunlight test ends in one comparison.
    std::vector<double> cover_top;
  };
  bool AnythingAbove(const Eigen::Vector3d& p) const;

  struct SmokeLocal {  // a smoke volume prepared for ray tests
    Eigen::Vector3d center, half;
    double c, s, density;
  };
  World world_;
  CompiledWorld compiled_;
  BoxBvh bvh_;
  std::vector<SmokeLocal> smoke_;
  RoofGrid roof_;
};

}  // namespace uavm::sim
