// energy/self_overlap.cc — ∫ M² of a data mixture over a uniform grid (self_overlap.h).
//
// The Gaussians are radix-sorted by a linear cell index (x fastest) into structure-of-arrays
// copies, so that a cell's Gaussians are contiguous, and so are those of any three cells
// (cx − 1, cx, cx + 1) of one row of cells: a row of neighbours is one overlapRows call. Each
// unordered pair of adjacent cells is visited once, from the cell that comes first in that order
// (the "forward" 13 of its 26 neighbours: the next cell in x, and four rows of three cells), and
// counted twice (O is symmetric); a cell against itself counts once (all its ordered pairs,
// i = j included, as in the all-pairs sum). The pair loops are E_a's SIMD kernel, overlapRows.
#include "energy/self_overlap.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace hotrack::internal {
namespace {

// Cells per axis at most, so that a cell index stays below 2⁶⁰. A mixture wider than this many
// cells gets larger cells: more pairs computed, none dropped that the cutoff keeps.
constexpr std::int64_t kMaxCellsPerAxis = std::int64_t(1) << 20;

// Grown in large steps: the tracker calls this every frame, with a count that varies.
template <typename T>
void grow(std::vector<T>& v, std::size_t n) {
  if (v.size() < n) v.resize(std::max({n, 2 * v.size(), std::size_t(4096)}));
}

struct Scratch {
  std::vector<std::uint64_t> key, key_swap;       // cell index per Gaussian
  std::vector<std::uint32_t> index, index_swap;   // the Gaussian, in cell order once sorted
  std::vector<float> x, y, z, sigma2, weight;     // the Gaussians in cell order
  std::vector<std::uint64_t> cell_key;            // the occupied cells, ascending
  std::vector<std::uint32_t> cell_start;          // their first Gaussian; one more at the end
  std::vector<double> row_value;
};

Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

// Sorts the first n (key, index) pairs by key: LSD radix sort, 8 bits a pass, as many passes
// as max_key needs (two for up to 65536 cells).
void sortByKey(Scratch& s, std::size_t n, std::uint64_t max_key) {
  for (int shift = 0; shift < 64 && (max_key >> shift) != 0; shift += 8) {
    std::size_t start[257] = {};
    for (std::size_t i = 0; i < n; ++i) ++start[((s.key[i] >> shift) & 255u) + 1];
    for (int b = 0; b < 256; ++b) start[b + 1] += start[b];
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t to = start[(s.key[i] >> shift) & 255u]++;
      s.key_swap[to] = s.key[i];
      s.index_swap[to] = s.index[i];
    }
    s.key.swap(s.key_swap);
    s.index.swap(s.index_swap);
  }
}

// The sorted Gaussians [begin, end) as kernel input.
GaussianArrays slice(const Scratch& s, std::size_t begin, std::size_t end) {
  GaussianArrays g;
  g.x = s.x.data() + begin;
  g.y = s.y.data() + begin;
  g.z = s.z.data() + begin;
  g.sigma2 = s.sigma2.data() + begin;
  g.weight = s.weight.data() + begin;
  g.count = g.padded = static_cast<int>(end - begin);
  return g;
}

// Σ_{i ∈ rows} w_i Σ_{j ∈ cols} w_j O_ij for two ranges of the sorted Gaussians.
double rangeOverlap(Scratch& s, std::size_t rows_begin, std::size_t rows_end,
                    std::size_t cols_begin, std::size_t cols_end) {
  const GaussianArrays rows = slice(s, rows_begin, rows_end);
  overlapRows(rows, slice(s, cols_begin, cols_end), s.row_value.data(), nullptr);
  double sum = 0;
  for (int r = 0; r < rows.count; ++r) sum += double(rows.weight[r]) * s.row_value[std::size_t(r)];
  return sum;
}

}  // namespace

double selfOverlapCellSize(double max_sigma2) {
  // exp(−h² / 2s) = cutoff at s = 2 max σ².
  return 2.0 * std::sqrt(max_sigma2 * std::log(1.0 / kSelfOverlapCutoff));
}

double selfOverlapAllPairs(const GaussianArrays& a) {
  if (a.count <= 0) return 0.0;
  thread_local std::vector<double> row_value;
  grow(row_value, std::size_t(a.count));
  overlapRows(a, a, row_value.data(), nullptr);
  double total = 0;
  for (int i = 0; i < a.count; ++i) total += double(a.weight[i]) * row_value[std::size_t(i)];
  return total;
}

