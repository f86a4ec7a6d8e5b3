// E_align, E_label and E_val (Eq. 3, Eq. 4, §6) as weighted sums of the terms, and the terms a
// user adds to them (add).
#include <cmath>
#include <memory>
#include <string>

#include "energy/combined_terms.h"
#include "energy/posed_scene.h"
#include "energy/terms.h"
#include "hotrack/energy.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

CombinedEnergy::CombinedEnergy(EnergyKind kind) : kind_(kind) {}

Expected<std::unique_ptr<CombinedEnergy>> CombinedEnergy::create(EnergyKind kind,
                                                                  const EnergyWeights& weights,
                                                                  const EnergyOptions& options) {
  HOTRACK_RETURN_IF_ERROR(weights.validate());
  HOTRACK_RETURN_IF_ERROR(options.validate());
  if (kind != EnergyKind::kAlign && kind != EnergyKind::kLabel && kind != EnergyKind::kVal) {
    return invalidArgument("CombinedEnergy::create: unknown energy kind");
  }
  std::unique_ptr<CombinedEnergy> e(new CombinedEnergy(kind));
  const internal::CombinedTerms terms = internal::combinedTerms(kind);
  for (int i = 0; i < terms.count; ++i) {
    const EnergyTermKind k = terms.kinds[std::size_t(i)];
    const double w = internal::combinedWeight(k, weights);
    if (w == 0.0) continue;  // a term with weight 0 is left out
    auto term = makeEnergyTerm(k, options);
    HOTRACK_RETURN_IF_ERROR(term.status());
    e->terms_.push_back(std::move(term).value());
    e->weights_.push_back(w);
  }
  e->last_values_.assign(e->terms_.size(), 0.0);
  return e;
}

Status CombinedEnergy::add(std::unique_ptr<EnergyTerm> term, double weight) {
  if (term == nullptr) return invalidArgument(std::string(name()) + ".add: the term is null");
  if (!(std::isfinite(weight) && weight >= 0.0 && weight <= kMaxEnergyWeight)) {
    return invalidArgument(std::string(name()) + ".add: weight of '" + term->name() +
                           "' = " + std::to_string(weight) +
                           ": must be finite and >= 0, at most 1e6 (kMaxEnergyWeight)");
  }
  if (weight == 0.0) return Status();  // as in create(): a term with weight 0 is left out
  terms_.push_back(std::move(term));
  weights_.push_back(weight);
  last_values_.push_back(0.0);
  return Status();
}

const Status& CombinedEnergy::lastStatus() const {
  for (const std::unique_ptr<EnergyTerm>& term : terms_)
    if (!term->lastStatus().ok()) return term->lastStatus();
  return EnergyTerm::lastStatus();
}

const char* CombinedEnergy::name() const {
  switch (kind_) {
    case EnergyKind::kAlign:
      return "align";
    case EnergyKind::kLabel:
      return "label";
    case EnergyKind::kVal:
      return "val";
  }
  return "unknown";
}

double CombinedEnergy::accumulate(const internal::PosedScene& scene, double weight,
                                  internal::SceneGradient* gradient) {
  double total = 0;
  for (std::size_t k = 0; k < terms_.size(); ++k) {
    const double e = terms_[k]->accumulate(scene, weight * weights_[k], gradient);
    last_values_[k] = e;
    total += weights_[k] * e;
  }
  return total;
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
