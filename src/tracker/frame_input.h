// The tracker's frame-input stage (architecture.md, stages 1–4 and the silhouette): one frame
// in, one immutable FrameInput out. In order, each stage entered once per attempt:
//   reduce     the frame to the working camera (working_resolution.h)
//   find hand  depth cut, colour segmentation of the object, the hand's region (InputPipeline)
//   classify   the part classifier on the hand pixels
//   mixtures   the quadtree data mixtures of hand and object
// then, with a hand in the data, the data's self-overlap and the silhouette's signed distance.
// A candidate found from the frame alone that the classifier calls mostly not hand is passed
// over and the frame searched again (the retries below): that rule belongs to finding the hand,
// so it lives here and not in the tracker.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "hotrack/camera.h"
#include "hotrack/frame.h"
#include "hotrack/input_pipeline.h"
#include "hotrack/part_classifier.h"
#include "hotrack/status.h"
#include "hotrack/tracker.h"

namespace hotrack::internal {

/// One frame's input, valid until the next FrameInputStage::run. Everything after this stage
/// reads it and none of it writes it.
struct FrameInput {
  RgbdFrameView frame;  ///< at the working camera (the reduced copy, or the frame given)
  const InputPipeline* pipeline = nullptr;        ///< segmentation, hand region, data mixtures
  const PartHistogramView* histograms = nullptr;  ///< null without a classifier
  /// buildMixtures' outcome: ok, kNotFound (no hand data), or an error to report.
  Status mixtures;
  /// The mixtures were built and hold at least InitOptions::min_hand_gaussians hand Gaussians.
  bool has_hand = false;
  /// The data's self-overlap (dataSelfOverlap over hand and, with an object, object data);
  /// 0 without a hand.
  double data_self_overlap = 0;
  /// Signed distance to the foreground's boundary per working pixel, px; null when no
  /// silhouette term is weighted or there is no hand.
  const float* silhouette_px = nullptr;
  /// The tracked frame's check (TrackerOptions::recheck_every) found a frame-alone candidate
  /// away from the followed hand that outscores it by recheck_margin: the input is of that
  /// candidate, found from the frame alone, and the tracker re-initialises on it.
  bool hand_switched = false;

  const DataMixture& handData() const { return pipeline->handMixture(); }
  const DataMixture& objectData() const { return pipeline->objectMixture(); }
  const SegmentedFrame& segmented() const { return pipeline->segmented(); }
};

class FrameInputStage {
 public:
  /// Sizes every buffer for the working camera (`reduction` times smaller than the frames),
  /// so that no frame allocates them. `options` and `working_camera` must be valid
  /// (TrackerOptions::validate, which Tracker::create calls): run() does not validate them
  /// again (gmm/unchecked.h).
  void configure(const TrackerOptions& options, const CameraIntrinsics& working_camera,
                 int reduction);

  /// Runs the stage on `full_frame`, validated by the caller at the full camera's size
  /// (Tracker::track) and not again here.
  /// `hint`: the hand finder's hint (its excluded centres grow with the retries; the caller's
  /// copy is not changed). `previous_hand_rotation`: the last pose's, while tracking (the
  /// classifier picks its viewpoint with it). `has_object`: an object model is set (its
  /// self-overlap and silhouette count). Times go to ms->segment, classify, mixture and
  /// visibility (self-overlap and silhouette).
  Status run(const RgbdFrameView& full_frame, const HandRegionHint& hint,
             const std::optional<Eigen::Matrix3d>& previous_hand_rotation, bool has_object,
             PartClassifier* classifier, StageTimes* ms);
  /// The input stage once on a made-up frame of the camera's size (a hand-sized disc at 500
  /// mm), so that the first real frame does not pay for the buffers: at 640×480 the first
  /// frame's segmentation, classification and mixtures cost 108 ms against 5.5 ms once warm
  /// (issue 20 §3). The outcome does not matter (an error here is an error of the next frame
  /// too, and is reported there); a forest classifier forgets the made-up frame.
  void warmUp(PartClassifier* classifier);

  const FrameInput& input() const { return input_; }
  const InputPipeline& pipeline() const { return pipeline_; }
  const PartHistograms& histograms() const { return histograms_; }
  const CameraIntrinsics& camera() const { return camera_; }
  /// The last frame reduced to the working camera; empty when frames are not reduced or
  /// before the first frame.
  RgbdFrameView lastReducedFrame() const;

 private:
  // One attempt at the frame: find the hand with `hint`, classify, build the mixtures.
  Status attempt(const HandRegionHint& hint,
                 const std::optional<Eigen::Matrix3d>& previous_hand_rotation,
                 PartClassifier* classifier, StageTimes* ms);
  // The hand's length at this frame's hint's scale, mm (HandRegionOptions::hand_length_mm).
  double handLengthMm() const { return options_.input.hand_region.hand_length_mm * hint_.scale; }
  // The frame-alone check says another candidate outscores the followed hand (run()).
  bool outscoredElsewhere(const HandRegion& region) const;
  PartClassifierInput classifierInput(
      const std::optional<Eigen::Matrix3d>& previous_hand_rotation) const;

  TrackerOptions options_;
  CameraIntrinsics camera_;
  int reduction_ = 1;
  RgbdFrame reduced_;
  // Whether reduced_ holds a frame: reduction > 1 and a frame was reduced since configure().
  bool last_reduced_ = false;

  InputPipeline pipeline_;
  PartHistograms histograms_;
  PartHistogramView histogram_view_;
  std::vector<float> silhouette_, silhouette_scratch_;
  HandRegionHint hint_;         // the hint with this frame's exclusions
  int frames_since_check_ = 0;  // tracked frames since the last frame-alone check
  int outscored_checks_ = 0;    // consecutive checks another candidate won
  FrameInput input_;
};

/// The 3-D centroid (camera mm) of the kept hand-depth pixels the classifier calls arm (arm
/// the largest bin), every second pixel each way; returns their number (0 without histograms).
int armCentroid(const FrameInput& input, const CameraIntrinsics& camera, Eigen::Vector3d* centroid);

}  // namespace hotrack::internal
