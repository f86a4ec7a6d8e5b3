// The classifier's reusable output buffer and the input's checks.
#include <algorithm>
#include <cstring>
#include <string>

#include "hotrack/part_classifier.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {

std::string sizeText(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

PixelRect clipRect(const PixelRect& r, int width, int height) {
  const int x0 = std::max(r.x, 0), y0 = std::max(r.y, 0);
  const int x1 = std::min(r.x + std::max(r.width, 0), width);
  const int y1 = std::min(r.y + std::max(r.height, 0), height);
  if (x1 <= x0 || y1 <= y0) return PixelRect();
  return PixelRect{x0, y0, x1 - x0, y1 - y0};
}

PixelRect unite(const PixelRect& a, const PixelRect& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  const int x0 = std::min(a.x, b.x), y0 = std::min(a.y, b.y);
  const int x1 = std::max(a.x + a.width, b.x + b.width);
  const int y1 = std::max(a.y + a.height, b.y + b.height);
  return PixelRect{x0, y0, x1 - x0, y1 - y0};
}

}  // namespace

Status PartClassifierInput::validate() const {
  HOTRACK_RETURN_IF_ERROR(camera.validate());
  HOTRACK_RETURN_IF_ERROR(frame.validate(camera.width, camera.height));
  if (hand_depth.data == nullptr) return invalidArgument("classifier input: hand_depth is null");
  if (hand_depth.width != camera.width || hand_depth.height != camera.height)
    return invalidArgument("classifier input: hand_depth is " +
                           sizeText(hand_depth.width, hand_depth.height) + ", expected " +
                           sizeText(camera.width, camera.height));
  if (!roi.empty() && (roi.x < 0 || roi.y < 0 || roi.x + roi.width > camera.width ||
                       roi.y + roi.height > camera.height))
    return invalidArgument("classifier input: roi " + sizeText(roi.width, roi.height) + " at (" +
                           std::to_string(roi.x) + ", " + std::to_string(roi.y) +
                           ") is not inside the " + sizeText(camera.width, camera.height) +
                           " image");
  return Status();
}

void PartHistograms::reset(int width, int height) {
  width = std::max(width, 0);
  height = std::max(height, 0);
  if (width != width_ || height != height_) {
    // assign() reuses the capacity when it suffices: no allocation for a smaller frame.
    bins_.assign(static_cast<std::size_t>(width) * height * kNumPartLabels, 0.0f);
    width_ = width;
    height_ = height;
    dirty_ = PixelRect();
    return;
  }
  if (dirty_.empty()) return;
  for (int y = dirty_.y; y < dirty_.y + dirty_.height; ++y) {
    float* row = bins_.data() + (static_cast<std::size_t>(y) * width_ + dirty_.x) * kNumPartLabels;
    std::memset(row, 0, sizeof(float) * dirty_.width * kNumPartLabels);
  }
  dirty_ = PixelRect();
}

float* PartHistograms::writable(const PixelRect& region) {
  dirty_ = unite(dirty_, clipRect(region, width_, height_));
  return bins_.empty() ? nullptr : bins_.data();
}

PartLabel PartHistograms::argmax(int x, int y) const {
  const float* bins = pixel(x, y);
  int best = 0;
  for (int k = 1; k < kNumPartLabels; ++k)
    if (bins[k] > bins[best]) best = k;
  return static_cast<PartLabel>(best);
}

PartClassifier::~PartClassifier() = default;

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
