// Two-pass chamfer distance transforms of the foreground and of the background, over the
// foreground's region only; outside it the distance grows with the distance to the region.
#include "tracker/silhouette.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace hotrack::internal {

namespace {

constexpr float kDiagonal = 1.41421356f;
constexpr float kFar = 1e6f;
// Pixels around the foreground's region computed exactly: wider than any Gaussian's disc that
// the terms ask to be inside (κσ ≤ 10 px at 300 mm).
constexpr int kMarginPx = 24;

// a, b: 0 at their source pixels, kFar elsewhere on entry; the chamfer distance to the nearest
// source on return. Both images in one sweep: each pixel's value depends on its left
// neighbour's, and two independent chains keep the core busy where one would wait.
void chamfer(float* a, float* b, int w, int h) {
  auto relax = [&](float* d, std::size_t i, std::size_t j, float step) {
    d[i] = std::min(d[i], d[j] + step);
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = std::size_t(y) * w + x;
      for (float* d : {a, b}) {
        if (x > 0) relax(d, i, i - 1, 1.0f);
        if (y > 0) {
          relax(d, i, i - w, 1.0f);
          if (x > 0) relax(d, i, i - w - 1, kDiagonal);
          if (x + 1 < w) relax(d, i, i - w + 1, kDiagonal);
        }
      }
    }
  }
  for (int y = h - 1; y >= 0; --y) {
    for (int x = w - 1; x >= 0; --x) {
      const std::size_t i = std::size_t(y) * w + x;
      for (float* d : {a, b}) {
        if (x + 1 < w) relax(d, i, i + 1, 1.0f);
        if (y + 1 < h) {
          relax(d, i, i + w, 1.0f);
          if (x + 1 < w) relax(d, i, i + w + 1, kDiagonal);
          if (x > 0) relax(d, i, i + w - 1, kDiagonal);
        }
      }
    }
  }
}

}  // namespace

void foregroundSignedDistance(const float* hand_depth, const float* object_depth, int w, int h,
                              const PixelRect& region, std::vector<float>* scratch,
                              std::vector<float>* out) {
  const std::size_t n = std::size_t(w) * std::size_t(h);
  out->resize(n);
  // The region grown by the margin, clipped to the image (the whole image when empty).
  int x0 = 0, y0 = 0, x1 = w, y1 = h;
  if (!region.empty()) {
    x0 = std::max(0, region.x - kMarginPx);
    y0 = std::max(0, region.y - kMarginPx);
    x1 = std::min(w, region.x + region.width + kMarginPx);
    y1 = std::min(h, region.y + region.height + kMarginPx);
  }
  const int rw = x1 - x0, rh = y1 - y0;
  if (rw <= 0 || rh <= 0) return;
  const std::size_t m = std::size_t(rw) * std::size_t(rh);
  scratch->assign(2 * m, kFar);
  float* to_fg = scratch->data();  // the distance to the foreground
  float* to_bg = to_fg + m;        // to the background
  for (int y = 0; y < rh; ++y) {
    for (int x = 0; x < rw; ++x) {
      const std::size_t i = std::size_t(y + y0) * w + std::size_t(x + x0);
      const bool fg = hand_depth[i] > 0.0f || object_depth[i] > 0.0f;
      (fg ? to_fg : to_bg)[std::size_t(y) * rw + x] = 0.0f;
    }
  }
  chamfer(to_fg, to_bg, rw, rh);
  // Inside the grown region: the signed distance; outside it: the value at the region's
  // nearest pixel less the distance to it (the foreground lies inside the region).
  auto signedAt = [&](std::size_t j) {
    return to_fg[j] == 0.0f ? to_bg[j] - 0.5f : -(to_fg[j] - 0.5f);
  };
  for (int y = 0; y < h; ++y) {
    const int cy = std::clamp(y, y0, y1 - 1);
    const float dy = float(y - cy);
    float* row = out->data() + std::size_t(y) * w;
    const std::size_t base = std::size_t(cy - y0) * rw;
    for (int x = 0; x < x0; ++x) {
      const float dx = float(x0 - x);
      row[x] = signedAt(base) - std::sqrt(dx * dx + dy * dy);
    }
    if (dy == 0.0f) {
      for (int x = x0; x < x1; ++x) row[x] = signedAt(base + std::size_t(x - x0));
    } else {
      for (int x = x0; x < x1; ++x) row[x] = signedAt(base + std::size_t(x - x0)) - std::abs(dy);
    }
    for (int x = x1; x < w; ++x) {
      const float dx = float(x - (x1 - 1));
      row[x] = signedAt(base + std::size_t(rw - 1)) - std::sqrt(dx * dx + dy * dy);
    }
  }
}

}  // namespace hotrack::internal
