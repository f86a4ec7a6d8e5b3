// The split search of one node (training_split.h).
#include "forest/training_split.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "forest/training_rng.h"

namespace hotrack::internal {

namespace {

// Samples per block: every candidate of a task runs over one block before the next block, so
// that the block's samples and the crops they probe stay in cache.
constexpr std::size_t kBlock = 512;

// Weighted Shannon entropy (bits) of class counts.
double entropy(const double* weighted, int classes) {
  double total = 0;
  for (int c = 0; c < classes; ++c) total += weighted[c];
  if (total <= 0) return 0;
  double h = 0;
  for (int c = 0; c < classes; ++c)
    if (weighted[c] > 0) h -= weighted[c] * std::log2(weighted[c] / total);
  return h / total;
}

// A point uniform in the disc of radius max_offset_mm.
void disc(TrainingRng& rng, double radius, float* x, float* y) {
  const double r = radius * std::sqrt(rng.uniform());
  const double a = 2.0 * 3.14159265358979323846 * rng.uniform();
  *x = static_cast<float>(r * std::cos(a));
  *y = static_cast<float>(r * std::sin(a));
}

// The node's candidates into `scratch`: offsets, and the samples whose feature values give
// the thresholds (every sample when the node has no more than `thresholds`). A function of
// (seed, tree, node) and the node's size only.
void drawCandidates(const OpenNode& open, const SplitSearch& search, SplitScratch* scratch) {
  const ForestTrainingOptions& options = *search.options;
  TrainingRng rng(streamSeed(options.seed, std::uint64_t(search.tree), std::uint64_t(open.node)));
  const std::size_t n = open.end - open.begin;
  const auto draws = std::size_t(options.thresholds);
  scratch->offsets.assign(std::size_t(options.candidates), Offsets());
  scratch->picks.resize(std::size_t(options.candidates) * draws);
  for (int c = 0; c < options.candidates; ++c) {
    Offsets& o = scratch->offsets[std::size_t(c)];
    const bool unary = rng.uniform() < options.unary_fraction;
    disc(rng, options.max_offset_mm, &o.ux, &o.uy);
    if (!unary) disc(rng, options.max_offset_mm, &o.vx, &o.vy);
    if (n <= draws) continue;
    std::uint32_t* picks = scratch->picks.data() + std::size_t(c) * draws;
    for (std::size_t j = 0; j < draws; ++j) picks[j] = static_cast<std::uint32_t>(rng.below(n));
  }
}

}  // namespace

// Up to 64 thresholds: one pass over the block per threshold, which vectorises (no branch, no
// dependency between samples); more: a branchless binary search.
void binValues(const float* f, std::size_t len, const float* t, std::size_t nt,
               std::int32_t* bins) {
  std::fill(bins, bins + len, 0);
  if (nt <= 64) {
    for (std::size_t j = 0; j < nt; ++j) {
      const float tj = t[j];
      for (std::size_t i = 0; i < len; ++i) bins[i] += tj <= f[i] ? 1 : 0;
    }
    return;
  }
  std::size_t top = 1;
  while (top < nt + 1) top *= 2;
  for (std::size_t i = 0; i < len; ++i) {
    std::size_t bin = 0;
    for (std::size_t step = top / 2; step > 0; step /= 2)
      bin += t[bin + step - 1] <= f[i] ? step : 0;
    bins[i] = static_cast<std::int32_t>(bin);
  }
}

// Per candidate: its thresholds, class counts per threshold bin (bin b = how many thresholds
// are <= f) over the node's samples block by block, then every threshold's gain from prefix
// sums. Only the classes present in the node are counted (deep nodes hold two or three).
Split bestSplit(const TreeSamples& data, const OpenNode& open, int first, int last,
                const SplitSearch& search, SplitScratch* scratch) {
  const ForestTrainingOptions& options = *search.options;
  const std::vector<Sample>& samples = data.samples();
  drawCandidates(open, search, scratch);
  const std::size_t n = open.end - open.begin;
  const auto draws = std::size_t(options.thresholds);
  int slot_of[kMaxClasses], present = 0;
  double parent[kMaxClasses], total = 0;
  for (int k = 0; k < search.classes; ++k) {
    slot_of[k] = -1;
    if (open.counts[std::size_t(k)] == 0) continue;
    slot_of[k] = present;
    parent[present] = double(open.counts[std::size_t(k)]) * search.weights[std::size_t(k)];
    scratch->weight[std::size_t(present)] = search.weights[std::size_t(k)];
    total += parent[present++];
  }
  const double h_parent = entropy(parent, present);
  const std::size_t count = std::size_t(last - first);

  // Thresholds. A node that fits in one block keeps its feature values (no second pass).
  const bool one_block = n <= std::max(kBlock, draws);
  // Each candidate's thresholds padded with +inf to 2^k − 1 values for the branchless search.
  std::size_t pad = 1;
  while (pad < draws + 1) pad *= 2;
  scratch->thresholds.assign(count * pad, std::numeric_limits<float>::infinity());
  scratch->threshold_count.resize(count);
  scratch->values.resize(one_block ? count * n : 0);
  for (std::size_t c = 0; c < count; ++c) {
    const Offsets& o = scratch->offsets[std::size_t(first) + c];
    float* t = scratch->thresholds.data() + c * pad;
    std::size_t nt = 0;
    if (one_block) {
      float* v = scratch->values.data() + c * n;
      for (std::size_t i = 0; i < n; ++i) v[i] = data.feature(samples[open.begin + i], o);
      if (n <= draws) {
        std::copy(v, v + n, t);
        nt = n;
      } else {
        const std::uint32_t* picks = scratch->picks.data() + (std::size_t(first) + c) * draws;
        for (std::size_t j = 0; j < draws; ++j) t[nt++] = v[picks[j]];
      }
    } else {
      const std::uint32_t* picks = scratch->picks.data() + (std::size_t(first) + c) * draws;
      for (std::size_t j = 0; j < draws; ++j)
        t[nt++] = data.feature(samples[open.begin + picks[j]], o);
    }
    std::sort(t, t + nt);
    const std::size_t distinct = std::size_t(std::unique(t, t + nt) - t);
    std::fill(t + distinct, t + pad, std::numeric_limits<float>::infinity());
    scratch->threshold_count[c] = distinct;
  }

  // Counts per (candidate, bin, present class).
  const std::size_t stride = (draws + 1) * std::size_t(present);
  scratch->counts.resize(count * stride);
  for (std::size_t c = 0; c < count; ++c)
    std::fill_n(scratch->counts.data() + c * stride,
                (scratch->threshold_count[c] + 1) * std::size_t(present), 0);
  float block_values[kBlock];
  std::int32_t bins[kBlock], slots[kBlock];
  for (std::size_t b0 = 0; b0 < n; b0 += kBlock) {
    const std::size_t len = std::min(n - b0, kBlock);
    for (std::size_t i = 0; i < len; ++i) slots[i] = slot_of[samples[open.begin + b0 + i].cls()];
    for (std::size_t c = 0; c < count; ++c) {
      const float* f = block_values;
      if (one_block) {
        f = scratch->values.data() + c * n + b0;
      } else {
        const Offsets& o = scratch->offsets[std::size_t(first) + c];
        for (std::size_t i = 0; i < len; ++i)
          block_values[i] = data.feature(samples[open.begin + b0 + i], o);
      }
      binValues(f, len, scratch->thresholds.data() + c * pad, scratch->threshold_count[c], bins);
      std::int64_t* hist = scratch->counts.data() + c * stride;
      for (std::size_t i = 0; i < len; ++i)
        ++hist[std::size_t(bins[i]) * std::size_t(present) + std::size_t(slots[i])];
    }
  }

  Split best;
  for (std::size_t c = 0; c < count; ++c) {
    const std::int64_t* hist = scratch->counts.data() + c * stride;
    const float* t = scratch->thresholds.data() + c * pad;
    std::int64_t left_n[kMaxClasses] = {};
    for (std::size_t j = 0; j < scratch->threshold_count[c]; ++j) {
      double left[kMaxClasses], right[kMaxClasses], wl = 0;
      std::int64_t nl = 0;
      for (int k = 0; k < present; ++k) {
        left_n[k] += hist[j * std::size_t(present) + std::size_t(k)];
        nl += left_n[k];
        left[k] = double(left_n[k]) * scratch->weight[std::size_t(k)];
        right[k] = parent[k] - left[k];
        wl += left[k];
      }
      if (nl == 0 || std::size_t(nl) == n) continue;  // one side empty: no split
      const double gain =
          h_parent - (wl * entropy(left, present) + (total - wl) * entropy(right, present)) / total;
      if (gain > best.gain) {
        best.gain = gain;
        best.candidate = first + int(c);
        best.offsets = scratch->offsets[std::size_t(first) + c];
        best.threshold = t[j];
      }
    }
  }
  return best;
}

}  // namespace hotrack::internal
