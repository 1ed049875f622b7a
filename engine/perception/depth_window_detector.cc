// depth_window_detector.cc — Surface labelling, enclosed-hole search and rectangle fit.
#include "engine/perception/depth_window_detector.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace uavm {

const char* ToString(DepthRejection r) {
  switch (r) {
    case DepthRejection::kNone: return "none";
    case DepthRejection::kEmpty: return "image width or height <= 0";
    case DepthRejection::kSizeMismatch: return "depth array size != width * height";
    case DepthRejection::kTooLarge: return "image larger than 4096 x 4096";
    case DepthRejection::kBadIntrinsics: return "intrinsics must be finite with fx, fy > 0";
    case DepthRejection::kBadPose: return "camera pose must be finite";
  }
  return "unknown";
}

CameraIntrinsics CameraIntrinsics::FromFov(int width, int height, double hfov_rad) {
  CameraIntrinsics k;
  k.fx = k.fy = 0.5 * width / std::tan(0.5 * hfov_rad);
  k.cx = 0.5 * (width - 1);
  k.cy = 0.5 * (height - 1);
  return k;
}

CameraPose CameraPose::FromUav(const Pose& uav, const Eigen::Vector3d& offset) {
  const Eigen::Matrix3d r_world_body =
      (Eigen::AngleAxisd(uav.yaw, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(uav.pitch, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(uav.roll, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  Eigen::Matrix3d r_body_optical;  // columns: optical x, y, z in the body frame
  r_body_optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  CameraPose p;
  p.rotation = r_world_body * r_body_optical;
  p.position = uav.position + r_world_body * offset;
  return p;
}

DepthWindowDetector::DepthWindowDetector(const DepthDetectorParams& params) : params_(params) {
  queue_.reserve(160 * 90);
  region_pixels_.reserve(160 * 90);
  regions_.reserve(256);
  frame_points_.reserve(4096);
}

void DepthWindowDetector::Downsample(const DepthImage& image, const CameraIntrinsics& k) {
  const int f = std::max(1, image.width / std::max(1, params_.working_width));
  w_ = image.width / f;
  h_ = image.height / f;
  fx_ = k.fx / f;
  fy_ = k.fy / f;
  cx_ = (k.cx + 0.5) / f - 0.5;
  cy_ = (k.cy + 0.5) / f - 0.5;
  d_.assign(static_cast<std::size_t>(w_) * h_, 0.0f);
  ray_x_.resize(w_);
  ray_y_.resize(h_);
  for (int x = 0; x < w_; ++x) ray_x_[x] = (x - cx_) / fx_;
  for (int y = 0; y < h_; ++y) ray_y_[y] = (y - cy_) / fy_;
  // (An image wider than the working width but fewer rows high than the block size has
  // no row at working resolution: w_ > 0, h_ = 0. Looking at col_[w_ - 1] then read an
  // empty vector, a crash on the first such frame: uavm_fuzz_depth_detector.)
  if (static_cast<int>(col_.size()) != w_ * h_ || (w_ > 0 && h_ > 0 && col_[w_ - 1] != w_ - 1)) {
    col_.resize(static_cast<std::size_t>(w_) * h_);
    row_.resize(col_.size());
    for (int y = 0; y < h_; ++y)
      for (int x = 0; x < w_; ++x) {
        col_[y * w_ + x] = x;
        row_[y * w_ + x] = y;
      }
  }
  const float lo = static_cast<float>(params_.min_depth), hi = static_cast<float>(params_.max_depth);
  for (int y = 0; y < h_; ++y) {
    for (int x = 0; x < w_; ++x) {
      // Nearest valid return of the block: a surface pixel wins over a hole pixel, so
      // downsampling can shrink a hole but never enlarge it.
      float best = std::numeric_limits<float>::infinity();
      for (int by = 0; by < f; ++by) {
        const float* row = &image.depth[static_cast<std::size_t>(y * f + by) * image.width + x * f];
        for (int bx = 0; bx < f; ++bx) {
          const float v = row[bx];
          if (v >= lo && v <= hi && v < best) best = v;  // NaN fails every comparison
        }
      }
      d_[static_cast<std::size_t>(y) * w_ + x] = std::isfinite(best) ? best : 0.0f;
    }
  }
}

void DepthWindowDetector::LabelSurfaces() {
  // Two-pass connected components (union-find on a raster scan): each pixel is compared
  // with its left and upper neighbours only, which is branch- and cache-friendly where a
  // flood fill is not. The continuity test is symmetric, so the components are those of
  // 4-connectivity.
  const int n = w_ * h_;
  label_.assign(n, -1);
  parent_.clear();
  const float abs_t = static_cast<float>(params_.continuity_abs);
  const float rel_t = static_cast<float>(params_.continuity_rel);
  auto continuous = [&](float a, float b) { return std::abs(a - b) < abs_t + rel_t * std::min(a, b); };
  auto find = [&](int x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  };
  for (int y = 0; y < h_; ++y) {
    const int row = y * w_;
    for (int x = 0; x < w_; ++x) {
      const int p = row + x;
      const float dp = d_[p];
      if (dp <= 0.0f) continue;
      int l = -1;
      if (x > 0 && label_[p - 1] >= 0 && continuous(dp, d_[p - 1])) l = label_[p - 1];
      if (y > 0 && label_[p - w_] >= 0 && continuous(dp, d_[p - w_])) {
        const int up = label_[p - w_];
        if (l < 0) {
          l = up;
        } else {
          const int ra = find(l), rb = find(up);
          if (ra != rb) parent_[std::max(ra, rb)] = std::min(ra, rb);
        }
      }
      if (l < 0) {
        l = static_cast<int>(parent_.size());
        parent_.push_back(l);
      }
      label_[p] = l;
    }
  }
  // Second pass: compact labels, sizes, boxes, and the sums for a plane fit per
  // surface, accumulated locally along runs of one label (accumulating into memory
  // pixel by pixel stalls on store forwarding).
  compact_.assign(parent_.size(), -1);
  surface_size_.clear();
  surface_box_.clear();
  sums_.clear();
  for (int y = 0; y < h_; ++y) {
    const int row = y * w_;
    int run_label = -1, run_x0 = 0, run_x1 = 0;
    PlaneSums run;
    auto flush = [&] {
      if (run_label < 0) return;
      PlaneSums& t = sums_[run_label];
      t.s += run.s;
      t.ss += run.ss;
      t.count += run.count;
      surface_size_[run_label] += run.count;
      Box& b = surface_box_[run_label];
      b.min_x = std::min(b.min_x, run_x0);
      b.max_x = std::max(b.max_x, run_x1);
      b.min_y = std::min(b.min_y, y);
      b.max_y = std::max(b.max_y, y);
      run = PlaneSums();
      run_label = -1;
    };
    for (int x = 0; x < w_; ++x) {
      const int p = row + x;
      if (label_[p] < 0) {
        flush();
        continue;
      }
      const int root = find(label_[p]);
      int& c = compact_[root];
      if (c < 0) {
        c = static_cast<int>(surface_size_.size());
        surface_size_.push_back(0);
        surface_box_.push_back({x, x, y, y});
        sums_.push_back(PlaneSums());
      }
      const int l = c;
      label_[p] = l;
      if (l != run_label) {
        flush();
        run_label = l;
        run_x0 = x;
      }
      run_x1 = x;
      const Eigen::Vector3d q = static_cast<double>(d_[p]) * Ray(x, y);
      run.s += q;
      run.ss.noalias() += q * q.transpose();
      ++run.count;
    }
    flush();
  }
  MergeCoplanarSurfaces();
}

// Close to a window the wall beside it can fall apart into pieces the image does not
// connect (the two jambs, with the lintel and sill out of view). Pieces of one plane
// are one wall: merge planar surfaces whose planes agree.
void DepthWindowDetector::MergeCoplanarSurfaces() {
  const int m = static_cast<int>(surface_size_.size());
  using Plane = SurfacePlane;
  planes_.assign(m, {});
  const int min_px = std::max(4, params_.min_surface_pixels / 4);
  for (int l = 0; l < m; ++l) {
    if (sums_[l].count < min_px) continue;
    const Eigen::Vector3d mean = sums_[l].s / sums_[l].count;
    const Eigen::Matrix3d cov = sums_[l].ss / sums_[l].count - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    planes_[l].mean = mean;
    planes_[l].normal = es.eigenvectors().col(0);
    planes_[l].planar = std::sqrt(std::max(0.0, es.eigenvalues()(0))) <
                        params_.max_plane_rms + params_.max_plane_rms_quadratic * mean.z() * mean.z();
  }
  parent_.resize(m);
  for (int l = 0; l < m; ++l) parent_[l] = l;
  auto find = [&](int x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  };
  // Grazing surfaces (the ground near the horizon) break into many tiny pieces; only
  // the planar ones take part in the pairwise test.
  planar_.clear();
  for (int l = 0; l < m; ++l)
    if (planes_[l].planar) planar_.push_back(l);
  bool merged = false;
  for (std::size_t ia = 0; ia < planar_.size(); ++ia) {
    const int a = planar_[ia];
    for (std::size_t ib = ia + 1; ib < planar_.size(); ++ib) {
      const int b = planar_[ib];
      const Plane& pa = planes_[a];
      const Plane& pb = planes_[b];
      const bool parallel = std::abs(pa.normal.dot(pb.normal)) > std::cos(0.1);
      const Eigen::Vector3d d = pb.mean - pa.mean;
      if (parallel && std::abs(pa.normal.dot(d)) < params_.coplanar_tol &&
          std::abs(pb.normal.dot(d)) < params_.coplanar_tol) {
        const int ra = find(a), rb = find(b);
        if (ra != rb) {
          parent_[rb] = ra;
          merged = true;
        }
      }
    }
  }
  if (!merged) return;
  for (int l = 0; l < m; ++l) {
    const int r = find(l);
    if (r == l) continue;
    surface_size_[r] += surface_size_[l];
    surface_size_[l] = 0;
    Box& br = surface_box_[r];
    const Box& bl = surface_box_[l];
    br.min_x = std::min(br.min_x, bl.min_x);
    br.max_x = std::max(br.max_x, bl.max_x);
    br.min_y = std::min(br.min_y, bl.min_y);
    br.max_y = std::max(br.max_y, bl.max_y);
  }
  for (int p = 0, n = w_ * h_; p < n; ++p)
    if (label_[p] >= 0) label_[p] = find(label_[p]);
}

bool DepthWindowDetector::Detect(const DepthImage& image, const CameraIntrinsics& k,
                                 const CameraPose& pose, std::vector<DepthWindowDetection>* out) {
  out->clear();
  ++stats_.frames;
  DepthRejection rej = DepthRejection::kNone;
  if (image.width <= 0 || image.height <= 0) {
    rej = DepthRejection::kEmpty;
  } else if (image.width > 4096 || image.height > 4096) {
    rej = DepthRejection::kTooLarge;
  } else if (image.depth.size() != static_cast<std::size_t>(image.width) * image.height) {
    rej = DepthRejection::kSizeMismatch;
  } else if (!std::isfinite(k.fx) || !std::isfinite(k.fy) || !std::isfinite(k.cx) ||
             !std::isfinite(k.cy) || k.fx <= 0.0 || k.fy <= 0.0) {
    rej = DepthRejection::kBadIntrinsics;
  } else if (!pose.rotation.allFinite() || !pose.position.allFinite()) {
    rej = DepthRejection::kBadPose;
  }
  if (rej != DepthRejection::kNone) {
    ++stats_.frames_rejected;
    stats_.last_rejection = rej;
    return false;
  }
  pose_ = pose;
  Downsample(image, k);
  LabelSurfaces();
  mark_.assign(static_cast<std::size_t>(w_) * h_, 0);
  stamp_ = 0;
  for (int s = 0; s < static_cast<int>(surface_size_.size()); ++s) {
    if (surface_size_[s] < params_.min_surface_pixels) continue;
    FindHoles(s, out);
    if (static_cast<int>(out->size()) >= params_.max_detections) break;
  }
  return true;
}

void DepthWindowDetector::FindHoles(int surface, std::vector<DepthWindowDetection>* out) {
  const Box& b = surface_box_[surface];
  regions_.clear();
  region_pixels_.clear();
  // Region stamps are unique across the frame: a pixel stamped above `base` belongs to a
  // region of this surface already; one claimed by an earlier surface is claimed again.
  const int base = stamp_;
  for (int y = b.min_y; y <= b.max_y; ++y) {
    for (int x = b.min_x; x <= b.max_x; ++x) {
      const int start = y * w_ + x;
      if (label_[start] == surface || mark_[start] > base) continue;
      Region r;
      r.first = static_cast<int>(region_pixels_.size());
      r.min_x = r.max_x = x;
      r.min_y = r.max_y = y;
      const int stamp = ++stamp_;
      queue_.clear();
      queue_.push_back(start);
      mark_[start] = stamp;
      for (std::size_t qi = 0; qi < queue_.size(); ++qi) {
        const int p = queue_[qi];
        const int px = X(p), py = Y(p);
        region_pixels_.push_back(p);
        r.min_x = std::min(r.min_x, px);
        r.max_x = std::max(r.max_x, px);
        r.min_y = std::min(r.min_y, py);
        r.max_y = std::max(r.max_y, py);
        if (px == 0) r.border_left = true;
        if (px == w_ - 1) r.border_right = true;
        if (py == 0) r.border_top = true;
        if (py == h_ - 1) r.border_bottom = true;
        // Reaching the box edge away from the image border: not enclosed by the surface.
        if ((px == b.min_x && px > 0) || (px == b.max_x && px < w_ - 1) ||
            (py == b.min_y && py > 0) || (py == b.max_y && py < h_ - 1))
          r.enclosed = false;
        const int nbr[4] = {px > b.min_x ? p - 1 : -1, px < b.max_x ? p + 1 : -1,
                            py > b.min_y ? p - w_ : -1, py < b.max_y ? p + w_ : -1};
        for (int q : nbr) {
          if (q < 0 || label_[q] == surface || mark_[q] == stamp) continue;
          mark_[q] = stamp;
          queue_.push_back(q);
        }
      }
      r.count = static_cast<int>(region_pixels_.size()) - r.first;
      regions_.push_back(r);
    }
  }
  for (const Region& r : regions_) {
    if (!r.enclosed || r.count < params_.min_hole_pixels) continue;
    ++stats_.candidates;
    DepthWindowDetection det;
    if (Examine(surface, r, &det)) {
      out->push_back(det);
      if (static_cast<int>(out->size()) >= params_.max_detections) return;
    }
  }
}

bool DepthWindowDetector::Examine(int surface, const Region& r, DepthWindowDetection* det) {
  const int stamp = mark_[region_pixels_[r.first]];
  WallPlane wall;
  Rectangle rect;
  return FitWallPlane(surface, r, stamp, &wall) && HoleBehindWall(r, wall) && FitRectangle(r, wall, &rect) &&
         FillsRectangle(r, stamp, wall, rect) && DescribeWindow(r, wall, rect, det);
}

// 1. The wall around the hole: surface pixels within frame_ring of it, fitted by a plane
// (refitted without the outliers when a reveal or a sill leaks into the band); vertical.
bool DepthWindowDetector::FitWallPlane(int surface, const Region& r, int stamp, WallPlane* wall) {
  frame_points_.clear();
  const int ring = std::max(1, params_.frame_ring);
  const int frame_stamp = -stamp;  // negative stamps mark frame pixels of this region
  for (int i = 0; i < r.count; ++i) {
    const int p = region_pixels_[r.first + i];
    const int px = X(p), py = Y(p);
    for (int dy = -ring; dy <= ring; ++dy) {
      const int y = py + dy;
      if (y < 0 || y >= h_) continue;
      for (int dx = -ring; dx <= ring; ++dx) {
        const int x = px + dx;
        if (x < 0 || x >= w_) continue;
        const int q = y * w_ + x;
        if (label_[q] != surface || mark_[q] == frame_stamp) continue;
        mark_[q] = frame_stamp;
        frame_points_.push_back(static_cast<double>(d_[q]) * Ray(x, y));
      }
    }
  }
  if (frame_points_.size() < 10) {
    ++stats_.rejected_plane;
    return false;
  }
  auto fit = [&](Eigen::Vector3d* mean, Eigen::Vector3d* normal, double max_residual) {
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    int used = 0;
    for (const auto& p : frame_points_) {
      if (max_residual < std::numeric_limits<double>::infinity() &&
          std::abs(normal->dot(p - *mean)) > max_residual)
        continue;
      m += p;
      ++used;
    }
    if (used < 10) return std::numeric_limits<double>::infinity();
    m /= used;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : frame_points_) {
      if (max_residual < std::numeric_limits<double>::infinity() &&
          std::abs(normal->dot(p - *mean)) > max_residual)
        continue;
      cov += (p - m) * (p - m).transpose();
    }
    cov /= used;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    *mean = m;
    *normal = es.eigenvectors().col(0);
    return std::sqrt(std::max(0.0, es.eigenvalues()(0)));
  };
  Eigen::Vector3d& mean = wall->mean;
  Eigen::Vector3d& n = wall->normal;
  double rms = fit(&mean, &n, std::numeric_limits<double>::infinity());
  const double rms_max = params_.max_plane_rms + params_.max_plane_rms_quadratic * mean.z() * mean.z();
  if (rms > rms_max && std::isfinite(rms)) rms = fit(&mean, &n, std::max(2.0 * rms, 0.03));
  if (!(rms <= rms_max)) {
    ++stats_.rejected_plane;
    return false;
  }
  if (n.dot(mean) < 0.0) n = -n;  // away from the camera
  wall->offset = n.dot(mean);
  // The window's axes in the world frame (a vertical window is assumed).
  const Eigen::Matrix3d& rot = pose_.rotation;
  wall->n_w = rot * n;
  wall->p0 = rot * mean + pose_.position;
  wall->left = Eigen::Vector3d::UnitZ().cross(wall->n_w);
  if (wall->left.norm() < 0.3) {  // a floor or ceiling opening, not a window
    ++stats_.rejected_plane;
    return false;
  }
  wall->left.normalize();
  wall->up = wall->n_w.cross(wall->left).normalized();
  return true;
}

// 2. A hole, not a protrusion: its pixels lie behind the wall plane (or show nothing).
bool DepthWindowDetector::HoleBehindWall(const Region& r, const WallPlane& wall) {
  int behind = 0;
  for (int i = 0; i < r.count; ++i) {
    const int p = region_pixels_[r.first + i];
    const double d = d_[p];
    if (d <= 0.0) {
      ++behind;
      continue;
    }
    const double nr = wall.normal.dot(Ray(X(p), Y(p)));
    const double plane_depth = nr > 1e-6 ? wall.offset / nr : std::numeric_limits<double>::infinity();
    if (d > plane_depth + params_.behind_margin) ++behind;
  }
  if (behind < params_.min_behind_fraction * r.count) {
    ++stats_.rejected_not_behind;
    return false;
  }
  return true;
}

// Pixel (x, y)'s ray met with the wall plane, in the plane's (left, up) coordinates.
bool DepthWindowDetector::PlaneCoordinates(const WallPlane& wall, int x, int y, Eigen::Vector2d* ab) const {
  const Eigen::Vector3d& cam = pose_.position;
  const Eigen::Vector3d dir = pose_.rotation * Ray(x, y);
  const double denom = wall.n_w.dot(dir);
  if (denom <= 1e-9) return false;
  const double t = wall.n_w.dot(wall.p0 - cam) / denom;
  const Eigen::Vector3d q = cam + t * dir - wall.p0;
  *ab = Eigen::Vector2d(wall.left.dot(q), wall.up.dot(q));
  return true;
}

// 3. The rectangle in the wall plane: the hole's extent, grown by half a pixel on each
// side (the outermost hole pixels sit half a pixel inside the true edge on average).
bool DepthWindowDetector::FitRectangle(const Region& r, const WallPlane& wall, Rectangle* rect) {
  double a_min = std::numeric_limits<double>::infinity(), a_max = -a_min, b_min = a_min, b_max = -a_min;
  for (int i = 0; i < r.count; ++i) {
    const int p = region_pixels_[r.first + i];
    Eigen::Vector2d ab;
    if (!PlaneCoordinates(wall, X(p), Y(p), &ab)) continue;
    a_min = std::min(a_min, ab.x());
    a_max = std::max(a_max, ab.x());
    b_min = std::min(b_min, ab.y());
    b_max = std::max(b_max, ab.y());
  }
  if (!(a_max > a_min && b_max > b_min)) {
    ++stats_.rejected_size;
    return false;
  }
  const int xc = (r.min_x + r.max_x) / 2, yc = (r.min_y + r.max_y) / 2;
  // One pixel's size from a neighbour of the centre pixel: the one before it when the
  // centre is in the last column or row (a hole at the image border; found by fuzzing,
  // docs/fuzzing.md), none in an image one pixel wide or high.
  const int xn = xc + 1 < w_ ? xc + 1 : xc - 1, yn = yc + 1 < h_ ? yc + 1 : yc - 1;
  Eigen::Vector2d c0, cx1, cy1;
  double fa = 0.0, fb = 0.0;
  if (xn >= 0 && yn >= 0 && PlaneCoordinates(wall, xc, yc, &c0) && PlaneCoordinates(wall, xn, yc, &cx1) &&
      PlaneCoordinates(wall, xc, yn, &cy1)) {
    fa = (cx1 - c0).norm();
    fb = (cy1 - c0).norm();
  }
  rect->a_min = a_min - 0.5 * fa;
  rect->a_max = a_max + 0.5 * fa;
  rect->b_min = b_min - 0.5 * fb;
  rect->b_max = b_max + 0.5 * fb;
  rect->fa = fa;
  rect->fb = fb;
  return true;
}

// 4. The region must fill its rectangle.
bool DepthWindowDetector::FillsRectangle(const Region& r, int stamp, const WallPlane& wall, const Rectangle& rect) {
  int in_rect = 0, in_rect_hole = 0;
  for (int y = r.min_y; y <= r.max_y; ++y) {
    for (int x = r.min_x; x <= r.max_x; ++x) {
      Eigen::Vector2d ab;
      if (!PlaneCoordinates(wall, x, y, &ab)) continue;
      if (ab.x() < rect.a_min + rect.fa || ab.x() > rect.a_max - rect.fa || ab.y() < rect.b_min + rect.fb ||
          ab.y() > rect.b_max - rect.fb)
        continue;
      ++in_rect;
      if (mark_[y * w_ + x] == stamp) ++in_rect_hole;
    }
  }
  if (in_rect == 0 || in_rect_hole < params_.min_fill * in_rect) {
    ++stats_.rejected_fill;
    return false;
  }
  return true;
}

// 5. The detection: edges valid unless the hole touches the image border (thesis 3.1's
// incomplete windows), its size within limits and a-priori sizes, corners in the world.
bool DepthWindowDetector::DescribeWindow(const Region& r, const WallPlane& wall, const Rectangle& rect,
                                         DepthWindowDetection* det) {
  det->valid.left = !r.border_left;
  det->valid.right = !r.border_right;
  det->valid.top = !r.border_top;
  det->valid.bottom = !r.border_bottom;
  const double width = rect.a_max - rect.a_min, height = rect.b_max - rect.b_min;
  if (4 - det->valid.Count() > params_.max_invalid_edges || width < params_.min_size ||
      height < params_.min_size) {
    ++stats_.rejected_size;
    return false;
  }
  if (!params_.apriori_sizes.empty()) {
    const double tol = params_.apriori_tol;
    bool fits = false;
    for (const Eigen::Vector2d& s : params_.apriori_sizes) {
      const bool w_ok = (det->valid.left && det->valid.right) ? std::abs(width - s.x()) < tol : width < s.x() + tol;
      const bool h_ok = (det->valid.top && det->valid.bottom) ? std::abs(height - s.y()) < tol : height < s.y() + tol;
      fits = fits || (w_ok && h_ok);
    }
    if (!fits) {
      ++stats_.rejected_apriori;
      return false;
    }
  }
  auto corner = [&](double a, double b) -> Eigen::Vector3d { return wall.p0 + a * wall.left + b * wall.up; };
  det->corners[DepthWindowDetection::kTopLeft] = corner(rect.a_max, rect.b_max);
  det->corners[DepthWindowDetection::kTopRight] = corner(rect.a_min, rect.b_max);
  det->corners[DepthWindowDetection::kBottomRight] = corner(rect.a_min, rect.b_min);
  det->corners[DepthWindowDetection::kBottomLeft] = corner(rect.a_max, rect.b_min);
  det->center = corner(0.5 * (rect.a_min + rect.a_max), 0.5 * (rect.b_min + rect.b_max));
  det->normal = wall.n_w.normalized();
  det->distance = (det->center - pose_.position).norm();
  det->width = width;
  det->height = height;
  return true;
}

}  // namespace uavm
