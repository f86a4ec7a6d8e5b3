#include "hotrack/gradient_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "energy/energy_common.h"
#include "core/option_check.h"

namespace hotrack {
inline namespace HOTRACK_ABI_NAMESPACE {

using internal::fieldError;

Status GradientCheckOptions::validate() const {
  if (!(std::isfinite(translation_step_mm) && translation_step_mm > 0)) {
    return fieldError("gradient_check.translation_step_mm",
                                              translation_step_mm, "must be > 0");
  }
  if (!(std::isfinite(angle_step_rad) && angle_step_rad > 0)) {
    return fieldError("gradient_check.angle_step_rad", angle_step_rad, "must be > 0");
  }
  if (!(tolerance > 0 && tolerance < 1)) {
    return fieldError("gradient_check.tolerance", tolerance, "must be in (0, 1)");
  }
  if (!(absolute_floor_fraction >= 0 && absolute_floor_fraction < 1)) {
    return fieldError("gradient_check.absolute_floor_fraction",
                                              absolute_floor_fraction, "must be in [0, 1)");
  }
  return Status();
}

const char* sceneParamName(int param) {
  static const char* const kObjectNames[kObjectDof] = {
      "object.translation_x", "object.translation_y", "object.translation_z",
      "object.rotation_x",    "object.rotation_y",    "object.rotation_z"};
  static const auto kHandNames = [] {
    std::array<std::string, kHandNumDofs> names;
    for (int i = 0; i < kHandNumDofs; ++i) names[std::size_t(i)] = std::string("hand.") + handDofName(i);
    return names;
  }();
  if (param >= 0 && param < kHandNumDofs) return kHandNames[std::size_t(param)].c_str();
  if (param >= kHandNumDofs && param < kSceneNumParams) return kObjectNames[param - kHandNumDofs];
  return "unknown";
}

namespace {

bool isTranslation(int param) {
  return param < 3 || (param >= kSceneObjectOffset && param < kSceneObjectOffset + 3);
}

}  // namespace

Expected<GradientCheckReport> checkGradient(EnergyTerm& term, const EnergyInputs& inputs,
                                            const ScenePose& pose,
                                            const GradientCheckOptions& options) {
  HOTRACK_RETURN_IF_ERROR(options.validate());
  GradientCheckReport report;
  std::array<double, kSceneNumParams> analytic{};
  HOTRACK_RETURN_IF_ERROR(term.evaluate(inputs, pose, &report.value, analytic.data()));
  std::array<double, kSceneNumParams> numeric{};
  for (int k = 0; k < kSceneNumParams; ++k) {
    const double h = isTranslation(k) ? options.translation_step_mm : options.angle_step_rad;
    double e[2] = {0, 0};
    for (int side = 0; side < 2; ++side) {
      std::array<double, kSceneNumParams> delta{};
      delta[std::size_t(k)] = side == 0 ? h : -h;
      ScenePose moved = pose;
      HOTRACK_RETURN_IF_ERROR(moved.applyIncrement(delta.data()));
      HOTRACK_RETURN_IF_ERROR(term.evaluate(inputs, moved, &e[side], nullptr));
    }
    numeric[std::size_t(k)] = (e[0] - e[1]) / (2.0 * h);
  }
  double largest = 0;
  for (double n : numeric) largest = std::max(largest, std::abs(n));
  const double floor = options.absolute_floor_fraction * largest;
  report.passed = true;
  for (int k = 0; k < kSceneNumParams; ++k) {
    GradientCheckEntry& entry = report.entries[std::size_t(k)];
    entry.analytic = analytic[std::size_t(k)];
    entry.numeric = numeric[std::size_t(k)];
    const double scale = std::max({std::abs(entry.analytic), std::abs(entry.numeric), floor});
    const double diff = std::abs(entry.analytic - entry.numeric);
    entry.relative_error = scale > 0 ? diff / scale : 0.0;
    if (!std::isfinite(entry.analytic) || !std::isfinite(entry.numeric)) {
      entry.relative_error = std::numeric_limits<double>::infinity();
    }
    if (report.worst_parameter < 0 || entry.relative_error > report.max_relative_error) {
      report.max_relative_error = entry.relative_error;
      report.worst_parameter = k;
    }
    if (!(entry.relative_error <= options.tolerance)) report.passed = false;
  }
  return report;
}

std::string GradientCheckReport::summary() const {
  std::ostringstream out;
  char line[160];
  for (int k = 0; k < kSceneNumParams; ++k) {
    const GradientCheckEntry& e = entries[std::size_t(k)];
    std::snprintf(line, sizeof line, "%-28s analytic %+.6e numeric %+.6e rel %.2e\n",
                  sceneParamName(k), e.analytic, e.numeric, e.relative_error);
    out << line;
  }
  out << (passed ? "passed" : "FAILED") << ": largest relative error " << max_relative_error
      << " at " << sceneParamName(worst_parameter) << ", energy " << value << "\n";
  return out.str();
}

}  // namespace HOTRACK_ABI_NAMESPACE
}  // namespace hotrack
