// hotrack/camera.h — pinhole intrinsics of the depth camera, with projection and back-projection.
//
// Camera frame: millimetres, x right, y down, z forward (OpenCV convention). Pixel (u, v) has
// its centre at integer coordinates: pixel (0, 0) covers [-0.5, 0.5)².
#pragma once

#include <Eigen/Core>

#include "hotrack/export.h"
#include "hotrack/status.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

struct HOTRACK_EXPORT CameraIntrinsics {
  int width = 0;    ///< image width in pixels; 1 to 8192
  int height = 0;   ///< image height in pixels; 1 to 8192
  double fx = 0.0;  ///< focal length along x in pixels; (0, 10^5]
  double fy = 0.0;  ///< focal length along y in pixels; (0, 10^5]
  double cx = 0.0;  ///< principal point x in pixels; inside [0, width]
  double cy = 0.0;  ///< principal point y in pixels; inside [0, height]

  /// ok, or an error naming the first field out of range (e.g. "camera.fx = -3: must be > 0").
  Status validate() const;

  /// Pixel coordinates of a camera-frame point. Precondition: p.z() > 0.
  Eigen::Vector2d project(const Eigen::Vector3d& p) const {
    return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
  }

  /// The camera-frame point at pixel (u, v) whose depth along the optical axis is z (mm).
  Eigen::Vector3d backProject(double u, double v, double z) const {
    return {(u - cx) * z / fx, (v - cy) * z / fy, z};
  }

  /// True when pixel (u, v), rounded to the nearest pixel, lies inside the image.
  bool contains(double u, double v) const {
    return u >= -0.5 && v >= -0.5 && u < width - 0.5 && v < height - 0.5;
  }

  /// The intrinsics of the same camera with the image scaled by `factor` (e.g. 0.5 halves
  /// 640×480 to 320×240). Pixel centres map as u' = (u + 0.5)·factor − 0.5.
  CameraIntrinsics scaled(double factor) const;
};

HOTRACK_EXPORT bool operator==(const CameraIntrinsics& a, const CameraIntrinsics& b);

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
