// hotrack/scene_pose.h — the scene's parameters X (§6): the hand's pose and the object's, and
// the 32 numbers they make (26 hand DOFs, then the object's 6). Beside the hand's and the
// object's own pose types; the energies (energy.h) and the tracker (tracker.h) read it.
#pragma once

#include <array>

#include "hotrack/export.h"
#include "hotrack/hand_model.h"
#include "hotrack/object_model.h"
#include "hotrack/pose.h"
#include "hotrack/status.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

/// |X|: 26 hand then 6 object parameters.
inline constexpr int kSceneNumParams = kHandNumDofs + kObjectDof;
/// The index of object parameter k (0–5) in a 32-vector.
inline constexpr int kSceneObjectOffset = kHandNumDofs;

/// The scene's parameters X: the hand's pose and the object's.
struct HOTRACK_EXPORT ScenePose {
  HandPose hand;
  RigidPose object;  ///< cam_from_object

  /// Applies δ (32 values): hand.applyIncrement(δ[0..25]), then the object's increment
  /// δ[26..31] (object_model.h: translation, then rotation about the object's origin). Error
  /// (pose unchanged) when delta is null or a value is not finite.
  Status applyIncrement(const double* delta);
  /// The pose as 32 numbers: HandPose::toVector(), then the object's translation and
  /// axis-angle rotation. For logging and the tracked CSV; not an increment.
  std::array<double, kSceneNumParams> toVector() const;
  /// False when any value is NaN or infinite.
  bool finite() const;
};

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
