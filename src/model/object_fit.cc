// The object-model fit: interior samples, k-means, coverage sigmas (§5 of Sridhar et al. 2016:
// "automatically fitting a predefined number N_o of Gaussians to its spatial extent, such that
// the one standard deviation spheres model the object's volumetric extent").
//
// Determinism: every number comes from std::mt19937_64 (its output is fixed by the standard)
// through uniform01; the arithmetic is +, −, ×, /, sqrt (correctly rounded in IEEE 754) in a
// fixed order, on scalars rather than Eigen expressions whose summation order may change with
// the vector width. Floating-point contraction into FMA is switched off for clang (GCC does not
// contract in ISO mode, which the build uses), so that ARM and x86 give the same bits.
#if defined(__clang__)
#pragma clang fp contract(off)
#endif

#include "model/object_fit.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {
namespace object_fit {

namespace {

double dist2(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double dx = a.x() - b.x();
  const double dy = a.y() - b.y();
  const double dz = a.z() - b.z();
  return dx * dx + dy * dy + dz * dz;
}

// ---- voxel grid helpers ----

// Padding around the points' bounding box, in voxels: one for the dilation, one so that the
// grid's border is always outside (the flood fill of the exterior starts there).
constexpr int kPad = 2;
// Automatic voxel size: the finest of these levels at which the points occupy at most one
// voxel per kPointsPerVoxel points — densely enough that the occupied voxels form a closed
// shell, which the one-voxel closing then seals.
constexpr double kPointsPerVoxel = 4.0;
constexpr double kFinestFraction = 1.0 / 128.0;  // of the largest extent
constexpr double kCoarsestFraction = 1.0 / 4.0;
constexpr double kLevelFactor = 1.25;
constexpr std::size_t kMaxVoxels = std::size_t(1) << 22;  // ~160³; bounds the working memory
// kSurface: when the flood fill encloses fewer voxels than this fraction of the (dilated) shell,
// the surface is taken as open and filled along grid lines instead.
constexpr double kMinEnclosedFraction = 0.05;

struct Box3 {
  Eigen::Vector3d lo, hi;
};

Box3 boundingBox(const std::vector<Eigen::Vector3d>& points) {
  Box3 b{points.front(), points.front()};
  for (const Eigen::Vector3d& p : points) {
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = std::min(b.lo[a], p[a]);
      b.hi[a] = std::max(b.hi[a], p[a]);
    }
  }
  return b;
}

// The number of distinct voxels of edge h (grid anchored at lo) that hold a point.
std::size_t occupiedVoxels(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& lo,
                           double h) {
  std::vector<std::uint64_t> keys;
  keys.reserve(points.size());
  for (const Eigen::Vector3d& p : points) {
    std::uint64_t key = 0;
    for (int a = 0; a < 3; ++a) {
      // At most 129 voxels per axis at the finest automatic level: 21 bits are plenty.
      const auto i = static_cast<std::uint64_t>(std::floor((p[a] - lo[a]) / h));
      key = (key << 21) | (i & 0x1FFFFF);
    }
    keys.push_back(key);
  }
  std::sort(keys.begin(), keys.end());
  return static_cast<std::size_t>(std::unique(keys.begin(), keys.end()) - keys.begin());
}

double automaticVoxelSize(const std::vector<Eigen::Vector3d>& points, const Box3& box) {
  const double longest = (box.hi - box.lo).maxCoeff();
  std::vector<double> levels;
  for (double h = longest * kFinestFraction; h <= longest * kCoarsestFraction * 1.000001;
       h *= kLevelFactor)
    levels.push_back(h);
  const double limit = static_cast<double>(points.size()) / kPointsPerVoxel;
  // Occupancy falls as the voxels grow: binary search the first level dense enough.
  std::size_t lo = 0, hi = levels.size() - 1;
  if (static_cast<double>(occupiedVoxels(points, box.lo, levels[hi])) > limit) return levels[hi];
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (static_cast<double>(occupiedVoxels(points, box.lo, levels[mid])) <= limit)
      hi = mid;
    else
      lo = mid + 1;
  }
  return levels[lo];
}

