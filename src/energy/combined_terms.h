// combined_terms.h — which terms E_align, E_label and E_val sum (Eq. 3, Eq. 4, §6), with which
// weight and in which order: the one source of CombinedEnergy::create and of the energies the
// tracker reports per proposal (src/tracker/tracker.cc, fillEnergies), so that the two cannot
// drift apart.
#pragma once

#include <array>

#include "hotrack/energy.h"

namespace hotrack::internal {

inline constexpr int kEnergyTermKinds = 9;

/// A combined energy's terms in summation order.
struct CombinedTerms {
  int count = 0;
  std::array<EnergyTermKind, kEnergyTermKinds> kinds{};
};

/// E_a and E_p in all three; E_s in E_label; E_t, E_c, E_o in E_align; E_d, E_f and E_fh in both
/// proposals' objectives but not in E_val (the selection compares data fits, §6).
inline CombinedTerms combinedTerms(EnergyKind kind) {
  CombinedTerms t;
  auto add = [&](EnergyTermKind k) { t.kinds[std::size_t(t.count++)] = k; };
  add(EnergyTermKind::kAlignment);
  if (kind == EnergyKind::kLabel) add(EnergyTermKind::kSemantic);
  add(EnergyTermKind::kJointLimits);
  if (kind == EnergyKind::kAlign) {
    add(EnergyTermKind::kTemporal);
    add(EnergyTermKind::kContact);
    add(EnergyTermKind::kOcclusion);
  }
  if (kind != EnergyKind::kVal) {
    add(EnergyTermKind::kCoverage);
    add(EnergyTermKind::kSilhouette);
    add(EnergyTermKind::kHandSilhouette);
  }
  return t;
}

/// The term's weight in a combined energy: E_a's is 1.
inline double combinedWeight(EnergyTermKind kind, const EnergyWeights& w) {
  switch (kind) {
    case EnergyTermKind::kAlignment: return 1.0;
    case EnergyTermKind::kSemantic: return w.semantic;
    case EnergyTermKind::kJointLimits: return w.limits;
    case EnergyTermKind::kTemporal: return w.temporal;
    case EnergyTermKind::kContact: return w.contact;
    case EnergyTermKind::kOcclusion: return w.occlusion;
    case EnergyTermKind::kSilhouette: return w.silhouette;
    case EnergyTermKind::kHandSilhouette: return w.hand_silhouette;
    case EnergyTermKind::kCoverage: return w.coverage;
  }
  return 0.0;
}

/// Σ weight · value over the energy's terms in its order; values indexed by EnergyTermKind.
inline double combinedValue(EnergyKind kind, const EnergyWeights& w,
                            const std::array<double, kEnergyTermKinds>& values) {
  const CombinedTerms t = combinedTerms(kind);
  double sum = 0;
  for (int i = 0; i < t.count; ++i) {
    const EnergyTermKind k = t.kinds[std::size_t(i)];
    const double weight = combinedWeight(k, w);
    if (weight != 0.0) sum += weight * values[std::size_t(k)];
  }
  return sum;
}

}  // namespace hotrack::internal
