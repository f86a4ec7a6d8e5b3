// The EnergyTerm base (pose the scene once, accumulate, chain) and the two pair-loop terms,
// E_a (Eq. 5) and E_s (Eq. 6–7).
#include <algorithm>
#include <memory>

#include "energy/pair_kernels.h"
#include "energy/posed_scene.h"
#include "energy/reference_kernels.h"
#include "energy/terms.h"
#include "hotrack/energy.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

using internal::GaussianArrays;
using internal::PosedScene;
using internal::SceneGradient;

EnergyTerm::EnergyTerm()
    : scene_(std::make_unique<PosedScene>()), gradient_(std::make_unique<SceneGradient>()) {}

EnergyTerm::~EnergyTerm() = default;

Status EnergyTerm::evaluate(const EnergyInputs& inputs, const ScenePose& pose, double* value,
                            double* gradient) {
  if (value == nullptr) return invalidArgument(std::string(name()) + ": value is null");
  HOTRACK_RETURN_IF_ERROR(scene_->prepare(inputs, pose, gradient != nullptr));
  SceneGradient* g = nullptr;
  if (gradient != nullptr) {
    gradient_->reset(scene_->objectCount());
    g = gradient_.get();
  }
  const double e = accumulate(*scene_, 1.0, g);
  // A problem of the term itself (a PoseTerm's): an error, nothing written.
  if (!lastStatus().ok()) return lastStatus();
  if (g != nullptr) g->chain(*scene_, gradient);
  *value = e;
  return Status();
}

const Status& EnergyTerm::lastStatus() const {
  static const Status ok;
  return ok;
}

Expected<std::unique_ptr<EnergyTerm>> makeEnergyTerm(EnergyTermKind kind,
                                                     const EnergyOptions& options) {
  HOTRACK_RETURN_IF_ERROR(options.validate());
  switch (kind) {
    case EnergyTermKind::kAlignment: return std::unique_ptr<EnergyTerm>(new AlignmentTerm(options));
    case EnergyTermKind::kSemantic: return std::unique_ptr<EnergyTerm>(new SemanticTerm(options));
    case EnergyTermKind::kJointLimits: return std::unique_ptr<EnergyTerm>(new JointLimitTerm());
    case EnergyTermKind::kTemporal: return std::unique_ptr<EnergyTerm>(new TemporalTerm());
    case EnergyTermKind::kContact: return std::unique_ptr<EnergyTerm>(new ContactTerm());
    case EnergyTermKind::kOcclusion: return std::unique_ptr<EnergyTerm>(new OcclusionTerm());
    case EnergyTermKind::kSilhouette: return std::unique_ptr<EnergyTerm>(new SilhouetteTerm());
    case EnergyTermKind::kHandSilhouette:
      return std::unique_ptr<EnergyTerm>(new HandSilhouetteTerm());
    case EnergyTermKind::kCoverage:
      return std::unique_ptr<EnergyTerm>(new DataCoverageTerm(options));
  }
  return invalidArgument("makeEnergyTerm: unknown kind " + std::to_string(static_cast<int>(kind)));
}

namespace {

void overlap(EnergyPrecision precision, const GaussianArrays& rows, const GaussianArrays& cols,
             double* value, double* grad) {
  if (precision == EnergyPrecision::kReference) {
    internal::overlapRowsReference(rows, cols, value, grad);
  } else {
    internal::overlapRows(rows, cols, value, grad);
  }
}

// Adds scale · w_i · row_grad[i] (w_i = 1 without weights) to the mean gradient of each row.
template <typename MeanOf>
void addRowGradients(const GaussianArrays& rows, const double* row_grad, const float* weights,
                     double scale, MeanOf mean_of) {
  for (int i = 0; i < rows.count; ++i) {
    const double s = scale * (weights ? double(weights[i]) : 1.0);
    double* m = mean_of(i);
    m[0] += s * row_grad[3 * i];
    m[1] += s * row_grad[3 * i + 1];
    m[2] += s * row_grad[3 * i + 2];
  }
}

// Σ_i w_i value[i] over the rows.
double weightedSum(const GaussianArrays& rows, const std::vector<double>& value) {
  double total = 0;
  for (int i = 0; i < rows.count; ++i) total += double(rows.weight[i]) * value[std::size_t(i)];
  return total;
}

}  // namespace

AlignmentTerm::AlignmentTerm(const EnergyOptions& options) : options_(options) {}

