// The frame-input stage (frame_input.h).
#include "tracker/frame_input.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <limits>

#include "gmm/unchecked.h"
#include "hotrack/forest_classifier.h"
#include "hotrack/visibility.h"
#include "tracker/silhouette.h"
#include "tracker/working_resolution.h"

namespace hotrack::internal {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Consecutive frame-alone checks (TrackerOptions::recheck_every) another candidate must win
// before the tracker switches to it: one frame's scores are noisy (a hand in mid-grasp scored
// a point under a ball on the table for one check, after 80 frames tracked well).
constexpr int kChecksToSwitch = 3;
// Frame-alone hand candidates passed over after one that held no hand, before the frame counts
// as without a hand: each retry costs another segmentation and classification.
constexpr int kCandidateRetries = 2;
// A frame-alone candidate is hand-like when the classifier's most likely class is a hand part
// on at least this share of its kept pixels (a hand with its stretch of forearm: 0.6–0.9).
constexpr double kMinHandShare = 0.5;

// The label of a pixel's largest bin (the first of equal ones).
int largestBin(const float* bins) {
  int best = 0;
  for (int k = 1; k < kNumPartLabels; ++k)
    if (bins[k] > bins[best]) best = k;
  return best;
}

// What the classifier calls hand among the kept hand-depth pixels of `roi`: their share, and
// their area on the surface (mm², a pixel at depth z covering z²/(fx·fy)), so that candidates
// compare alike at any resolution.
struct HandAmount {
  double share = -1;  // −1: no hand data
  double area_mm2 = -1;
};

HandAmount handAmount(const float* hand_depth_mm, const PartHistogramView& h, const PixelRect& roi,
                      const CameraIntrinsics& camera) {
  long kept = 0, hand = 0;
  double area = 0;
  const double per_mm2 = 1.0 / (camera.fx * camera.fy);
  for (int y = roi.y; y < roi.y + roi.height; ++y) {
    for (int x = roi.x; x < roi.x + roi.width; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(h.width) + std::size_t(x);
      const float z = hand_depth_mm[i];
      if (!(z > 0)) continue;
      const int best = largestBin(h.data + i * kNumPartLabels);
      ++kept;
      if (best >= int(PartLabel::kPalm) && best <= int(PartLabel::kLittle)) {
        ++hand;
        area += double(z) * double(z) * per_mm2;
      }
    }
  }
  HandAmount a;
  a.share = kept ? double(hand) / double(kept) : 0.0;
  a.area_mm2 = area;
  return a;
}

}  // namespace

void FrameInputStage::configure(const TrackerOptions& options,
                                const CameraIntrinsics& working_camera, int reduction) {
  options_ = options;
  camera_ = working_camera;
  reduction_ = reduction;
  last_reduced_ = false;
  frames_since_check_ = 0;
  outscored_checks_ = 0;
  if (reduction > 1) reduced_.resize(camera_.width, camera_.height, true);
  // The silhouette's buffers for the whole image, so that no frame allocates them.
  const std::size_t pixels = std::size_t(camera_.width) * std::size_t(camera_.height);
  silhouette_.reserve(pixels);
  silhouette_scratch_.reserve(2 * pixels);
  input_ = FrameInput();
}

// What the part classifier reads of this frame: the segmented hand depth, its region of
// interest, the object mask, and the last hand rotation while tracking.
PartClassifierInput FrameInputStage::classifierInput(
    const std::optional<Eigen::Matrix3d>& previous_hand_rotation) const {
  PartClassifierInput in;
  in.frame = input_.frame;
  in.hand_depth = DepthMmView{pipeline_.segmented().handDepthMm(), camera_.width, camera_.height};
  in.roi = pipeline_.segmented().roi();
  in.object_mask = pipeline_.segmented().objectMask();
  in.camera = camera_;
  in.previous_hand_rotation = previous_hand_rotation;
  return in;
}

Status FrameInputStage::attempt(const HandRegionHint& hint,
                                const std::optional<Eigen::Matrix3d>& previous_hand_rotation,
                                PartClassifier* classifier, StageTimes* ms) {
  Clock::time_point t = Clock::now();
  HOTRACK_RETURN_IF_ERROR(
      GmmAccess::segment(pipeline_, input_.frame, camera_, options_.input, hint));
  ms->segment += msSince(t);

  input_.histograms = nullptr;
  if (classifier != nullptr) {
    t = Clock::now();
    HOTRACK_RETURN_IF_ERROR(
        classifier->classify(classifierInput(previous_hand_rotation), &histograms_)
            .withContext("classifier"));
    histogram_view_ = histograms_.view();
    input_.histograms = &histogram_view_;
    ms->classify += msSince(t);
  }

  t = Clock::now();
  input_.mixtures = pipeline_.buildMixtures(input_.histograms);
  ms->mixture += msSince(t);
  return Status();
}