double selfOverlapGrid(const GaussianArrays& a) {
  if (a.count <= 0) return 0.0;
  const std::size_t n = static_cast<std::size_t>(a.count);
  const float* const axis[3] = {a.x, a.y, a.z};
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  double max_sigma2 = 0, check = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], double(axis[k][i]));
      hi[k] = std::max(hi[k], double(axis[k][i]));
      check += double(axis[k][i]);
    }
    max_sigma2 = std::max(max_sigma2, double(a.sigma2[i]));
    check += double(a.sigma2[i]);
  }
  double h = selfOverlapCellSize(max_sigma2);
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  // A NaN or infinite input (check) or no positive σ: no grid to speak of.
  if (!std::isfinite(check) || !(h > 0)) return selfOverlapAllPairs(a);
  h = std::max(h, extent / double(kMaxCellsPerAxis - 1));
  const double inv_h = 1.0 / h;
  std::int64_t dim[3];
  for (int k = 0; k < 3; ++k) dim[k] = std::int64_t((hi[k] - lo[k]) * inv_h) + 1;

  Scratch& s = scratch();
  for (auto* v : {&s.key, &s.key_swap, &s.cell_key}) grow(*v, n);
  for (auto* v : {&s.index, &s.index_swap}) grow(*v, n);
  for (auto* v : {&s.x, &s.y, &s.z, &s.sigma2, &s.weight}) grow(*v, n);
  grow(s.cell_start, n + 1);
  grow(s.row_value, n);
  for (std::size_t i = 0; i < n; ++i) {
    std::int64_t c[3];
    for (int k = 0; k < 3; ++k) {
      c[k] = std::min(dim[k] - 1, std::int64_t((double(axis[k][i]) - lo[k]) * inv_h));
    }
    s.key[i] = std::uint64_t((c[2] * dim[1] + c[1]) * dim[0] + c[0]);
    s.index[i] = static_cast<std::uint32_t>(i);
  }
  sortByKey(s, n, std::uint64_t(dim[0] * dim[1] * dim[2] - 1));
  std::size_t cells = 0;
  for (std::size_t r = 0; r < n; ++r) {
    const std::uint32_t i = s.index[r];
    s.x[r] = a.x[i], s.y[r] = a.y[i], s.z[r] = a.z[i];
    s.sigma2[r] = a.sigma2[i], s.weight[r] = a.weight[i];
    if (r == 0 || s.key[r] != s.key[r - 1]) {
      s.cell_key[cells] = s.key[r];
      s.cell_start[cells++] = static_cast<std::uint32_t>(r);
    }
  }
  s.cell_start[cells] = static_cast<std::uint32_t>(n);

  // The rows of three cells after a cell in cell order: (Δy, Δz) of each.
  constexpr int kForwardRows[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
  const std::uint64_t* const keys = s.cell_key.data();
  double total = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    const std::int64_t key = std::int64_t(keys[c]);
    const std::int64_t cx = key % dim[0], cy = key / dim[0] % dim[1], cz = key / dim[0] / dim[1];
    const std::size_t begin = s.cell_start[c], end = s.cell_start[c + 1];
    total += rangeOverlap(s, begin, end, begin, end);
    double forward = 0;
    if (cx + 1 < dim[0] && c + 1 < cells && std::int64_t(keys[c + 1]) == key + 1)
      forward += rangeOverlap(s, begin, end, end, s.cell_start[c + 2]);
    for (const auto& row : kForwardRows) {
      const std::int64_t y = cy + row[0], z = cz + row[1];
      if (y < 0 || y >= dim[1] || z >= dim[2]) continue;
      const std::int64_t base = (z * dim[1] + y) * dim[0];
      const std::uint64_t first_key = std::uint64_t(base + std::max<std::int64_t>(cx - 1, 0));
      const std::uint64_t last_key = std::uint64_t(base + std::min(cx + 1, dim[0] - 1));
      // Forward rows come after this cell in cell order.
      const std::uint64_t* first = std::lower_bound(keys + c + 1, keys + cells, first_key);
      const std::uint64_t* last = std::upper_bound(first, keys + cells, last_key);
      if (first == last) continue;
      forward += rangeOverlap(s, begin, end, s.cell_start[std::size_t(first - keys)],
                              s.cell_start[std::size_t(last - keys)]);
    }
    total += 2.0 * forward;
  }
  return total;
}

}  // namespace hotrack::internal
