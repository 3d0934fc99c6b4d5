#pragma once
// The pose convention of every grasp the tool reports (DESIGN.md, Grasp output; README, "Pose
// convention"). A pose is the gripper frame of core/gripper.h expressed in an output frame:
//   x = closing axis, from the pad on face i to the pad on face j (= −n_i, §4.1),
//   z = approach, palm → fingertips (the direction the hand travels to reach the part),
//   y = z × x (right-handed),
//   origin = midway between the two pad centres (the grasp centre on the mid-plane).
// The "flange" pose is the same frame moved back along −z by the gripper's flange_to_pad
// distance, so that it sits on the robot's mounting face; the pre-grasp pose is moved back along
// −z by a stand-off distance (MoveIt Grasps' pre-grasp approach). Lengths are in the mesh unit.
#include <array>
#include <string>

#include "core/dual_model.h"
#include "core/gripper.h"

namespace dg {

// Which frame an output document uses: the mesh file's own coordinates (default) or the model
// frame of §3.2 (origin at the volume centroid, +y away from the table).
enum class OutputFrame { file, model };
const char* outputFrameName(OutputFrame f);
// "file" or "model"; throws dg::Error for anything else.
OutputFrame parseOutputFrame(const std::string& name);

// Which point of the hand a pose places: the pad centre frame (default) or the flange.
enum class PoseOf { pads, flange };
const char* poseOfName(PoseOf p);
PoseOf parsePoseOf(const std::string& name);

// Homogeneous transform model frame → output frame (identity for the model frame).
Mat4 modelToOutput(const ModelFrame& frame, OutputFrame out);

// Unit quaternion of a rotation matrix, in ROS order (x, y, z, w), sign fixed so that w ≥ 0
// (and, for w = 0, the first non-zero of x, y, z positive) so equal rotations print equally.
std::array<double, 4> quaternionXyzw(const Mat3& R);
// The rotation matrix of a quaternion (x, y, z, w); the quaternion is normalized first.
Mat3 rotationFromXyzw(const std::array<double, 4>& q);

// pose · Translation(0, 0, dz): the frame moved by dz along its own z (approach) axis.
Mat4 alongApproach(const Mat4& pose, double dz);
// The flange pose for a pad-centre pose: pose · Translation(0, 0, −flange_to_pad).
Mat4 flangePose(const Mat4& pad_pose, double flange_to_pad);
// The pre-grasp pose `distance` back along the approach: pose · Translation(0, 0, −distance).
Mat4 pregraspPose(const Mat4& pose, double distance);

// The pad centres of a pose, model frame: contact_i = c − (width/2) x on face i's plane,
// contact_j = c + (width/2) x on face j's plane.
std::array<Vec3, 2> padCentres(const GraspPose& pose);

// Axis-aligned bounding box of the model's mesh in the file frame or the model frame.
struct BoundingBox {
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  Vec3 size() const { return hi - lo; }
};
BoundingBox modelBoundingBox(const DualModel& m, OutputFrame frame);

}  // namespace dg
