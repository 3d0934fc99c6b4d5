// The one-line reasons why no pose is valid (app/plan_json.h, noGraspHints): one per dominant
// reason, and the unit question only where the part is implausible for a real gripper.
#include <gtest/gtest.h>

#include "app/plan_json.h"
#include "core/dual_model.h"

using namespace dg;

namespace {

bool anyHas(const std::vector<std::string>& lines, const std::string& s) {
  for (const auto& l : lines)
    if (l.find(s) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(PlanHints, DominantReasonsAndUnitQuestions) {
  const DualModel cube = loadDualModel(std::string(DUALGRASP_SOURCE_DIR) + "/assets/cube.obj");  // 40 mm
  PlanCounts c;
  c.candidate_pairs = 15;
  c.rejected[Reason::too_wide] = 2;
  c.rejected[Reason::rest_face] = 1;
  // A 40 mm cube against a 30 mm opening is plausible: the reason, no unit question.
  GripperParams small = presetGripper("robotiq-2f-85");
  small.max_opening = 30;
  auto h = app::noGraspHints(cube, small, "mm", c);
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[0], "2 of 3 parallel face pairs are wider than the 30 mm opening");
  EXPECT_TRUE(anyHas(h, "resting face"));
  EXPECT_FALSE(anyHas(h, "--unit"));
  // Read as inches the cube is larger than the opening in every direction: ask about mm.
  h = app::noGraspHints(cube, presetGripper("robotiq-2f-85", "in"), "in", c);
  EXPECT_TRUE(anyHas(h, "is the mesh in mm? try --unit mm")) << h[0];
  // The gripper scaled to the object is never asked about.
  GripperParams d = defaultGripper(1.0);
  h = app::noGraspHints(cube, d, "mm", c);
  EXPECT_FALSE(anyHas(h, "--unit"));
  // Pose stage: all poses off small faces, as for a part in inches read as mm.
  PlanCounts p;
  p.suitable_pairs = 3;
  p.pairs_with_overlap = 3;
  p.poses = 36;
  p.rejected[Reason::pad_off_face] = 30;
  p.rejected[Reason::palm] = 6;
  h = app::noGraspHints(cube, presetGripper("robotiq-2f-85"), "mm", p);
  ASSERT_EQ(h.size(), 1u);  // 6 of 36 palm rejections are not dominant
  EXPECT_NE(h[0].find("30 of 36 poses have a pad too little on its face"), std::string::npos) << h[0];
  EXPECT_EQ(h[0].find("--unit"), std::string::npos);  // the 40 mm cube is larger than a pad
  // Something valid: no hint.
  p.valid = 1;
  EXPECT_TRUE(app::noGraspHints(cube, presetGripper("robotiq-2f-85"), "mm", p).empty());
}
