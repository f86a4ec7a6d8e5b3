// hotrack/data_mixture.h — the input depth as a Gaussian mixture (Sridhar et al., ECCV 2016, §5,
// "Input Depth Data"): a bottom-up quadtree over the depth image and one isotropic Gaussian per
// leaf, stored as structure-of-arrays floats for the energy kernels.
//
// The quadtree, exactly as §5 with the choices the paper leaves open made explicit:
//  * The image is cut into 8×8 blocks aligned to pixel (0, 0); a block is a tree of depth
//    max_depth (4: leaves of 1×1, 2×2, 4×4 or 8×8 pixels, at most (2^(4−1))² = 64 pixels).
//  * A node is kept whole when all four children are whole, enough of its pixels are valid
//    (min_valid_fraction; default 1: every pixel valid, so a leaf never straddles a hole or the
//    edge of the hand) and its depth spread is under cluster_threshold. Otherwise its whole
//    children are leaves. A 1×1 node is whole when its pixel is valid; invalid pixels give
//    nothing. Pixels outside the image (blocks at the right and bottom edges) are invalid.
//  * The paper's ε_cluster = 30 mm is a "variance" given in mm; we read it as a standard
//    deviation (mm) by default. DepthSpreadMeasure::kVariance reads the threshold in mm².
//  * Leaf Gaussian: (ū, v̄) the centre of gravity of the leaf's valid pixels, z̄ their mean
//    depth, a = side_px · z̄ / f the back-projected side (f = (fx + fy) / 2), σ = a / 2 and
//    μ = p + a · p / |p| with p the back-projection of (ū, v̄) at depth z̄: displaced by a along
//    the viewing ray, away from the camera, so that it sits inside the surface like the model's
//    Gaussians.
//  * Label: the argmax of the sum of the leaf's per-pixel class histograms, with p = that sum /
//    the sum of all bins. Without histograms a hand leaf is kDataLabelHand with p = 1; object
//    leaves are always PartLabel::kObject with p = 1 (§3: "object pixel histograms are set to an
//    object class probability of 1").
//  * Weights are all 1 (§5).
#pragma once

#include <cstdint>
#include <vector>

#include "hotrack/camera.h"
#include "hotrack/export.h"
#include "hotrack/scene.h"
#include "hotrack/segmentation.h"
#include "hotrack/status.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

/// The label of a hand data Gaussian when no part classification was given: "some part of the
/// hand". Not a PartLabel value (those are 0–8); a semantic term should treat it as matching
/// every hand part (kPalm … kLittle).
inline constexpr std::uint8_t kDataLabelHand = 9;

/// What cluster_threshold measures.
enum class DepthSpreadMeasure {
  kStandardDeviation,  ///< the node's depth standard deviation, threshold in mm (default)
  kVariance,           ///< the node's depth variance, threshold in mm²
};

struct HOTRACK_EXPORT QuadtreeOptions {
  /// Levels of the tree; the largest leaf has 2^(max_depth − 1) pixels per side. 1 to 4,
  /// default 4 (§5).
  int max_depth = 4;
  /// ε_cluster: a node is merged while its depth spread is below this; > 0, default 30 (§5).
  /// mm with kStandardDeviation, mm² with kVariance.
  double cluster_threshold = 30.0;
  DepthSpreadMeasure spread_measure = DepthSpreadMeasure::kStandardDeviation;
  /// The fraction of a node's pixels that must be valid for it to merge; (0, 1], default 1.
  /// Below 1, leaves may cover small holes; their centre is that of their valid pixels.
  double min_valid_fraction = 1.0;
  /// The most leaves a mixture keeps: a larger one is thinned to this many by keeping evenly
  /// spaced leaves of the quadtree's order (neighbouring blocks), which bounds every per-frame
  /// cost that grows with the data (a frame of depth noise made 15000 leaves and cost over a
  /// second, issue 21). 16 to 10^6, default 3000 (a hand at 320×240 makes 400–800 and at
  /// 640×480 in full about 2100).
  int max_leaves = 3000;

  /// ok, or an error naming the field, e.g. "quadtree.cluster_threshold = nan: must be > 0".
  Status validate() const;
};

