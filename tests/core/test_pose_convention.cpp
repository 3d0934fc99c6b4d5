// The pose convention of every reported grasp: quaternion ↔ matrix round trips (also at the
// 180° turns where w = 0), the flange pose as the pad pose times the flange offset, the
// pre-grasp pose along the approach, the pad centres, and the frame a document is written in.
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include <Eigen/Geometry>

#include "core/dual_model.h"
#include "core/error.h"
#include "core/gripper.h"
#include "core/pose_convention.h"

using namespace dg;

namespace {

Mat3 randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q.toRotationMatrix();
}

}  // namespace

TEST(PoseConvention, QuaternionMatrixRoundTrip) {
  std::mt19937 rng(7);
  std::vector<Mat3> rotations;
  for (int k = 0; k < 200; ++k) rotations.push_back(randomRotation(rng));
  // Half turns about the axes and a diagonal (w = 0), and the identity.
  rotations.push_back(Mat3::Identity());
  for (const Vec3& a : {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 1, 0).normalized(), Vec3(-1, 2, 3).normalized()})
    rotations.push_back(Eigen::AngleAxisd(std::numbers::pi, a).toRotationMatrix());
  for (const Mat3& R : rotations) {
    const auto q = quaternionXyzw(R);
    EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0, 1e-14);
    EXPECT_GE(q[3], 0.0);
    const Mat3 back = rotationFromXyzw(q);
    EXPECT_LT((back - R).cwiseAbs().maxCoeff(), 1e-13);
    // The quaternion rotates vectors as the matrix does: v' = q v q*, written out by hand.
    const Vec3 u(q[0], q[1], q[2]);
    const double w = q[3];
    const Vec3 v(0.3, -1.7, 2.2);
    const Vec3 rotated = v + 2.0 * w * u.cross(v) + 2.0 * u.cross(u.cross(v));
    EXPECT_LT((rotated - R * v).norm(), 1e-12);
    // And the quaternion of the round-tripped matrix is the same quaternion (one sign).
    const auto q2 = quaternionXyzw(back);
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(q2[c], q[c], 1e-12);
  }
  // A known value: 90° about +z is (0, 0, sin 45°, cos 45°).
  const auto qz = quaternionXyzw(Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitZ()).toRotationMatrix());
  EXPECT_NEAR(qz[0], 0, 1e-15);
  EXPECT_NEAR(qz[1], 0, 1e-15);
  EXPECT_NEAR(qz[2], std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(qz[3], std::sqrt(0.5), 1e-15);
  // 180° about +x has w = 0 and keeps x positive.
  const auto qx = quaternionXyzw(Eigen::AngleAxisd(std::numbers::pi, Vec3::UnitX()).toRotationMatrix());
  EXPECT_NEAR(qx[0], 1, 1e-15);
  EXPECT_NEAR(qx[3], 0, 1e-15);
}

TEST(PoseConvention, FlangeIsPadPoseTimesOffset) {
  std::mt19937 rng(11);
  for (int k = 0; k < 50; ++k) {
    Mat4 T = Mat4::Identity();
    T.topLeftCorner<3, 3>() = randomRotation(rng);
    T.topRightCorner<3, 1>() = Vec3(10.0 * k, -3, 7);
    const double d = 1 + k;
    Mat4 offset = Mat4::Identity();
    offset(2, 3) = -d;  // the flange sits d back along the approach (−z of the pad frame)
    const Mat4 F = flangePose(T, d);
    EXPECT_LT((F - T * offset).cwiseAbs().maxCoeff(), 1e-12);
    // Same orientation, origin moved by −d along the approach column.
    EXPECT_LT((F.topLeftCorner<3, 3>() - T.topLeftCorner<3, 3>()).cwiseAbs().maxCoeff(), 0.0 + 1e-15);
    const Vec3 expected = T.topRightCorner<3, 1>() - d * T.block<3, 1>(0, 2);
    EXPECT_LT((F.topRightCorner<3, 1>() - expected).norm(), 1e-12);
    // The pre-grasp of the pad pose: the same construction with the stand-off.
    const Mat4 P = pregraspPose(T, 2.5);
    EXPECT_LT((P.topRightCorner<3, 1>() - (T.topRightCorner<3, 1>() - 2.5 * T.block<3, 1>(0, 2))).norm(), 1e-12);
  }
}

TEST(PoseConvention, PresetFlangeDistances) {
  // Franka Hand: flange → TCP 103.4 mm (the fingertip centre), pad 18 mm long: 103.4 − 9.
  EXPECT_NEAR(flangeToPad(presetGripper("franka-hand")), 94.4, 1e-12);
  EXPECT_NEAR(flangeToPad(presetGripper("franka-hand", "m")), 0.0944, 1e-15);
  for (const auto& p : gripperPresets()) {
    EXPECT_GT(p.mm.flange_to_pad, 0) << p.name;
    EXPECT_NE(p.source.find("flange"), std::string::npos) << p.name;
    // The flange lies behind the palm face.
    EXPECT_GE(p.mm.flange_to_pad, p.mm.finger_length - 0.5 * p.mm.pad_length) << p.name;
  }
  // Not given: the palm's back face of the model.
  GripperParams g = presetGripper("robotiq-2f-85");
  g.flange_to_pad = 0;
  EXPECT_DOUBLE_EQ(flangeToPad(g), g.finger_length + g.palm_depth - 0.5 * g.pad_length);
  g.flange_to_pad = 5;  // in front of the palm face
  EXPECT_THROW(validateGripper(g, "g.json"), Error);
}

TEST(PoseConvention, PadCentresAndNames) {
  GraspPose p;
  p.center = Vec3(1, 2, 3);
  p.axis = Vec3(0, 0, 2);  // not unit on purpose
  p.width = 10;
  const auto c = padCentres(p);
  EXPECT_LT((c[0] - Vec3(1, 2, -2)).norm(), 1e-15);
  EXPECT_LT((c[1] - Vec3(1, 2, 8)).norm(), 1e-15);
  EXPECT_EQ(parseOutputFrame("model"), OutputFrame::model);
  EXPECT_EQ(parsePoseOf("flange"), PoseOf::flange);
  EXPECT_THROW(parseOutputFrame("world"), Error);
  EXPECT_THROW(parsePoseOf("tcp"), Error);
}

TEST(PoseConvention, ModelToOutputIsTheModelFrame) {
  ModelFrame f;
  f.origin_in_file = Vec3(4, -1, 2);
  f.rotation = Eigen::AngleAxisd(0.3, Vec3(1, 2, 0.5).normalized()).toRotationMatrix();
  const Vec3 p_model(0.7, 1.1, -2.0);
  const Mat4 T = modelToOutput(f, OutputFrame::file);
  EXPECT_LT(((T * p_model.homogeneous()).head<3>() - f.toFile(p_model)).norm(), 1e-13);
  EXPECT_EQ(modelToOutput(f, OutputFrame::model), Mat4(Mat4::Identity()));
}
