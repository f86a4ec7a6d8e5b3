#include "segmentation/binary_morphology.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace hotrack::internal {
namespace {

// The half-width of OpenCV's ellipse element in row dy (|dy| <= r): cvRound(r·√(1 − dy²/r²)),
// as cv::getStructuringElement computes it (cvRound rounds half to even, as std::lrint does).
int halfWidth(int r, int dy) {
  const double inv_r2 = 1.0 / (double(r) * double(r));
  return int(std::lrint(double(r) * std::sqrt(double(r * r - dy * dy) * inv_r2)));
}

// One erosion (all set within the element) or dilation (any set) of src's rect into dst's.
// Rows' prefix counts of set pixels make each row's window an O(1) test.
void erodeOrDilate(const std::uint8_t* src, std::uint8_t* dst, int width, const PixelRect& rect,
                   int radius, bool erode, std::vector<std::int32_t>* prefix) {
  const int rw = rect.width, rh = rect.height;
  const std::size_t stride = std::size_t(rw) + 1;
  if (prefix->size() < stride * std::size_t(rh)) prefix->resize(stride * std::size_t(rh));
  for (int y = 0; y < rh; ++y) {
    const std::uint8_t* row = src + std::size_t(rect.y + y) * std::size_t(width) + rect.x;
    std::int32_t* p = prefix->data() + stride * std::size_t(y);
    p[0] = 0;
    for (int x = 0; x < rw; ++x) p[x + 1] = p[x] + (row[x] != 0);
  }
  std::array<int, 31> hw{};
  for (int dy = -radius; dy <= radius; ++dy) hw[std::size_t(dy + radius)] = halfWidth(radius, dy);
  for (int y = 0; y < rh; ++y) {
    std::uint8_t* out = dst + std::size_t(rect.y + y) * std::size_t(width) + rect.x;
    const int y0 = std::max(0, y - radius), y1 = std::min(rh - 1, y + radius);
    for (int x = 0; x < rw; ++x) {
      bool result = erode;
      for (int yy = y0; yy <= y1 && result == erode; ++yy) {
        const int h = hw[std::size_t(yy - y + radius)];
        const int a = std::max(0, x - h), b = std::min(rw, x + h + 1);
        const std::int32_t* p = prefix->data() + stride * std::size_t(yy);
        const std::int32_t set = p[b] - p[a];
        result = erode ? set == b - a : set > 0;
      }
      out[x] = result ? 255 : 0;
    }
  }
}

}  // namespace

void binaryMorphology(std::uint8_t* mask, std::uint8_t* scratch, int width, const PixelRect& rect,
                      MorphologyOp op, int radius, std::vector<std::int32_t>* prefix) {
  if (radius <= 0 || rect.empty()) return;
  radius = std::min(radius, 15);
  const bool open = op == MorphologyOp::kOpen;
  erodeOrDilate(mask, scratch, width, rect, radius, open, prefix);
  erodeOrDilate(scratch, mask, width, rect, radius, !open, prefix);
}

}  // namespace hotrack::internal
