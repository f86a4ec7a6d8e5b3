// forest_frame.h — the forearm's frame of the part forests: the image turned so that the hand
// lies above its forearm.
//
// Why. Depth-difference features are not invariant to turns in the image plane, and a hand
// can appear at any roll: trained in the image's axes, a part forest must learn every finger
// at every roll, which it cannot with the data and size it has (fingers were right on 24–36 %
// of their pixels). Layer one already finds the arm and the hand; the direction from the
// arm's centroid to the hand's is the forearm's direction in the image, and offsets measured
// in that frame see nearly the same hand at any roll (what remains is the wrist's bend).
// Training takes the direction from the true labels, inference from layer one's
// probabilities; the same estimator gives both.
//
// Where the arm does not show (the hand enters the image from its edge, or a sleeve), the
// classifier falls back to the foreground on the image's border (where the forearm leaves the
// image), then to the previous frame's hand axis as projected, then to the last frame it had.
//
// The frame: canonical "up" (0, −1) in the forest's offsets maps to the unit direction
// (ax, ay) from the arm's centroid to the hand's, i.e. c = −ay, s = ax (ProbeFrame, forest.h).
#pragma once

#include <cmath>
#include <optional>

#include "forest/forest.h"

namespace hotrack::internal {

/// Fewer arm or hand pixels (weight) than this, or centroids closer than kMinCentroidGapPx,
/// give no direction: the arm is out of view or the split is noise.
inline constexpr double kMinFrameWeight = 40.0;
inline constexpr double kMinCentroidGapPx = 4.0;
/// When the arm is out of view, the foreground pixels on the image's border stand for it (the
/// forearm leaves the image there): at least this many.
inline constexpr double kMinBorderWeight = 5.0;

/// The frame whose up (0, −1) is the image direction (dx, dy) (not normalised; none when it is
/// shorter than kMinCentroidGapPx).
inline std::optional<ProbeFrame> frameAlong(double dx, double dy) {
  const double gap = std::hypot(dx, dy);
  if (!(gap >= kMinCentroidGapPx)) return std::nullopt;
  ProbeFrame f;
  f.c = static_cast<float>(-dy / gap);
  f.s = static_cast<float>(dx / gap);
  return f;
}

/// Weighted image positions of arm and hand pixels.
struct ForearmCentroids {
  double arm_w = 0, arm_x = 0, arm_y = 0;
  double hand_w = 0, hand_x = 0, hand_y = 0;

  void addArm(double x, double y, double w) { arm_w += w, arm_x += w * x, arm_y += w * y; }
  void addHand(double x, double y, double w) { hand_w += w, hand_x += w * x, hand_y += w * y; }

  /// The forearm's frame, or none (see kMinFrameWeight; `min_arm` replaces it for the arm).
  std::optional<ProbeFrame> frame(double min_arm = kMinFrameWeight) const {
    if (arm_w < min_arm || hand_w < kMinFrameWeight) return std::nullopt;
    return frameAlong(hand_x / hand_w - arm_x / arm_w, hand_y / hand_w - arm_y / arm_w);
  }
};

}  // namespace hotrack::internal
