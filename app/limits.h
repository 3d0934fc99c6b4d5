#pragma once
// Ranges of the numeric command-line options, checked before any work or allocation (README,
// "Limits"). A value outside its range is refused with one line naming the option and the range.
#include <optional>
#include <string>

#include "core/error.h"
#include "core/planner_limits.h"

namespace dg::app {

struct OptionLimits {
  int max_rolls = kMaxRolls;
  int max_points_per_pair = kMaxPointsPerPair;
  int max_threads = 1024;
  int max_face_id = 100000000;     // --rest, --body, --point: ids, far above any real model
};

// Throws dg::Error(option, "must lie in LO..HI (got V)") unless lo <= value <= hi.
inline void requireRange(const std::string& option, long long value, long long lo, long long hi) {
  if (value < lo || value > hi)
    throw Error(option, "must lie in " + std::to_string(lo) + ".." + std::to_string(hi) + " (got " +
                            std::to_string(value) + ")");
}

// An optional id option (--rest, --body): absent means −1 (the default choice), present must be ≥ 0.
inline int idOption(const std::string& option, const std::optional<int>& value, const OptionLimits& limits = {}) {
  if (!value) return -1;
  requireRange(option, *value, 0, limits.max_face_id);
  return *value;
}

}  // namespace dg::app
