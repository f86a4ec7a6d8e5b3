#include "energy/posed_scene.h"

#include "hotrack/scene.h"

namespace hotrack::internal {

void GaussianBuffer::resize(int n) {
  count = n;
  padded = (n + DataMixture::kPadding - 1) / DataMixture::kPadding * DataMixture::kPadding;
  if (static_cast<int>(x.size()) < padded) {
    for (auto* v : {&x, &y, &z, &sigma2, &weight}) v->resize(std::size_t(padded));
    for (auto* v : {&x_double, &y_double, &z_double}) v->resize(std::size_t(padded));
    label.resize(std::size_t(padded));
  }
  for (int i = n; i < padded; ++i) {
    x[i] = y[i] = z[i] = 0.0f;
    x_double[i] = y_double[i] = z_double[i] = 0.0;
    sigma2[i] = 1.0f;
    weight[i] = 0.0f;
    label[i] = static_cast<std::uint8_t>(PartLabel::kBackground);
  }
}

GaussianArrays GaussianBuffer::arrays() const {
  GaussianArrays a;
  a.x = x.data();
  a.y = y.data();
  a.z = z.data();
  a.sigma2 = sigma2.data();
  a.weight = weight.data();
  a.label = label.data();
  a.x_double = x_double.data();
  a.y_double = y_double.data();
  a.z_double = z_double.data();
  a.count = count;
  a.padded = padded;
  return a;
}

GaussianArrays dataArrays(const DataMixture* mixture) {
  GaussianArrays a;
  if (mixture == nullptr || mixture->empty()) return a;
  a.x = mixture->x();
  a.y = mixture->y();
  a.z = mixture->z();
  a.sigma2 = mixture->sigma2();
  a.weight = mixture->weight();
  a.label = mixture->label();
  a.probability = mixture->probability();
  a.count = mixture->size();
  a.padded = mixture->paddedSize();
  return a;
}

Status PosedScene::prepare(const EnergyInputs& inputs, const ScenePose& pose,
                           bool with_jacobians) {
  HOTRACK_RETURN_IF_ERROR(inputs.validate());
  if (!pose.finite()) return invalidArgument("energy: the pose is not finite");
  const Status posed = inputs.hand_model->evaluate(pose.hand, &kinematics_, with_jacobians);
  // The context only on failure: building the string would allocate on every evaluation.
  if (!posed.ok()) return posed.withContext("energy: hand pose");
  inputs_ = &inputs;
  pose_ = pose;
  with_jacobians_ = with_jacobians;

  hand_arrays_.resize(kHandNumGaussians);
  for (int g = 0; g < kHandNumGaussians; ++g) {
    const IsotropicGaussian& h = kinematics_.gaussians[std::size_t(g)];
    hand_arrays_.x[g] = float(h.mean.x());
    hand_arrays_.y[g] = float(h.mean.y());
    hand_arrays_.z[g] = float(h.mean.z());
    hand_arrays_.x_double[g] = h.mean.x();
    hand_arrays_.y_double[g] = h.mean.y();
    hand_arrays_.z_double[g] = h.mean.z();
    hand_arrays_.sigma2[g] = float(h.sigma * h.sigma);
    hand_arrays_.weight[g] = inputs.hand_visibility ? inputs.hand_visibility[g] : 1.0f;
    hand_arrays_.label[g] = static_cast<std::uint8_t>(inputs.hand_model->gaussian(g).part);
  }

  const ObjectModel* object = inputs.object_model;
  object_count_ = (object == nullptr || object->empty()) ? 0 : object->gaussianCount();
  object_means_.resize(std::size_t(object_count_));
  object_arrays_.resize(object_count_);
  for (int g = 0; g < object_count_; ++g) {
    const IsotropicGaussian& local = object->localGaussians()[std::size_t(g)];
    const Eigen::Vector3d m = pose.object * local.mean;
    object_means_[std::size_t(g)] = m;
    object_arrays_.x[g] = float(m.x());
    object_arrays_.y[g] = float(m.y());
    object_arrays_.z[g] = float(m.z());
    object_arrays_.x_double[g] = m.x();
    object_arrays_.y_double[g] = m.y();
    object_arrays_.z_double[g] = m.z();
    object_arrays_.sigma2[g] = float(local.sigma * local.sigma);
    object_arrays_.weight[g] = inputs.object_visibility ? inputs.object_visibility[g] : 1.0f;
    object_arrays_.label[g] = static_cast<std::uint8_t>(PartLabel::kObject);
  }
  return Status();
}

void SceneGradient::reset(int object_count) {
  hand_mean_.fill(0.0);
  params_.fill(0.0);
  object_count_ = object_count;
  object_mean_.assign(std::size_t(3 * object_count), 0.0);
}

void SceneGradient::chain(const PosedScene& scene, double* out) const {
  for (int k = 0; k < kSceneNumParams; ++k) out[k] = params_[std::size_t(k)];
  // Hand: Σ_g J_gᵀ ∂E/∂μ_g with the 3×26 column-major Jacobians of the Gaussian centres.
  const double* jac = scene.hand().jacobianData() + 3 * kHandNumDofs * kHandNumKeypoints;
  for (int g = 0; g < kHandNumGaussians; ++g, jac += 3 * kHandNumDofs) {
    const double gx = hand_mean_[std::size_t(3 * g)];
    const double gy = hand_mean_[std::size_t(3 * g + 1)];
    const double gz = hand_mean_[std::size_t(3 * g + 2)];
    if (gx == 0.0 && gy == 0.0 && gz == 0.0) continue;
    for (int c = 0; c < kHandNumDofs; ++c) {
      out[c] += jac[3 * c] * gx + jac[3 * c + 1] * gy + jac[3 * c + 2] * gz;
    }
  }
  // Object: ∂p/∂δ = [I | −[p − t]×], so ∂E/∂t = Σ g and ∂E/∂ω = Σ (p − t) × g.
  Eigen::Vector3d dt = Eigen::Vector3d::Zero();
  Eigen::Vector3d dw = Eigen::Vector3d::Zero();
  const Eigen::Vector3d& t = scene.pose().object.translation;
  for (int g = 0; g < object_count_ && g < scene.objectCount(); ++g) {
    const Eigen::Vector3d grad(object_mean_[std::size_t(3 * g)],
                               object_mean_[std::size_t(3 * g + 1)],
                               object_mean_[std::size_t(3 * g + 2)]);
    dt += grad;
    dw += (scene.objectMeans()[std::size_t(g)] - t).cross(grad);
  }
  for (int k = 0; k < 3; ++k) {
    out[kSceneObjectOffset + k] += dt[k];
    out[kSceneObjectOffset + 3 + k] += dw[k];
  }
}

}  // namespace hotrack::internal
