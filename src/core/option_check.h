// Helpers for the validate() functions of every module's option structs: each message names the
// field, its value and the rule it breaks ("quadtree.cluster_threshold = nan: must be > 0").
#pragma once

#include <cmath>
#include <sstream>
#include <string>

#include "hotrack/status.h"
#include "core/number_text.h"

namespace hotrack::internal {

/// "field = value: rule", the value as numberText (core/number_text.h) writes it.
inline Status fieldError(const std::string& field, double value, const std::string& rule) {
  return invalidArgument(field + " = " + numberText(value) + ": " + rule);
}

// The checks take the field name as a C string and build text only on failure: validate() runs
// on every frame and must not allocate when all is well.

/// ok when lo <= value <= hi (integers).
inline Status checkIntRange(const char* field, int value, int lo, int hi) {
  if (value < lo || value > hi)
    return fieldError(field, value, "must be " + std::to_string(lo) + " to " + std::to_string(hi));
  return Status();
}

/// ok when value is finite and > 0.
inline Status checkPositive(const char* field, double value) {
  if (!std::isfinite(value) || value <= 0) return fieldError(field, value, "must be > 0");
  return Status();
}

}  // namespace hotrack::internal
