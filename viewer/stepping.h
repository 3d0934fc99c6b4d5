#pragma once
// The step panel: the current pose (pair, grasp point, roll) of a plan, moving it, and its four
// criteria of §4.2 checked each on its own. Model frame, file units, angles in degrees where named so.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/dual_model.h"
#include "core/planner.h"
#include "core/validity.h"

namespace dg::viewer {

// One criterion of §4.2 for the current pose, in words.
struct CriterionResult {
  bool passed = false;
  std::string text;  // "passed: ..." / the failure reason
  Offense offense;   // criteria 3 and 4: what it points at
  bool has_offense = false;
};

// The current pose of the step panel: pair (index into PlanResult::pairs), grasp point, roll
// index out of options.rolls.
struct StepState {
  int pair = -1, point = 0, roll = 0;
};

struct PoseReport {
  bool have = false;
  int fi = -1, fj = -1;
  GraspPose pose;
  double roll_deg = 0;
  std::array<CriterionResult, 4> criteria;  // criteria 1..4
  bool valid = false;
};

// The four criteria for `step` of `result`, each checked on its own (not only the first
// failure). `checker` is built for the same model and gripper as the plan.
PoseReport evaluatePose(const DualModel& m, const PlanResult& result, const PoseChecker& checker,
                        const PlannerOptions& options, const StepState& step);

// checkPose for every roll of the step's pair and point (the roll diagram), in roll order.
std::vector<PoseVerdict> rollSweep(const DualModel& m, const PlanResult& result,
                                   const PoseChecker& checker, const PlannerOptions& options,
                                   const StepState& step);

// Which pairs the step controls move through (issue 11: most of a CAD part's pairs have no valid
// pose). Each part that is set must hold; the default admits every pair.
struct PairFilter {
  bool valid_only = false;      // pairs with at least one valid pose (PairResult::valid_poses > 0)
  std::optional<PairSet> set;   // pairs of this FPO set (§7.1.2)
  int face = -1;                // pairs with this face as f_i or f_j; −1: any
  bool any() const { return valid_only || set || face >= 0; }
};
bool admits(const PairFilter& f, const PairResult& p);
// The filter in words for the panel ("valid, FPO_ch, face G"); "" when it admits every pair.
std::string describe(const PairFilter& f, const DualModel& m);
// Pair indices the filter admits, in plan order.
std::vector<int> admittedPairs(const PlanResult& r, const PairFilter& f);

// Moves the step: pair ±1 (point and roll reset), point ±1 (roll kept), roll ±1, wrapping.
// A step with no pairs stays at pair −1. stepPair moves through the pairs `f` admits only; when
// it admits none the step stays where it is. From pair −1, +1 goes to the first admitted pair.
StepState stepPair(const PlanResult& r, StepState s, int delta, const PairFilter& f = {});
// The first pair the filter admits at or after s.pair (wrapping), point and roll reset when the
// pair changes; s itself when it already passes or when no pair does.
StepState admittedStep(const PlanResult& r, StepState s, const PairFilter& f);
StepState stepPoint(const PlanResult& r, StepState s, int delta);
StepState stepRoll(const PlannerOptions& o, StepState s, int delta);
// The next valid pose after `s` in (pair, point, roll) order, wrapping, on a pair `f` admits;
// nullopt when none.
std::optional<StepState> nextValidPose(const PlanResult& r, const PlannerOptions& o, StepState s,
                                       const PairFilter& f = {});
// Clamps a step into range for the result (pair −1 when there are no pairs).
StepState clampStep(const PlanResult& r, const PlannerOptions& o, StepState s);

}  // namespace dg::viewer
