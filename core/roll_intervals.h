#pragma once
// Roll intervals at one grasp point: the maximal ranges of roll angle θ (about the grasp axis,
// core/gripper.h) whose poses all pass criteria 3 and 4 (§4.2), instead of the planner's evenly
// spaced samples. The samples bracket each end (one valid, the next invalid); bisection between
// them narrows the end to `resolution_deg`, and the reported end is the last roll *checked
// valid*, so the true end lies within resolution_deg beyond it. What lies wholly between two
// samples (a valid sliver between two invalid rolls, or an invalid one between two valid rolls)
// is not seen: more samples (--rolls) find more. Degrees; 0 is the roll-0 approach of
// gripperRotation, increasing counter-clockwise about +x.
#include <vector>

#include "core/dual_model.h"
#include "core/validity.h"

namespace dg {

// One interval [start_deg, end_deg] with 0 ≤ start_deg < 360 and start_deg ≤ end_deg ≤
// start_deg + 360; an interval that wraps through 0 ends above 360 (350 → 370 is 350°…10°).
// `full`: every roll is valid (start 0, end 360).
struct RollInterval {
  double start_deg = 0, end_deg = 0;
  bool full = false;
  double length() const { return end_deg - start_deg; }
  // Does the interval hold roll `deg` (any real, taken modulo 360)? Ends included.
  bool contains(double deg) const;
};

struct RollIntervalOptions {
  double resolution_deg = 0.01;  // bisection stops when the bracket is this narrow
};

// The intervals for samples already checked: valid[k] is the verdict at roll 360·k/n (n =
// valid.size(), the planner's samples). Each end is refined by bisection with `checker` at the
// pose graspPoseFor(model, fi, fj, point, θ). Sorted by start_deg.
std::vector<RollInterval> rollIntervals(const PoseChecker& checker, const DualModel& model, int fi, int fj,
                                        const Vec3& point, const std::vector<bool>& valid,
                                        const RollIntervalOptions& options = {});

// The same, sampling `samples` evenly spaced rolls first.
std::vector<RollInterval> rollIntervals(const PoseChecker& checker, const DualModel& model, int fi, int fj,
                                        const Vec3& point, int samples, const RollIntervalOptions& options = {});

// The interval holding roll `deg`, or nullptr.
const RollInterval* intervalContaining(const std::vector<RollInterval>& intervals, double deg);

}  // namespace dg
