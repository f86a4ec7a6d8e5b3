// Bottom-up quadtree clustering of the depth image into isotropic Gaussians (§5, "Input Depth
// Data"). The image is processed in independent 8×8 blocks; inside one, the statistics of each
// level are summed from the level below (pixel → 2×2 → 4×4 → 8×8), then the whole nodes nearest
// the root become the leaves.
//
// Speed (goal: 0.25 ms for 320×240 on one core): blocks inside the region of interest are read
// in place; only blocks cut by its edge are copied, with the pixels outside it zeroed. The
// statistics are kept in double, so the spread n·Σz² − (Σz)² needs no reference depth.
#include "gmm/quadtree.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

namespace hotrack::internal {

namespace {

constexpr int kLevels = 4;  // pixel, 2×2, 4×4, 8×8
constexpr int kB = kQuadtreeBlock;

// A reading is valid when positive and finite: 0 is "no reading", NaN, negative and infinite
// values are treated the same.
inline bool validDepth(float z) { return z > 0.0f && z <= FLT_MAX; }
inline float cleanDepth(float z) { return validDepth(z) ? z : 0.0f; }

class BlockKernel {
 public:
  BlockKernel(const DepthMmView& depth, const CameraIntrinsics& camera,
              const QuadtreeOptions& options, const PartHistogramView* histograms,
              std::uint8_t default_label, DataMixture* out)
      : depth_(depth),
        hist_(histograms),
        default_label_(default_label),
        out_(out),
        top_(options.max_depth - 1),
        fx_(static_cast<float>(camera.fx)),
        fy_(static_cast<float>(camera.fy)),
        cx_(static_cast<float>(camera.cx)),
        cy_(static_cast<float>(camera.cy)),
        inv_f_(static_cast<float>(2.0 / (camera.fx + camera.fy))) {
    // Spread test without divisions: variance = q/n − (s/n)², so variance < L ⇔ n·q − s² < L·n².
    const double t = options.cluster_threshold;
    limit_ = options.spread_measure == DepthSpreadMeasure::kVariance ? t : t * t;
    for (int level = 0; level < kLevels; ++level) {
      const int pixels = 1 << (2 * level);
      need_[level] = std::max(1.0, std::ceil(options.min_valid_fraction * pixels - 1e-9));
    }
  }

  /// The leaves of the block with top-left pixel (bx, by), pixels outside [x0, x1) × [y0, y1)
  /// counting as invalid.
  void run(int bx, int by, int x0, int x1, int y0, int y1) {
    bx_ = bx;
    by_ = by;
    if (bx >= x0 && by >= y0 && bx + kB <= x1 && by + kB <= y1) {
      pix_ = depth_.data + std::size_t(by) * depth_.width + bx;  // in place
      stride_ = depth_.width;
    } else {
      copyCut(x0, x1, y0, y1);
      pix_ = copy_;
      stride_ = kB;
    }
    if (!sumLevel1()) return;
    for (int level = 2; level <= top_; ++level) sumLevel(level);
    const int g = kB >> top_;
    for (int j = 0; j < g; ++j)
      for (int i = 0; i < g; ++i) emit(top_, i, j);
  }

 private:
  float pixel(int c, int r) const { return cleanDepth(pix_[std::size_t(r) * stride_ + c]); }

  // A block cut by the roi's edge: its pixels inside the roi, 0 elsewhere.
  void copyCut(int x0, int x1, int y0, int y1) {
    for (int r = 0; r < kB; ++r) {
      const int y = by_ + r;
      for (int c = 0; c < kB; ++c) {
        const int x = bx_ + c;
        const bool inside = x >= x0 && x < x1 && y >= y0 && y < y1;
        copy_[r * kB + c] = inside ? depth_.data[std::size_t(y) * depth_.width + x] : 0.0f;
      }
    }
  }

