// depth_window_detector.h — Rectangular holes in a depth image (the detector of thesis 3.1).
//
// The thesis uses an external detector and describes only its output; this is ours.
// Steps: block-downsample to the working resolution (1280x720 -> 160x90) keeping the
// nearest return per block, so holes never grow; split the image into continuous
// surfaces; every region enclosed by a surface (or by it and the image border) is a hole
// candidate. A candidate is kept when the surface around it is planar, the region lies
// behind that plane (a hole, not a protrusion), and it fills the rectangle fitted to it
// in the wall plane. Output is in the world frame, with the edges that touch the image
// border marked invalid.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "engine/common/pose.h"
#include "engine/perception/window_detections.h"

namespace uavm {

// Depth along the optical axis [m], row-major; 0, NaN or +inf mean "no data".
struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<float> depth;
};

// Pinhole intrinsics of the image as given (not of the working resolution).
struct CameraIntrinsics {
  double fx = 0.0, fy = 0.0;  // [px]
  double cx = 0.0, cy = 0.0;  // [px] principal point
  // A camera of the given size and horizontal field of view, square pixels.
  static CameraIntrinsics FromFov(int width, int height, double hfov_rad);
};

// The optical frame (z forward, x right, y down) in the world.
struct CameraPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // world <- optical
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // [m]
  // A forward-looking camera at `offset` [m] in the UAV body frame (x fwd, y left, z up).
  static CameraPose FromUav(const Pose& uav, const Eigen::Vector3d& offset = Eigen::Vector3d::Zero());
};

struct DepthDetectorParams {
  int working_width = 160;     // [px] wider images are block-downsampled by width / working_width
  double min_depth = 0.105;    // [m] RealSense D435 range
  double max_depth = 10.0;     // [m]
  double continuity_abs = 0.15;  // [m] neighbours closer than abs + rel * depth are one surface
  double continuity_rel = 0.04;  // [-]
  int min_surface_pixels = 40;   // [px] smaller surfaces cannot frame a window
  double coplanar_tol = 0.1;     // [m] surface pieces this close to one plane are one wall
  int min_hole_pixels = 12;      // [px] at working resolution
  int frame_ring = 2;            // [px] width of the band of wall around a hole used for the plane fit
  // The frame must be planar to max_plane_rms + max_plane_rms_quadratic * depth^2 [m]:
  // stereo depth noise grows with the square of the distance.
  double max_plane_rms = 0.04;             // [m]
  double max_plane_rms_quadratic = 0.003;  // [1/m]
  double behind_margin = 0.25;   // [m] hole pixels lie at least this far behind the wall plane ...
  double min_behind_fraction = 0.85;  // ... this many of them (no data counts as behind)
  double min_fill = 0.8;         // fraction of the fitted rectangle covered by the hole
  double min_size = 0.3;         // [m] smallest seen width and height
  int max_invalid_edges = 2;     // a region cut by three image borders is sky, not a window
  // Optional a-priori sizes (width, height) [m]: detections must fit one of them.
  std::vector<Eigen::Vector2d> apriori_sizes;
  double apriori_tol = 0.3;      // [m]
  int max_detections = 16;
};

enum class DepthRejection : std::uint8_t {
  kNone = 0,
  kEmpty,            // width or height <= 0
  kSizeMismatch,     // depth.size() != width * height
  kTooLarge,         // more than 4096 x 4096
  kBadIntrinsics,    // non-finite, or fx/fy <= 0
  kBadPose,          // non-finite camera pose
};
const char* ToString(DepthRejection r);

struct DepthDetectorStats {
  std::uint64_t frames = 0;
  std::uint64_t frames_rejected = 0;
  DepthRejection last_rejection = DepthRejection::kNone;
  std::uint64_t candidates = 0;         // enclosed regions examined
  std::uint64_t rejected_plane = 0;     // frame not planar / too few frame pixels
  std::uint64_t rejected_not_behind = 0;
  std::uint64_t rejected_fill = 0;
  std::uint64_t rejected_size = 0;
  std::uint64_t rejected_apriori = 0;
};

