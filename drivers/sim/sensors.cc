// sensors.cc — Ray-cast sensor models.
#include "drivers/sim/sensors.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace uavm::sim {

namespace {

// Standard normal quantiles at (i + 0.5) / 4096: a table lookup per draw. The inverse
// CDF is Acklam's rational approximation (relative error < 1.2e-9).
double InverseNormal(double p) {
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01,  -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double lo = 0.02425;
  if (p < lo) {
    const double q = std::sqrt(-2 * std::log(p));
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  if (p > 1 - lo) return -InverseNormal(1 - p);
  const double q = p - 0.5, r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
}

struct NormalTable {
  std::array<double, 4096> q;
  NormalTable() {
    for (int i = 0; i < 4096; ++i) q[i] = InverseNormal((i + 0.5) / 4096.0);
  }
};
const NormalTable& Table() {
  static const NormalTable t;
  return t;
}

}  // namespace

FastNoise::FastNoise(std::mt19937_64* seed_source) : table_(Table().q.data()) {
  s_[0] = (*seed_source)() | 1ULL;
  s_[1] = (*seed_source)();
}

std::uint64_t FastNoise::Next() {  // xorshift128+
  std::uint64_t a = s_[0];
  const std::uint64_t b = s_[1];
  s_[0] = b;
  a ^= a << 23;
  s_[1] = a ^ b ^ (a >> 17) ^ (b >> 26);
  return s_[1] + b;
}

double FastNoise::Normal() { return table_[Next() >> 52]; }
double FastNoise::Uniform() { return (Next() >> 11) * (1.0 / 9007199254740992.0); }

const char* ToString(LidarMode m) { return m == LidarMode::kSensitivity ? "sensitivity" : "stability"; }

Eigen::Matrix3d BodyRotation(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

namespace {
// atan2 to within 1e-5 rad: only used to bin boxes by bearing, with a beam of margin
// (0.0059 rad) either side, where libm's exact atan2 was 6 % of a whole mission.
double BinningAtan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  if (ax == 0.0 && ay == 0.0) return 0.0;
  const double z = std::min(ax, ay) / std::max(ax, ay), z2 = z * z;
  double a = z * (0.9998660 + z2 * (-0.3302995 + z2 * (0.1801410 + z2 * (-0.0851330 + z2 * 0.0208351))));
  if (ay > ax) a = 0.5 * kPi - a;
  if (x < 0.0) a = kPi - a;
  return y < 0.0 ? -a : a;
}
}  // namespace

LaserScan RenderLidar(const Scene& scene, const Eigen::Vector3d& position, const Eigen::Matrix3d& body_to_world,
                      LidarMode mode, const LidarConfig& cfg, std::mt19937_64* rng) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const bool indoor = mode == LidarMode::kSensitivity;
  const double res = indoor ? cfg.resolution_sensitivity : cfg.resolution_stability;
  const int n = static_cast<int>(std::lround(kTwoPi / res));
  LaserScan scan;
  scan.angle_min = 0.0;  // the array starts at the back (sensor convention)
  scan.angle_increment = kTwoPi / n;
  scan.range_min = cfg.range_min;
  scan.range_max = indoor ? cfg.range_white_sensitivity : cfg.range_white_stability;
  scan.ranges.assign(n, kInf);
  const double max_range = scan.range_max;
  const double smoke_k = indoor ? cfg.smoke_k_sensitivity : cfg.smoke_k_stability;
  FastNoise noise(rng);
  const Eigen::Vector3d origin = position + body_to_world * cfg.offset;
  const Eigen::Vector3d ex = body_to_world.col(0), ey = body_to_world.col(1);
  // All beams lie in the scan plane: only boxes that cross it can be hit, and each only
  // by the beams within the arc of bearings its corners span. Bin the boxes by arc (bins
  // of kBin beams), so that each beam tests a handful of boxes instead of walking the BVH.
  constexpr int kBin = 16;
  const int bins = (n + kBin - 1) / kBin;
  const Eigen::Vector3d ez = body_to_world.col(2);
  std::vector<std::vector<int>> binned(bins);
  const BoxBvh& bvh = scene.bvh();
  Eigen::Vector3d corners[8];
  for (int b = 0; b < bvh.size(); ++b) {
    bvh.BoxCorners(b, corners);
    double wmin = 1e300, wmax = -1e300;
    double bearing[8];
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d p = corners[k] - origin;
      const double w = ez.dot(p);
      wmin = std::min(wmin, w);
      wmax = std::max(wmax, w);
      // Sensor bearing: body bearing minus pi (beam 0 points back).
      bearing[k] = WrapAngle(BinningAtan2(ey.dot(p), ex.dot(p)) - kPi);
    }
    if (wmin > 0.0 || wmax < 0.0) continue;  // entirely above or below the scan plane
    // The arc covering the corner bearings: the complement of their largest gap.
    std::sort(bearing, bearing + 8);
    double gap = bearing[0] + kTwoPi - bearing[7];
    int start = 0;  // arc starts at bearing[start]
    for (int k = 1; k < 8; ++k) {
      if (bearing[k] - bearing[k - 1] > gap) {
        gap = bearing[k] - bearing[k - 1];
        start = k;
      }
    }
    // Seen from outside its projection, a box spans less than half a turn (the largest
    // gap exceeds pi); otherwise the sensor is within its projection: all bearings.
    const bool full = gap <= kPi;
    const double a0 = bearing[start], span = full ? kTwoPi : kTwoPi - gap;
    auto beam_of = [&](double a) {
      double rel = a - scan.angle_min;  // a is wrapped, so one turn either way suffices
      if (rel < 0.0) rel += kTwoPi;
      if (rel >= kTwoPi) rel -= kTwoPi;
      return static_cast<int>(rel / scan.angle_increment);
    };
    const int i0 = beam_of(a0) - 1;
    const int count = std::min(n + 2, static_cast<int>(span / scan.angle_increment) + 3);
    for (int bin = -1, k = 0; k < count; ++k) {
      const int beam = ((i0 + k) % n + n) % n;
      const int this_bin = beam / kBin;
      if (this_bin == bin) continue;
      bin = this_bin;
      if (binned[bin].empty() || binned[bin].back() != b) binned[bin].push_back(b);
    }
  }
  // Bearings by a rotation recurrence, re-anchored every 64 beams (one sincos per 64).
  const double ci = std::cos(scan.angle_increment), si = std::sin(scan.angle_increment);
  double cb = 1.0, sb = 0.0;
  for (int i = 0; i < n; ++i) {
    // Sensor bearing 0 is the UAV's back: body bearing = sensor bearing + pi.
    if ((i & 63) == 0) {
      const double b = scan.angle_min + i * scan.angle_increment + kPi;
      cb = std::cos(b);
      sb = std::sin(b);
    } else {
      const double c_next = cb * ci - sb * si;
      sb = sb * ci + cb * si;
      cb = c_next;
    }
    const Eigen::Vector3d dir = cb * ex + sb * ey;
    SceneHit hit;
    // Draw the noise for every beam, hit or not, so that one beam's outcome does not
    // shift the random stream of the others.
    const double e = cfg.noise_sigma * noise.Normal(), u = noise.Uniform();
    const std::vector<int>& candidates = binned[i / kBin];
    if (!scene.CastAmong(origin, dir, max_range, candidates.data(), static_cast<int>(candidates.size()), &hit))
      continue;
    if (hit.surface == Surface::kBlack && !indoor) continue;       // absorbed in outdoor mode
    if (hit.surface != Surface::kWhite && (!indoor || hit.range > cfg.range_dark_sensitivity)) continue;
    if (indoor && scene.Sunlit(origin, dir, hit)) continue;        // blinded by direct sunlight
    if (!scene.compiled().smoke.empty()) {
      const SmokeAlongRay s = scene.Smoke(origin, dir, hit.range);
      if (s.optical_depth > 0.0 && u > std::exp(-smoke_k * s.optical_depth)) continue;
    }
    const double r = hit.range + e;
    if (r < cfg.range_min) continue;
    scan.ranges[i] = r;
  }
  return scan;
}