class Grid {
 public:
  explicit Grid(const std::array<int, 3>& dims)
      : nx_(dims[0]),
        ny_(dims[1]),
        nz_(dims[2]),
        stride_{{1, std::size_t(nx_), std::size_t(nx_) * std::size_t(ny_)}} {}
  std::size_t size() const { return stride_[2] * std::size_t(nz_); }
  std::size_t index(int x, int y, int z) const {
    return std::size_t(x) + stride_[1] * std::size_t(y) + stride_[2] * std::size_t(z);
  }
  int dim(int axis) const { return axis == 0 ? nx_ : axis == 1 ? ny_ : nz_; }
  std::size_t stride(int axis) const { return stride_[std::size_t(axis)]; }
  std::array<int, 3> coords(std::size_t i) const {
    const int z = static_cast<int>(i / stride_[2]);
    const std::size_t r = i % stride_[2];
    return {{static_cast<int>(r % stride_[1]), static_cast<int>(r / stride_[1]), z}};
  }

  // One pass of a 3-voxel line operation along `axis`: out = in[-1] op in[0] op in[+1], with
  // voxels beyond the grid counted as empty. A cube structuring element is three such passes.
  std::vector<std::uint8_t> linePass(const std::vector<std::uint8_t>& in, int axis,
                                     bool dilate) const {
    std::vector<std::uint8_t> out(in.size());
    const std::size_t s = stride(axis);
    for (int z = 0; z < nz_; ++z) {
      for (int y = 0; y < ny_; ++y) {
        for (int x = 0; x < nx_; ++x) {
          const int c = axis == 0 ? x : axis == 1 ? y : z;
          const std::size_t i = index(x, y, z);
          const std::uint8_t prev = c > 0 ? in[i - s] : 0;
          const std::uint8_t next = c + 1 < dim(axis) ? in[i + s] : 0;
          out[i] = dilate ? std::uint8_t(prev | in[i] | next) : std::uint8_t(prev & in[i] & next);
        }
      }
    }
    return out;
  }
  std::vector<std::uint8_t> cube(std::vector<std::uint8_t> v, bool dilate) const {
    for (int axis = 0; axis < 3; ++axis) v = linePass(v, axis, dilate);
    return v;
  }

  // 1 for every voxel connected (6-neighbourhood, through empty voxels) to the grid's border.
  std::vector<std::uint8_t> exterior(const std::vector<std::uint8_t>& wall) const {
    std::vector<std::uint8_t> out(wall.size(), 0);
    std::vector<std::size_t> stack;
    auto push = [&](std::size_t i) {
      if (!wall[i] && !out[i]) {
        out[i] = 1;
        stack.push_back(i);
      }
    };
    for (int z = 0; z < nz_; ++z)
      for (int y = 0; y < ny_; ++y)
        for (int x = 0; x < nx_; ++x)
          if (x == 0 || y == 0 || z == 0 || x == nx_ - 1 || y == ny_ - 1 || z == nz_ - 1)
            push(index(x, y, z));
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      const std::array<int, 3> c = coords(i);
      for (int axis = 0; axis < 3; ++axis) {
        if (c[std::size_t(axis)] > 0) push(i - stride(axis));
        if (c[std::size_t(axis)] + 1 < dim(axis)) push(i + stride(axis));
      }
    }
    return out;
  }

  // 1 for every voxel that lies between two occupied voxels (inclusive) along at least two of
  // the three axes: a fill for open surfaces that keeps convex shapes whole and leaves
  // L- or U-shaped notches empty (only through-holes, seen across two axes, get filled).
  std::vector<std::uint8_t> lineFill(const std::vector<std::uint8_t>& wall) const {
    std::vector<std::uint8_t> votes(wall.size(), 0);
    for (int axis = 0; axis < 3; ++axis) {
      const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
      const std::size_t s = stride(axis);
      for (int u = 0; u < dim(a1); ++u) {
        for (int v = 0; v < dim(a2); ++v) {
          std::array<int, 3> c{{0, 0, 0}};
          c[std::size_t(a1)] = u;
          c[std::size_t(a2)] = v;
          const std::size_t base = index(c[0], c[1], c[2]);
          int first = -1, last = -1;
          for (int k = 0; k < dim(axis); ++k) {
            if (wall[base + s * std::size_t(k)]) {
              if (first < 0) first = k;
              last = k;
            }
          }
          for (int k = first; first >= 0 && k <= last; ++k) ++votes[base + s * std::size_t(k)];
        }
      }
    }
    for (std::uint8_t& v : votes) v = v >= 2 ? 1 : 0;
    return votes;
  }

 private:
  int nx_, ny_, nz_;
  std::array<std::size_t, 3> stride_;
};

