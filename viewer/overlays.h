#pragma once
// What the viewer draws of the plan: the planner Overlay for the current pose, and the counts of
// the suitable pairs by set for the live origin panel.
#include <vector>

#include "core/dual_model.h"
#include "core/gripper.h"
#include "core/planner.h"
#include "render/model_scene.h"
#include "render/plan_overlay.h"
#include "viewer/linking.h"
#include "viewer/stepping.h"

namespace dg::viewer {

// The planner overlay for the current step (render::poseOverlay: pair, overlap polygon on both
// faces, grasp points, axis, the gripper as `draw` says) with the offense of each failed
// criterion drawn as a failure; a caption with the verdict.
render::Overlay poseOverlay(const DualModel& m, const PlanResult& result, const GripperParams& gripper,
                            const StepState& step, const PoseReport& report, const render::PoseOverlayOptions& draw);

// Counts of the suitable pairs by set (FPO_ch, FPO_d − FPO_ch, FPO_s) without running the rest of
// the planner, for the live origin panel (computed when the model, its origin or the gripper
// change, not per frame).
struct PairSetCounts {
  long long ch = 0, d = 0, s = 0;
};
PairSetCounts countPairSets(const DualModel& m, const GripperParams& g);

}  // namespace dg::viewer
