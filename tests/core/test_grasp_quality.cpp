// Grasp quality on the thesis's Fig. 1 object (assets/fig1-offcentre-notch.obj) against closed
// forms worked out by hand below, the box–object distance against closed forms on the cube, and
// the combined score's terms.
//
// Fig. 1 object (file frame, mm): x ∈ [−30, 30], y ∈ [−15, 15] (resting face J at y = −15, the
// table), z ∈ [−20, 20], a notch x ∈ [5, 25], z ∈ [−10, 20] through all of y. Volume centroid
// (−5, 0, −5/3). Faces D (x = −30, outward −x) and H (x = +30, outward +x) are grasped with the
// Robotiq 2F-85 preset: pads 22 (finger width, along gripper y) × 22 (pad length, along the
// approach), fingers 38 long, palm 100 deep × 75 wide, x extent ±(85/2 + 9) = ±51.5.
// At roll 0 the approach is −y (from above) and gripper y = z × x = (−y) × x = +z.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/dual_model.h"
#include "core/grasp_quality.h"
#include "core/pose_convention.h"
#include "mesh_factory.h"

using namespace dg;

namespace {

const std::string kFig1 = std::string(DUALGRASP_SOURCE_DIR) + "/assets/fig1-offcentre-notch.obj";

// The face whose outward normal is `n_file` and whose plane passes through `p_file`.
int faceAt(const DualModel& m, const Vec3& n_file, const Vec3& p_file) {
  const Vec3 n = m.frame.rotation * n_file, p = m.frame.toModel(p_file);
  for (size_t f = 0; f < m.faces.size(); ++f)
    if (m.faces[f].normal.dot(n) > 1 - 1e-9 && std::abs(m.faces[f].normal.dot(p) - m.faces[f].offset) < 1e-9)
      return int(f);
  return -1;
}

}  // namespace

TEST(GraspQuality, Fig1ClosedForms) {
  const DualModel m = loadDualModel(kFig1);
  const GripperParams g = presetGripper("robotiq-2f-85");
  const PoseChecker checker(m, g);
  const int D = faceAt(m, Vec3(-1, 0, 0), Vec3(-30, 0, 0)), H = faceAt(m, Vec3(1, 0, 0), Vec3(30, 0, 0));
  ASSERT_GE(D, 0);
  ASSERT_GE(H, 0);
  // Pair (D, H): the axis runs from D to H, +x; width 60.
  struct Case {
    double cy, cz;            // grasp centre (0, cy, cz), file frame
    double area;              // pad ∩ face on each side
  };
  // Pads span y ∈ cy ± 11, z ∈ cz ± 11 on faces y ∈ [−15, 15], z ∈ [−20, 20]:
  //   (2, 3): wholly on the face, 22 · 22 = 484;  (2, 15): z ∈ [4, 20] covered, 22 · 16 = 352;
  //   (−1, −14): z ∈ [−20, −3] covered, 22 · 17 = 374.
  for (const Case c : {Case{2, 3, 484}, Case{2, 15, 352}, Case{-1, -14, 374}}) {
    SCOPED_TRACE(testing::Message() << "centre (0, " << c.cy << ", " << c.cz << ")");
    const Vec3 centre_file(0, c.cy, c.cz);
    const GraspPose pose = graspPoseFor(m, D, H, m.frame.toModel(centre_file), 0.0);
    EXPECT_LT((m.frame.toFile(pose.center) - centre_file).norm(), 1e-9);
    EXPECT_NEAR(pose.width, 60, 1e-9);
    const auto pads = padCentres(pose);
    EXPECT_LT((m.frame.toFile(pads[0]) - Vec3(-30, c.cy, c.cz)).norm(), 1e-9);
    EXPECT_LT((m.frame.toFile(pads[1]) - Vec3(30, c.cy, c.cz)).norm(), 1e-9);
    const GraspQuality q = graspQuality(checker, m, pose, D, H);
    EXPECT_NEAR(q.contact_area[0], c.area, 1e-6);
    EXPECT_NEAR(q.contact_area[1], c.area, 1e-6);
    EXPECT_NEAR(q.contact_area_min, c.area, 1e-6);
    // The axis is the line {(t, cy, cz)}: its distance from (−5, 0, −5/3).
    EXPECT_NEAR(q.com_distance, std::hypot(c.cy, c.cz + 5.0 / 3.0), 1e-9);
    // The palm's inner face is 38 − 11 = 27 above the centre, over the whole top y = 15 (its
    // ±51.5 by ±37.5 footprint covers x ∈ [−30, 30] and z ∈ [−20, 20] for these cz).
    EXPECT_NEAR(q.object_clearance, c.cy + 27 - 15, 1e-9);
    // The lowest point is a fingertip, 11 below the centre; the table is y = −15.
    EXPECT_NEAR(q.table_clearance, c.cy - 11 + 15, 1e-9);
  }
}

