#pragma once
// The planner's state as an Overlay (render/model_scene.h): one suitable pair of a PlanResult,
// one of its grasp points and a roll angle, checked with criteria 3 and 4 (core/validity.h).
// Model frame, file units; the roll in degrees as the CLI takes it.
#include <optional>
#include <string>

#include "core/planner.h"
#include "core/validity.h"
#include "render/model_scene.h"

namespace dg::render {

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

struct PlanOverlay {
  Overlay overlay;
  std::optional<GraspPose> pose;        // unset when the pair has no grasp point
  std::optional<PoseVerdict> verdict;   // criteria 3 and 4 at the pose
};

// The pair's faces highlighted, its overlap polygon on both faces, its grasp points (the chosen
// one larger), the grasp axis, the gripper at the pose (G_o and G_i translucent, pads opaque;
// the failing part's box added in red), the offending vertex/edge/face in red and a caption with
// the verdict in words. Throws dg::Error("pose", checkPlanChoice's text) for a choice it refuses.
PlanOverlay planOverlay(const DualModel& model, const PlanResult& plan, const PoseChecker& checker,
                        const PlanOverlayChoice& choice);

// The verdict in words, e.g. "valid" or "rejected (criterion 3): finger i meets the object:
// object vertex inside a gripper part (vertex 12)".
std::string describeVerdict(const DualModel& model, const PoseVerdict& verdict);

// The gripper's boxes in the model frame for `pose`: G_o, G_i (cut to G_o's y and z extent for
// drawing), pad i, pad j (thin plates on the pad planes), in that order.
std::vector<GripperBox> gripperBoxes(const GripperParams& gripper, const GraspPose& pose);

}  // namespace dg::render