  // Level 1 (2×2) from the pixels: valid pixels n, Σz and Σz² per node, in double so that the
  // spread keeps its precision at any depth and threshold. False when the block has no valid
  // pixel.
  bool sumLevel1() {
    constexpr int g1 = kB / 2;
    const double need1 = need_[1];
    double total = 0;
    for (int j = 0; j < g1; ++j) {
      const float* r0 = pix_ + std::size_t(2 * j) * stride_;
      const float* r1 = r0 + stride_;
      for (int i = 0; i < g1; ++i) {
        const float a = cleanDepth(r0[2 * i]), b = cleanDepth(r0[2 * i + 1]);
        const float c = cleanDepth(r1[2 * i]), d = cleanDepth(r1[2 * i + 1]);
        const double n = double((a > 0.0f) + (b > 0.0f) + (c > 0.0f) + (d > 0.0f));
        const double s = double(a) + double(b) + double(c) + double(d);
        const double q = double(a) * a + double(b) * b + double(c) * c + double(d) * d;
        const int idx = j * g1 + i;
        n_[1][idx] = n;
        s_[1][idx] = s;
        q_[1][idx] = q;
        // A 2×2 node's children are pixels: always whole (valid) or empty (invalid).
        whole_[1][idx] = (n >= need1) & (n * q - s * s < limit_ * n * n);
        whole_or_empty_[1][idx] = whole_[1][idx] | (n == 0);
        total += n;
      }
    }
    return total > 0;
  }

  // Level ≥ 2 from the four nodes below each node.
  void sumLevel(int level) {
    const int g = kB >> level, gc = 2 * g;  // grid sides of this level and the one below
    const double* n = n_[level - 1];
    const double* s = s_[level - 1];
    const double* q = q_[level - 1];
    const std::int32_t* ok = whole_or_empty_[level - 1];
    const double need = need_[level];
    for (int j = 0; j < g; ++j) {
      for (int i = 0; i < g; ++i) {
        const int a = 2 * j * gc + 2 * i, b = a + 1, c = a + gc, d = c + 1;
        const double nn = n[a] + n[b] + n[c] + n[d];
        const double ss = s[a] + s[b] + s[c] + s[d];
        const double qq = q[a] + q[b] + q[c] + q[d];
        const int idx = j * g + i;
        n_[level][idx] = nn;
        s_[level][idx] = ss;
        q_[level][idx] = qq;
        // Whole: every child whole or without valid pixels, enough valid pixels, small spread.
        whole_[level][idx] =
            (ok[a] & ok[b] & ok[c] & ok[d]) & (nn >= need) & (nn * qq - ss * ss < limit_ * nn * nn);
        whole_or_empty_[level][idx] = whole_[level][idx] | (nn == 0);
      }
    }
  }

  void emit(int level, int i, int j) {
    if (level == 0) {  // a pixel: a leaf when valid
      const float z = pixel(i, j);
      if (z > 0.0f) leaf(0, i, j, 1.0f, z);
      return;
    }
    const int g = kB >> level, idx = j * g + i;
    const double n = n_[level][idx];
    if (n == 0) return;
    if (whole_[level][idx]) {
      leaf(level, i, j, static_cast<float>(n), static_cast<float>(s_[level][idx] / n));
      return;
    }
    for (int dj = 0; dj < 2; ++dj)
      for (int di = 0; di < 2; ++di) emit(level - 1, 2 * i + di, 2 * j + dj);
  }