std::size_t countOnes(const std::vector<std::uint8_t>& v) {
  return static_cast<std::size_t>(std::count(v.begin(), v.end(), std::uint8_t(1)));
}

}  // namespace

bool insideShape(const ObjectShapeSpec& spec, const Eigen::Vector3d& p, double tolerance_mm) {
  const Eigen::Vector3d h = spec.size_mm / 2.0;
  switch (spec.shape) {
    case ObjectShape::kBox:
      return std::abs(p.x()) <= h.x() + tolerance_mm && std::abs(p.y()) <= h.y() + tolerance_mm &&
             std::abs(p.z()) <= h.z() + tolerance_mm;
    case ObjectShape::kCylinder: {
      const double r = h.x() + tolerance_mm;
      return p.x() * p.x() + p.y() * p.y() <= r * r && std::abs(p.z()) <= h.y() + tolerance_mm;
    }
    case ObjectShape::kSphere: {
      const double r = h.x() + tolerance_mm;
      return p.x() * p.x() + p.y() * p.y() + p.z() * p.z() <= r * r;
    }
    case ObjectShape::kNone: return false;
  }
  return false;
}

void sampleShapeInterior(const ObjectShapeSpec& spec, std::size_t count, std::mt19937_64* rng,
                         std::vector<Eigen::Vector3d>* out) {
  const Eigen::Vector3d h = spec.size_mm / 2.0;
  auto symmetric = [rng](double half) { return (2.0 * uniform01(*rng) - 1.0) * half; };
  out->reserve(out->size() + count);
  std::size_t made = 0;
  while (made < count) {
    switch (spec.shape) {
      case ObjectShape::kBox: {
        const double x = symmetric(h.x());
        const double y = symmetric(h.y());
        const double z = symmetric(h.z());
        out->emplace_back(x, y, z);
        ++made;
        break;
      }
      case ObjectShape::kCylinder: {  // size_mm = (diameter, height)
        const double x = symmetric(h.x());
        const double y = symmetric(h.x());
        if (x * x + y * y > h.x() * h.x()) break;
        const double z = symmetric(h.y());
        out->emplace_back(x, y, z);
        ++made;
        break;
      }
      case ObjectShape::kSphere: {
        const double x = symmetric(h.x());
        const double y = symmetric(h.x());
        const double z = symmetric(h.x());
        if (x * x + y * y + z * z > h.x() * h.x()) break;
        out->emplace_back(x, y, z);
        ++made;
        break;
      }
      case ObjectShape::kNone: return;
    }
  }
}

bool VoxelSolid::contains(const Eigen::Vector3d& p) const {
  std::array<int, 3> c{{0, 0, 0}};
  for (int a = 0; a < 3; ++a) {
    const double f = std::floor((p[a] - origin[a]) / voxel_mm);
    if (!(f >= 0) || f >= dims[std::size_t(a)]) return false;
    c[std::size_t(a)] = static_cast<int>(f);
  }
  const std::size_t i = std::size_t(c[0]) + std::size_t(dims[0]) * std::size_t(c[1]) +
                        std::size_t(dims[0]) * std::size_t(dims[1]) * std::size_t(c[2]);
  return solid[i] != 0;
}

double VoxelSolid::voxelVolumeMm3() const {
  return static_cast<double>(solid_indices.size()) * voxel_mm * voxel_mm * voxel_mm;
}

