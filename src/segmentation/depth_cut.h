// The depth range cut (DepthRangeOptions near_mm … far_mm) on raw depth values: a reading d is
// kept when lo <= d <= hi, the raw values whose d · depth_scale_mm lies in the range (0 never).
// One home for the segmentation, the forests' training samples and their labelled foreground,
// so that the three keep the same pixels; the loops then compare raw values only.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "hotrack/segmentation.h"

namespace hotrack::internal {

struct RawDepthCut {
  std::uint16_t lo = 1;
  std::uint16_t hi = 0;  // lo > hi: the range holds no raw value, nothing is kept
  bool empty() const { return lo > hi; }
  bool keeps(std::uint16_t d) const { return d >= lo && d <= hi; }
};

inline RawDepthCut rawDepthCut(const DepthRangeOptions& range, double depth_scale_mm) {
  const double lo = std::max(1.0, std::ceil(range.near_mm / depth_scale_mm));
  const double hi = std::min(65535.0, std::floor(range.far_mm / depth_scale_mm));
  RawDepthCut cut;
  if (lo > hi) return cut;
  cut.lo = static_cast<std::uint16_t>(lo);
  cut.hi = static_cast<std::uint16_t>(hi);
  return cut;
}

}  // namespace hotrack::internal
