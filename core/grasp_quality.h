#pragma once
// Measures a user ranks valid grasps by, beyond the thesis's (7.1.10) order: how much pad rests
// on each face, how far the grasp axis passes from the centre of mass (the torque arm under
// gravity), how much roll is free around the pose, and how far the gripper stays from the
// object and the table. Model frame, mesh units (areas in unit², angles in degrees).
#include <array>
#include <vector>

#include "core/planner.h"
#include "core/roll_intervals.h"

namespace dg {

struct GraspQuality {
  // Pad ∩ face area on face i and face j (criterion 3a's overlap, §6.8), unit².
  std::array<double, 2> contact_area{0, 0};
  double contact_area_min = 0;
  // Distance of the grasp axis (the line through the centre along x) from the volume centroid.
  double com_distance = 0;
  // The valid-roll interval holding the pose's roll (core/roll_intervals.h), its length and the
  // smaller distance from the pose's roll to either end (360/180 when every roll is valid).
  double roll_free_deg = 0;
  double roll_margin_deg = 0;
  // Distance from the palm (the part that never touches the part) to the object, and height of
  // the body's lowest point above the table plane. The fingers touch by definition.
  double object_clearance = 0;
  double table_clearance = 0;
  double score = 0;  // qualityScore, in [0, 1]
};

// The combined score, each term in [0, 1], their mean (README, "Ranking"):
//   contact   = contact_area_min / (finger_width · pad_length)
//   torque    = 1 − min(1, com_distance / (diagonal / 2))
//   roll      = roll_margin_deg / 180
//   clearance = min(1, min(object_clearance, table_clearance) / pad_length)
double qualityScore(const GraspQuality& q, const GripperParams& g, double diagonal);

// Everything but the roll terms for one pose of pair (fi, fj); the gripper is checker's.
GraspQuality graspQuality(const PoseChecker& checker, const DualModel& model, const GraspPose& pose, int fi, int fj);

// Distance between a box (gripper frame, placed by R and c) and the object's triangles; 0 when
// they touch or cross.
double boxObjectDistance(const DualModel& model, const GripperBox& box, const Mat3& R, const Vec3& c);

struct GraspAnalysisOptions {
  RollIntervalOptions roll;
  int threads = 0;  // 0: the hardware's; results do not depend on it
};

// Roll intervals for every grasp point of every suitable pair, and the quality of every valid
// grasp, for a finished plan (the same checker options the plan used).
struct GraspAnalysis {
  std::vector<std::vector<std::vector<RollInterval>>> intervals;  // [pair][point]
  std::vector<GraspQuality> quality;                               // [grasp], as result.grasps
};
GraspAnalysis analyzeGrasps(const DualModel& model, const GripperParams& gripper, const PlannerOptions& plan_options,
                            const PlanResult& result, const GraspAnalysisOptions& options = {});

// Grasp indices by score, highest first; equal scores (to 1e-12) keep the thesis order.
std::vector<int> qualityOrder(const std::vector<GraspQuality>& quality);

}  // namespace dg