// The check of TrackerOptions::recheck_every on the hinted attempt: the best frame-alone
// candidate lies more than a hand length from the followed hand and beats the followed hand's
// own frame-alone score by recheck_margin. When the followed hand is no candidate at all there
// is nothing to compare, and the hint stands: the nearer clutter that fills the candidates'
// places must not take over a hand that is tracked well.
bool FrameInputStage::outscoredElsewhere(const HandRegion& region) const {
  if (!region.from_hint || !region.alone_scored) return false;
  constexpr double kNone = -std::numeric_limits<double>::max();
  if (region.alone_best_score == kNone || region.alone_hint_score == kNone) return false;
  if ((region.alone_best_centre_mm - hint_.centre_mm).norm() <= handLengthMm()) return false;
  return region.alone_best_score - region.alone_hint_score >= options_.recheck_margin;
}

Status FrameInputStage::run(const RgbdFrameView& full_frame, const HandRegionHint& hint,
                            const std::optional<Eigen::Matrix3d>& previous_hand_rotation,
                            bool has_object, PartClassifier* classifier, StageTimes* ms) {
  // Reduced to the working resolution (part of the segment stage's time).
  const Clock::time_point reduce_start = Clock::now();
  input_ = FrameInput();
  input_.pipeline = &pipeline_;
  input_.frame = full_frame;
  last_reduced_ = reduction_ > 1;
  if (last_reduced_) {
    reduceFrame(full_frame, reduction_, &reduced_);
    input_.frame = reduced_.view();
    if (full_frame.color.empty()) input_.frame.color = ColorImageView();
  }
  pipeline_.setHandLikelihood(options_.input.hand_region.score_by_classifier
                                  ? dynamic_cast<HandLikelihood*>(classifier)
                                  : nullptr);
  ms->segment += msSince(reduce_start);

  // A candidate found from the frame alone that the classifier calls mostly not hand (under
  // kMinHandShare of its pixels: a fruit in front of the hand, a box on the table) is passed
  // over and the frame searched again, up to kCandidateRetries times; of the candidates tried,
  // the one with the largest area called hand is kept. Not the first with a hand-like share:
  // at 320×240 a real hand called hand on 49 % of its pixels was passed over for a 416-pixel
  // blob at 69 % (SR305, frame 230536/90, 25.7 → 412 px). A candidate holding the object is
  // the hand whatever layer one says (HandRegionOptions::held_object_bonus).
  hint_ = hint;
  std::optional<Eigen::Matrix3d> rotation = previous_hand_rotation;
  if (!hint.has_centre) {
    frames_since_check_ = 0;
    outscored_checks_ = 0;
  } else if (options_.recheck_every > 0 && ++frames_since_check_ >= options_.recheck_every) {
    hint_.score_alone = true;
    frames_since_check_ = 0;
  }
  const int min_gaussians = options_.init.min_hand_gaussians;
  auto attemptAmount = [&]() {
    HandAmount a;
    if (!input_.mixtures.ok() || pipeline_.handMixture().size() < min_gaussians) return a;
    if (input_.histograms == nullptr) return HandAmount{1.0, 1.0};
    return handAmount(pipeline_.segmented().handDepthMm(), *input_.histograms,
                      pipeline_.segmented().roi(), camera_);
  };
  HandAmount best_amount, last;
  std::size_t best_exclusions = 0;
  for (int attempt_index = 0;; ++attempt_index) {
    HOTRACK_RETURN_IF_ERROR(attempt(hint_, rotation, classifier, ms));
    const HandRegion& region = pipeline_.handRegion();
    if (attempt_index == 0 && hint_.score_alone)
      outscored_checks_ = outscoredElsewhere(region) ? outscored_checks_ + 1 : 0;
    if (attempt_index == 0 && !input_.hand_switched && outscored_checks_ >= kChecksToSwitch) {
      outscored_checks_ = 0;
      // Search the frame alone from here, as the first frame is (with its retries).
      hint_.has_centre = false;
      hint_.score_alone = false;
      rotation.reset();
      input_.hand_switched = true;
      attempt_index = -1;
      continue;
    }
    last = attemptAmount();
    const bool searching = region.found && !region.from_hint && options_.input.hand_region.enabled;
    const bool holds_object =
        options_.input.hand_region.held_object_bonus > 0 && region.held_object_mm2 > 0;
    if (!searching || (attempt_index == 0 && (last.share >= kMinHandShare || holds_object))) break;
    if (last.area_mm2 > best_amount.area_mm2) {
      best_amount = last;
      best_exclusions = hint_.excluded_centres_mm.size();
    }
    if (attempt_index >= kCandidateRetries) break;
    hint_.excluded_centres_mm.push_back(region.centre_mm);
  }
  if (best_amount.area_mm2 > last.area_mm2) {  // back to the candidate with the most hand
    hint_.excluded_centres_mm.resize(best_exclusions);
    HOTRACK_RETURN_IF_ERROR(attempt(hint_, rotation, classifier, ms));
  }
  if (input_.hand_switched) {
    // The frame-alone search, with its retries, may come back to the followed hand (the
    // candidate that outscored it called not hand by the classifier): then nothing is
    // switched and the hand is tracked on from its hint, not started again.
    const HandRegion& region = pipeline_.handRegion();
    if (!region.found || (region.centre_mm - hint.centre_mm).norm() <= handLengthMm()) {
      input_.hand_switched = false;
      hint_ = hint;
      HOTRACK_RETURN_IF_ERROR(attempt(hint_, previous_hand_rotation, classifier, ms));
    }
  }
  input_.has_hand = input_.mixtures.ok() && pipeline_.handMixture().size() >= min_gaussians;
  if (!input_.has_hand) return Status();

  // The data's self-overlap and the silhouette are part of the visibility stage's time
  // (StageTimes): at 640×480 in clutter the self-overlap was 180 ms that no stage showed
  // (issue 20).
  const Clock::time_point t = Clock::now();
  input_.data_self_overlap =
      dataSelfOverlap(&pipeline_.handMixture(), has_object ? &pipeline_.objectMixture() : nullptr);
  if ((has_object && options_.weights.silhouette > 0) || options_.weights.hand_silhouette > 0) {
    const float* hand_mm = pipeline_.segmented().handDepthMm();
    const float* object_mm = pipeline_.segmented().objectDepthMm();
    foregroundSignedDistance(hand_mm, object_mm != nullptr ? object_mm : hand_mm, camera_.width,
                             camera_.height, pipeline_.segmented().roi(), &silhouette_scratch_,
                             &silhouette_);
    input_.silhouette_px = silhouette_.data();
  }
  ms->visibility += msSince(t);
  return Status();
}

