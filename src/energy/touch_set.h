// energy/touch_set.h — the set T of E_c (Eq. 10, §7), kept across frames: which fingertip
// Gaussian touches which object Gaussian, and at what distance t_d. Private: the tracker keeps
// one and passes its constraints to the energies (EnergyInputs::touches); the public types are
// TouchConstraint and TouchOptions (hotrack/energy.h).
#pragma once

#include <vector>

#include "hotrack/energy.h"
#include "hotrack/hand_model.h"
#include "hotrack/scene.h"
#include "hotrack/status.h"

namespace hotrack::internal {

/// Reuse one per tracker; it does not allocate once it has held its largest set (at most 5
/// fingertips × the object's Gaussians).
class TouchSet {
 public:
  /// Updates the set from the last pose: keeps each contact until its distance exceeds
  /// release_factor · t_d, and adds (k, l, t_d = σ_k + σ_l) for every fingertip Gaussian k
  /// closer than σ_k + σ_l to object Gaussian l. `object_gaussians` are in the camera frame (the
  /// object model's order); nullptr with count 0 clears the set (no object). `options` must be
  /// valid (TouchOptions::validate; the tracker checks them once, in Tracker::create). Errors
  /// (the set unchanged): a negative count, a null list with a positive count.
  Status update(const HandModel& hand_model, const HandKinematics& hand,
                const IsotropicGaussian* object_gaussians, int object_count,
                const TouchOptions& options = {});
  void clear() { constraints_.clear(); }
  const std::vector<TouchConstraint>& constraints() const { return constraints_; }

 private:
  std::vector<TouchConstraint> constraints_;
};

}  // namespace hotrack::internal
