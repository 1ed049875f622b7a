// world.cc — Compiling walls with openings into solid boxes; geometry validation.
#include "drivers/sim/world.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace uavm::sim {

const char* ToString(Surface s) {
  switch (s) {
    case Surface::kWhite: return "white";
    case Surface::kDark: return "dark";
    case Surface::kBlack: return "black";
  }
  return "unknown";
}

const char* ToString(OpeningState s) {
  switch (s) {
    case OpeningState::kOpen: return "open";
    case OpeningState::kClosed: return "closed";
    case OpeningState::kCovered: return "covered";
  }
  return "unknown";
}

namespace {

Eigen::Vector3d AxisX(double yaw) { return {std::cos(yaw), std::sin(yaw), 0.0}; }
Eigen::Vector3d AxisY(double yaw) { return {-std::sin(yaw), std::cos(yaw), 0.0}; }

// A piece of a wall between along-wall coordinates [a0, a1] and altitudes [z0, z1].
Box Piece(const Box& wall, double a0, double a1, double z0, double z1, double thickness) {
  Box b = wall;
  const double mid = 0.5 * (a0 + a1);
  b.center = Eigen::Vector3d(wall.center.x(), wall.center.y(), 0.5 * (z0 + z1)) + mid * AxisX(wall.yaw);
  b.size = Eigen::Vector3d(a1 - a0, thickness, z1 - z0);
  return b;
}

}  // namespace

CompiledWorld Compile(const World& world) {
  CompiledWorld out;
  constexpr double kCoverThickness = 0.02;  // [m] a shutter or a black sheet in the opening
  for (int wi = 0; wi < static_cast<int>(world.walls.size()); ++wi) {
    const Wall& wall = world.walls[wi];
    const Box& b = wall.box;
    const double half_len = 0.5 * b.size.x();
    const double z_lo = b.center.z() - 0.5 * b.size.z(), z_hi = b.center.z() + 0.5 * b.size.z();
    auto add = [&](const Box& piece) {
      if (piece.size.minCoeff() <= 1e-9) return;
      out.solids.push_back(piece);
      out.solid_wall.push_back(wi);
    };
    // Subtract the openings from the wall's (along, up) rectangle: cut it into vertical
    // strips at every opening side; in each strip the solid pieces are the gaps between
    // the openings that span the strip.
    std::vector<double> cuts = {-half_len, half_len};
    for (const Opening& o : wall.openings) {
      cuts.push_back(o.offset - 0.5 * o.width);
      cuts.push_back(o.offset + 0.5 * o.width);
    }
    std::sort(cuts.begin(), cuts.end());
    cuts.erase(std::unique(cuts.begin(), cuts.end(), [](double x, double y) { return std::abs(x - y) < 1e-9; }),
               cuts.end());
    std::vector<std::pair<double, double>> spans;  // z intervals of openings in a strip
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
      const double a0 = cuts[k], a1 = cuts[k + 1], mid = 0.5 * (a0 + a1);
      spans.clear();
      for (const Opening& o : wall.openings)
        if (std::abs(mid - o.offset) < 0.5 * o.width) spans.push_back({o.z - 0.5 * o.height, o.z + 0.5 * o.height});
      std::sort(spans.begin(), spans.end());
      double z = z_lo;
      for (const auto& sp : spans) {
        add(Piece(b, a0, a1, z, sp.first, b.size.y()));
        z = sp.second;
      }
      add(Piece(b, a0, a1, z, z_hi, b.size.y()));
    }
    for (const Opening& o : wall.openings) {
      const double a0 = o.offset - 0.5 * o.width, a1 = o.offset + 0.5 * o.width;
      const double oz0 = o.z - 0.5 * o.height, oz1 = o.z + 0.5 * o.height;
      if (o.state != OpeningState::kOpen) {
        Box cover = Piece(b, a0, a1, oz0, oz1, kCoverThickness);
        cover.surface = o.state == OpeningState::kCovered ? Surface::kBlack : b.surface;
        add(cover);
      }
      WorldWindow w;
      w.name = o.name;
      w.geometry.center = Eigen::Vector3d(b.center.x(), b.center.y(), o.z) + o.offset * AxisX(b.yaw);
      const Eigen::Vector3d n = AxisY(b.yaw);
      w.geometry.yaw = std::atan2(n.y(), n.x());
      w.geometry.width = o.width;
      w.geometry.height = o.height;
      w.thickness = b.size.y();
      w.state = o.state;
      w.wall = wi;
      out.windows.push_back(w);
    }
  }

  for (const auto* list : {&world.floors, &world.ceilings, &world.obstacles}) {
    for (const Box& b : *list) {
      out.solids.push_back(b);
      out.solid_wall.push_back(-1);
    }
  }
  out.smoke = world.smoke;
  return out;
}

std::string ValidateGeometry(const World& world) {
  std::ostringstream err;
  for (std::size_t wi = 0; wi < world.walls.size(); ++wi) {
    const Wall& wall = world.walls[wi];
    const Box& b = wall.box;
    const double half_len = 0.5 * b.size.x();
    const double z_lo = b.center.z() - 0.5 * b.size.z(), z_hi = b.center.z() + 0.5 * b.size.z();
    for (std::size_t oi = 0; oi < wall.openings.size(); ++oi) {
      const Opening& o = wall.openings[oi];
      const std::string where = "walls[" + std::to_string(wi + 1) + "].openings[" + std::to_string(oi + 1) + "]";
      if (o.offset - 0.5 * o.width < -half_len - 1e-9 || o.offset + 0.5 * o.width > half_len + 1e-9) {
        err << where << ": the opening (offset " << o.offset << ", width " << o.width
            << ") runs past the wall's ends at +-" << half_len;
        return err.str();
      }
      if (o.z - 0.5 * o.height < z_lo - 1e-9 || o.z + 0.5 * o.height > z_hi + 1e-9) {
        err << where << ": the opening (z " << o.z << ", height " << o.height << ") runs past the wall's bottom "
            << z_lo << " or top " << z_hi;
        return err.str();
      }
    }
    for (std::size_t i = 0; i < wall.openings.size(); ++i) {
      for (std::size_t k = i + 1; k < wall.openings.size(); ++k) {
        const Opening& a = wall.openings[i];
        const Opening& c = wall.openings[k];
        const bool along = std::abs(a.offset - c.offset) < 0.5 * (a.width + c.width) - 1e-9;
        const bool up = std::abs(a.z - c.z) < 0.5 * (a.height + c.height) - 1e-9;
        if (along && up) {
          err << "walls[" << wi + 1 << "].openings[" << k + 1 << "]: overlaps openings[" << i + 1 << "]";
          return err.str();
        }
      }
    }
  }
  if ((world.bounds_min.array() >= world.bounds_max.array()).any()) return "bounds: min must be below max on every axis";
  const Eigen::Vector3d& s = world.start.position;
  if ((s.array() < world.bounds_min.array()).any() || (s.array() > world.bounds_max.array()).any())
    return "start.position: outside the world's bounds";
  if (world.ground && s.z() < world.ground_z) return "start.position: below the ground";
  return "";
}

double ApertureDistance(const WorldWindow& w, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = p - w.geometry.center;
  const Eigen::Vector3d n(std::cos(w.geometry.yaw), std::sin(w.geometry.yaw), 0.0);
  const Eigen::Vector3d along(-n.y(), n.x(), 0.0);
  const double normal = std::max(0.0, std::abs(d.dot(n)) - 0.5 * w.thickness);
  return std::sqrt(std::pow(d.dot(along), 2) + d.z() * d.z() + normal * normal);
}

}  // namespace uavm::sim