TEST(GraspQuality, BoxObjectDistanceOnTheCube) {
  // assets/cube.obj: the 40 mm cube centred on the origin; the model frame's origin is its
  // centre and its axes are the file's up to a rotation about y, so distances are the file's.
  const DualModel m = loadDualModel(std::string(DUALGRASP_SOURCE_DIR) + "/assets/cube.obj");
  const GripperBox unit{Vec3(-1, -1, -1), Vec3(1, 1, 1)};
  const Mat3 I = Mat3::Identity();
  // Face gap: a box 5 above the top face.
  EXPECT_NEAR(boxObjectDistance(m, unit, I, Vec3(0, 20 + 5 + 1, 0)), 5, 1e-9);
  // Corner to corner: box corner at (25, 26, 27) against the cube corner (20, 20, 20).
  EXPECT_NEAR(boxObjectDistance(m, unit, I, Vec3(26, 27, 28)), std::sqrt(25.0 + 36 + 49), 1e-9);
  // Edge to edge (parallel): the box's vertical edge (25, ·, 25) against the cube's (20, ·, 20).
  EXPECT_NEAR(boxObjectDistance(m, unit, I, Vec3(26, 0, 26)), 5 * std::sqrt(2.0), 1e-9);
  // Turned 45° about y, the box's section is the diamond |dx| + |dz| ≤ √2 about (26, 26); its
  // side x + z = 52 − √2 faces the cube's edge (20, 20) at (52 − √2 − 40)/√2 = 6√2 − 1.
  const Mat3 R = Eigen::AngleAxisd(std::numbers::pi / 4, Vec3::UnitY()).toRotationMatrix();
  EXPECT_NEAR(boxObjectDistance(m, unit, R, Vec3(26, 0, 26)), 6 * std::sqrt(2.0) - 1, 1e-9);
  // Overlapping: 0.
  EXPECT_EQ(boxObjectDistance(m, unit, I, Vec3(20, 0, 0)), 0.0);
}

TEST(GraspQuality, ScoreTerms) {
  GripperParams g = presetGripper("robotiq-2f-85");
  GraspQuality q;
  q.contact_area_min = 22 * 22;  // whole pad: 1
  q.com_distance = 0;           // on the centroid: 1
  q.roll_margin_deg = 90;       // 0.5
  q.object_clearance = 11;      // 11 / 22 = 0.5
  q.table_clearance = 40;
  EXPECT_NEAR(qualityScore(q, g, 100), (1 + 1 + 0.5 + 0.5) / 4, 1e-15);
  q.com_distance = 25;  // half of diagonal/2: 0.5
  EXPECT_NEAR(qualityScore(q, g, 100), (1 + 0.5 + 0.5 + 0.5) / 4, 1e-15);
  std::vector<GraspQuality> v(3);
  v[0].score = 0.2;
  v[1].score = 0.7;
  v[2].score = 0.2;
  EXPECT_EQ(qualityOrder(v), (std::vector<int>{1, 0, 2}));
}
