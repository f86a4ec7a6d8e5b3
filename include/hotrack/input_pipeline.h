// hotrack/input_pipeline.h — one frame from RGB-D pixels to the two data mixtures M_dh (hand) and
// M_do (object) of Sridhar et al., ECCV 2016, §3 and §5: depth range cut and region of interest,
// colour segmentation of the object, then the quadtree mixtures.
//
// The part classifier (§3) runs between segmentation and the mixtures on the hand depth, so the
// pipeline has two steps: segment(), then buildMixtures() with the classifier's histograms;
// process() does both when there is no classifier.
#pragma once

#include <vector>

#include "hotrack/camera.h"
#include "hotrack/data_mixture.h"
#include "hotrack/export.h"
#include "hotrack/frame.h"
#include "hotrack/hand_region.h"
#include "hotrack/segmentation.h"
#include "hotrack/status.h"

namespace hotrack {
namespace internal {
struct GmmAccess;  // private: the unchecked entry points (src/gmm/unchecked.h)
}  // namespace internal

inline namespace HOTRACK_ABI_NAMESPACE {

struct HOTRACK_EXPORT InputOptions {
  DepthRangeOptions depth;
  /// The supporting plane's removal after the depth cut; on by default.
  SupportPlaneOptions plane;
  ObjectSegmentationOptions object;
  /// Finding the hand after the plane's removal (hotrack/hand_region.h); on by default (see
  /// HandRegionOptions::enabled).
  HandRegionOptions hand_region;
  QuadtreeOptions quadtree;

  /// ok, or the first error of its parts (each names its field).
  Status validate() const;
};

/// The per-frame input stage with all its buffers. Reuse one pipeline for a stream: in the
/// steady state (frames of one size) the mixtures do not allocate.
class HOTRACK_EXPORT InputPipeline {
 public:
  /// Segments `frame` (see SegmentedFrame::compute). The frame must have the camera's size.
  /// Clears both mixtures. Errors: invalid options, camera or frame (each naming what is
  /// wrong, e.g. "frame depth image is 320x200, expected 320x240").
  /// Then keeps only the hand found (InputOptions::hand_region) with `hint`: the hand's size
  /// and, while tracking, its last centre.
  Status segment(const RgbdFrameView& frame, const CameraIntrinsics& camera,
                 const InputOptions& options, const HandRegionHint& hint = {});

  /// Builds the hand and object mixtures from the last segment(). `histograms` (optional) are
  /// the classifier's per-pixel part histograms of the hand depth, of the frame's size; hand
  /// pixels whose most likely class is background or arm are then left out of the hand mixture
  /// (§3: the first forest layer separates the hand from the arm and the background).
  /// Returns a kNotFound status ("no depth reading in [150, 1000] mm: the data mixtures are
  /// empty") when neither mixture has a Gaussian — the hand is out of view or the sensor gave
  /// nothing; the tracker should keep its last pose and not optimise this frame. Any other
  /// error is an invalid argument (or a failed precondition without a successful segment()).
  Status buildMixtures(const PartHistogramView* histograms = nullptr);

  /// segment(), then buildMixtures() without histograms.
  Status process(const RgbdFrameView& frame, const CameraIntrinsics& camera,
                 const InputOptions& options);

  /// The hand finder's candidate scoring by a classifier (HandRegionFinder::setLikelihood);
  /// nullptr (default): size and nearness only. Not owned.
  void setHandLikelihood(HandLikelihood* likelihood) { finder_.setLikelihood(likelihood); }

  const SegmentedFrame& segmented() const { return segmented_; }
  /// The hand found by the last segment().
  const HandRegion& handRegion() const { return region_; }
  /// Per-pixel InputRegionClass values of the last frame (width × height, row-major) into `out`:
  /// what the depth cut kept and dropped, the hand, the arm (by `histograms`, layer one, when
  /// given) and the object. `frame` is the frame given to the last segment(). Errors: no
  /// successful segment(), a frame or histograms of another size.
  Status regionClasses(const RgbdFrameView& frame, const PartHistogramView* histograms,
                       std::vector<std::uint8_t>* out) const;
  const DataMixture& handMixture() const { return hand_; }      ///< M_dh
  const DataMixture& objectMixture() const { return object_; }  ///< M_do

 private:
  friend struct internal::GmmAccess;
  // segment() without validating its options, camera and frame, for a caller that has
  // (gmm/unchecked.h); segment() validates, then calls it.
  Status segmentUnchecked(const RgbdFrameView& frame, const CameraIntrinsics& camera,
                          const InputOptions& options, const HandRegionHint& hint);

  SegmentedFrame segmented_;
  HandRegionFinder finder_;
  HandRegion region_;
  std::vector<float> filtered_hand_depth_;  // hand depth without background and arm pixels
  DataMixture hand_;
  DataMixture object_;
  CameraIntrinsics camera_;
  InputOptions options_;
  bool segmented_ok_ = false;
};

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