Expected<VoxelSolid> solidFromPoints(const std::vector<Eigen::Vector3d>& points,
                                     ObjectPointKind kind, double voxel_mm) {
  if (points.empty()) return invalidArgument("points: empty");
  const Box3 box = boundingBox(points);
  const Eigen::Vector3d extent = box.hi - box.lo;
  if (!(extent.maxCoeff() > 0)) return invalidArgument("points: all points coincide");

  VoxelSolid out;
  out.voxel_mm = voxel_mm > 0 ? voxel_mm : automaticVoxelSize(points, box);
  std::size_t total = 1;
  for (int a = 0; a < 3; ++a) {
    const double n = std::floor(extent[a] / out.voxel_mm) + 1 + 2 * kPad;
    if (n * static_cast<double>(total) > static_cast<double>(kMaxVoxels))
      return invalidArgument("voxel_mm = " + std::to_string(out.voxel_mm) +
                             ": the points' grid would exceed 2^22 voxels; use a larger size");
    out.dims[std::size_t(a)] = static_cast<int>(n);
    total *= static_cast<std::size_t>(n);
  }
  out.origin = box.lo - Eigen::Vector3d::Constant(kPad * out.voxel_mm);
  const Grid grid(out.dims);

  std::vector<std::uint8_t> occupied(grid.size(), 0);
  for (const Eigen::Vector3d& p : points) {
    std::array<int, 3> c{{0, 0, 0}};
    for (int a = 0; a < 3; ++a) {
      const int i = static_cast<int>(std::floor((p[a] - out.origin[a]) / out.voxel_mm));
      c[std::size_t(a)] = std::clamp(i, 0, out.dims[std::size_t(a)] - 1);
    }
    occupied[grid.index(c[0], c[1], c[2])] = 1;
  }

  // Closing by one voxel (dilate, fill, erode): gaps between neighbouring samples up to about
  // two voxels wide do not let the outside in.
  const std::vector<std::uint8_t> wall = grid.cube(occupied, /*dilate=*/true);
  const std::vector<std::uint8_t> outside = grid.exterior(wall);
  std::vector<std::uint8_t> filled(grid.size());
  for (std::size_t i = 0; i < filled.size(); ++i) filled[i] = outside[i] ? 0 : 1;
  if (kind == ObjectPointKind::kSurface) {
    const double wall_count = static_cast<double>(countOnes(wall));
    const double enclosed = static_cast<double>(countOnes(filled)) - wall_count;
    if (enclosed < kMinEnclosedFraction * wall_count) {
      filled = grid.lineFill(wall);
      out.filled_along_lines = true;
    }
  }
  out.solid = grid.cube(filled, /*dilate=*/false);
  // Closing never removes an occupied voxel; keep that true at the grid's edge too.
  for (std::size_t i = 0; i < occupied.size(); ++i)
    if (occupied[i]) out.solid[i] = 1;
  for (std::size_t i = 0; i < out.solid.size(); ++i)
    if (out.solid[i]) out.solid_indices.push_back(i);
  return out;
}

void sampleSolid(const VoxelSolid& solid, std::size_t count, std::mt19937_64* rng,
                 std::vector<Eigen::Vector3d>* out) {
  if (solid.solid_indices.empty()) return;
  const Grid grid(solid.dims);
  out->reserve(out->size() + count);
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t v = solid.solid_indices[uniformIndex(*rng, solid.solid_indices.size())];
    const std::array<int, 3> c = grid.coords(v);
    const double x = solid.origin.x() + (c[0] + uniform01(*rng)) * solid.voxel_mm;
    const double y = solid.origin.y() + (c[1] + uniform01(*rng)) * solid.voxel_mm;
    const double z = solid.origin.z() + (c[2] + uniform01(*rng)) * solid.voxel_mm;
    out->emplace_back(x, y, z);
  }
}

