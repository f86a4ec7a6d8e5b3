// hotrack/gradient_check.h — compares an energy's analytic gradient with central differences.
//
// The differences are taken along the same increments the gradient is defined for
// (ScenePose::applyIncrement): translations in mm, the hand's and the object's rotations as
// left-multiplied rotation vectors about the camera axes (so a step is a true rotation, never a
// move in some angle chart), joint angles in rad. Use it on your own frames and terms:
//
//   auto term = hotrack::makeEnergyTerm(hotrack::EnergyTermKind::kAlignment);
//   auto report = hotrack::checkGradient(**term, inputs, pose);
//   if (!report->passed) std::cerr << report->summary();
#pragma once

#include <array>
#include <string>

#include "hotrack/energy.h"
#include "hotrack/export.h"
#include "hotrack/status.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

struct HOTRACK_EXPORT GradientCheckOptions {
  /// Central-difference step of the translations, mm; > 0, default 1e-3.
  double translation_step_mm = 1e-3;
  /// Central-difference step of the rotations and joint angles, rad; > 0, default 1e-5.
  double angle_step_rad = 1e-5;
  /// A parameter passes when |analytic − numeric| <= tolerance · max(|analytic|, |numeric|,
  /// floor), floor = absolute_floor_fraction · max over parameters of |numeric|. (0, 1),
  /// default 1e-4.
  double tolerance = 1e-4;
  /// Keeps components that are zero up to rounding from failing on relative noise; [0, 1),
  /// default 1e-6.
  double absolute_floor_fraction = 1e-6;
  /// ok, or an error naming the field.
  Status validate() const;
};

struct GradientCheckEntry {
  double analytic = 0;
  double numeric = 0;
  double relative_error = 0;  ///< |analytic − numeric| / max(|analytic|, |numeric|, floor)
};

struct HOTRACK_EXPORT GradientCheckReport {
  std::array<GradientCheckEntry, kSceneNumParams> entries{};
  double max_relative_error = 0;
  int worst_parameter = -1;  ///< the parameter with max_relative_error
  double value = 0;          ///< the energy at the pose
  bool passed = false;       ///< every parameter within the tolerance
  /// One line per parameter ("hand.index_pip_flexion analytic … numeric … rel …") and a verdict.
  std::string summary() const;
};

/// Evaluates `term` at `pose` with its gradient, and at pose ± step along each of the 32
/// parameters. Errors: invalid options, and whatever term.evaluate returns.
HOTRACK_EXPORT Expected<GradientCheckReport> checkGradient(
    EnergyTerm& term, const EnergyInputs& inputs, const ScenePose& pose,
    const GradientCheckOptions& options = {});

/// "hand.translation_x" … "hand.little_dip_flexion", "object.translation_x" …
/// "object.rotation_z"; "unknown" outside 0–31.
HOTRACK_EXPORT const char* sceneParamName(int param);

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
