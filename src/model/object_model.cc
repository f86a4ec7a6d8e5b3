// The rigid object model (§5 of Sridhar et al. 2016): building it from a shape or from points,
// placing it in the camera frame, and the 6-DOF increment the optimiser applies to its pose.
#include "hotrack/object_model.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <utility>

#include "model/object_fit.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

namespace {

std::string valueMessage(const std::string& field, double value, const char* rule) {
  std::ostringstream out;
  out.precision(17);
  out << field << " = " << value << ": " << rule;
  return out.str();
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

// exp([w]×) by Rodrigues' formula; a Taylor expansion near 0 where sin θ / θ loses digits.
Eigen::Matrix3d rotationExp(const Eigen::Vector3d& w) {
  const double theta2 = w.squaredNorm();
  const Eigen::Matrix3d k = skew(w);
  double a = 0, b = 0;  // sin θ / θ and (1 − cos θ) / θ²
  if (theta2 < 1e-8) {  // θ < 1e-4: the next terms are below 1e-17
    a = 1.0 - theta2 / 6.0;
    b = 0.5 - theta2 / 24.0;
  } else {
    const double theta = std::sqrt(theta2);
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  return Eigen::Matrix3d::Identity() + a * k + b * (k * k);
}

// ObjectShapeSpec::validate (sequence.yaml) and the fit accept the same sizes.
static_assert(kMaxObjectSizeMm == object_fit::kMaxCoordinateMm);

Status validateShape(const ObjectShapeSpec& spec) {
  if (spec.shape == ObjectShape::kNone)
    return invalidArgument("shape = none: fromShape needs a box, cylinder or sphere");
  for (int i = 0; i < spec.sizeCount(); ++i) {
    const double s = spec.size_mm[i];
    if (!std::isfinite(s) || s <= 0 || s > object_fit::kMaxCoordinateMm)
      return invalidArgument(valueMessage("size_mm[" + std::to_string(i) + "]", s,
                                          "must be a positive length in mm, at most 1e6"));
  }
  return Status();
}

std::size_t sampleCount(const ObjectFitOptions& options) {
  const std::size_t wanted =
      std::size_t(options.n_gaussians) * std::size_t(options.samples_per_gaussian);
  return std::clamp(wanted, object_fit::kMinSamples, object_fit::kMaxSamples);
}

}  // namespace

// ---- the 6-DOF increment ----

Status applyIncrement(RigidPose* cam_from_object, const double* delta6) {
  if (cam_from_object == nullptr) return invalidArgument("applyIncrement: cam_from_object is null");
  if (delta6 == nullptr) return invalidArgument("applyIncrement: delta6 is null");
  for (int i = 0; i < kObjectDof; ++i)
    if (!std::isfinite(delta6[i]))
      return invalidArgument(
          valueMessage("delta6[" + std::to_string(i) + "]", delta6[i], "must be finite"));
  cam_from_object->translation += Eigen::Vector3d(delta6[0], delta6[1], delta6[2]);
  const Eigen::Matrix3d rotated =
      rotationExp(Eigen::Vector3d(delta6[3], delta6[4], delta6[5])) * cam_from_object->rotation;
  // Re-orthonormalise through the quaternion so rounding does not accumulate over the many
  // increments of a long sequence (§6: 10 iterations per proposal, two proposals per frame).
  cam_from_object->rotation = Eigen::Quaterniond(rotated).normalized().toRotationMatrix();
  return Status();
}

ObjectPointJacobian incrementJacobian(const RigidPose& cam_from_object,
                                      const Eigen::Vector3d& p_object) {
  // p(δ) = exp([δω]×) R p_o + t + δt, so ∂p/∂δt = I and ∂p/∂δω = −[R p_o]× = −[p − t]×.
  ObjectPointJacobian j;
  j.leftCols<3>().setIdentity();
  j.rightCols<3>() = -skew(cam_from_object.rotation * p_object);
  return j;
}

// ---- options ----

Status ObjectFitOptions::validate() const {
  if (n_gaussians < kMinObjectGaussians || n_gaussians > kMaxObjectGaussians)
    return invalidArgument("n_gaussians = " + std::to_string(n_gaussians) + ": must be " +
                           std::to_string(kMinObjectGaussians) + " to " +
                           std::to_string(kMaxObjectGaussians));
  if (seed < 0)
    return invalidArgument("seed = " + std::to_string(seed) + ": must be 0 to 2147483647");
  if (samples_per_gaussian < 16 || samples_per_gaussian > 4096)
    return invalidArgument("samples_per_gaussian = " + std::to_string(samples_per_gaussian) +
                           ": must be 16 to 4096");
  if (!(coverage_quantile >= 0.5 && coverage_quantile <= 1.0))
    return invalidArgument(
        valueMessage("coverage_quantile", coverage_quantile, "must lie in [0.5, 1]"));
  if (!(voxel_mm == 0.0 || (voxel_mm >= 0.01 && voxel_mm <= 1e4)))
    return invalidArgument(
        valueMessage("voxel_mm", voxel_mm, "must be 0 (automatic) or lie in [0.01, 10000] mm"));
  return Status();
}

bool operator==(const ObjectFitOptions& a, const ObjectFitOptions& b) {
  return a.n_gaussians == b.n_gaussians && a.seed == b.seed &&
         a.samples_per_gaussian == b.samples_per_gaussian &&
         a.coverage_quantile == b.coverage_quantile && a.voxel_mm == b.voxel_mm;
}

// ---- the model ----

ObjectModel::ObjectModel(const ObjectShapeSpec& shape, const ObjectFitOptions& options,
                         std::vector<IsotropicGaussian> gaussians,
                         const std::array<std::optional<Eigen::Vector3d>, 3>& corners)
    : shape_(shape),
      options_(options),
      gaussians_(std::move(gaussians)),
      labels_(gaussians_.size(), PartLabel::kObject),
      corners_(corners) {
  // Unused sizes are 0, so that equal shapes compare equal after a file round trip.
  for (int i = shape_.sizeCount(); i < 3; ++i) shape_.size_mm[i] = 0.0;
}

Expected<ObjectModel> ObjectModel::fromShape(const ObjectShapeSpec& spec,
                                             const ObjectFitOptions& options) {
  HOTRACK_RETURN_IF_ERROR(options.validate());
  HOTRACK_RETURN_IF_ERROR(validateShape(spec));
  std::mt19937_64 rng(static_cast<std::uint64_t>(options.seed));
  std::vector<Eigen::Vector3d> samples;
  object_fit::sampleShapeInterior(spec, sampleCount(options), &rng, &samples);
  // Primitives are convex: a centroid of interior samples is inside, but the check is cheap
  // and keeps "every mean inside the object" true even for a degenerate cell.
  auto inside = [&spec](const Eigen::Vector3d& p) { return object_fit::insideShape(spec, p); };
  std::vector<IsotropicGaussian> gaussians = object_fit::fitGaussians(
      samples, options.n_gaussians, options.coverage_quantile, &rng, inside);
  return ObjectModel(spec, options, std::move(gaussians), objectCornersLocal(spec));
}

Expected<ObjectModel> ObjectModel::fromPoints(const std::vector<Eigen::Vector3d>& points,
                                              ObjectPointKind kind,
                                              const ObjectFitOptions& options) {
  HOTRACK_RETURN_IF_ERROR(options.validate());
  if (points.size() < 4)
    return invalidArgument("points: " + std::to_string(points.size()) +
                           " given, at least 4 are needed");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& p = points[i];
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > object_fit::kMaxCoordinateMm)
      return invalidArgument("points[" + std::to_string(i) +
                             "]: not finite or beyond 1e6 mm from the origin");
  }
  Expected<object_fit::VoxelSolid> solid =
      object_fit::solidFromPoints(points, kind, options.voxel_mm);
  if (!solid.ok()) return solid.status();
  std::mt19937_64 rng(static_cast<std::uint64_t>(options.seed));
  std::vector<Eigen::Vector3d> samples;
  object_fit::sampleSolid(*solid, sampleCount(options), &rng, &samples);
  const object_fit::VoxelSolid& s = *solid;
  auto inside = [&s](const Eigen::Vector3d& p) { return s.contains(p); };
  std::vector<IsotropicGaussian> gaussians = object_fit::fitGaussians(
      samples, options.n_gaussians, options.coverage_quantile, &rng, inside);
  return ObjectModel(ObjectShapeSpec(), options, std::move(gaussians),
                     object_fit::principalBoxCorners(points));
}

