#include "hotrack/frame.h"

#include <cmath>
#include <cstdint>
#include <string>

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

Status RgbdFrameView::validate() const {
  if (depth.data == nullptr) return invalidArgument("frame depth image is null");
  if (depth.width <= 0 || depth.height <= 0)
    return invalidArgument("frame depth image is empty (" + std::to_string(depth.width) + "x" +
                           std::to_string(depth.height) + ")");
  if (depth.stride_bytes != 0 && depth.stride_bytes < std::size_t(depth.width) * 2)
    return invalidArgument("frame depth stride " + std::to_string(depth.stride_bytes) +
                           " bytes is shorter than a row of " + std::to_string(depth.width * 2));
  // Rows of 16-bit values are read as such: an odd stride (or start) would misalign every
  // other row (undefined behaviour, found by tests/fuzz/tracker_fuzz.cc).
  if (depth.stride_bytes % 2 != 0)
    return invalidArgument("frame depth stride " + std::to_string(depth.stride_bytes) +
                           " bytes is odd: rows of 16-bit depth must start 2-byte aligned");
  if (reinterpret_cast<std::uintptr_t>(depth.data) % alignof(std::uint16_t) != 0)
    return invalidArgument("frame depth image does not start 2-byte aligned");
  if (!std::isfinite(depth_scale_mm) || depth_scale_mm <= 0)
    return invalidArgument("frame depth_scale_mm = " + std::to_string(depth_scale_mm) +
                           ": must be > 0");
  if (!color.empty()) {
    if (color.width != depth.width || color.height != depth.height)
      return invalidArgument("frame colour image is " + std::to_string(color.width) + "x" +
                             std::to_string(color.height) + " but depth is " +
                             std::to_string(depth.width) + "x" + std::to_string(depth.height) +
                             ": colour must be registered to depth");
    if (color.stride_bytes != 0 && color.stride_bytes < std::size_t(color.width) * 3)
      return invalidArgument("frame colour stride " + std::to_string(color.stride_bytes) +
                             " bytes is shorter than a row of " + std::to_string(color.width * 3));
  }
  if (!std::isfinite(timestamp_s)) return invalidArgument("frame timestamp_s is not finite");
  return Status();
}

Status RgbdFrameView::validate(int expected_width, int expected_height) const {
  HOTRACK_RETURN_IF_ERROR(validate());
  if (depth.width != expected_width || depth.height != expected_height)
    return invalidArgument("frame depth image is " + std::to_string(depth.width) + "x" +
                           std::to_string(depth.height) + ", expected " +
                           std::to_string(expected_width) + "x" + std::to_string(expected_height));
  return Status();
}

void RgbdFrame::resize(int width, int height, bool with_color) {
  const bool empty = width <= 0 || height <= 0;
  width_ = empty ? 0 : width;
  height_ = empty ? 0 : height;
  const std::size_t pixels = std::size_t(width_) * std::size_t(height_);
  depth_.resize(pixels);
  if (with_color) {
    color_.resize(pixels * 3);
  } else {
    color_.clear();
  }
}

RgbdFrameView RgbdFrame::view() const {
  RgbdFrameView v;
  v.depth.data = depth_.empty() ? nullptr : depth_.data();
  v.depth.width = width_;
  v.depth.height = height_;
  if (!color_.empty()) {
    v.color.data = color_.data();
    v.color.width = width_;
    v.color.height = height_;
  }
  v.depth_scale_mm = depth_scale_mm;
  v.timestamp_s = timestamp_s;
  v.index = index;
  return v;
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
