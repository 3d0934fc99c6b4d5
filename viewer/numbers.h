#pragma once
// Numbers in the viewer's words: a few significant digits, "?" for a non-finite value, no "-0".
#include <cmath>
#include <cstdio>
#include <string>

#include "core/dual_space.h"

namespace dg::viewer {

inline std::string num(double v, int prec = 3) {
  if (!std::isfinite(v)) return "?";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, std::abs(v) < 5e-13 ? 0.0 : v);
  return b;
}
inline std::string vec(const Vec3& p) { return "(" + num(p.x()) + ", " + num(p.y()) + ", " + num(p.z()) + ")"; }

}  // namespace dg::viewer