void ObjectModel::gaussiansInCamera(const RigidPose& cam_from_object,
                                    std::vector<IsotropicGaussian>* out) const {
  if (out == nullptr) return;
  out->resize(gaussians_.size());
  for (std::size_t i = 0; i < gaussians_.size(); ++i) {
    (*out)[i].mean = cam_from_object * gaussians_[i].mean;
    (*out)[i].sigma = gaussians_[i].sigma;
    (*out)[i].weight = gaussians_[i].weight;
  }
}

std::vector<IsotropicGaussian> ObjectModel::gaussiansInCamera(
    const RigidPose& cam_from_object) const {
  std::vector<IsotropicGaussian> out;
  gaussiansInCamera(cam_from_object, &out);
  return out;
}

std::array<std::optional<Eigen::Vector3d>, 3> ObjectModel::cornersInCamera(
    const RigidPose& cam_from_object) const {
  std::array<std::optional<Eigen::Vector3d>, 3> out;
  for (std::size_t i = 0; i < 3; ++i)
    if (corners_[i]) out[i] = cam_from_object * *corners_[i];
  return out;
}

bool ObjectModel::equals(const ObjectModel& other) const {
  if (shape_.shape != other.shape_.shape || shape_.size_mm != other.shape_.size_mm) return false;
  if (options_ != other.options_ || labels_ != other.labels_) return false;
  if (gaussians_.size() != other.gaussians_.size()) return false;
  for (std::size_t i = 0; i < gaussians_.size(); ++i) {
    const IsotropicGaussian& a = gaussians_[i];
    const IsotropicGaussian& b = other.gaussians_[i];
    if (a.mean != b.mean || a.sigma != b.sigma || a.weight != b.weight) return false;
  }
  return corners_ == other.corners_;
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
