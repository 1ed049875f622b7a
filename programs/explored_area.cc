// explored_area.cc — Rooms, reachable and explored area from the truth (see explored_area.h).
#include "programs/explored_area.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

namespace uavm::programs {

namespace explored_detail {

namespace {
constexpr double kFar = 1e20;

// One row or column: d[q] = min_p (q - p)^2 + f[p] (the lower envelope of parabolas).
void Transform1d(const double* f, int n, double* d, int* v, double* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -kFar, z[1] = kFar;
  for (int q = 1; q < n; ++q) {
    double s = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * q - 2.0 * v[k]);
    while (s <= z[k]) {
      --k;
      s = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * q - 2.0 * v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s, z[k + 1] = kFar;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    d[q] = double(q - v[k]) * (q - v[k]) + f[v[k]];
  }
}
}  // namespace

std::vector<float> SquaredDistance(const std::vector<std::uint8_t>& source, int nx, int ny) {
  const int m = std::max(nx, ny);
  std::vector<double> f(static_cast<std::size_t>(m)), d(static_cast<std::size_t>(m)), z(static_cast<std::size_t>(m) + 1);
  std::vector<int> v(static_cast<std::size_t>(m));
  std::vector<double> grid(source.size());
  for (std::size_t i = 0; i < source.size(); ++i) grid[i] = source[i] ? 0.0 : kFar;
  for (int x = 0; x < nx; ++x) {  // columns
    for (int y = 0; y < ny; ++y) f[static_cast<std::size_t>(y)] = grid[static_cast<std::size_t>(y) * nx + x];
    Transform1d(f.data(), ny, d.data(), v.data(), z.data());
    for (int y = 0; y < ny; ++y) grid[static_cast<std::size_t>(y) * nx + x] = d[static_cast<std::size_t>(y)];
  }
  std::vector<float> out(source.size());
  for (int y = 0; y < ny; ++y) {  // rows
    const std::size_t row = static_cast<std::size_t>(y) * nx;
    Transform1d(grid.data() + row, nx, d.data(), v.data(), z.data());
    for (int x = 0; x < nx; ++x) out[row + x] = static_cast<float>(std::min(d[static_cast<std::size_t>(x)], 1e30));
  }
  return out;
}

}  // namespace explored_detail

namespace {

using explored_detail::SquaredDistance;

// The box's footprint contains (x, y), the box grown by `grow` on every side.
bool FootprintContains(const sim::Box& b, double x, double y, double grow = 0.0) {
  const double c = std::cos(b.yaw), s = std::sin(b.yaw), dx = x - b.center.x(), dy = y - b.center.y();
  return std::abs(c * dx + s * dy) <= 0.5 * b.size.x() + grow && std::abs(-s * dx + c * dy) <= 0.5 * b.size.y() + grow;
}

void AddFootprint(const sim::Box& b, double* lo_x, double* lo_y, double* hi_x, double* hi_y) {
  const double c = std::cos(b.yaw), s = std::sin(b.yaw);
  for (int k = 0; k < 4; ++k) {
    const double u = (k & 1 ? 0.5 : -0.5) * b.size.x(), v = (k & 2 ? 0.5 : -0.5) * b.size.y();
    const double x = b.center.x() + c * u - s * v, y = b.center.y() + s * u + c * v;
    *lo_x = std::min(*lo_x, x), *hi_x = std::max(*hi_x, x), *lo_y = std::min(*lo_y, y), *hi_y = std::max(*hi_y, y);
  }
}

// Calls f(m) for each of the 4-neighbours m of cell k in an nx x ny grid.
template <typename F>
void ForNeighbours(std::size_t k, int nx, int ny, F f) {
  constexpr int kSteps[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  const std::size_t w = static_cast<std::size_t>(nx);
  const int i = static_cast<int>(k % w), j = static_cast<int>(k / w);
  for (const auto& d : kSteps) {
    const int a = i + d[0], b = j + d[1];
    if (a >= 0 && b >= 0 && a < nx && b < ny) f(static_cast<std::size_t>(b) * nx + a);
  }
}

// The rooms of the free cells (not `blocked`): their cores, the cells farther than
// sqrt(core_d2) cells from any blocked one, split the free space at its narrow places;
// cores smaller than `min_core` cells (niches) are none; every free cell joins the core
// nearest to it through free space, and free space with no core is a room of its own.
// Per cell the room's index, -1 for none; `rooms` their number.
std::vector<int> SegmentRooms(const std::vector<std::uint8_t>& blocked, int nx, int ny, double core_d2,
                              std::size_t min_core, int* rooms) {
  const std::size_t n = blocked.size();
  const std::vector<float> d2 = SquaredDistance(blocked, nx, ny);
  std::vector<int> label(n, -1);
  std::deque<std::size_t> queue;
  std::vector<std::size_t> members;
  *rooms = 0;
  for (std::size_t k0 = 0; k0 < n; ++k0) {
    if (label[k0] != -1 || !(d2[k0] > core_d2)) continue;
    members.clear();
    label[k0] = *rooms;
    queue.push_back(k0);
    while (!queue.empty()) {
      const std::size_t k = queue.front();
      queue.pop_front();
      members.push_back(k);
      ForNeighbours(k, nx, ny, [&](std::size_t m) {
        if (label[m] == -1 && d2[m] > core_d2) label[m] = *rooms, queue.push_back(m);
      });
    }
    if (members.size() < min_core)
      for (std::size_t k : members) label[k] = -2;  // a niche: joins a room below
    else ++*rooms;
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (label[k] == -2) label[k] = -1;
    if (label[k] >= 0) queue.push_back(k);
  }
  // The growth, breadth first: the nearest core through free space.
  auto grow = [&]() {
    while (!queue.empty()) {
      const std::size_t k = queue.front();
      queue.pop_front();
      ForNeighbours(k, nx, ny, [&](std::size_t m) {
        if (label[m] == -1 && !blocked[m]) label[m] = label[k], queue.push_back(m);
      });
    }
  };
  grow();
  for (std::size_t k = 0; k < n; ++k)
    if (label[k] == -1 && !blocked[k]) {
      label[k] = (*rooms)++;
      queue.push_back(k);
      grow();
    }
  return label;
}

// What the body and its margin sweep from `seed` (n: none): the `centre_ok` cells
// connected to it, then the `open_cell` ones (free, under a roof) within sqrt(clear_d2) cells of one of those,
// reached through free space. Per cell the centre cell it is swept from, -1 for none.
std::vector<int> SweptFrom(std::size_t seed, const std::vector<std::uint8_t>& centre_ok,
                           const std::vector<std::uint8_t>& open_cell, int nx, int ny, double clear_d2) {
  std::vector<int> source(centre_ok.size(), -1);
  if (seed >= centre_ok.size()) return source;
  std::deque<std::size_t> queue;
  std::vector<std::size_t> centres;
  source[seed] = static_cast<int>(seed);
  queue.push_back(seed);
  while (!queue.empty()) {
    const std::size_t k = queue.front();
    queue.pop_front();
    centres.push_back(k);
    ForNeighbours(k, nx, ny, [&](std::size_t m) {
      if (source[m] == -1 && centre_ok[m]) source[m] = static_cast<int>(m), queue.push_back(m);
    });
  }
  for (std::size_t k : centres) queue.push_back(k);
  while (!queue.empty()) {
    const std::size_t k = queue.front();
    queue.pop_front();
    const std::size_t c = static_cast<std::size_t>(source[k]);
    const std::size_t w = static_cast<std::size_t>(nx);
    const double ci = static_cast<double>(c % w), cj = static_cast<double>(c / w);
    ForNeighbours(k, nx, ny, [&](std::size_t m) {
      if (source[m] != -1 || !open_cell[m]) return;
      const double a = static_cast<double>(m % w) - ci, b = static_cast<double>(m / w) - cj;
      if (a * a + b * b > clear_d2) return;
      source[m] = static_cast<int>(c);
      queue.push_back(m);
    });
  }
  return source;
}

}  // namespace

ExploredArea::ExploredArea(const sim::Scene& scene, const ExploredAreaOptions& options)
    : scene_(scene), options_(options) {
  // The grid covers the building (its walls, slabs and roofs) and a metre round it.
  const sim::World& w = scene.world();
  double lo_x = std::numeric_limits<double>::infinity(), lo_y = lo_x, hi_x = -lo_x, hi_y = -lo_x;
  for (const sim::Wall& wall : w.walls) AddFootprint(wall.box, &lo_x, &lo_y, &hi_x, &hi_y);
  for (const sim::Box& b : w.floors) AddFootprint(b, &lo_x, &lo_y, &hi_x, &hi_y);
  for (const sim::Box& b : w.ceilings) AddFootprint(b, &lo_x, &lo_y, &hi_x, &hi_y);
  if (!(hi_x > lo_x) || !(hi_y > lo_y)) return;  // nothing to be inside of
  lo_x = std::max(lo_x - 1.0, w.bounds_min.x()), lo_y = std::max(lo_y - 1.0, w.bounds_min.y());
  hi_x = std::min(hi_x + 1.0, w.bounds_max.x()), hi_y = std::min(hi_y + 1.0, w.bounds_max.y());
  const double r = options_.resolution;
  // At most 2000 x 2000 cells (a 200 m building at 0.1 m): 4 MB a storey.
  if (!(hi_x > lo_x) || !(hi_y > lo_y) || (hi_x - lo_x) / r > 2000 || (hi_y - lo_y) / r > 2000) return;
  x0_ = lo_x, y0_ = lo_y;
  nx_ = static_cast<int>(std::ceil((hi_x - lo_x) / r));
  ny_ = static_cast<int>(std::ceil((hi_y - lo_y) / r));
}

double ExploredArea::CeilingAbove(double x, double y, double z) const {
  const sim::World& w = scene_.world();
  double best = std::numeric_limits<double>::quiet_NaN();
  for (const std::vector<sim::Box>* list : {&w.floors, &w.ceilings})
    for (const sim::Box& b : *list) {
      const double bottom = b.center.z() - 0.5 * b.size.z();
      if (bottom >= z && !(bottom >= best) && FootprintContains(b, x, y)) best = bottom;
    }
  return best;
}

int ExploredArea::CellOf(double x, double y) const {
  const int i = static_cast<int>(std::floor((x - x0_) / options_.resolution));
  const int j = static_cast<int>(std::floor((y - y0_) / options_.resolution));
  return i < 0 || j < 0 || i >= nx_ || j >= ny_ ? -1 : j * nx_ + i;
}

void ExploredArea::OnScan(const PreparedScan& scan, const Pose& truth) {
  if (nx_ == 0) return;
  const Eigen::Vector3d& p = truth.position;
  // Inside: under a slab or roof within 10 m (as Simulator::TrulyInside), and not in the
  // thickness of a wall (passing an opening, where the roof over the walls is no storey's
  // ceiling).
  const double ceiling = CeilingAbove(p.x(), p.y(), p.z());
  if (!(ceiling - p.z() <= 10.0)) return;
  for (const sim::Wall& w : scene_.world().walls)
    if (p.z() >= w.box.center.z() - 0.5 * w.box.size.z() && p.z() <= w.box.center.z() + 0.5 * w.box.size.z() &&
        FootprintContains(w.box, p.x(), p.y()))
      return;
  Storey* s = nullptr;
  for (Storey& k : storeys_)
    if (std::abs(k.ceiling_z - ceiling) < 0.05) s = &k;
  if (!s) {
    storeys_.emplace_back();
    storeys_.back().ceiling_z = ceiling;
    storeys_.back().seen.assign(static_cast<std::size_t>(nx_) * ny_, 0);
    s = &storeys_.back();
  }
  ++scans_;
  s->positions.push_back(p.head<2>());
  s->altitudes.push_back(p.z());
  // A scan from within a cell of the last one marked, with no more returns, sees what it
  // saw (a hover, a turn in place): not marked again.
  int returns = 0;
  for (int i = 0; i < scan.size(); ++i) returns += scan.HasReturn(i);
  if (s->marked_returns >= 0 && (p.head<2>() - s->marked_at).norm() < options_.resolution && returns <= s->marked_returns)
    return;
  s->marked_at = p.head<2>();
  s->marked_returns = returns;
  // Near the UAV the beams are far denser than the cells: beam i, whose index is a
  // multiple of k = 2^j and no higher power, starts where beams k apart are half a cell
  // apart (beams 64 apart or coarser start at the UAV), or where either of its two
  // neighbours of the coarser level (i - k, i + k) ended, if that is nearer: every cell is
  // still crossed, at a quarter of the cost in a 20 m room.
  const int n = scan.size();
  auto range = [&](int i) {
    if (i < 0 || i >= n) {
      if (!scan.circular) return std::numeric_limits<double>::infinity();
      i = (i % n + n) % n;
    }
    return scan.HasReturn(i) ? scan.ranges[static_cast<std::size_t>(i)] : 0.0;  // no return: covers nothing
  };
  for (int i = 0; i < n; ++i) {
    if (!scan.HasReturn(i)) continue;
    const int k = i == 0 ? kCoarsestStride : std::min(kCoarsestStride, i & -i);
    double start = 0.0;
    if (k < kCoarsestStride && scan.angle_increment > 0) {
      start = 0.5 * options_.resolution / (k * scan.angle_increment);
      start = std::min({start, range(i - k), range(i + k)});
    }
    const double a = truth.yaw + scan.Bearing(i);
    MarkBeam(s, p.head<2>(), Eigen::Vector2d(std::cos(a), std::sin(a)), start, scan.ranges[static_cast<std::size_t>(i)]);
  }
}

// The cells the segment origin + t * dir, t in [start, range), passes through (Amanatides
// and Woo's grid walk: each cell once).
void ExploredArea::MarkBeam(Storey* s, const Eigen::Vector2d& origin, const Eigen::Vector2d& dir, double start,
                            double range) const {
  const double r = options_.resolution;
  const Eigen::Vector2d from = origin + start * dir;
  range -= start;
  const double gx = (from.x() - x0_) / r, gy = (from.y() - y0_) / r;
  int ix = static_cast<int>(std::floor(gx)), iy = static_cast<int>(std::floor(gy));
  const int step_x = dir.x() >= 0 ? 1 : -1, step_y = dir.y() >= 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double delta_x = dir.x() != 0 ? r / std::abs(dir.x()) : inf, delta_y = dir.y() != 0 ? r / std::abs(dir.y()) : inf;
  double t_x = dir.x() != 0 ? ((step_x > 0 ? ix + 1 - gx : gx - ix) * r) / std::abs(dir.x()) : inf;
  double t_y = dir.y() != 0 ? ((step_y > 0 ? iy + 1 - gy : gy - iy) * r) / std::abs(dir.y()) : inf;
  double t = 0.0;
  while (t < range) {
    if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return;  // left the building's grid
    s->seen[static_cast<std::size_t>(iy) * nx_ + ix] = 1;
    if (t_x < t_y) t = t_x, t_x += delta_x, ix += step_x;
    else t = t_y, t_y += delta_y, iy += step_y;
  }
}

void ExploredArea::Rasterise(double z_slice, double band_lo, double band_hi, StoreyCells* c) const {
  const double res = options_.resolution;
  const std::size_t n = static_cast<std::size_t>(nx_) * ny_;
  c->blocked_slice.assign(n, 0);
  c->blocked.assign(n, 0);
  c->roofed.assign(n, 0);
  for (const sim::Box& b : scene_.compiled().solids) {
    const double z0 = b.center.z() - 0.5 * b.size.z(), z1 = b.center.z() + 0.5 * b.size.z();
    const bool at_slice = z0 <= z_slice && z1 >= z_slice, in_band = z1 >= band_lo && z0 <= band_hi;
    if (!at_slice && !in_band) continue;
    double lo_x = std::numeric_limits<double>::infinity(), lo_y = lo_x, hi_x = -lo_x, hi_y = -lo_x;
    AddFootprint(b, &lo_x, &lo_y, &hi_x, &hi_y);
    const int i0 = std::max(0, static_cast<int>(std::floor((lo_x - x0_) / res)) - 1);
    const int i1 = std::min(nx_ - 1, static_cast<int>(std::floor((hi_x - x0_) / res)) + 1);
    const int j0 = std::max(0, static_cast<int>(std::floor((lo_y - y0_) / res)) - 1);
    const int j1 = std::min(ny_ - 1, static_cast<int>(std::floor((hi_y - y0_) / res)) + 1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const std::size_t k = static_cast<std::size_t>(j) * nx_ + i;
        if (!FootprintContains(b, CellX(k), CellY(k), 0.5 * res)) continue;
        if (at_slice) c->blocked_slice[k] = 1;
        if (in_band) c->blocked[k] = 1;
      }
  }
  for (std::size_t k = 0; k < n; ++k) c->roofed[k] = std::isfinite(CeilingAbove(CellX(k), CellY(k), z_slice));
}

void ExploredArea::Evaluate(const Storey& s, int index, ExploredSummary* out) const {
  const double res = options_.resolution, cell_m2 = res * res;
  const std::size_t n = static_cast<std::size_t>(nx_) * ny_;
  const double z_slice = s.ceiling_z - 0.05;  // under the lintels of doors and windows
  std::vector<double> zs = s.altitudes;
  std::nth_element(zs.begin(), zs.begin() + static_cast<long>(zs.size() / 2), zs.end());
  const double z_e = zs[zs.size() / 2];
  StoreyCells c;
  Rasterise(z_slice, z_e - options_.body_half_height, z_e + options_.body_half_height, &c);

  std::vector<std::uint8_t> not_interior(n);
  for (std::size_t k = 0; k < n; ++k) not_interior[k] = c.blocked_slice[k] || !c.roofed[k];
  int rooms = 0;
  const std::vector<int> label =
      SegmentRooms(not_interior, nx_, ny_, std::pow(options_.doorway_half_width / res, 2),
                   static_cast<std::size_t>(std::ceil(options_.min_room_m2 / cell_m2)), &rooms);

  // The centre's cells: clearance from everything in the band, under a roof; the flood
  // starts at the first place on the storey that is one.
  const std::vector<float> d2 = SquaredDistance(c.blocked, nx_, ny_);
  const double clear_d2 = std::pow(options_.clearance / res, 2);
  std::vector<std::uint8_t> centre_ok(n), open_cell(n);
  for (std::size_t k = 0; k < n; ++k) {
    open_cell[k] = c.roofed[k] && !c.blocked[k];
    centre_ok[k] = open_cell[k] && d2[k] >= clear_d2;
  }
  std::size_t seed = n;
  for (const Eigen::Vector2d& p : s.positions) {
    const int k = CellOf(p.x(), p.y());
    if (k >= 0 && centre_ok[static_cast<std::size_t>(k)]) {
      seed = static_cast<std::size_t>(k);
      break;
    }
  }
  const std::vector<int> source = SweptFrom(seed, centre_ok, open_cell, nx_, ny_, clear_d2);

  // The room entered: the first reachable room cell the UAV was in (the seed may lie in
  // the opening it came through, which is no room's).
  int entry_room = -1;
  std::vector<RoomCoverage> cov(static_cast<std::size_t>(rooms));
  for (const Eigen::Vector2d& p : s.positions) {
    const int k = CellOf(p.x(), p.y());
    if (k < 0 || source[static_cast<std::size_t>(k)] < 0 || label[static_cast<std::size_t>(k)] < 0) continue;
    if (entry_room < 0) entry_room = label[static_cast<std::size_t>(k)];
    cov[static_cast<std::size_t>(label[static_cast<std::size_t>(k)])].visited = true;
  }
  std::vector<long> reach(static_cast<std::size_t>(rooms), 0), seen(static_cast<std::size_t>(rooms), 0);
  for (std::size_t k = 0; k < n; ++k) {
    if (source[k] < 0 || label[k] < 0) continue;
    const std::size_t r = static_cast<std::size_t>(label[k]);
    ++reach[r];
    seen[r] += s.seen[k];
    cov[r].centre += Eigen::Vector2d(CellX(k), CellY(k));
  }
  int room_index = 0;
  for (std::size_t r = 0; r < cov.size(); ++r) {
    const double area = static_cast<double>(reach[r]) * cell_m2;
    if (area < options_.min_room_m2) continue;  // a corner of a room seen only through a doorway
    RoomCoverage& rc = cov[r];
    rc.storey = index;
    rc.room = room_index++;
    rc.centre /= static_cast<double>(reach[r]);
    rc.ceiling_z = s.ceiling_z;
    rc.altitude = z_e;
    rc.reachable_m2 = area;
    rc.explored_m2 = static_cast<double>(seen[r]) * cell_m2;
    rc.fraction = static_cast<double>(seen[r]) / static_cast<double>(reach[r]);
    rc.entry = entry_room == static_cast<int>(r);
    out->rooms.push_back(rc);
    out->reachable_m2 += rc.reachable_m2;
    out->explored_m2 += rc.explored_m2;
  }
}

const ExploredSummary& ExploredArea::Summary() const {
  if (summarised_scans_ == scans_) return summary_;
  summary_ = ExploredSummary{};
  summary_.scans = scans_;
  for (std::size_t i = 0; i < storeys_.size(); ++i) Evaluate(storeys_[i], static_cast<int>(i), &summary_);
  double sum = 0;
  for (const RoomCoverage& r : summary_.rooms) sum += r.fraction;
  summary_.mean_fraction =
      summary_.rooms.empty() ? std::numeric_limits<double>::quiet_NaN() : sum / static_cast<double>(summary_.rooms.size());
  summarised_scans_ = scans_;
  return summary_;
}

Json ToJson(const ExploredSummary& s) {
  Json rooms = Json::array();
  for (const RoomCoverage& r : s.rooms)
    rooms.push_back({{"storey", r.storey},
                     {"room", r.room},
                     {"x", Rounded(r.centre.x())},
                     {"y", Rounded(r.centre.y())},
                     {"ceiling_z_m", Rounded(r.ceiling_z)},
                     {"altitude_m", Rounded(r.altitude)},
                     {"entry", r.entry},
                     {"visited", r.visited},
                     {"reachable_m2", Rounded(r.reachable_m2)},
                     {"explored_m2", Rounded(r.explored_m2)},
                     {"fraction", Rounded(r.fraction)}});
  return {{"rooms", rooms},
          {"mean_fraction", Rounded(s.mean_fraction)},
          {"reachable_m2", Rounded(s.reachable_m2)},
          {"explored_m2", Rounded(s.explored_m2)},
          {"scans", s.scans}};
}

}  // namespace uavm::programs
