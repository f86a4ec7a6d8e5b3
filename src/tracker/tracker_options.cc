// TrackerOptions and InitOptions validation, and the status names.
#include <cmath>
#include <iterator>

#include "hotrack/tracker.h"
#include "core/option_check.h"
#include "tracker/working_resolution.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

using internal::checkIntRange;
using internal::fieldError;

TrackerOptions TrackerOptions::forSequence(const SequenceInfo& info) {
  TrackerOptions o;
  o.camera = info.camera;
  o.hand_side = info.hand_side;
  o.hand_scale = info.hand_scale;
  o.object = info.object;
  o.estimate_hand_scale = !info.has_hand_scale;
  if (info.has_hsv) {
    HsvRange range;
    range.h_low = info.hsv_low[0];
    range.s_low = info.hsv_low[1];
    range.v_low = info.hsv_low[2];
    range.h_high = info.hsv_high[0];
    range.s_high = info.hsv_high[1];
    range.v_high = info.hsv_high[2];
    o.input.object.colors.push_back(range);
  }
  return o;
}

TrackerOptions TrackerOptions::paper() {
  TrackerOptions o;
  o.energy = EnergyOptions::paper();
  o.weights = EnergyWeights::paper();
  o.optimizer = OptimizerOptions::paper();
  o.object_turns = false;
  return o;
}

Status InitOptions::validate() const {
  HOTRACK_RETURN_IF_ERROR(checkIntRange("init.hypotheses", hypotheses, 1, 64));
  HOTRACK_RETURN_IF_ERROR(checkIntRange("init.iterations", iterations, 1, 1000));
  HOTRACK_RETURN_IF_ERROR(
      checkIntRange("init.screen_iterations", screen_iterations, 0, 1000));
  HOTRACK_RETURN_IF_ERROR(checkIntRange("init.finalists", finalists, 1, 64));
  HOTRACK_RETURN_IF_ERROR(checkIntRange("init.refine_iterations", refine_iterations, 0, 1000));
  return checkIntRange("init.min_hand_gaussians", min_hand_gaussians, 1, 10000);
}

Status TrackerOptions::validate() const {
  HOTRACK_RETURN_IF_ERROR(camera.validate().withContext("tracker.camera"));
  if (working_width != 0 && (working_width < 64 || working_width > 8192)) {
    return fieldError("tracker.working_width", working_width,
                      "must be 0 (full resolution) or 64 to 8192");
  }
  const Status working = internal::reducedCamera(
                             camera, internal::reductionFactor(camera, working_width))
                             .validate();
  if (!working.ok()) {
    return fieldError("tracker.working_width", working_width,
                      "the camera reduced to it is invalid: " + working.message());
  }
  if (!(hand_scale >= 0.3 && hand_scale <= 3.0)) {
    return fieldError("tracker.hand_scale", hand_scale, "must be in [0.3, 3]");
  }
  if (hand_side != HandSide::kLeft && hand_side != HandSide::kRight) {
    return invalidArgument("tracker.hand_side: unknown value");
  }
  HOTRACK_RETURN_IF_ERROR(input.validate());
  HOTRACK_RETURN_IF_ERROR(visibility.validate());
  HOTRACK_RETURN_IF_ERROR(weights.validate());
  HOTRACK_RETURN_IF_ERROR(energy.validate());
  HOTRACK_RETURN_IF_ERROR(touch.validate());
  HOTRACK_RETURN_IF_ERROR(optimizer.validate());
  HOTRACK_RETURN_IF_ERROR(init.validate());
  if (proposals != ProposalMode::kBoth && proposals != ProposalMode::kAlignOnly &&
      proposals != ProposalMode::kLabelOnly) {
    return invalidArgument("tracker.proposals: unknown value");
  }
  if (!(label_preference >= 0.5 && label_preference <= 2.0)) {
    return fieldError("tracker.label_preference", label_preference, "must be in [0.5, 2]");
  }
  if (!(lost_confidence >= 0.0 && lost_confidence <= 1.0)) {
    return fieldError("tracker.lost_confidence", lost_confidence, "must be in [0, 1]");
  }
  HOTRACK_RETURN_IF_ERROR(checkIntRange("tracker.lost_frames", lost_frames, 1, 1000));
  HOTRACK_RETURN_IF_ERROR(checkIntRange("tracker.recheck_every", recheck_every, 0, 1000));
  if (!(recheck_margin >= 0.0 && recheck_margin <= 10.0)) {
    return fieldError("tracker.recheck_margin", recheck_margin, "must be in [0, 10]");
  }
  if (!(object_turn_margin >= 0.0 && object_turn_margin <= 1.0)) {
    return fieldError("tracker.object_turn_margin", object_turn_margin, "must be in [0, 1]");
  }
  if (!(hand_scale_step > 0.0 && hand_scale_step <= 0.2)) {
    return fieldError("tracker.hand_scale_step", hand_scale_step, "must be in (0, 0.2]");
  }
  if (!(hand_scale_min_confidence >= 0.0 && hand_scale_min_confidence <= 1.0)) {
    return fieldError("tracker.hand_scale_min_confidence", hand_scale_min_confidence,
                      "must be in [0, 1]");
  }
  if (!(object_turn_min_difference >= 0.0 && object_turn_min_difference <= 1.0)) {
    return fieldError("tracker.object_turn_min_difference", object_turn_min_difference,
                      "must be in [0, 1]");
  }
  if (part_classifier != PartClassifierChoice::kForest &&
      part_classifier != PartClassifierChoice::kNone) {
    return invalidArgument("tracker.part_classifier: unknown value");
  }
  return forest.validate();
}

const char* trackStatusName(TrackStatus status) {
  switch (status) {
    case TrackStatus::kTracked:
      return "tracked";
    case TrackStatus::kInitialized:
      return "initialised";
    case TrackStatus::kNoHand:
      return "no_hand";
    case TrackStatus::kLost:
      return "lost";
  }
  return "unknown";
}

bool hasPose(TrackStatus status) {
  return status == TrackStatus::kTracked || status == TrackStatus::kInitialized ||
         status == TrackStatus::kLost;
}

double proposalEnergy(const ProposalEnergies& e, int i) {
  const double values[] = {e.align,           e.label,    e.val,     e.alignment, e.semantic,
                           e.joint_limits,    e.temporal, e.contact, e.occlusion, e.silhouette,
                           e.hand_silhouette, e.coverage};
  static_assert(std::size(values) == kProposalEnergyNames.size());
  return i >= 0 && i < int(std::size(values)) ? values[i] : std::nan("");
}

double stageTime(const StageTimes& t, int i) {
  const double values[] = {t.segment,  t.classify,   t.mixture, t.visibility,
                           t.optimize, t.initialize, t.total};
  static_assert(std::size(values) == kStageNames.size());
  return i >= 0 && i < int(std::size(values)) ? values[i] : std::nan("");
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
