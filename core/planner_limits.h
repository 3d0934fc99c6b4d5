#pragma once
// How much work one planner run may be asked for (ch. 7): the roll sweep's resolution and the
// grasp points per face pair. The CLI refuses values outside these ranges (app/limits.h), the
// viewer's panel and settings file keep to them.

namespace dg {

inline constexpr int kMaxRolls = 3600;          // 0.1° steps; each roll multiplies the poses tested
inline constexpr int kMaxPointsPerPair = 1000;  // grasp points per face pair

}  // namespace dg
