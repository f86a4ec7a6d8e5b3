// The touch set T of E_c (energy/touch_set.h).
#include "energy/touch_set.h"

#include <algorithm>
#include <string>

namespace hotrack::internal {

Status TouchSet::update(const HandModel& hand_model, const HandKinematics& hand,
                        const IsotropicGaussian* object_gaussians, int object_count,
                        const TouchOptions& options) {
  if (object_count < 0 || (object_count > 0 && object_gaussians == nullptr)) {
    return invalidArgument("TouchSet::update: object_count = " + std::to_string(object_count) +
                           " with " + (object_gaussians ? "a" : "no") + " Gaussian list");
  }
  if (object_count == 0) {
    constraints_.clear();
    return Status();
  }
  auto distance = [&](int k, int l) {
    return (hand.gaussians[std::size_t(k)].mean - object_gaussians[l].mean).norm();
  };
  // Keep a contact until it is released past δ_R = release_factor · t_d.
  std::size_t kept = 0;
  for (const TouchConstraint& c : constraints_) {
    if (c.object_gaussian < object_count &&
        distance(c.hand_gaussian, c.object_gaussian) <= options.release_factor * c.target_mm) {
      constraints_[kept++] = c;
    }
  }
  constraints_.resize(kept);
  // At most one touch per fingertip and object Gaussian: reserving that once keeps a frame
  // that touches more than any before it from allocating (TrackerSteadyState).
  constraints_.reserve(std::size_t(kHandNumFingers) * std::size_t(std::max(object_count, 0)));
  for (int f = 0; f < kHandNumFingers; ++f) {
    const int k = hand_model.fingertipGaussian(static_cast<HandFinger>(f));
    const double sigma_k = hand.gaussians[std::size_t(k)].sigma;
    for (int l = 0; l < object_count; ++l) {
      const double t_d = sigma_k + object_gaussians[l].sigma;
      if (distance(k, l) >= t_d) continue;
      bool known = false;
      for (std::size_t i = 0; i < kept && !known; ++i)
        known = constraints_[i].hand_gaussian == k && constraints_[i].object_gaussian == l;
      if (!known) constraints_.push_back({k, l, t_d});
    }
  }
  return Status();
}

}  // namespace hotrack::internal
