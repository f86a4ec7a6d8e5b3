// Two-pass chamfer distance transforms of the foreground and of the background.
#include "tracker/silhouette.h"

#include <algorithm>
#include <cstddef>

namespace hotrack::internal {

namespace {

constexpr float kDiagonal = 1.41421356f;
constexpr float kFar = 1e6f;

// d: 0 at the source pixels, kFar elsewhere on entry; the chamfer distance to the nearest
// source on return.
void chamfer(std::vector<float>& d, int w, int h) {
  auto at = [&](int x, int y) -> float& { return d[std::size_t(y) * w + x]; };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float v = at(x, y);
      if (x > 0) v = std::min(v, at(x - 1, y) + 1.0f);
      if (y > 0) {
        v = std::min(v, at(x, y - 1) + 1.0f);
        if (x > 0) v = std::min(v, at(x - 1, y - 1) + kDiagonal);
        if (x + 1 < w) v = std::min(v, at(x + 1, y - 1) + kDiagonal);
      }
      at(x, y) = v;
    }
  }
  for (int y = h - 1; y >= 0; --y) {
    for (int x = w - 1; x >= 0; --x) {
      float v = at(x, y);
      if (x + 1 < w) v = std::min(v, at(x + 1, y) + 1.0f);
      if (y + 1 < h) {
        v = std::min(v, at(x, y + 1) + 1.0f);
        if (x + 1 < w) v = std::min(v, at(x + 1, y + 1) + kDiagonal);
        if (x > 0) v = std::min(v, at(x - 1, y + 1) + kDiagonal);
      }
      at(x, y) = v;
    }
  }
}

}  // namespace

void foregroundSignedDistance(const float* hand_depth, const float* object_depth, int w, int h,
                              std::vector<float>* scratch, std::vector<float>* out) {
  const std::size_t n = std::size_t(w) * std::size_t(h);
  std::vector<float>& to_fg = *scratch;  // the distance to the foreground
  std::vector<float>& to_bg = *out;      // to the background; then the result, in place
  to_fg.assign(n, kFar);
  to_bg.assign(n, kFar);
  for (std::size_t i = 0; i < n; ++i) {
    const bool fg = hand_depth[i] > 0.0f || object_depth[i] > 0.0f;
    (fg ? to_fg : to_bg)[i] = 0.0f;
  }
  chamfer(to_fg, w, h);
  chamfer(to_bg, w, h);
  for (std::size_t i = 0; i < n; ++i)
    to_bg[i] = to_fg[i] == 0.0f ? to_bg[i] - 0.5f : -(to_fg[i] - 0.5f);
}

}  // namespace hotrack::internal
