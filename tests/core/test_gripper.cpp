// The gripper of §4.1: parameters and their errors, presets and units, the frame and roll
// convention, the part boxes against G_o − G_i, and the signed dual models of §6.9.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Geometry>

#include "core/error.h"
#include "core/gripper.h"

using namespace dg;

namespace {
GripperParams good() {
  GripperParams g;
  g.max_opening = 80;
  g.min_opening = 5;
  g.finger_length = 40;
  g.finger_width = 20;
  g.finger_thickness = 8;
  g.palm_depth = 50;
  g.palm_width = 20;
  g.pad_length = 15;
  return g;
}
double volume(const GripperBox& b) { return (b.hi - b.lo).prod(); }
}  // namespace

TEST(Gripper, ValidationNamesTheProblem) {
  EXPECT_NO_THROW(validateGripper(good(), "g.json"));
  GripperParams g = good();
  g.min_opening = 0;
  EXPECT_NO_THROW(validateGripper(g, "g.json"));
  auto expectError = [](GripperParams g, const std::string& needle) {
    try {
      validateGripper(g, "g.json");
      ADD_FAILURE() << "no error for " << needle;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind("g.json: ", 0), 0u) << e.what();
    }
  };
  g = good(); g.finger_width = -1; expectError(g, "finger_width is negative");
  g = good(); g.palm_depth = 0; expectError(g, "palm_depth is missing");
  g = good(); g.max_opening = 4; expectError(g, "smaller than min_opening");
  g = good(); g.pad_length = 50; expectError(g, "pad_length");
  g = good(); g.finger_length = NAN; expectError(g, "not finite");
}

TEST(Gripper, PresetsAndUnits) {
  ASSERT_GE(gripperPresets().size(), 2u);
  for (const auto& p : gripperPresets()) {
    EXPECT_NO_THROW(validateGripper(p.mm, p.name));
    EXPECT_FALSE(p.source.empty());
  }
  EXPECT_DOUBLE_EQ(presetGripper("robotiq-2f-85").max_opening, 85.0);
  EXPECT_DOUBLE_EQ(presetGripper("robotiq-2f-140").max_opening, 140.0);
  EXPECT_NEAR(presetGripper("robotiq-2f-85", "m").max_opening, 0.085, 1e-15);
  EXPECT_NEAR(presetGripper("franka-hand", "cm").max_opening, 8.0, 1e-12);
  EXPECT_NEAR(presetGripper("robotiq-2f-85", "in").max_opening, 85.0 / 25.4, 1e-12);
  try {
    presetGripper("robotiq-3f");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown gripper preset 'robotiq-3f'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("robotiq-2f-85"), std::string::npos);
  }
  EXPECT_THROW(presetGripper("robotiq-2f-85", "furlong"), Error);
  const GripperParams d = defaultGripper(10.0);
  EXPECT_NO_THROW(validateGripper(d, "default"));
  EXPECT_DOUBLE_EQ(defaultGripper(20.0).max_opening, 2 * d.max_opening);
  EXPECT_NE(describeGripper(d).find("max_opening=6"), std::string::npos);
}

TEST(Gripper, FrameAndRollConvention) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int k = 0; k < 200; ++k) {
    const Vec3 axis = Vec3(U(rng), U(rng), U(rng)).normalized();
    const Mat3 R0 = gripperRotation(axis, 0, Vec3(0, 0, -1));
    EXPECT_NEAR((R0.transpose() * R0 - Mat3::Identity()).norm(), 0, 1e-12);
    EXPECT_NEAR(R0.determinant(), 1, 1e-12);
    EXPECT_NEAR((R0.col(0) - axis).norm(), 0, 1e-12);
    EXPECT_NEAR((R0.col(1) - R0.col(2).cross(R0.col(0))).norm(), 0, 1e-12);  // y = z × x
    // Roll 0 is the approach nearest to −y among all rolls.
    for (double roll = 0.1; roll < 2 * std::numbers::pi; roll += 0.1)
      EXPECT_LE(gripperRotation(axis, roll, Vec3(0, 0, -1)).col(2).dot(-Vec3::UnitY()), R0.col(2).dot(-Vec3::UnitY()) + 1e-12);
    // Roll turns z about x (right-handed).
    const Mat3 R = gripperRotation(axis, 0.7, Vec3(0, 0, -1));
    const Mat3 turn = Eigen::AngleAxisd(0.7, axis).toRotationMatrix();
    EXPECT_NEAR((R.col(2) - turn * R0.col(2)).norm(), 0, 1e-12);
  }
  // Vertical axis: −z reference, still a rotation.
  for (const Vec3 axis : {Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(1e-9, 1, 0).normalized()}) {
    const Mat3 R = gripperRotation(axis, 0, Vec3(0, 0, -1));
    EXPECT_TRUE(R.allFinite());
    EXPECT_NEAR(R.determinant(), 1, 1e-12);
    EXPECT_NEAR(R.col(2).dot(Vec3(0, 0, -1)), 1, 1e-9);
  }
  GraspPose p;
  p.center = Vec3(1, 2, 3);
  p.axis = Vec3(0, 0, 1);
  p.roll = 0.3;
  const Mat4 T = gripperToModel(p);
  EXPECT_NEAR((T.topRightCorner<3, 1>() - p.center).norm(), 0, 0);
  EXPECT_NEAR((T.topLeftCorner<3, 3>() - gripperRotation(p)).norm(), 0, 0);
  EXPECT_EQ(T(3, 3), 1.0);
}

