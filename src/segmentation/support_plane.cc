// The supporting plane's removal (SupportPlaneOptions, hotrack/segmentation.h): RANSAC on a grid
// of the hand's pixels in (x, y, 1/d), a least-squares refit, then the accept tests and the
// removal on every pixel of the region of interest.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/option_check.h"
#include "core/splitmix64.h"
#include "hotrack/segmentation.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {

// w = 1/d = a·x + b·y + e: a plane of the scene seen through a pinhole camera.
struct InversePlane {
  double a = 0, b = 0, e = 0;
  double at(double x, double y) const { return a * x + b * y + e; }
};

// |d − d_plane| < tol with d = 1/w, d_plane = 1/p (p > 0), without the divisions:
// |p − w| < tol · w · p.
bool onPlane(double w, double p, double tol) { return p > 0 && std::abs(p - w) < tol * w * p; }

}  // namespace

Status SupportPlaneOptions::validate() const {
  if (!(tolerance_mm >= 1 && tolerance_mm <= 100))
    return internal::fieldError("plane.tolerance_mm", tolerance_mm, "must be 1 to 100");
  if (!(min_area_fraction >= 0 && min_area_fraction <= 1))
    return internal::fieldError("plane.min_area_fraction", min_area_fraction, "must be 0 to 1");
  if (!(min_inlier_fraction >= 0 && min_inlier_fraction <= 1))
    return internal::fieldError("plane.min_inlier_fraction", min_inlier_fraction, "must be 0 to 1");
  if (!(min_front_fraction >= 0 && min_front_fraction <= 1))
    return internal::fieldError("plane.min_front_fraction", min_front_fraction, "must be 0 to 1");
  if (!(max_behind_fraction >= 0 && max_behind_fraction <= 1))
    return internal::fieldError("plane.max_behind_fraction", max_behind_fraction, "must be 0 to 1");
  return internal::checkIntRange("plane.iterations", iterations, 1, 10000);
}

// After cut(): plane_pixels_ is 0 (clearRoi).
void SegmentedFrame::removePlane(const SupportPlaneOptions& plane_options) {
  if (!plane_options.enabled || roi_.empty()) return;
  const int w = width_, h = height_;
  const double min_area = plane_options.min_area_fraction * double(w) * double(h);
  if (hand_pixels_ < std::max(3.0, min_area)) return;
  const PixelRect roi = roi_;
  const double tol = plane_options.tolerance_mm;

  // The grid: about 2000 of the hand's pixels, as (x, y, 1/d).
  const int step = std::max(1, static_cast<int>(std::sqrt(hand_pixels_ / 2000.0)));
  plane_points_.clear();
  for (int y = roi.y; y < roi.y + roi.height; y += step) {
    const float* row = hand_depth_.data() + std::size_t(y) * w;
    for (int x = roi.x; x < roi.x + roi.width; x += step) {
      if (row[x] > 0) {
        plane_points_.push_back(float(x));
        plane_points_.push_back(float(y));
        plane_points_.push_back(1.0f / row[x]);
      }
    }
  }
  const std::size_t n = plane_points_.size() / 3;
  if (n < 30) return;
  const float* pts = plane_points_.data();
  auto countInliers = [&](const InversePlane& p) {
    std::size_t count = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const float* q = pts + 3 * i;
      count += onPlane(q[2], p.at(q[0], q[1]), tol) ? 1 : 0;
    }
    return count;
  };

  // RANSAC: planes through three grid points that span a triangle of at least 8 px² · step².
  // Deterministic draws: the same frame always gives the same plane.
  internal::SplitMix64 draws(0x9E3779B97F4A7C15ull);
  auto drawn = [&] { return pts + 3 * static_cast<std::size_t>(draws.next() % n); };
  InversePlane best;
  std::size_t best_count = 0;
  for (int it = 0; it < plane_options.iterations; ++it) {
    const float* p0 = drawn();
    const float* p1 = drawn();
    const float* p2 = drawn();
    Eigen::Matrix3d m;
    m << p0[0], p0[1], 1, p1[0], p1[1], 1, p2[0], p2[1], 1;
    const double det = m.determinant();
    if (!(std::abs(det) >= 16.0 * step * step)) continue;
    const Eigen::Vector3d abe = m.inverse() * Eigen::Vector3d(p0[2], p1[2], p2[2]);
    const InversePlane candidate{abe.x(), abe.y(), abe.z()};
    const std::size_t count = countInliers(candidate);
    if (count > best_count) best_count = count, best = candidate;
  }
  if (double(best_count) < plane_options.min_inlier_fraction * double(n)) return;

  // Least squares on the grid's inliers (centred, for conditioning).
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  const double cx = roi.x + 0.5 * roi.width, cy = roi.y + 0.5 * roi.height;
  for (std::size_t i = 0; i < n; ++i) {
    const float* q = pts + 3 * i;
    if (!onPlane(q[2], best.at(q[0], q[1]), tol)) continue;
    const Eigen::Vector3d r(q[0] - cx, q[1] - cy, 1.0);
    ata += r * r.transpose();
    atb += r * double(q[2]);
  }
  const Eigen::Vector3d fit = ata.ldlt().solve(atb);
  if (fit.allFinite()) {
    const InversePlane refit{fit.x(), fit.y(), fit.z() - fit.x() * cx - fit.y() * cy};
    if (countInliers(refit) >= best_count) best = refit;
  }

  // Every pixel: on the plane, in front of it or behind it.
  int on = 0, front = 0, behind = 0;
  for (int y = roi.y; y < roi.y + roi.height; ++y) {
    const float* row = hand_depth_.data() + std::size_t(y) * w;
    for (int x = roi.x; x < roi.x + roi.width; ++x) {
      if (!(row[x] > 0)) continue;
      const double wv = 1.0 / row[x], p = best.at(x, y);
      if (onPlane(wv, p, tol)) {
        ++on;
      } else if (p <= 0 || wv > p) {
        ++front;  // nearer than the plane (or the plane does not reach this ray)
      } else {
        ++behind;
      }
    }
  }
  const double min_front = plane_options.min_front_fraction * double(w) * double(h);
  if (on < min_area || on < plane_options.min_inlier_fraction * hand_pixels_ || front < min_front ||
      behind > plane_options.max_behind_fraction * front)
    return;

  // Remove it, and shrink the region of interest to what is left. The test is repeated rather
  // than remembered in scratch_mask_: the next frame's object morphology reads that buffer, and
  // marks left in it changed the tracker's results.
  int x_min = w, x_max = -1, y_min = h, y_max = -1;
  for (int y = roi.y; y < roi.y + roi.height; ++y) {
    float* row = hand_depth_.data() + std::size_t(y) * w;
    const std::uint8_t* mask = object_mask_.data() + std::size_t(y) * w;
    for (int x = roi.x; x < roi.x + roi.width; ++x) {
      if (row[x] > 0 && onPlane(1.0 / row[x], best.at(x, y), tol)) row[x] = 0.0f;
      if (row[x] > 0 || mask[x] != 0) {
        x_min = std::min(x_min, x), x_max = std::max(x_max, x);
        y_min = std::min(y_min, y), y_max = y;
      }
    }
  }
  hand_pixels_ -= on;
  plane_pixels_ = on;
  if (x_max < 0) {
    roi_ = PixelRect{};
    return;
  }
  setRoiAround(x_min, x_max, y_min, y_max, margin_px_);
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