namespace {

// Turns the exact depth of the ray through pixel (x, y) into what the camera reports:
// smoke scattering, the range limits, stereo noise. `depth` is +inf without a hit.
// Every pixel draws the same random numbers, hit or not, so frames stay reproducible.
float FinishPixel(const Scene& scene, const CameraPose& pose, const DepthCameraConfig& cfg, const Eigen::Vector3d& ray_opt,
                  double depth, bool smoky, FastNoise& noise) {
  const double e = noise.Normal(), u = noise.Uniform();
  if (smoky) {
    // Stereo matching locks onto the smoke where the ray first scatters: a free path
    // drawn from the smoke's extinction. Dense smoke so returns a false surface just
    // inside the smoke front (thesis 6.3: the window looks filled); thin smoke scatters
    // few rays, spread deeper.
    const double len = ray_opt.norm();
    const Eigen::Vector3d dir = pose.rotation * (ray_opt / len);
    const double range = std::min(depth, cfg.range_max) * len;
    const SmokeAlongRay s = scene.Smoke(pose.position, dir, range);
    if (s.first_density > 0.0) {
      const double free_path = -std::log(std::max(u, 1e-300)) / (cfg.smoke_k * s.first_density);
      const double at = s.first_entry + free_path;
      if (at < s.first_exit && at < range) depth = at / len;
    }
  }
  if (!(depth >= cfg.range_min && depth <= cfg.range_max)) return 0.0f;
  return static_cast<float>(depth + e * cfg.noise_k * depth * depth);
}

}  // namespace