double AlignmentTerm::accumulate(const PosedScene& scene, double weight,
                                 SceneGradient* gradient) {
  const double data_overlap = scene.inputs().data_self_overlap;
  const double scale = options_.normalize_alignment && data_overlap > 0 ? 1.0 / data_overlap : 1.0;
  weight *= scale;
  const double beta = options_.self_overlap_weight;
  const double beta_object = options_.object_self_overlap_weight >= 0
                                 ? options_.object_self_overlap_weight
                                 : beta;
  double weighted_model = 0;  // Σ over the kinds of β_kind · model part
  Parts parts;
  parts.data = data_overlap;
  for (int kind = 0; kind < 2; ++kind) {
    const bool hand = kind == 0;
    const GaussianArrays model = hand ? scene.handArrays().arrays() : scene.objectArrays().arrays();
    const GaussianArrays data = hand ? scene.handData() : scene.objectData();
    if (model.count == 0) continue;
    row_value_.resize(std::size_t(model.count));
    row_grad_.resize(std::size_t(3 * model.count));
    double* grad = gradient ? row_grad_.data() : nullptr;
    auto mean_of = [&](int i) {
      return hand ? gradient->handMean(i) : gradient->objectMean(i);
    };
    if (hand) {
      // Model–model: Σ_ij w_i w_j O_ij; each pair counts twice in ∂/∂μ_k, hence 2 w_k.
      overlap(options_.precision, model, model, row_value_.data(), grad);
      const double self = weightedSum(model, row_value_);
      parts.model += self;
      weighted_model += beta * self;
      if (grad) addRowGradients(model, grad, model.weight, 2.0 * beta * weight, mean_of);
    } else {
      // Rigid: the object's model–model part has no gradient and changes only with f_i.
      const double self = objectSelfOverlap(scene);
      parts.model += self;
      weighted_model += beta_object * self;
    }
    if (data.count == 0) continue;
    // Data–model: −2 Σ_ij w_i O_ij (data weights 1).
    overlap(options_.precision, model, data, row_value_.data(), grad);
    parts.cross += weightedSum(model, row_value_);
    if (grad) addRowGradients(model, grad, model.weight, -2.0 * weight, mean_of);
  }
  parts_ = parts;
  return scale * (parts.data + weighted_model - 2.0 * parts.cross);
}

double AlignmentTerm::objectSelfOverlap(const PosedScene& scene) {
  const GaussianArrays model = scene.objectArrays().arrays();
  const ObjectModel* object = scene.inputs().object_model;
  // Keyed on the model's own Gaussians too: a model replaced at the same address must not
  // reuse a stale value.
  const std::vector<IsotropicGaussian>& local = object->localGaussians();
  bool same = object == cached_object_ && cached_weights_.size() == std::size_t(model.count) &&
              cached_local_.size() == local.size() &&
              std::equal(cached_weights_.begin(), cached_weights_.end(), model.weight);
  for (std::size_t i = 0; same && i < local.size(); ++i)
    same = local[i].mean == cached_local_[i].mean && local[i].sigma == cached_local_[i].sigma;
  if (same) return cached_self_overlap_;
  // The cache's vectors keep their capacity; they grow only with a larger object model.
  row_value_.resize(std::size_t(model.count));
  overlap(options_.precision, model, model, row_value_.data(), nullptr);
  const double total = weightedSum(model, row_value_);
  cached_object_ = object;
  cached_weights_.assign(model.weight, model.weight + model.count);
  cached_local_.assign(local.begin(), local.end());
  cached_self_overlap_ = total;
  return total;
}

SemanticTerm::SemanticTerm(const EnergyOptions& options) : options_(options) {}

double SemanticTerm::accumulate(const PosedScene& scene, double weight,
                                SceneGradient* gradient) {
  double total = 0;
  for (int kind = 0; kind < 2; ++kind) {
    const bool hand = kind == 0;
    const GaussianArrays model = hand ? scene.handArrays().arrays() : scene.objectArrays().arrays();
    const GaussianArrays data = hand ? scene.handData() : scene.objectData();
    if (model.count == 0 || data.count == 0) continue;
    row_value_.resize(std::size_t(model.count));
    row_grad_.resize(std::size_t(3 * model.count));
    double* grad = gradient ? row_grad_.data() : nullptr;
    if (options_.precision == EnergyPrecision::kReference) {
      internal::semanticRowsReference(model, model.label, data, options_.semantic_cutoff_mm,
                                      row_value_.data(), grad);
    } else {
      internal::semanticRows(model, model.label, data, float(options_.semantic_cutoff_mm),
                             row_value_.data(), grad);
    }
    for (int i = 0; i < model.count; ++i) total += row_value_[std::size_t(i)];
    if (grad) {
      addRowGradients(model, grad, nullptr, weight, [&](int i) {
        return hand ? gradient->handMean(i) : gradient->objectMean(i);
      });
    }
  }
  return total;
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
