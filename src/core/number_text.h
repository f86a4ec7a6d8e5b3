// core/number_text.h — a number as error messages show it: %g (6 significant digits, "1e+300",
// "nan", "inf"), or more digits where a message must give the value exactly. One home for what
// seven files each wrote for themselves.
#pragma once

#include <cstdio>
#include <string>

namespace hotrack::internal {

inline std::string numberText(double v, int significant_digits = 6) {
  char text[40];
  std::snprintf(text, sizeof text, "%.*g", significant_digits, v);
  return text;
}

}  // namespace hotrack::internal
