// hotrack/object_model.h — the rigid object as a mixture of isotropic Gaussians (Sridhar et
// al., ECCV 2016, §5 "Hand and Object Model"), its 6-DOF pose increment, and its model file.
//
// The paper represents the object "by automatically fitting a predefined number N_o of
// Gaussians to its spatial extent, such that the one standard deviation spheres model the
// object's volumetric extent" (§5). This header builds such a model from a primitive shape
// (box, cylinder, sphere) or from points (a scan or a mesh's vertices), places it in the camera
// frame for a pose `cam_from_object`, and gives the optimiser the object's 6 parameters
// (|X_o| = 6, §5) as an increment and its Jacobian.
//
// How the fit works (object_fit.cc has the details): many points are drawn uniformly from the
// object's interior, Lloyd's k-means (seeded by k-means++) groups them into N_o cells, each
// Gaussian's mean is its cell's centroid (moved onto the nearest interior sample if the
// centroid falls outside a non-convex object), and its sigma is a high quantile
// (coverage_quantile) of its cell's distances to the mean. So the one-sigma spheres cover the
// volume (by default about 98 % of it) and each sphere overshoots the surface by at most its
// cell's reach beyond it. The fit is deterministic under the seed, and meant to give the same
// bits on every platform: the engine is std::mt19937_64 seeded explicitly, the uniform numbers
// are made here from its raw output (std::uniform_real_distribution differs between standard
// libraries), and the arithmetic is scalar in a fixed order. (A point model's corners come
// from Eigen's 3×3 eigensolver and may differ in the last bits between builds.)
//
// Millimetres and radians throughout.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "hotrack/export.h"
#include "hotrack/pose.h"
#include "hotrack/scene.h"
#include "hotrack/status.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

// ---- The object's 6 pose parameters ----

/// The object's number of degrees of freedom, |X_o| = 6 (§5).
inline constexpr int kObjectDof = 6;

/// Applies a 6-parameter increment δ = (δt_x, δt_y, δt_z, δω_x, δω_y, δω_z) to
/// `cam_from_object`, the convention of the pose optimiser:
///   translation ← translation + δt            (δt in mm, camera axes)
///   rotation    ← exp([δω]×) · rotation       (δω an axis-angle vector in rad, camera axes)
/// The rotation is left-multiplied, so it turns the object about its own origin with the axis
/// given in camera coordinates; the rotation is re-orthonormalised afterwards (pose.h's
/// invariant). Error (pose unchanged) when a pointer is null or a δ component is not finite;
/// the message names the component, e.g. "delta6[4]".
HOTRACK_EXPORT Status applyIncrement(RigidPose* cam_from_object, const double* delta6);

/// A 3×6 Jacobian ∂p/∂δ of a camera-frame point p w.r.t. the increment δ of applyIncrement.
/// DontAlign: the same layout and alignment whatever SIMD flags the caller compiles with.
using ObjectPointJacobian =
    Eigen::Matrix<double, 3, kObjectDof, Eigen::ColMajor | Eigen::DontAlign>;

/// ∂p/∂δ at δ = 0 of p = cam_from_object · p_object under applyIncrement:
/// [ I | −[p − t]× ], with t the pose's translation (so p − t = rotation · p_object).
/// The same for a Gaussian's mean (its sigma does not move).
HOTRACK_EXPORT ObjectPointJacobian incrementJacobian(const RigidPose& cam_from_object,
                                                     const Eigen::Vector3d& p_object);

// ---- Fitting options ----

/// Limits of ObjectFitOptions, for validation and for callers that build user interfaces.
inline constexpr int kMinObjectGaussians = 1;
inline constexpr int kMaxObjectGaussians = 256;

