// ScenePose, EnergyInputs and the options of the energy terms: construction and validation.
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/option_check.h"
#include "energy/energy_common.h"
#include "energy/pair_kernels.h"
#include "energy/posed_scene.h"
#include "energy/self_overlap.h"
#include "hotrack/energy.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

using internal::fieldError;

Status ScenePose::applyIncrement(const double* delta) {
  if (delta == nullptr) return invalidArgument("ScenePose::applyIncrement: delta is null");
  for (int i = 0; i < kSceneNumParams; ++i) {
    if (!std::isfinite(delta[i])) {
      return fieldError("delta[" + std::to_string(i) + "]", delta[i], "must be finite");
    }
  }
  HOTRACK_RETURN_IF_ERROR(hand.applyIncrement(delta));
  return hotrack::applyIncrement(&object, delta + kSceneObjectOffset);
}

std::array<double, kSceneNumParams> ScenePose::toVector() const {
  std::array<double, kSceneNumParams> v{};
  const auto h = hand.toVector();
  for (int i = 0; i < kHandNumDofs; ++i) v[std::size_t(i)] = h[std::size_t(i)];
  const Eigen::Vector3d r = object.axisAngle();
  for (int k = 0; k < 3; ++k) {
    v[std::size_t(kSceneObjectOffset + k)] = object.translation[k];
    v[std::size_t(kSceneObjectOffset + 3 + k)] = r[k];
  }
  return v;
}

bool ScenePose::finite() const {
  if (!hand.translation.allFinite() || !hand.rotation.allFinite()) return false;
  for (double a : hand.angles)
    if (!std::isfinite(a)) return false;
  return object.translation.allFinite() && object.rotation.allFinite();
}

namespace {

Status checkFactors(const float* values, int count, const char* name) {
  if (values == nullptr) return Status();
  for (int i = 0; i < count; ++i) {
    if (!(values[i] >= 0.0f && values[i] <= 1.0f)) {
      return fieldError(std::string("energy inputs: ") + name + "[" + std::to_string(i) + "]",
                        values[i], "must be in [0, 1]");
    }
  }
  return Status();
}

Status checkMixture(const DataMixture* m, const char* name) {
  if (m == nullptr) return Status();
  if (m->paddedSize() < m->size() || m->paddedSize() % DataMixture::kPadding != 0) {
    return invalidArgument(std::string("energy inputs: ") + name +
                           " is not padded (call DataMixture::finish after the last push)");
  }
  return Status();
}

}  // namespace

Status EnergyInputs::validate() const {
  if (hand_model == nullptr) return invalidArgument("energy inputs: hand_model is null");
  HOTRACK_RETURN_IF_ERROR(checkMixture(hand_data, "hand_data"));
  HOTRACK_RETURN_IF_ERROR(checkMixture(object_data, "object_data"));
  const int object_count =
      (object_model == nullptr || object_model->empty()) ? 0 : object_model->gaussianCount();
  HOTRACK_RETURN_IF_ERROR(checkFactors(hand_visibility, kHandNumGaussians, "hand_visibility"));
  HOTRACK_RETURN_IF_ERROR(checkFactors(object_visibility, object_count, "object_visibility"));
  HOTRACK_RETURN_IF_ERROR(checkFactors(occlusion_weights, kHandNumGaussians, "occlusion_weights"));
  if (!previous.finite()) return invalidArgument("energy inputs: previous pose is not finite");
  if (!before_previous.finite()) {
    return invalidArgument("energy inputs: before_previous pose is not finite");
  }
  if (touch_count < 0 || (touch_count > 0 && touches == nullptr)) {
    return invalidArgument("energy inputs: touch_count = " + std::to_string(touch_count) +
                           " with " + (touches ? "a" : "no") + " touch list");
  }
  for (int i = 0; i < touch_count; ++i) {
    const TouchConstraint& t = touches[i];
    // Built only on failure: validate() runs on every evaluation and must not allocate.
    auto name = [i] { return "energy inputs: touches[" + std::to_string(i) + "]"; };
    if (t.hand_gaussian < 0 || t.hand_gaussian >= kHandNumGaussians) {
      return invalidArgument(name() + ".hand_gaussian = " + std::to_string(t.hand_gaussian) +
                             ": must be in [0, 30)");
    }
    if (t.object_gaussian < 0 || t.object_gaussian >= object_count) {
      return invalidArgument(name() + ".object_gaussian = " + std::to_string(t.object_gaussian) +
                             ": must be in [0, " + std::to_string(object_count) + ")");
    }
    if (!std::isfinite(t.target_mm) || t.target_mm < 0) {
      return fieldError(name() + ".target_mm", t.target_mm, "must be finite and >= 0");
    }
  }
  if (!std::isfinite(data_self_overlap)) {
    return invalidArgument("energy inputs: data_self_overlap is not finite");
  }
  return Status();
}