void FrameInputStage::warmUp(PartClassifier* classifier) {
  const int w = camera_.width, h = camera_.height;
  RgbdFrame frame;
  frame.resize(w, h, true);
  std::uint16_t* depth = frame.depthData();
  const double r = 0.2 * std::min(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double dx = x - 0.5 * w, dy = y - 0.5 * h;
      depth[std::size_t(y) * std::size_t(w) + std::size_t(x)] =
          dx * dx + dy * dy <= r * r ? std::uint16_t(500) : std::uint16_t(0);
    }
  }
  std::fill_n(frame.colorData(), std::size_t(w) * std::size_t(h) * 3, std::uint8_t(128));
  input_ = FrameInput();
  input_.pipeline = &pipeline_;
  input_.frame = frame.view();
  if (GmmAccess::segment(pipeline_, input_.frame, camera_, options_.input, HandRegionHint()).ok()) {
    const PartHistogramView* hist = nullptr;
    if (classifier != nullptr &&
        classifier->classify(classifierInput(std::nullopt), &histograms_).ok()) {
      histogram_view_ = histograms_.view();
      hist = &histogram_view_;
    }
    (void)pipeline_.buildMixtures(hist);  // sizes the mixtures; the made-up data are not kept
  }
  if (auto* forest = dynamic_cast<ForestClassifier*>(classifier)) forest->forgetLastFrame();
  input_ = FrameInput();  // the made-up frame's view dies here
  input_.pipeline = &pipeline_;
}

RgbdFrameView FrameInputStage::lastReducedFrame() const {
  return last_reduced_ ? reduced_.view() : RgbdFrameView();
}

int armCentroid(const FrameInput& input, const CameraIntrinsics& camera,
                Eigen::Vector3d* centroid) {
  if (input.histograms == nullptr) return 0;
  const PartHistogramView& h = *input.histograms;
  const float* hand_depth_mm = input.segmented().handDepthMm();
  const PixelRect& roi = input.segmented().roi();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int count = 0;
  for (int y = roi.y; y < roi.y + roi.height; y += 2) {
    for (int x = roi.x; x < roi.x + roi.width; x += 2) {
      const std::size_t i = std::size_t(y) * std::size_t(h.width) + std::size_t(x);
      const float z = hand_depth_mm[i];
      if (!(z > 0)) continue;
      if (largestBin(h.data + i * kNumPartLabels) != int(PartLabel::kArm)) continue;
      sum += camera.backProject(x, y, z);
      ++count;
    }
  }
  if (count > 0) *centroid = sum / double(count);
  return count;
}

}  // namespace hotrack::internal
