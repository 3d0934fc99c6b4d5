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

// Moves the step: pair ±1 (point and roll reset), point ±1 (roll kept), roll ±1, wrapping.
// A step with no pairs stays at pair −1.
StepState stepPair(const PlanResult& r, StepState s, int delta);
StepState stepPoint(const PlanResult& r, StepState s, int delta);
StepState stepRoll(const PlannerOptions& o, StepState s, int delta);
// The next valid pose after `s` in (pair, point, roll) order, wrapping; nullopt when none.
std::optional<StepState> nextValidPose(const PlanResult& r, const PlannerOptions& o, StepState s);
// Clamps a step into range for the result (pair −1 when there are no pairs).
StepState clampStep(const PlanResult& r, const PlannerOptions& o, StepState s);

}  // namespace dg::viewer