double dataSelfOverlap(const DataMixture* hand_data, const DataMixture* object_data) {
  // Only pairs within reach of each other (energy/self_overlap.h): the tracker calls this once
  // per frame, and all pairs cost O(n²): 13 ms at 4.9k Gaussians, 90 ms at 12.8k (a 640×480
  // frame without QuadtreeOptions::max_leaves), against 1.5 and 6.4 ms over the grid
  // (benchmarks/self_overlap_bench.cc). No allocation once the thread has seen its largest
  // mixture.
  double total = 0;
  for (const DataMixture* m : {hand_data, object_data})
    total += internal::selfOverlapGrid(internal::dataArrays(m));
  return total;
}

EnergyOptions EnergyOptions::paper() {
  EnergyOptions o;
  o.self_overlap_weight = 1.0;
  o.object_self_overlap_weight = -1.0;
  o.normalize_alignment = false;
  return o;
}

EnergyWeights EnergyWeights::paper() {
  EnergyWeights w;
  w.semantic = 3e-7;
  w.silhouette = 0.0;
  w.hand_silhouette = 0.0;
  w.coverage = 0.0;
  return w;
}

Status EnergyOptions::validate() const {
  if (!(std::isfinite(semantic_cutoff_mm) && semantic_cutoff_mm > 0 && semantic_cutoff_mm <= 1e5)) {
    return fieldError("energy.semantic_cutoff_mm", semantic_cutoff_mm, "must be > 0, at most 1e5");
  }
  if (!(self_overlap_weight >= 0.0 && self_overlap_weight <= 1.0)) {
    return fieldError("energy.self_overlap_weight", self_overlap_weight, "must be in [0, 1]");
  }
  if (!(object_self_overlap_weight == -1.0 ||
        (object_self_overlap_weight >= 0.0 && object_self_overlap_weight <= 1.0))) {
    return fieldError("energy.object_self_overlap_weight", object_self_overlap_weight,
                      "must be -1 (as self_overlap_weight) or in [0, 1]");
  }
  if (!(coverage_softness_mm > 0.0 && coverage_softness_mm <= 100.0)) {
    return fieldError("energy.coverage_softness_mm", coverage_softness_mm, "must be in (0, 100]");
  }
  if (!(coverage_outlier_mm > 0.0 && coverage_outlier_mm <= 1000.0)) {
    return fieldError("energy.coverage_outlier_mm", coverage_outlier_mm, "must be in (0, 1000]");
  }
  if (precision != EnergyPrecision::kFast && precision != EnergyPrecision::kReference) {
    return invalidArgument("energy.precision: unknown value");
  }
  return Status();
}

Status EnergyWeights::validate() const {
  const std::pair<const char*, double> fields[] = {{"weights.limits", limits},
                                                   {"weights.temporal", temporal},
                                                   {"weights.semantic", semantic},
                                                   {"weights.contact", contact},
                                                   {"weights.occlusion", occlusion},
                                                   {"weights.silhouette", silhouette},
                                                   {"weights.hand_silhouette", hand_silhouette},
                                                   {"weights.coverage", coverage}};
  for (const auto& [name, value] : fields) {
    if (!(std::isfinite(value) && value >= 0 && value <= kMaxEnergyWeight)) {
      return fieldError(name, value, "must be finite and >= 0, at most 1e6");
    }
  }
  return Status();
}

Status TouchOptions::validate() const {
  if (!(release_factor > 1.0 && release_factor <= 10.0)) {
    return fieldError("touch.release_factor", release_factor, "must be in (1, 10]");
  }
  return Status();
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