TEST(Gripper, GeometryIsGoMinusGi) {
  const GripperParams g = good();  // finger_width == palm_width
  const double w = 30;
  const GripperGeometry G = gripperGeometry(g, w);
  const double xo = g.max_opening / 2 + g.finger_thickness;
  EXPECT_DOUBLE_EQ(G.outside.hi.x() - G.outside.lo.x(), 2 * xo);
  EXPECT_DOUBLE_EQ(G.outside.hi.z() - G.outside.lo.z(), g.finger_length + g.palm_depth);
  EXPECT_DOUBLE_EQ(G.inside.hi.x() - G.inside.lo.x(), w);
  // G_i opens past G_o at the tip and the sides, not at the palm.
  EXPECT_GT(G.inside.hi.z(), G.outside.hi.z());
  EXPECT_LT(G.inside.lo.y(), G.outside.lo.y());
  EXPECT_GT(G.inside.hi.y(), G.outside.hi.y());
  EXPECT_DOUBLE_EQ(G.inside.lo.z(), G.palm_face_z);
  // Volume: parts = G_o − (G_i ∩ G_o).
  const Vec3 lo = G.inside.lo.cwiseMax(G.outside.lo), hi = G.inside.hi.cwiseMin(G.outside.hi);
  const double removed = (hi - lo).prod();
  EXPECT_NEAR(volume(G.parts[0]) + volume(G.parts[1]) + volume(G.parts[2]), volume(G.outside) - removed, 1e-9);
  // Swept fingers: from fully open (outer face at max/2 + t) to the current width.
  EXPECT_DOUBLE_EQ(G.parts[1].hi.x(), -w / 2);
  EXPECT_DOUBLE_EQ(G.parts[2].lo.x(), w / 2);
  EXPECT_DOUBLE_EQ(G.parts[2].hi.x(), xo);
  // Pads centred on the grasp point in the planes x = ∓w/2, at the fingertips.
  EXPECT_DOUBLE_EQ(G.pads[0].lo.x(), -w / 2);
  EXPECT_DOUBLE_EQ(G.pads[1].hi.x(), w / 2);
  EXPECT_DOUBLE_EQ(G.pads[0].hi.z(), G.parts[1].hi.z());
  EXPECT_DOUBLE_EQ(G.pads[0].center().z(), 0);
  EXPECT_DOUBLE_EQ(G.pads[0].hi.y() - G.pads[0].lo.y(), g.finger_width);
}

TEST(Gripper, SignedDualModels) {
  const GripperParams g = good();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int k = 0; k < 50; ++k) {
    GraspPose p;
    p.center = 50 * Vec3(U(rng), U(rng), U(rng));
    p.axis = Vec3(U(rng), U(rng), U(rng)).normalized();
    p.roll = 3 * U(rng);
    p.width = 30;
    const GripperDualModel D = dualizeGripper(g, p, 100);
    const GripperGeometry G = gripperGeometry(g, p.width);
    const Mat3 R = gripperRotation(p);
    for (int m = 0; m < 2; ++m) {
      const auto& planes = m == 0 ? D.outside : D.inside;
      const GripperBox& box = m == 0 ? G.outside : G.inside;
      for (int f = 0; f < 6; ++f) {
        const GripperPlane& P = planes[f];
        ASSERT_TRUE(P.dual_valid);
        // Sign rule (§3.1.1) and P' = n/d; the box centre is inside every plane, a point of
        // face f lies on its plane: q·P' − 1 = 0.
        EXPECT_EQ(P.sign, P.offset > 0 ? 1 : -1);
        EXPECT_NEAR((P.dual - P.normal / P.offset).norm(), 0, 1e-12 * P.dual.norm());
        EXPECT_LT(planeSide(P, R * box.center() + p.center), 0);
        Vec3 l = box.center();
        l[f / 2] = f % 2 ? box.hi[f / 2] : box.lo[f / 2];
        EXPECT_NEAR(intersectionValue(R * l + p.center, P.dual), 0, 1e-9);
        // Outward normal from the signed dual point (DESIGN.md).
        EXPECT_NEAR((outwardNormal(P.dual, P.sign) - P.normal).norm(), 0, 1e-12);
      }
    }
  }
}