DepthImage RenderDepthRaycast(const Scene& scene, const CameraPose& pose, const CameraIntrinsics& k,
                              const DepthCameraConfig& cfg, std::mt19937_64* rng) {
  DepthImage img;
  img.width = cfg.width;
  img.height = cfg.height;
  img.depth.assign(static_cast<std::size_t>(cfg.width) * cfg.height, 0.0f);
  FastNoise noise(rng);
  const bool smoky = !scene.compiled().smoke.empty();
  for (int y = 0; y < cfg.height; ++y) {
    for (int x = 0; x < cfg.width; ++x) {
      const Eigen::Vector3d ray_opt((x - k.cx) / k.fx, (y - k.cy) / k.fy, 1.0);
      const double len = ray_opt.norm();
      const Eigen::Vector3d dir = pose.rotation * (ray_opt / len);
      SceneHit hit;
      double depth = std::numeric_limits<double>::infinity();
      if (scene.Cast(pose.position, dir, cfg.range_max * len, &hit)) depth = hit.range / len;
      img.depth[static_cast<std::size_t>(y) * cfg.width + x] =
          FinishPixel(scene, pose, cfg, ray_opt, depth, smoky, noise);
    }
  }
  return img;
}

DepthImage RenderDepth(const Scene& scene, const CameraPose& pose, const CameraIntrinsics& k,
                       const DepthCameraConfig& cfg, std::mt19937_64* rng) {
  std::vector<double> zbuf;
  DepthImage img;
  RenderDepthInto(scene, pose, k, cfg, rng, &zbuf, &img);
  return img;
}

