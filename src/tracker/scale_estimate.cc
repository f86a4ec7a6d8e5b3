#include "tracker/scale_estimate.h"

#include <algorithm>
#include <cmath>

namespace hotrack::internal {

HandScaleEstimate::HandScaleEstimate(int frames, double quantile)
    : frames_(std::clamp(frames, 1, kMaxFrames)), quantile_(std::clamp(quantile, 0.0, 1.0)) {}

void HandScaleEstimate::reset(double scale) {
  count_ = 0;
  scale_ = scale;
  frozen_ = false;
}

double HandScaleEstimate::add(double measured) {
  if (frozen_ || !std::isfinite(measured) || count_ >= kMaxFrames) return scale_;
  measures_[std::size_t(count_++)] = measured;
  std::copy(measures_.begin(), measures_.begin() + count_, sorted_.begin());
  std::sort(sorted_.begin(), sorted_.begin() + count_);
  // Linear interpolation between the order statistics.
  const double pos = quantile_ * double(count_ - 1);
  const int lo = int(pos);
  const int hi = std::min(lo + 1, count_ - 1);
  scale_ = sorted_[std::size_t(lo)] + (pos - lo) * (sorted_[std::size_t(hi)] - sorted_[std::size_t(lo)]);
  if (count_ >= frames_) frozen_ = true;
  return scale_;
}

}  // namespace hotrack::internal