class DepthWindowDetector {
 public:
  explicit DepthWindowDetector(const DepthDetectorParams& params = {});

  // Detects windows; `out` is cleared first. Returns false (and counts why) when the
  // frame is refused.
  bool Detect(const DepthImage& image, const CameraIntrinsics& k, const CameraPose& pose,
              std::vector<DepthWindowDetection>* out);

  const DepthDetectorStats& stats() const { return stats_; }
  const DepthDetectorParams& params() const { return params_; }
  int working_width() const { return w_; }
  int working_height() const { return h_; }

 private:
  struct Region {
    int first = 0, count = 0;  // span in region_pixels_
    int min_x = 0, max_x = 0, min_y = 0, max_y = 0;
    bool enclosed = true;
    bool border_left = false, border_right = false, border_top = false, border_bottom = false;
  };
  void Downsample(const DepthImage& image, const CameraIntrinsics& k);
  void LabelSurfaces();
  void MergeCoplanarSurfaces();
  void FindHoles(int surface, std::vector<DepthWindowDetection>* out);
  // A hole of `surface` examined as a window, step by step (the thesis' description of
  // the detector in 3.1: a rectangle in the wall, a hole not a protrusion, edges valid
  // unless cut by the image border).
  bool Examine(int surface, const Region& r, DepthWindowDetection* det);
  // The hole's frame: the wall around it as a plane (camera frame), and the window's
  // axes in the world frame.
  struct WallPlane {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::UnitZ();  // camera frame
    double offset = 0.0;                   // normal . x = offset
    Eigen::Vector3d n_w, p0, left, up;     // world frame: normal, a point, the window's axes
  };
  // The hole's extent in the wall's (left, up) coordinates, and one pixel's size there.
  struct Rectangle {
    double a_min = 0, a_max = 0, b_min = 0, b_max = 0;
    double fa = 0, fb = 0;
  };
  bool FitWallPlane(int surface, const Region& r, int stamp, WallPlane* wall);
  bool HoleBehindWall(const Region& r, const WallPlane& wall);
  bool PlaneCoordinates(const WallPlane& wall, int x, int y, Eigen::Vector2d* ab) const;
  bool FitRectangle(const Region& r, const WallPlane& wall, Rectangle* rect);
  bool FillsRectangle(const Region& r, int stamp, const WallPlane& wall, const Rectangle& rect);
  bool DescribeWindow(const Region& r, const WallPlane& wall, const Rectangle& rect, DepthWindowDetection* det);
  // Per-pixel lookups: integer division and the ray's divisions are the hot spots of a
  // per-pixel loop, so both are tabulated once per image size / intrinsics.
  Eigen::Vector3d Ray(int x, int y) const { return {ray_x_[x], ray_y_[y], 1.0}; }  // z = 1
  int X(int p) const { return col_[p]; }
  int Y(int p) const { return row_[p]; }

  DepthDetectorParams params_;
  DepthDetectorStats stats_;
  CameraPose pose_;
  int w_ = 0, h_ = 0;
  double fx_ = 0, fy_ = 0, cx_ = 0, cy_ = 0;
  std::vector<float> d_;         // working depth, 0 = no data
  std::vector<double> ray_x_, ray_y_;
  std::vector<int> col_, row_;
  std::vector<int> label_;       // surface label per pixel, -1 = no data
  std::vector<int> surface_size_;
  struct Box { int min_x, max_x, min_y, max_y; };
  std::vector<Box> surface_box_;
  std::vector<int> mark_;        // per pixel: region stamp / frame stamp
  int stamp_ = 0;
  std::vector<int> queue_;
  std::vector<int> region_pixels_;
  std::vector<Region> regions_;
  std::vector<Eigen::Vector3d> frame_points_;
  struct PlaneSums {
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    Eigen::Matrix3d ss = Eigen::Matrix3d::Zero();
    int count = 0;
  };
  struct SurfacePlane {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::UnitZ();
    bool planar = false;
  };
  std::vector<PlaneSums> sums_;
  std::vector<SurfacePlane> planes_;
  std::vector<int> parent_;
  std::vector<int> planar_;
  std::vector<int> compact_;
};

}  // namespace uavm
