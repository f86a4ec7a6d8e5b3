// model/object_fit.h — the pieces of the object-model fit (private): deterministic random
// numbers, interior sampling of primitive shapes and of point sets, k-means with coverage
// sigmas, and principal-axes corners. ObjectModel (object_model.cc) puts them together.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <random>
#include <vector>

#include "hotrack/object_model.h"
#include "hotrack/scene.h"
#include "hotrack/status.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {
namespace object_fit {

/// The fewest and the most interior samples one fit draws (ObjectFitOptions documents them).
/// The floor keeps few-Gaussian fits steady (with N_o = 1 and 256 samples the centroid of a
/// sphere wanders by a millimetre and its sphere covers only 94 %); the cap bounds the time.
inline constexpr std::size_t kMinSamples = 4096;
inline constexpr std::size_t kMaxSamples = 32768;
/// The largest plausible object size or coordinate, in mm (1 km): beyond it volumes and
/// squared distances lose the precision the fit needs.
inline constexpr double kMaxCoordinateMm = 1e6;

/// A double uniform in [0, 1) from the top 53 bits of one raw engine output. Made here, not by
/// std::uniform_real_distribution, whose algorithm each standard library chooses: this way
/// a seed gives the same numbers with libstdc++, libc++ and MSVC.
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

/// An index uniform in [0, n), n > 0 (bias below 2^-53 · n, irrelevant here).
inline std::size_t uniformIndex(std::mt19937_64& rng, std::size_t n) {
  const auto i = static_cast<std::size_t>(uniform01(rng) * static_cast<double>(n));
  return i < n ? i : n - 1;
}

/// Whether p lies inside (or within tolerance_mm of) a primitive shape centred at the origin.
bool insideShape(const ObjectShapeSpec& spec, const Eigen::Vector3d& p, double tolerance_mm = 0);

/// Appends `count` points drawn uniformly from a primitive's interior. Rejection sampling from
/// the bounding box (no sin/cos: only +, ×, comparisons, so identical on every platform).
/// Precondition: spec validated, shape not none.
void sampleShapeInterior(const ObjectShapeSpec& spec, std::size_t count, std::mt19937_64* rng,
                         std::vector<Eigen::Vector3d>* out);

/// The object's solid as voxels, recovered from points (ObjectPointKind). The voxels the
/// surface passes through count as solid, so the solid may reach up to one voxel beyond the
/// surface (on average about half a voxel: ~1 mm for a dense scan at the automatic size).
struct VoxelSolid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< corner of voxel (0, 0, 0), mm
  double voxel_mm = 1.0;                             ///< voxel edge, mm
  std::array<int, 3> dims{{0, 0, 0}};                ///< voxels along x, y, z
  std::vector<std::uint8_t> solid;                   ///< 1 = object, x fastest
  std::vector<std::size_t> solid_indices;            ///< the indices with solid == 1, ascending
  bool filled_along_lines = false;  ///< the open-surface fallback was used (kSurface only)

  /// Whether p lies in a solid voxel.
  bool contains(const Eigen::Vector3d& p) const;
  /// The volume of the solid voxels, mm³.
  double voxelVolumeMm3() const;
};

/// Voxelises `points` and recovers the solid: occupied voxels, closed by one voxel (dilate,
/// fill, erode) so that small gaps between samples do not leak; kSurface also fills what the
/// surface encloses (flood fill of the outside), and when nothing is enclosed (an open scan)
/// fills instead every voxel lying between occupied voxels along at least two of the three
/// grid axes. voxel_mm = 0 picks the size automatically (ObjectFitOptions::voxel_mm).
/// Errors name "points" or "voxel_mm". Precondition: points finite, at least one.
Expected<VoxelSolid> solidFromPoints(const std::vector<Eigen::Vector3d>& points,
                                     ObjectPointKind kind, double voxel_mm);

/// Appends `count` points uniform in the solid's voxels.
void sampleSolid(const VoxelSolid& solid, std::size_t count, std::mt19937_64* rng,
                 std::vector<Eigen::Vector3d>* out);

/// Fits n Gaussians to `samples` (n ≤ samples.size()): k-means++ start, Lloyd iterations
/// (at most kMaxLloydIterations, stopping when at most 1 in 200 samples changes cell), a
/// centroid outside the object (inside(centroid) false; inside may be empty = convex) moved onto
/// its cell's nearest sample, sigma = coverage_quantile of the cell's distances to the mean
/// (nearest rank), at least 1e-6 of the samples' extent. Weights 1.
inline constexpr int kMaxLloydIterations = 60;
std::vector<IsotropicGaussian> fitGaussians(
    const std::vector<Eigen::Vector3d>& samples, int n, double coverage_quantile,
    std::mt19937_64* rng, const std::function<bool(const Eigen::Vector3d&)>& inside);

/// The corners c0, c1, c2 of the points' principal-axes bounding box (ObjectModel::fromPoints
/// documents the convention). Precondition: at least one point.
std::array<std::optional<Eigen::Vector3d>, 3> principalBoxCorners(
    const std::vector<Eigen::Vector3d>& points);

}  // namespace object_fit
}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
