// Private pieces of the colour segmentation (§3): BGR→HSV conversion into reused buffers, the
// per-pixel HSV test as lookup tables, and the removal of small blobs.
#pragma once

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "hotrack/frame.h"
#include "hotrack/segmentation.h"
#include "hotrack/status.h"

namespace hotrack::internal {

/// HsvRange::validate with the field names prefixed by `prefix` and, when index >= 0, "[index]"
/// ("object.colors[2].h_low").
Status validateHsvRange(const HsvRange& range, const char* prefix, int index);

/// The HSV pixels of `rect` of a BGR image, in a new Mat (CV_8UC3). Precondition: rect inside.
cv::Mat bgrToHsv(const ColorImageView& color, const PixelRect& rect);
/// The same written into the rect of `dst`, a tightly packed 3-channel image `dst_width` pixels
/// wide; nothing is allocated.
void bgrToHsvInto(const ColorImageView& color, const PixelRect& rect, std::uint8_t* dst,
                  int dst_width);

/// Up to 8 HSV ranges as three 256-entry tables: bit r of hue[h] is set when H = h lies in
/// range r's hue interval (wrap-around included), and so on, so a pixel matches some range when
/// hue[h] & sat[s] & val[v] is not 0 — three loads and two ANDs per pixel.
class HsvMatcher {
 public:
  explicit HsvMatcher(const std::vector<HsvRange>& ranges);
  bool matches(std::uint8_t h, std::uint8_t s, std::uint8_t v) const {
    return (hue_[h] & sat_[s] & val_[v]) != 0;
  }

 private:
  std::array<std::uint8_t, 256> hue_{};
  std::array<std::uint8_t, 256> sat_{};
  std::array<std::uint8_t, 256> val_{};
};

/// Clears the 8-connected blobs of non-zero pixels inside `rect` of `mask` (`width` pixels per
/// row, tightly packed) that have fewer than min_pixels pixels; kept pixels become 255. The vectors
/// are scratch, reused to avoid allocating. Returns the number of kept pixels.
int removeSmallBlobs(std::uint8_t* mask, int width, const PixelRect& rect, int min_pixels,
                     std::vector<std::int32_t>* stack, std::vector<std::int32_t>* blob);

}  // namespace hotrack::internal
