#include "core/pose_convention.h"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "core/error.h"

namespace dg {

const char* outputFrameName(OutputFrame f) { return f == OutputFrame::file ? "file" : "model"; }

OutputFrame parseOutputFrame(const std::string& name) {
  if (name == "file") return OutputFrame::file;
  if (name == "model") return OutputFrame::model;
  throw Error("unknown frame '" + name + "' (expected file or model)");
}

const char* poseOfName(PoseOf p) { return p == PoseOf::pads ? "pads" : "flange"; }

PoseOf parsePoseOf(const std::string& name) {
  if (name == "pads") return PoseOf::pads;
  if (name == "flange") return PoseOf::flange;
  throw Error("unknown pose reference '" + name + "' (expected pads or flange)");
}

Mat4 modelToOutput(const ModelFrame& frame, OutputFrame out) {
  return out == OutputFrame::file ? frame.modelToFile() : Mat4(Mat4::Identity());
}

std::array<double, 4> quaternionXyzw(const Mat3& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  std::array<double, 4> v{q.x(), q.y(), q.z(), q.w()};
  // q and −q are one rotation: pick the one with w > 0 (ties: first non-zero component > 0).
  int lead = 3;
  if (std::abs(v[3]) < 1e-15)
    for (int k = 0; k < 3; ++k)
      if (std::abs(v[k]) >= 1e-15) {
        lead = k;
        break;
      }
  if (v[lead] < 0)
    for (double& c : v) c = -c;
  if (v[3] < 0) v[3] = 0;  // |w| below 1e-15 after the sign choice: rounding of a half turn
  for (double& c : v) c += 0.0;  // no −0 in the output
  return v;
}

Mat3 rotationFromXyzw(const std::array<double, 4>& q) {
  Eigen::Quaterniond e(q[3], q[0], q[1], q[2]);
  e.normalize();
  return e.toRotationMatrix();
}

Mat4 alongApproach(const Mat4& pose, double dz) {
  Mat4 T = Mat4::Identity();
  T(2, 3) = dz;
  return pose * T;
}

Mat4 flangePose(const Mat4& pad_pose, double flange_to_pad) { return alongApproach(pad_pose, -flange_to_pad); }

Mat4 pregraspPose(const Mat4& pose, double distance) { return alongApproach(pose, -distance); }

std::array<Vec3, 2> padCentres(const GraspPose& pose) {
  const Vec3 x = pose.axis.normalized();
  return {pose.center - 0.5 * pose.width * x, pose.center + 0.5 * pose.width * x};
}

BoundingBox modelBoundingBox(const DualModel& m, OutputFrame frame) {
  BoundingBox b;
  if (m.mesh.positions.empty()) return b;
  const double inf = std::numeric_limits<double>::infinity();
  b.lo = Vec3::Constant(inf);
  b.hi = Vec3::Constant(-inf);
  for (const Vec3& p : m.mesh.positions) {
    const Vec3 q = frame == OutputFrame::file ? m.frame.toFile(p) : p;
    b.lo = b.lo.cwiseMin(q);
    b.hi = b.hi.cwiseMax(q);
  }
  return b;
}

}  // namespace dg