/// How the Gaussians are fitted. validate() names the field that is out of range.
struct HOTRACK_EXPORT ObjectFitOptions {
  /// N_o, the number of Gaussians; [1, 256], default 32. The paper finds 12–64 a good
  /// trade-off between accuracy and speed (§5): the tracker's cost grows linearly with it.
  int n_gaussians = 32;
  /// Seed of the std::mt19937_64 engine that draws the samples and the k-means++ start;
  /// [0, 2147483647] (it must fit a model file's 32-bit integer), default 1. Same seed, same
  /// options, same input: identical model on every platform.
  int seed = 1;
  /// Interior samples drawn per Gaussian; [16, 4096], default 256. The total,
  /// n_gaussians · samples_per_gaussian, is kept within [4096, 32768]: at least enough for a
  /// steady few-Gaussian fit, at most what keeps the fit fast (so N_o = 256 gets 128 each). More
  /// samples: steadier sigmas, slower fit (about linear). With the defaults, 30 seeds of box,
  /// cylinder and sphere at N_o = 12, 32, 64 all cover 96.7–98.5 % of the volume; with 128 the
  /// worst seed covers 95.5 %.
  int samples_per_gaussian = 256;
  /// Each sigma is this quantile (nearest rank) of its cell's sample distances to the mean;
  /// [0.5, 1], default 0.98, which covers about that fraction of the volume. 1 covers every
  /// sample of the cell (largest spheres, most overshoot beyond the surface); lower values
  /// trade coverage for tighter spheres.
  double coverage_quantile = 0.98;
  /// Only for fromPoints: the edge of the voxels used to find the object's interior, in mm;
  /// 0 (default) = automatic (the finest size at which the points fill their voxels densely,
  /// between 1/128 and 1/4 of the points' largest extent), else [0.01, 10000]. The grid may
  /// hold at most 2^22 voxels (about 160³; some 60 MB of working memory).
  double voxel_mm = 0.0;

  /// ok, or an invalid-argument error naming the field, e.g. "n_gaussians = 0: must be 1 to 256".
  Status validate() const;
};

HOTRACK_EXPORT bool operator==(const ObjectFitOptions& a, const ObjectFitOptions& b);
inline bool operator!=(const ObjectFitOptions& a, const ObjectFitOptions& b) { return !(a == b); }

/// What a point set passed to ObjectModel::fromPoints samples.
enum class ObjectPointKind {
  /// Points on the object's surface (a scan, a mesh's vertices). The interior is what the
  /// surface encloses; a surface with holes too large to close (an open scan) is filled along
  /// grid lines instead, which keeps convex shapes whole but may also fill through-holes.
  kSurface,
  /// Points inside the object (e.g. a voxelised mesh); they are the object's volume.
  kInterior,
};

// ---- The model ----

/// A rigid object model: N_o isotropic Gaussians in the object's own frame, each labelled
/// PartLabel::kObject, plus the object's annotated corner points (docs/sequence-format.md).
///
/// The model file (YAML as cv::FileStorage writes it, with its `%YAML:1.0` header; or JSON, told
/// by the content; at most 1 MiB, nested a few levels) holds:
///
///   format_version: 1                     required, 1
///   shape: box                            required: box, cylinder, sphere, or none (from points)
///   size_mm: [ 60., 40., 100. ]           primitives only: box 3, cylinder 2, sphere 1 values > 0
///   corners: [ [x, y, z], [x, y, z], [] ] shape none only: c0, c1, c2 in mm, [] = absent
///   n_gaussians: 32                       required, 1 to 256, = the number of gaussians
///   seed: 1                               required, 0 to 2147483647 (provenance)
///   fit: { samples_per_gaussian: 256, coverage_quantile: 0.98, voxel_mm: 0. }
///                                         optional (provenance), ranges as ObjectFitOptions
///   gaussians:                            required: n_gaussians entries
///      - { mean: [ x, y, z ], sigma: s }  mean finite (mm), sigma > 0 (mm)
///
/// A primitive's corners are not stored: they follow from shape and size_mm. Unknown keys are
/// ignored. Gaussian weights are not stored: a model's weights are 1 (the tracker sets them
/// to the visibility factor f_i per frame, §5).
class HOTRACK_EXPORT ObjectModel {
 public:
  /// An empty model: no Gaussians, shape none, no corners.
  ObjectModel() = default;

  /// Fits options.n_gaussians Gaussians to the volume of a primitive shape centred at the
  /// origin (axes as in scene.h). Errors: invalid options (naming the field), shape none, a
  /// size that is not positive and finite or above 10^6 mm (naming "size_mm[i]").
  static Expected<ObjectModel> fromShape(const ObjectShapeSpec& spec,
                                         const ObjectFitOptions& options = ObjectFitOptions());

