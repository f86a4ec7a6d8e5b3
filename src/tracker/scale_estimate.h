// The hand's size from the data (issue 19 §5): recordings come without hand.scale. Each
// well-seen frame gives a measure of the scale (the tracker's measureScale); the estimate is an
// upper quantile of the measures so far, because what hides part of the hand (the object, the
// hand itself) only ever shortens what the data show; it is frozen after a number of measures.
#pragma once

#include <array>
#include <cstddef>

namespace hotrack::internal {

class HandScaleEstimate {
 public:
  /// `frames`: measures before the estimate is frozen (1 to kMaxFrames); `quantile`: of the
  /// measures, in [0, 1].
  explicit HandScaleEstimate(int frames = 30, double quantile = 0.75);

  void reset(double scale);
  /// Records one frame's measure (ignored when frozen or not finite); returns the scale to
  /// use from the next frame.
  double add(double measured);
  double scale() const { return scale_; }
  bool frozen() const { return frozen_; }
  int frames() const { return count_; }

  static constexpr int kMaxFrames = 128;

 private:
  int frames_;
  double quantile_;
  std::array<double, kMaxFrames> measures_{};
  std::array<double, kMaxFrames> sorted_{};
  int count_ = 0;
  double scale_ = 1.0;
  bool frozen_ = false;
};

}  // namespace hotrack::internal
