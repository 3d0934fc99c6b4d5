#pragma once
// The one pose overlay (render/model_scene.h Overlay) for the viewer, `snapshot --pair` and the
// figures: a suitable pair of a PlanResult, its overlap polygon and grasp points, and the
// gripper at one pose drawn as what it is (palm, two fingers, pads), with what fails at the
// pose in red. It draws a verdict; it checks nothing: the caller passes what core found
// (PoseChecker::checkPose, core/validity.h). Model frame, file units; rolls in degrees.
#include <optional>
#include <string>
#include <vector>

#include "core/planner.h"
#include "core/validity.h"
#include "render/model_scene.h"

namespace dg::render {

struct PoseOverlayOptions {
  bool gripper = true;  // the gripper's body (palm, fingers) and pads at the pose
  // G_o and G_i (§4.1) as a translucent layer with their dual points (§6.9), G_i cut to G_o:
  // the dual-model lesson; off, the gripper is drawn as the body only.
  bool models = false;
};

// The gripper at `pose`, model frame, in this order: palm, finger i, finger j (the body the
// interference test uses, swept from fully open to the pose's width, §4.1), pad i, pad j (thin
// plates inside their fingers on the pad planes); with `models`, then G_o and G_i, G_i cut to
// G_o's extent (it is open past G_o at the tip and the sides). kPalmBox… index the list.
std::vector<GripperBox> gripperBoxes(const GripperParams& gripper, const GraspPose& pose, bool models = false);
inline constexpr int kPalmBox = 0, kFingerBox[2] = {1, 2}, kPadBox[2] = {3, 4}, kOutsideBox = 5, kInsideBox = 6;

// The overlay of grasp point `point` of `pair` at `pose` (unset: the pair has no grasp point, or
// none is chosen): the pair's faces, the overlap polygon on both, the grasp points (`point` the
// larger), the grasp axis and the gripper as `options` say. `offenses`: what core found failing
// at the pose (a PoseVerdict's offense; the viewer's criteria checked each on its own give up
// to one each); empty: the pose is valid. Each offense's object vertex, edge and face go to
// fail_*; its gripper part to fail_gripper: the pad that lies off its face (pad_area), else the
// palm or finger that meets the object or lies below the table. No caption.
Overlay poseOverlay(const PairResult& pair, int point, const std::optional<GraspPose>& pose,
                    const GripperParams& gripper, const std::vector<Offense>& offenses,
                    const PoseOverlayOptions& options = {});

struct PlanOverlayChoice {
  int pair = 0;         // index into PlanResult::pairs (priority order)
  int point = 0;        // index into that pair's grasp points
  double roll_deg = 0;  // roll about the grasp axis (§4.1), degrees
};

// What is wrong with a choice for a plan, in the plan's words ("pair 7 does not exist: the plan
// has 3 suitable pairs (0..2)"), and which of the choice's fields it is about; nullopt when the
// choice names an existing pair and point and a finite roll. A command line maps `field` to its
// own option.
struct PlanChoiceProblem {
  enum class Field { pair, point, roll } field;
  std::string text;
};
std::optional<PlanChoiceProblem> checkPlanChoice(const PlanResult& plan, const PlanOverlayChoice& choice);

// The pose of a choice (graspPoseFor at the chosen point and roll); unset when the pair has no
// grasp point. Throws dg::Error("pose", checkPlanChoice's text) for a choice it refuses.
std::optional<GraspPose> choicePose(const DualModel& model, const PlanResult& plan, const PlanOverlayChoice& choice);

struct PlanOverlay {
  Overlay overlay;
  std::optional<GraspPose> pose;        // unset when the pair has no grasp point
  std::optional<PoseVerdict> verdict;   // what the caller passed
};

// poseOverlay for a choice of a plan with the verdict core gave at choicePose (unset when there
// is no pose), and a caption: "pair 0 (B, I; ch), point 0 of 6, roll 260 deg: " and the verdict
// in words. Throws dg::Error("pose", checkPlanChoice's text) for a choice it refuses.
PlanOverlay planOverlay(const DualModel& model, const PlanResult& plan, const GripperParams& gripper,
                        const PlanOverlayChoice& choice, const std::optional<PoseVerdict>& verdict,
                        const PoseOverlayOptions& options = {});

// The verdict in words, e.g. "valid" or "rejected (criterion 3): finger i meets the object:
// object vertex inside a gripper part (vertex 12)".
std::string describeVerdict(const DualModel& model, const PoseVerdict& verdict);

}  // namespace dg::render