  /// Fits the Gaussians to the volume that `points` (object frame, mm) describe; see
  /// ObjectPointKind. The model keeps the points' frame. Corners: those of the points'
  /// principal-axes bounding box, in the box convention of docs/sequence-format.md with the
  /// box's x and y along the axes of largest and middle variance (each signed so that its
  /// largest component is positive) and z = x × y; c0 is the box's (−x, −y, −z) corner, c1 the
  /// next along x, c2 the next along y. For equal variances (a cube) the axes are arbitrary.
  /// Errors: invalid options, fewer than 4 points, a point that is not finite or beyond
  /// 10^6 mm (naming "points[i]"), points that all coincide, a voxel grid above 2^22 voxels.
  static Expected<ObjectModel> fromPoints(const std::vector<Eigen::Vector3d>& points,
                                          ObjectPointKind kind,
                                          const ObjectFitOptions& options = ObjectFitOptions());

  /// Reads a model file (format above). Errors: kNotFound when there is no file; kIoError
  /// when it cannot be read; kParseError, with the file name and the key, when its content is
  /// malformed (not YAML or JSON, XML, a missing key, a wrong type, a wrong sequence length, a
  /// value out of range, an integer beyond 32 bits — which cv::FileStorage would silently
  /// wrap —, NUL bytes, more than 1 MiB, nested deeper than a model ever is). Never throws or
  /// crashes, whatever the content.
  static Expected<ObjectModel> load(const std::string& path);

  /// Writes the model file (YAML; JSON when the path ends in ".json"), with every number to 17
  /// significant digits, so that load() gives back an equal model. kIoError naming the file
  /// when it cannot be written; kInvalidArgument for a ".xml" path (XML is not read);
  /// kFailedPrecondition for an empty model.
  Status save(const std::string& path) const;

  bool empty() const { return gaussians_.empty(); }
  /// N_o, the number of Gaussians (0 for an empty model).
  int gaussianCount() const { return static_cast<int>(gaussians_.size()); }
  /// The shape it was fitted to; shape none for a model fitted to points. Unused sizes are 0.
  const ObjectShapeSpec& shape() const { return shape_; }
  /// The options it was fitted with (from the file for a loaded model).
  const ObjectFitOptions& fitOptions() const { return options_; }

  /// The Gaussians in the object's frame; weights 1.
  const std::vector<IsotropicGaussian>& localGaussians() const { return gaussians_; }
  /// One label per Gaussian, all PartLabel::kObject (the label l_i of §5 and Eq. 7).
  const std::vector<PartLabel>& labels() const { return labels_; }
  /// The corner points c0, c1, c2 in the object's frame; absent ones are std::nullopt.
  const std::array<std::optional<Eigen::Vector3d>, 3>& localCorners() const { return corners_; }

  /// The Gaussians placed by `cam_from_object` (means moved, sigmas and weights kept), written
  /// into *out (resized; no allocation once its capacity suffices). Does nothing if out is null.
  void gaussiansInCamera(const RigidPose& cam_from_object,
                         std::vector<IsotropicGaussian>* out) const;
  std::vector<IsotropicGaussian> gaussiansInCamera(const RigidPose& cam_from_object) const;
  /// The corner points placed by `cam_from_object`.
  std::array<std::optional<Eigen::Vector3d>, 3> cornersInCamera(
      const RigidPose& cam_from_object) const;

  /// Exact equality of shape, options, Gaussians, labels and corners.
  bool equals(const ObjectModel& other) const;

 private:
  ObjectModel(const ObjectShapeSpec& shape, const ObjectFitOptions& options,
              std::vector<IsotropicGaussian> gaussians,
              const std::array<std::optional<Eigen::Vector3d>, 3>& corners);

  ObjectShapeSpec shape_;
  ObjectFitOptions options_;
  std::vector<IsotropicGaussian> gaussians_;
  std::vector<PartLabel> labels_;
  std::array<std::optional<Eigen::Vector3d>, 3> corners_;
};

inline bool operator==(const ObjectModel& a, const ObjectModel& b) { return a.equals(b); }
inline bool operator!=(const ObjectModel& a, const ObjectModel& b) { return !a.equals(b); }

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