/// Per-pixel class probabilities from the part classifier (§3): kNumPartLabels floats per pixel
/// in PartLabel order, pixel (x, y) at data[(y · width + x) · kNumPartLabels]. Bins need not sum
/// to 1 (they are summed per leaf and normalised there).
struct PartHistogramView {
  const float* data = nullptr;
  int width = 0;
  int height = 0;
};

/// A depth image in millimetres as floats, 0 = no reading; row-major, tightly packed.
struct DepthMmView {
  const float* data = nullptr;
  int width = 0;
  int height = 0;
};

/// One data Gaussian with its label, as read from a DataMixture.
struct DataGaussian {
  IsotropicGaussian gaussian;
  std::uint8_t label = kDataLabelHand;  ///< a PartLabel value or kDataLabelHand
  float probability = 1.0f;             ///< p_i of the label, [0, 1]
};

/// A data mixture in structure-of-arrays form. The arrays hold paddedSize() entries: size()
/// real ones, then padding up to a multiple of kPadding with weight 0, sigma 1, mean 0,
/// label kBackground and probability 0, so a SIMD kernel may run over whole vectors and
/// multiply by weight. Reused from frame to frame, it stops allocating once it has held the
/// largest mixture.
class HOTRACK_EXPORT DataMixture {
 public:
  static constexpr int kPadding = 16;

  int size() const { return size_; }
  bool empty() const { return size_ == 0; }
  int paddedSize() const { return padded_size_; }

  // Camera frame, mm.
  const float* x() const { return x_.data(); }
  const float* y() const { return y_.data(); }
  const float* z() const { return z_.data(); }
  const float* sigma() const { return sigma_.data(); }    ///< σ_i, mm
  const float* sigma2() const { return sigma2_.data(); }  ///< σ_i², mm²
  const float* weight() const { return weight_.data(); }  ///< 1, or 0 in the padding
  const std::uint8_t* label() const { return label_.data(); }
  const float* probability() const { return probability_.data(); }
  // The leaves, for drawing and debugging: centre of gravity in pixels, side and valid pixels.
  const float* u() const { return u_.data(); }
  const float* v() const { return v_.data(); }
  const std::uint8_t* sidePx() const { return side_px_.data(); }
  const std::uint8_t* pixelCount() const { return pixel_count_.data(); }

  /// Gaussian i as an IsotropicGaussian view with its label. Precondition: 0 <= i < size().
  DataGaussian at(int i) const;
  /// All Gaussians as IsotropicGaussians (weight 1), appended after clearing `out`.
  void toGaussians(std::vector<IsotropicGaussian>* out) const;

  /// Empties the mixture; keeps the capacity.
  void clear();
  /// Makes room for `count` entries without allocating later (used by the builder).
  void reserve(int count);
  /// Appends one leaf (used by the builder). Precondition: size() < the reserved count.
  void push(float x, float y, float z, float sigma, std::uint8_t label, float probability, float u,
            float v, int side_px, int pixel_count);
  /// Keeps `count` evenly spaced entries of the size() (every size()/count-th, in order) when
  /// there are more (used by the builder, before finish()).
  void thinTo(int count);
  /// Writes the padding after the last entry (used by the builder, after the last push).
  void finish();

 private:
  int size_ = 0;
  int padded_size_ = 0;
  int capacity_ = 0;
  std::vector<float> x_, y_, z_, sigma_, sigma2_, weight_, probability_, u_, v_;
  std::vector<std::uint8_t> label_, side_px_, pixel_count_;
};

/// Builds the quadtree mixture of the valid (> 0) pixels of `depth` that lie inside `roi`
/// (pixels outside it count as invalid; blocks stay aligned to pixel (0, 0), so a roi holding
/// every valid pixel gives the same mixture as the whole image). `histograms` is optional
/// (nullptr: every leaf gets `default_label` with p = 1); when given it must have the depth's
/// size, as must `camera`. The mixture is cleared first; an empty result is not an error here.
HOTRACK_EXPORT Status buildDataMixture(const DepthMmView& depth, const PixelRect& roi,
                                       const CameraIntrinsics& camera,
                                       const QuadtreeOptions& options,
                                       const PartHistogramView* histograms,
                                       std::uint8_t default_label, DataMixture* mixture);

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
