// hotrack/visibility.h — the visibility factors f_i of the model Gaussians (Sridhar et al., ECCV
// 2016, §5) and the occlusion weights f̂_i of the occlusion prior E_o (§7, Eq. 11), from an
// occlusion map rendered at the previous pose.
//
// Each Gaussian is drawn as a disc of radius σ·f/z px around its projected centre (f = (fx +
// fy) / 2, z its centre's depth), with one depth, z, over the whole disc; per pixel the nearest
// disc wins (ties: the lower index, hand before object). A disc's pixels are the pixel centres
// within the radius, or its nearest pixel when none is.
//
//   f_i  = (pixels of disc i that it wins) / (all pixels of disc i).
//   f̂_i = (pixels of hand disc i not covered by a nearer object disc) / (all pixels of disc i).
//
// Choices the paper leaves open:
//  * Pixels of a disc outside the image count in the denominator and are never visible: a
//    Gaussian out of view produces no data either, so f_i = 0 keeps it out of E_a (w_i = f_i)
//    and f̂_i = 0 holds its joints in E_o. A Gaussian with z <= 1 mm (at or behind the camera)
//    has f_i = f̂_i = 0.
//  * f̂_i uses only the object's Gaussians as occluders (OcclusionPriorOccluders::kObject,
//    default): §7 lists E_o as the term for "object-hand occlusions", and a finger hidden by
//    its own palm is already handled by f_i in E_a. kAll gives f̂_i = f_i.
#pragma once

#include <cstdint>
#include <vector>

#include "hotrack/camera.h"
#include "hotrack/export.h"
#include "hotrack/scene.h"
#include "hotrack/status.h"

namespace hotrack {
namespace internal {
struct GmmAccess;  // private: the unchecked entry points (src/gmm/unchecked.h)
}  // namespace internal

inline namespace HOTRACK_ABI_NAMESPACE {

/// What occludes a hand Gaussian in f̂_i.
enum class OcclusionPriorOccluders {
  kObject,  ///< only the object's Gaussians (default; §7 "object-hand occlusions")
  kAll,     ///< every Gaussian: f̂_i = f_i
};

struct HOTRACK_EXPORT VisibilityOptions {
  /// The occlusion map's resolution relative to the camera; (0, 1], default 1. 0.5 draws a
  /// quarter of the pixels; discs smaller than a pixel then round to one pixel.
  double resolution_scale = 1.0;
  OcclusionPriorOccluders prior_occluders = OcclusionPriorOccluders::kObject;

  /// ok, or an error naming the field, e.g. "visibility.resolution_scale = 0: must be in (0, 1]".
  Status validate() const;
};

/// The occlusion map and the factors computed from it. Reuse one per tracker: once it has seen
/// the map size it does not allocate again (the factor vectors keep their capacity).
class HOTRACK_EXPORT VisibilityMap {
 public:
  /// Renders the hand's and the object's Gaussians (camera frame, mm) and computes the factors.
  /// Either list may be empty (nullptr with count 0). Errors: invalid options or camera, a
  /// negative count, a null list with a positive count, a Gaussian with a non-finite mean or a
  /// sigma that is not finite and > 0 (named "hand[3].sigma", "object[0].mean").
  Status compute(const CameraIntrinsics& camera, const IsotropicGaussian* hand, int hand_count,
                 const IsotropicGaussian* object, int object_count,
                 const VisibilityOptions& options = {});

  /// f_i of the hand Gaussians (input order), then of the object Gaussians; in [0, 1].
  const std::vector<float>& visibility() const { return visibility_; }
  float handVisibility(int i) const { return visibility_[std::size_t(i)]; }
  float objectVisibility(int i) const { return visibility_[std::size_t(hand_count_ + i)]; }
  /// f̂_i of the hand Gaussians (input order), in [0, 1].
  const std::vector<float>& occlusionWeights() const { return occlusion_weights_; }

  /// The occlusion map (for debugging and drawing): per pixel the index of the winning Gaussian
  /// in visibility() order, −1 where none; mapWidth() × mapHeight(), row-major.
  const std::int32_t* map() const { return map_.data(); }
  int mapWidth() const { return width_; }
  int mapHeight() const { return height_; }

 private:
  friend struct internal::GmmAccess;
  // compute() without validating its options and camera, for a caller that has
  // (gmm/unchecked.h); compute() validates, then calls it.
  Status computeUnchecked(const CameraIntrinsics& camera, const IsotropicGaussian* hand,
                          int hand_count, const IsotropicGaussian* object, int object_count,
                          const VisibilityOptions& options);

  int width_ = 0;
  int height_ = 0;
  int hand_count_ = 0;
  std::vector<float> visibility_;
  std::vector<float> occlusion_weights_;
  std::vector<std::int32_t> map_;
  std::vector<float> depth_;         // the winning disc's depth per pixel
  std::vector<float> object_depth_;  // the nearest object disc's depth per pixel
  std::vector<std::int64_t> totals_;
  std::vector<std::int64_t> hat_counts_;
  int dirty_x0_ = 0, dirty_y0_ = 0, dirty_x1_ = -1, dirty_y1_ = -1;  // drawn box, inclusive
};

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