void RenderDepthInto(const Scene& scene, const CameraPose& pose, const CameraIntrinsics& k,
                     const DepthCameraConfig& cfg, std::mt19937_64* rng, std::vector<double>* zbuf_storage,
                     DepthImage* out) {
  const int w = cfg.width, h = cfg.height;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr double kNear = 0.01;  // [m] clip plane, below the camera's minimum range
  std::vector<double>& zbuf = *zbuf_storage;
  zbuf.assign(static_cast<std::size_t>(w) * h + w + h, kInf);
  double* rx = zbuf.data() + static_cast<std::size_t>(w) * h;  // ray tables share the buffer
  double* ry = rx + w;
  for (int x = 0; x < w; ++x) rx[x] = (x - k.cx) / k.fx;
  for (int y = 0; y < h; ++y) ry[y] = (y - k.cy) / k.fy;
  const Eigen::Matrix3d r_cw = pose.rotation.transpose();  // world -> optical
  const Eigen::Vector3d cam = pose.position;
  const World& world = scene.world();
  // The ground plane, analytically per pixel.
  if (world.ground) {
    const Eigen::Vector3d up_c = r_cw * Eigen::Vector3d::UnitZ();
    const double height = world.ground_z - cam.z();  // negative above the ground
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const double dz = up_c.x() * rx[x] + up_c.y() * ry[y] + up_c.z();  // world z of the ray
        if (dz < -1e-12 && height < 0.0) zbuf[static_cast<std::size_t>(y) * w + x] = height / dz;
      }
  }
  // Every face of every box in reach, front-facing, clipped to z > kNear, filled.
  const double reach = cfg.range_max * std::sqrt(1.0 + std::pow(0.5 * w / k.fx, 2) + std::pow(0.5 * h / k.fy, 2));
  for (const Box& b : scene.compiled().solids) {
    const double c = std::cos(b.yaw), sn = std::sin(b.yaw);
    const Eigen::Vector3d ax(c, sn, 0.0), ay(-sn, c, 0.0), az(0.0, 0.0, 1.0);
    const Eigen::Vector3d half = 0.5 * b.size;
    if ((b.center - cam).norm() - half.norm() > reach) continue;
    for (int f = 0; f < 6; ++f) {
      const int axis = f / 2;
      const double sign = (f % 2) ? 1.0 : -1.0;
      const Eigen::Vector3d& a0 = axis == 0 ? ax : axis == 1 ? ay : az;
      const Eigen::Vector3d& a1 = axis == 0 ? ay : axis == 1 ? az : ax;
      const Eigen::Vector3d& a2 = axis == 0 ? az : axis == 1 ? ax : ay;
      const double h0 = half[axis], h1 = half[(axis + 1) % 3], h2 = half[(axis + 2) % 3];
      const Eigen::Vector3d normal = sign * a0;
      const Eigen::Vector3d fc = b.center + sign * h0 * a0;
      if (normal.dot(fc - cam) >= 0.0) continue;  // facing away
      Eigen::Vector3d quad[4] = {fc + h1 * a1 + h2 * a2, fc - h1 * a1 + h2 * a2, fc - h1 * a1 - h2 * a2,
                                 fc + h1 * a1 - h2 * a2};
      // To the optical frame, then clip against z = kNear (Sutherland-Hodgman, one plane).
      Eigen::Vector3d in[4], poly[8];
      for (int i = 0; i < 4; ++i) in[i] = r_cw * (quad[i] - cam);
      int np = 0;
      for (int i = 0; i < 4; ++i) {
        const Eigen::Vector3d& p = in[i];
        const Eigen::Vector3d& q = in[(i + 1) % 4];
        const bool pin = p.z() >= kNear, qin = q.z() >= kNear;
        if (pin) poly[np++] = p;
        if (pin != qin) poly[np++] = p + (q - p) * ((kNear - p.z()) / (q.z() - p.z()));
      }
      if (np < 3) continue;
      // Pixel-space polygon and its bounding box.
      double px[8], py[8];
      double x_lo = kInf, x_hi = -kInf, y_lo = kInf, y_hi = -kInf;
      for (int i = 0; i < np; ++i) {
        px[i] = k.fx * poly[i].x() / poly[i].z() + k.cx;
        py[i] = k.fy * poly[i].y() / poly[i].z() + k.cy;
        x_lo = std::min(x_lo, px[i]);
        x_hi = std::max(x_hi, px[i]);
        y_lo = std::min(y_lo, py[i]);
        y_hi = std::max(y_hi, py[i]);
      }
      const int x0 = std::max(0, static_cast<int>(std::ceil(x_lo))), x1 = std::min(w - 1, static_cast<int>(std::floor(x_hi)));
      const int y0 = std::max(0, static_cast<int>(std::ceil(y_lo))), y1 = std::min(h - 1, static_cast<int>(std::floor(y_hi)));
      if (x0 > x1 || y0 > y1) continue;
      // Convex polygon: each row it covers is one span between its edges' crossings.
      const Eigen::Vector3d n_c = r_cw * normal;
      const double d_c = n_c.dot(in[0]);
      for (int y = y0; y <= y1; ++y) {
        double span_lo = kInf, span_hi = -kInf;
        for (int i = 0; i < np; ++i) {
          const int j = (i + 1) % np;
          const double ya = py[i], yb = py[j];
          if ((y < ya && y < yb) || (y > ya && y > yb)) continue;
          if (std::abs(yb - ya) < 1e-12) {
            span_lo = std::min({span_lo, px[i], px[j]});
            span_hi = std::max({span_hi, px[i], px[j]});
            continue;
          }
          const double xc = px[i] + (px[j] - px[i]) * ((y - ya) / (yb - ya));
          span_lo = std::min(span_lo, xc);
          span_hi = std::max(span_hi, xc);
        }
        const int xa = std::max(x0, static_cast<int>(std::ceil(span_lo - 1e-9)));
        const int xb = std::min(x1, static_cast<int>(std::floor(span_hi + 1e-9)));
        const double row_term = n_c.y() * ry[y] + n_c.z();
        double* zrow = &zbuf[static_cast<std::size_t>(y) * w];
        for (int x = xa; x <= xb; ++x) {
          const double denom = n_c.x() * rx[x] + row_term;
          if (denom >= -1e-12) continue;
          const double depth = d_c / denom;
          if (depth > 0.0 && depth < zrow[x]) zrow[x] = depth;
        }
      }
    }
  }
  // Smoke is looked up only in the image rectangles its volumes project to (all of the
  // image for a volume reaching behind the camera).
  // A volume no ray can reach within the camera's range is skipped first: a smoke-filled
  // floor above the one the UAV is in has corners behind the camera, which would
  // otherwise send every pixel through the smoke test.
  int sx0 = w, sx1 = -1, sy0 = h, sy1 = -1;
  const double corner_len = Eigen::Vector3d(std::max(k.cx, w - k.cx) / k.fx, std::max(k.cy, h - k.cy) / k.fy, 1.0).norm();
  const double smoke_reach = cfg.range_max * corner_len;
  // A point the camera sees lies at optical depth z <= range_max along a ray (x, y, 1):
  // its height above the camera is z times the ray's (unnormalised) vertical component,
  // which over the image is largest and smallest at corners.
  double up_max = -1e300, up_min = 1e300;
  for (int corner = 0; corner < 4; ++corner) {
    const Eigen::Vector3d ray((corner & 1 ? w - k.cx : -k.cx) / k.fx, (corner & 2 ? h - k.cy : -k.cy) / k.fy, 1.0);
    const double up = pose.rotation.row(2).dot(ray);
    up_max = std::max(up_max, up);
    up_min = std::min(up_min, up);
  }
  for (const SmokeVolume& v : scene.compiled().smoke) {
    const double c = std::cos(v.box.yaw), sn = std::sin(v.box.yaw);
    const Eigen::Vector3d half = 0.5 * v.box.size;
    const Eigen::Vector3d d0 = cam - v.box.center;
    const Eigen::Vector3d local(c * d0.x() + sn * d0.y(), -sn * d0.x() + c * d0.y(), d0.z());
    if ((local.cwiseAbs() - half).cwiseMax(0.0).norm() > smoke_reach) continue;
    const double below = -half.z() - local.z(), above = local.z() - half.z();  // > 0: outside in z
    if (below > 0 && below > cfg.range_max * up_max) continue;
    if (above > 0 && above > -cfg.range_max * up_min) continue;
    bool behind = false;
    for (int corner = 0; corner < 8 && !behind; ++corner) {
      const Eigen::Vector3d l((corner & 1 ? 1 : -1) * half.x(), (corner & 2 ? 1 : -1) * half.y(),
                              (corner & 4 ? 1 : -1) * half.z());
      const Eigen::Vector3d p = v.box.center + Eigen::Vector3d(c * l.x() - sn * l.y(), sn * l.x() + c * l.y(), l.z());
      const Eigen::Vector3d q = r_cw * (p - cam);
      if (q.z() < kNear) {
        behind = true;
        break;
      }
      const double u = k.fx * q.x() / q.z() + k.cx, vv = k.fy * q.y() / q.z() + k.cy;
      sx0 = std::min(sx0, static_cast<int>(std::floor(u)));
      sx1 = std::max(sx1, static_cast<int>(std::ceil(u)));
      sy0 = std::min(sy0, static_cast<int>(std::floor(vv)));
      sy1 = std::max(sy1, static_cast<int>(std::ceil(vv)));
    }
    if (behind) {
      sx0 = sy0 = 0;
      sx1 = w - 1;
      sy1 = h - 1;
    }
  }
  DepthImage& img = *out;
  img.width = w;
  img.height = h;
  img.depth.resize(static_cast<std::size_t>(w) * h);
  FastNoise noise(rng);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      const bool smoky = x >= sx0 && x <= sx1 && y >= sy0 && y <= sy1;
      img.depth[i] = FinishPixel(scene, pose, cfg, Eigen::Vector3d(rx[x], ry[y], 1.0), zbuf[i], smoky, noise);
    }
}

double RenderRangefinder(const Scene& scene, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                         const RangefinderConfig& cfg, std::mt19937_64* rng) {
  FastNoise noise(rng);
  const double e = cfg.noise_sigma * noise.Normal();
  SceneHit hit;
  if (!scene.Cast(origin, dir, cfg.range_max, &hit)) return std::numeric_limits<double>::quiet_NaN();
  const double r = hit.range + e;
  if (r < cfg.range_min) return std::numeric_limits<double>::quiet_NaN();
  return r;
}

}  // namespace uavm::sim