std::vector<IsotropicGaussian> fitGaussians(
    const std::vector<Eigen::Vector3d>& samples, int n, double coverage_quantile,
    std::mt19937_64* rng, const std::function<bool(const Eigen::Vector3d&)>& inside) {
  const std::size_t m = samples.size();
  const auto k = static_cast<std::size_t>(n);
  std::vector<Eigen::Vector3d> centres;
  centres.reserve(k);

  // k-means++ (Arthur & Vassilvitskii 2007): each new centre drawn with probability ∝ its
  // squared distance to the nearest centre so far — spreads the start over the volume.
  std::vector<double> d2(m);
  centres.push_back(samples[uniformIndex(*rng, m)]);
  for (std::size_t i = 0; i < m; ++i) d2[i] = dist2(samples[i], centres[0]);
  while (centres.size() < k) {
    double total = 0;
    for (double d : d2) total += d;
    std::size_t pick = 0;
    if (!(total > 0)) {
      pick = uniformIndex(*rng, m);
    } else {
      const double target = uniform01(*rng) * total;
      double cumulative = 0;
      pick = m;
      for (std::size_t i = 0; i < m; ++i) {
        cumulative += d2[i];
        if (cumulative > target && d2[i] > 0) {
          pick = i;
          break;
        }
      }
      if (pick == m) {  // rounding at the end of the sum: the last sample not yet a centre
        for (std::size_t i = m; i-- > 0;)
          if (d2[i] > 0) {
            pick = i;
            break;
          }
      }
    }
    centres.push_back(samples[pick]);
    for (std::size_t i = 0; i < m; ++i) d2[i] = std::min(d2[i], dist2(samples[i], centres.back()));
  }

  // Lloyd iterations. Ties go to the lower centre index; an empty cell takes the sample
  // farthest from its own centre (from a cell with more than one sample).
  //
  // The assignment skips centres by the triangle inequality (Elkan 2003): with d_a the
  // distance from a sample to its current centre a, a centre j with |c_a − c_j| > 2·d_a is
  // farther than a, so each sample scans a's neighbours in order of distance and stops there.
  // Only the centres within (2 · the cell's farthest member) of a can ever win, so each centre
  // keeps just those, sorted. That makes N_o = 256 about ten times faster than a full scan and
  // gives the same cells as the full scan (exact ties go to the lower index either way).
  std::vector<std::size_t> cell(m, k);
  std::vector<std::size_t> counts(k);
  std::vector<double> cc2(k * k);                // squared centre-centre distances
  std::vector<double> reach2(k);                 // per centre: (2 · its farthest member)²
  std::vector<std::uint32_t> neighbours(k * k);  // per centre: the centres within reach
  std::vector<std::size_t> neighbour_count(k);
  auto assign = [&]() {
    // Distances to the current centres (moved since the last pass) and each cell's reach.
    std::fill(reach2.begin(), reach2.end(), 0.0);
    for (std::size_t i = 0; i < m; ++i) {
      const std::size_t a = cell[i] < k ? cell[i] : 0;
      d2[i] = dist2(samples[i], centres[a]);
      reach2[a] = std::max(reach2[a], 4.0 * d2[i]);
    }
    for (std::size_t a = 0; a < k; ++a) {
      std::uint32_t* list = &neighbours[a * k];
      std::size_t n_list = 0;
      for (std::size_t j = 0; j < k; ++j) {
        cc2[a * k + j] = dist2(centres[a], centres[j]);
        if (j != a && cc2[a * k + j] <= reach2[a]) list[n_list++] = static_cast<std::uint32_t>(j);
      }
      const double* row = &cc2[a * k];
      std::sort(list, list + n_list, [row](std::uint32_t x, std::uint32_t y) {
        return row[x] < row[y] || (row[x] == row[y] && x < y);
      });
      neighbour_count[a] = n_list;
    }
    std::size_t changed = 0;
    for (std::size_t i = 0; i < m; ++i) {
      const std::size_t a = cell[i] < k ? cell[i] : 0;
      std::size_t best = a;
      double best_d2 = d2[i];
      const double reach = 4.0 * best_d2;  // (2·d_a)²
      const std::uint32_t* list = &neighbours[a * k];
      for (std::size_t n_i = 0; n_i < neighbour_count[a]; ++n_i) {
        const std::size_t j = list[n_i];
        if (cc2[a * k + j] > reach) break;
        const double d = dist2(samples[i], centres[j]);
        if (d < best_d2 || (d == best_d2 && j < best)) {
          best_d2 = d;
          best = j;
        }
      }
      if (best != cell[i]) ++changed;
      cell[i] = best;
      d2[i] = best_d2;
    }
    std::fill(counts.begin(), counts.end(), 0);
    for (std::size_t i = 0; i < m; ++i) ++counts[cell[i]];
    return changed;
  };
  for (int iteration = 0; iteration < kMaxLloydIterations; ++iteration) {
    std::size_t changed = assign();
    for (std::size_t j = 0; j < k; ++j) {
      if (counts[j] > 0) continue;
      std::size_t far = m;
      for (std::size_t i = 0; i < m; ++i)
        if (counts[cell[i]] > 1 && (far == m || d2[i] > d2[far])) far = i;
      if (far == m) continue;  // fewer distinct cells than samples allow; leave it
      --counts[cell[far]];
      cell[far] = j;
      counts[j] = 1;
      d2[far] = 0;
      ++changed;
    }
    std::vector<double> sums(3 * k, 0.0);
    for (std::size_t i = 0; i < m; ++i) {
      sums[3 * cell[i] + 0] += samples[i].x();
      sums[3 * cell[i] + 1] += samples[i].y();
      sums[3 * cell[i] + 2] += samples[i].z();
    }
    for (std::size_t j = 0; j < k; ++j) {
      if (counts[j] == 0) continue;
      const double c = static_cast<double>(counts[j]);
      centres[j] = Eigen::Vector3d(sums[3 * j] / c, sums[3 * j + 1] / c, sums[3 * j + 2] / c);
    }
    if (changed * 200 <= m) break;
  }

  // A centroid can leave a non-convex object: put it on its cell's sample nearest to it.
  if (inside) {
    assign();
    for (std::size_t j = 0; j < k; ++j) {
      if (inside(centres[j])) continue;
      std::size_t nearest = m;
      double nearest_d2 = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < m; ++i) {
        if (counts[j] > 0 && cell[i] != j) continue;
        const double d = dist2(samples[i], centres[j]);
        if (d < nearest_d2) {
          nearest_d2 = d;
          nearest = i;
        }
      }
      if (nearest < m) centres[j] = samples[nearest];
    }
  }

  // Sigma: the cells are the final Voronoi cells, so each sample is judged by its nearest mean.
  assign();
  const Box3 box = boundingBox(samples);
  const double floor_sigma = std::max(1e-6 * std::sqrt(dist2(box.lo, box.hi)), 1e-9);
  std::vector<std::vector<double>> distances(k);
  for (std::size_t j = 0; j < k; ++j) distances[j].reserve(counts[j]);
  for (std::size_t i = 0; i < m; ++i) distances[cell[i]].push_back(std::sqrt(d2[i]));
  std::vector<IsotropicGaussian> gaussians(k);
  for (std::size_t j = 0; j < k; ++j) {
    std::vector<double>& d = distances[j];
    double sigma = 0;
    if (d.empty()) {  // a mean no sample is nearest to: reach the nearest sample
      double nearest = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3d& s : samples) nearest = std::min(nearest, dist2(s, centres[j]));
      sigma = std::sqrt(nearest);
    } else {
      const double rank = std::ceil(coverage_quantile * static_cast<double>(d.size()) - 1e-9);
      const std::size_t r =
          std::min(d.size() - 1, static_cast<std::size_t>(std::max(rank, 1.0)) - 1);
      std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(r), d.end());
      sigma = d[r];
    }
    gaussians[j].mean = centres[j];
    gaussians[j].sigma = std::max(sigma, floor_sigma);
    gaussians[j].weight = 1.0;
  }
  return gaussians;
}

