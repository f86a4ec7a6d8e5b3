#include "segmentation/color_mask.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace hotrack::internal {

namespace {

cv::Mat colorMatOf(const ColorImageView& color, const PixelRect& rect) {
  const cv::Mat whole(color.height, color.width, CV_8UC3, const_cast<std::uint8_t*>(color.data),
                      color.strideBytes());
  return whole(cv::Rect(rect.x, rect.y, rect.width, rect.height));
}

}  // namespace

cv::Mat bgrToHsv(const ColorImageView& color, const PixelRect& rect) {
  cv::Mat hsv;
  cv::cvtColor(colorMatOf(color, rect), hsv, cv::COLOR_BGR2HSV);
  return hsv;
}

void bgrToHsvInto(const ColorImageView& color, const PixelRect& rect, std::uint8_t* dst,
                  int dst_width) {
  const std::size_t step = std::size_t(dst_width) * 3;
  cv::Mat out(rect.height, rect.width, CV_8UC3, dst + std::size_t(rect.y) * step + rect.x * 3,
              step);
  // `out` already has the size and type, so cvtColor writes into it without reallocating.
  cv::cvtColor(colorMatOf(color, rect), out, cv::COLOR_BGR2HSV);
}

HsvMatcher::HsvMatcher(const std::vector<HsvRange>& ranges) {
  for (std::size_t r = 0; r < ranges.size() && r < 8; ++r) {
    const HsvRange& range = ranges[r];
    const auto bit = static_cast<std::uint8_t>(1u << r);
    for (int h = 0; h < 180; ++h) {
      const bool in = range.h_low <= range.h_high ? (h >= range.h_low && h <= range.h_high)
                                                  : (h >= range.h_low || h <= range.h_high);
      if (in) hue_[std::size_t(h)] |= bit;
    }
    for (int s = range.s_low; s <= range.s_high; ++s) sat_[std::size_t(s)] |= bit;
    for (int v = range.v_low; v <= range.v_high; ++v) val_[std::size_t(v)] |= bit;
  }
}

int removeSmallBlobs(std::uint8_t* mask, int width, const PixelRect& rect, int min_pixels,
                     std::vector<std::int32_t>* stack, std::vector<std::int32_t>* blob) {
  // Marks while filling: 255 not visited yet, 1 visited, 2 kept. Flood fill with an explicit
  // stack of packed (x, y) (no recursion, no division; no allocation once the vectors have the
  // rect's size).
  constexpr std::uint8_t kVisited = 1, kKept = 2;
  constexpr int kShift = 13;  // x < 8192 (the largest image side)
  const int x0 = rect.x, y0 = rect.y, x1 = rect.x + rect.width, y1 = rect.y + rect.height;
  const auto area = std::size_t(rect.area());
  if (stack->size() < area) stack->resize(area);
  if (blob->size() < area) blob->resize(area);
  std::int32_t* st = stack->data();
  std::int32_t* bl = blob->data();
  int kept = 0;
  for (int y = y0; y < y1; ++y) {
    std::uint8_t* row = mask + std::size_t(y) * width;
    for (int x = x0; x < x1; ++x) {
      // Skip to the next unvisited pixel (std::find is a fast scan over the zeros).
      x = static_cast<int>(std::find(row + x, row + x1, std::uint8_t{255}) - row);
      if (x >= x1) break;
      int top = 0, count = 0;
      st[top++] = (y << kShift) | x;
      row[x] = kVisited;
      while (top > 0) {
        const std::int32_t packed = st[--top];
        bl[count++] = packed;
        const int px = packed & ((1 << kShift) - 1), py = packed >> kShift;
        const bool interior = px > x0 && px < x1 - 1 && py > y0 && py < y1 - 1;
        for (int dy = -1; dy <= 1; ++dy) {
          const int ny = py + dy;
          if (!interior && (ny < y0 || ny >= y1)) continue;
          std::uint8_t* nrow = mask + std::size_t(ny) * width;
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = px + dx;
            if (!interior && (nx < x0 || nx >= x1)) continue;
            if (nrow[nx] == 255) {
              nrow[nx] = kVisited;
              st[top++] = (ny << kShift) | nx;
            }
          }
        }
      }
      const bool keep = count >= min_pixels;
      for (int k = 0; k < count; ++k) {
        const std::int32_t packed = bl[k];
        mask[std::size_t(packed >> kShift) * width + (packed & ((1 << kShift) - 1))] =
            keep ? kKept : 0;
      }
      if (keep) kept += count;
    }
  }
  for (int y = y0; y < y1; ++y) {
    std::uint8_t* row = mask + std::size_t(y) * width;
    for (int x = x0; x < x1; ++x) row[x] = row[x] != 0 ? 255 : 0;
  }
  return kept;
}

}  // namespace hotrack::internal
