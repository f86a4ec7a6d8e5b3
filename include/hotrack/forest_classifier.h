// hotrack/forest_classifier.h — the §3 classifier of Sridhar et al. (ECCV 2016): two layers of
// per-pixel random forests over depth-difference features (Shotton et al. 2011). Layer one
// separates hand, arm and background; layer two splits the hand into palm and the five fingers
// with one forest per viewpoint (front, back, thumb side, little-finger side), chosen from the
// hand's rotation in the previous frame. The part forests read their features in the forearm's
// frame: turned by the image direction from layer one's arm to its hand (when the arm does not
// show: from the foreground on the image's border, else the previous rotation's hand axis, else
// the last frame's direction), so that a hand at any roll in the image looks the same to them.
//
// The trained forests ship with the library (models/forest/ in the source tree, installed to
// <prefix>/share/hotrack/forest): hand_arm.htf, parts_front.htf, parts_back.htf,
// parts_thumb.htf, parts_little.htf and parts_any.htf (trained on every viewpoint, used when
// viewpoint selection is off). docs/forest.md says how they were trained and how to retrain.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hotrack/export.h"
#include "hotrack/hand_model.h"
#include "hotrack/hand_region.h"
#include "hotrack/part_classifier.h"
#include "hotrack/segmentation.h"
#include "hotrack/status.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

struct HOTRACK_EXPORT ForestClassifierOptions {
  /// A directory in the shipped layout (the six .htf files above); "" (default):
  /// defaultForestDirectory().
  std::string model_dir;
  /// Pick the part forest by the previous frame's hand rotation (§3); false: parts_any.htf for
  /// every frame (the ablation "without viewpoint selection"). Default true.
  bool viewpoint_selection = true;
  /// Threads of the per-pixel traversal: 1 or 2, default 2 (the caller's and one worker).
  int threads = 2;

  /// ok, or an error naming the field ("forest.threads = 3: must be 1 or 2").
  Status validate() const;
};

/// Where the shipped forests are: $HOTRACK_FOREST_DIR when set, else the installed
/// <prefix>/share/hotrack/forest when it exists, else the source tree's models/forest.
HOTRACK_EXPORT std::string defaultForestDirectory();

/// What the forests see of a labelled frame (for training and evaluation): the tracker's depth
/// cut with the object's pixels removed, as SegmentedFrame::handDepthMm() gives it at run time.
/// depth_mm (width × height): the depth in mm where it is within [range.near_mm, range.far_mm]
/// and the label is not kObject, else 0; object_mask: 255 where the label is kObject with a
/// reading in range, else 0. `labels`: width × height PartLabel values. Returns the number of
/// foreground pixels.
HOTRACK_EXPORT int labelledForeground(const RgbdFrameView& frame, const std::uint8_t* labels,
                                      const DepthRangeOptions& range, std::vector<float>* depth_mm,
                                      std::vector<std::uint8_t>* object_mask);

/// The two-layer forest classifier. Output per hand pixel: P(background), P(arm) from layer
/// one, P(part) = P(hand) · P(part | hand) from layer two (what layer two calls "not hand" goes
/// to background); object pixels (PartClassifierInput::object_mask) get "object" with
/// probability 1.
class HOTRACK_EXPORT ForestClassifier final : public PartClassifier, public HandLikelihood {
 public:
  /// Loads the six forests for a hand of `side`: the forests are trained on right hands, and a
  /// left hand is classified by the mirrored forests (the tracker passes
  /// TrackerOptions::hand_side). Errors name the file and what is wrong with it (missing,
  /// truncated, corrupt, wrong version or endianness, the wrong layer or viewpoint), or an
  /// invalid option or side.
  static Expected<std::unique_ptr<ForestClassifier>> load(
      const ForestClassifierOptions& options = {}, HandSide side = HandSide::kRight);
  ~ForestClassifier() override;

  /// Without a previous rotation (the first frame, after a loss) every viewpoint forest runs
  /// and the most confident one (the largest mean top probability) is kept.
  Status classify(const PartClassifierInput& input, PartHistograms* out) override;
  /// Layer one's P(hand) of the given pixels (HandLikelihood, for the hand finder's
  /// candidates). Errors: null pointers, a negative count, a pixel outside the camera's image,
  /// an invalid camera.
  Status handProbability(const float* depth_mm, const CameraIntrinsics& camera, const int* xs,
                         const int* ys, int count, float* out) override;
  const char* name() const override { return "forest"; }

  /// Re-reads the forests for the other hand (a left hand uses mirrored features). On an error
  /// (the files are gone or damaged) the classifier keeps the forests it had.
  Status setHandSide(HandSide side);
  /// The hand the forests are for (load's `side`, or the last successful setHandSide).
  HandSide handSide() const;

  /// Forces the part forest: a viewpoint, or nullopt (default) for the automatic choice.
  /// For evaluation against the true viewpoint.
  void forceViewpoint(std::optional<HandViewpoint> viewpoint);
  /// The part forest used on the last frame: 0…3 (HandViewpoint), 4 for parts_any, −1 before
  /// the first frame.
  int lastViewpoint() const;
  /// Forgets what the last frame left (its forearm direction, the last viewpoint), as before
  /// the first frame; the buffers keep their size. The tracker calls it after its warm-up.
  void forgetLastFrame();
  /// Node visits of the last frame (all forests, all pixels) and pixels classified.
  long long lastVisits() const;
  int lastPixels() const;

  const ForestClassifierOptions& options() const;

 private:
  struct Impl;
  explicit ForestClassifier(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