std::array<std::optional<Eigen::Vector3d>, 3> principalBoxCorners(
    const std::vector<Eigen::Vector3d>& points) {
  const double n = static_cast<double>(points.size());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points)
    for (int a = 0; a < 3; ++a) mean[a] += p[a];
  for (int a = 0; a < 3; ++a) mean[a] /= n;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) cov(r, c) += (p[r] - mean[r]) * (p[c] - mean[c]);
  cov /= n;

  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);
  // Eigenvalues ascending: x = largest variance, y = middle, z = x × y (right-handed).
  Eigen::Vector3d axes[3] = {solver.eigenvectors().col(2), solver.eigenvectors().col(1),
                             Eigen::Vector3d::Zero()};
  for (int k = 0; k < 2; ++k) {
    Eigen::Index largest = 0;
    axes[k].cwiseAbs().maxCoeff(&largest);
    if (axes[k][largest] < 0) axes[k] = -axes[k];
  }
  axes[2] = axes[0].cross(axes[1]).normalized();

  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const Eigen::Vector3d& p : points) {
    for (int k = 0; k < 3; ++k) {
      const double s = axes[k].dot(p - mean);
      lo[k] = std::min(lo[k], s);
      hi[k] = std::max(hi[k], s);
    }
  }
  const Eigen::Vector3d c0 = mean + lo[0] * axes[0] + lo[1] * axes[1] + lo[2] * axes[2];
  std::array<std::optional<Eigen::Vector3d>, 3> corners;
  corners[0] = c0;
  corners[1] = Eigen::Vector3d(c0 + (hi[0] - lo[0]) * axes[0]);
  corners[2] = Eigen::Vector3d(c0 + (hi[1] - lo[1]) * axes[1]);
  return corners;
}

}  // namespace object_fit
}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
