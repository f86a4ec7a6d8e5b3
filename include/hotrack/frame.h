// hotrack/frame.h — RGB-D frames: a non-owning view for the per-frame call, an owning frame
// for sources that produce images.
//
// Depth is 16-bit, one value per pixel along the optical axis, 0 = no reading; multiply by
// depth_scale_mm to get millimetres. Colour, when present, is 8-bit BGR registered to the
// depth image (same size, pixel for pixel).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "hotrack/export.h"
#include "hotrack/status.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

/// A view of a 16-bit single-channel depth image owned by someone else.
struct DepthImageView {
  const std::uint16_t* data = nullptr;
  int width = 0;
  int height = 0;
  std::size_t stride_bytes = 0;  ///< bytes from one row to the next, even; 0 means width · 2

  std::size_t strideBytes() const { return stride_bytes ? stride_bytes : std::size_t(width) * 2; }
  const std::uint16_t* row(int y) const {
    return reinterpret_cast<const std::uint16_t*>(reinterpret_cast<const unsigned char*>(data) +
                                                  std::size_t(y) * strideBytes());
  }
  std::uint16_t at(int x, int y) const { return row(y)[x]; }
};

/// A view of an 8-bit 3-channel BGR image owned by someone else; data == nullptr: no colour.
struct ColorImageView {
  const std::uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  std::size_t stride_bytes = 0;  ///< 0 means width · 3

  std::size_t strideBytes() const { return stride_bytes ? stride_bytes : std::size_t(width) * 3; }
  const std::uint8_t* row(int y) const { return data + std::size_t(y) * strideBytes(); }
  bool empty() const { return data == nullptr; }
};

/// One RGB-D frame as the tracker takes it: nothing is copied, nothing is owned.
struct HOTRACK_EXPORT RgbdFrameView {
  DepthImageView depth;
  ColorImageView color;          ///< optional: empty() when the source has no colour
  double depth_scale_mm = 1.0;   ///< millimetres per depth unit; > 0 (0.125 for some RealSense)
  double timestamp_s = 0.0;      ///< capture time in seconds, increasing within a stream
  std::int64_t index = -1;       ///< frame number within its stream; -1 when unknown

  /// ok, or an error naming what is wrong: a null or empty depth image, a non-positive scale,
  /// a stride smaller than a row, an odd depth stride or a depth image that does not start
  /// 2-byte aligned, a colour image of a different size than the depth image.
  Status validate() const;
  /// Same, and the size must equal width × height (e.g. the camera's).
  Status validate(int expected_width, int expected_height) const;

  /// Depth at (x, y) in millimetres, 0 where there is no reading. Precondition: inside.
  double depthMm(int x, int y) const { return depth.at(x, y) * depth_scale_mm; }
};

/// An RGB-D frame that owns its pixels (tightly packed rows). Reused by frame sources: its
/// buffers keep their capacity, so reading frame after frame into one RgbdFrame does not
/// allocate once the first frame has set the size.
class HOTRACK_EXPORT RgbdFrame {
 public:
  RgbdFrame() = default;

  /// Sets the size; keeps the buffers' capacity. Colour is dropped unless with_color.
  void resize(int width, int height, bool with_color);

  int width() const { return width_; }
  int height() const { return height_; }
  bool hasColor() const { return !color_.empty(); }

  std::uint16_t* depthData() { return depth_.data(); }
  const std::uint16_t* depthData() const { return depth_.data(); }
  std::uint8_t* colorData() { return color_.empty() ? nullptr : color_.data(); }
  const std::uint8_t* colorData() const { return color_.empty() ? nullptr : color_.data(); }

  double depth_scale_mm = 1.0;  ///< millimetres per depth unit; > 0
  double timestamp_s = 0.0;     ///< capture time in seconds
  std::int64_t index = -1;      ///< frame number within its stream

  /// A view of this frame, valid while the frame lives and is not resized.
  RgbdFrameView view() const;

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint16_t> depth_;
  std::vector<std::uint8_t> color_;
};

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