  // Node (i, j) of `level` as a leaf: n valid pixels of mean depth z.
  void leaf(int level, int i, int j, float n, float z) {
    const int side = 1 << level, ox = i * side, oy = j * side;
    // The 2D centre of gravity of the valid pixels (the geometric centre when all are).
    float u = static_cast<float>(bx_ + ox) + 0.5f * static_cast<float>(side - 1);
    float v = static_cast<float>(by_ + oy) + 0.5f * static_cast<float>(side - 1);
    if (n < static_cast<float>(side * side)) {
      float su = 0, sv = 0;
      for (int r = oy; r < oy + side; ++r)
        for (int c = ox; c < ox + side; ++c)
          if (pixel(c, r) > 0.0f) {
            su += static_cast<float>(bx_ + c);
            sv += static_cast<float>(by_ + r);
          }
      u = su / n;
      v = sv / n;
    }
    std::uint8_t label = default_label_;
    float probability = 1.0f;
    if (hist_ != nullptr) labelOf(ox, oy, side, &label, &probability);

    // a: the back-projected side; μ: the back-projected centre pushed a along the viewing ray
    // (§5: "displacing by a in camera viewing direction").
    const float a = static_cast<float>(side) * z * inv_f_;
    const float px = (u - cx_) * z / fx_, py = (v - cy_) * z / fy_;
    const float push = 1.0f + a / std::sqrt(px * px + py * py + z * z);
    out_->push(px * push, py * push, z * push, 0.5f * a, label, probability, u, v, side,
               static_cast<int>(n));
  }

  // §5: "We obtain the best label and its probability by summing over all corresponding
  // per-pixel histograms".
  void labelOf(int ox, int oy, int side, std::uint8_t* label, float* probability) const {
    float sum[kNumPartLabels] = {};
    for (int r = oy; r < oy + side; ++r) {
      for (int c = ox; c < ox + side; ++c) {
        if (!(pixel(c, r) > 0.0f)) continue;
        const float* h =
            hist_->data + (std::size_t(by_ + r) * hist_->width + (bx_ + c)) * kNumPartLabels;
        for (int k = 0; k < kNumPartLabels; ++k) sum[k] += h[k];
      }
    }
    int best = 0;
    float total = 0;
    for (int k = 0; k < kNumPartLabels; ++k) {
      total += sum[k];
      if (sum[k] > sum[best]) best = k;
    }
    // No histogram mass: no information, so the leaf keeps the default label but p = 0 gives
    // it no pull in the semantic term.
    *label = total > 0.0f ? static_cast<std::uint8_t>(best) : default_label_;
    *probability = total > 0.0f ? std::min(1.0f, sum[best] / total) : 0.0f;
  }

  const DepthMmView& depth_;
  const PartHistogramView* hist_;
  std::uint8_t default_label_;
  DataMixture* out_;
  int top_;
  float fx_, fy_, cx_, cy_, inv_f_;
  double limit_ = 0;
  double need_[kLevels] = {};

  int bx_ = 0, by_ = 0;
  const float* pix_ = nullptr;  // the block's top-left pixel, in the image or in copy_
  int stride_ = kB;             // floats from one row of pix_ to the next
  float copy_[kB * kB] = {};
  // Per level from 1 (2×2) up, per node (row-major over the level's grid): valid pixels, Σz,
  // Σz², whether it is whole, and whether it is whole or has no valid pixel.
  double n_[kLevels][kB * kB / 4] = {};
  double s_[kLevels][kB * kB / 4] = {};
  double q_[kLevels][kB * kB / 4] = {};
  std::int32_t whole_[kLevels][kB * kB / 4] = {};
  std::int32_t whole_or_empty_[kLevels][kB * kB / 4] = {};
};

}  // namespace

void appendQuadtreeLeaves(const DepthMmView& depth, const PixelRect& roi,
                          const CameraIntrinsics& camera, const QuadtreeOptions& options,
                          const PartHistogramView* histograms, std::uint8_t default_label,
                          DataMixture* mixture) {
  if (roi.empty()) return;
  BlockKernel kernel(depth, camera, options, histograms, default_label, mixture);
  const int x1 = roi.x + roi.width, y1 = roi.y + roi.height;
  for (int by = roi.y / kB * kB; by < y1; by += kB)
    for (int bx = roi.x / kB * kB; bx < x1; bx += kB) kernel.run(bx, by, roi.x, x1, roi.y, y1);
}

}  // namespace hotrack::internal
