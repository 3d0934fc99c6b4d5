#pragma once
// The generate-and-test planner of chapter 7: FC → FPO (criterion 1, (7.1.2)–(7.1.4) with the
// §6.1 sign rule) → FPO_ch, FPO_d − FPO_ch, FPO_s (each sorted by (7.1.10)) → OP_ij (criterion
// 2, (7.1.11)) → grasp points OPP_ij (§7.2) → roll angles over 360° → criteria 3 and 4. Results
// are identical for any thread count. Model frame, file units, angles in degrees where named so.
#include <atomic>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/dual_model.h"
#include "core/gripper.h"
#include "core/overlap.h"
#include "core/suitable_pairs.h"
#include "core/validity.h"

namespace dg {

struct PlannerOptions {
  int rolls = 36;            // roll angles per point, evenly over 360°, roll 0 first
  int points_per_pair = 16;  // cap on OPP_ij
  int threads = 0;           // 0: the hardware's; results do not depend on it
  bool keep_rejected = false;  // fill PlanResult::rejected (every rejected pose, with reasons)
  ValidityOptions validity;
};

struct PairResult {
  int fi = -1, fj = -1;     // fi < fj; the grasp axis runs from face fi to face fj (−n_i)
  PairSet set = PairSet::d;
  double rank_key = 0;      // (7.1.10): |sgn_i/|f'_i| − sgn_j/|f'_j||
  PairVerdict verdict;      // criterion 1 (suitable, spacing, s, axis)
  OverlapPolygon overlap;   // criterion 2
  std::vector<Vec3> points; // OPP_ij on face i's plane
  int poses = 0, valid_poses = 0;
};

struct Grasp {
  int rank = 0;           // 0-based, priority order
  int pair = -1;          // index into PlanResult::pairs
  int point = -1;         // index into that pair's points
  int roll_index = 0;
  double roll_deg = 0;
  GraspPose pose;         // centre on the mid-plane, axis, roll (radians), width
  Mat4 pose_model = Mat4::Identity();  // gripper frame → model frame
  Mat4 pose_file = Mat4::Identity();   // gripper frame → file frame
};

struct Rejection {
  int pair = -1, point = -1, roll_index = 0;
  double roll_deg = 0;
  PoseVerdict verdict;
};

struct PlanCounts {
  long long candidate_pairs = 0;  // |FC|: unordered pairs of distinct faces
  long long suitable_pairs = 0;   // |FPO|
  long long suitable_ch = 0, suitable_d = 0, suitable_s = 0;
  long long pairs_with_overlap = 0;
  long long points = 0, poses = 0, valid = 0;
  std::map<Reason, long long> rejected;  // pair reasons count pairs, pose reasons count poses
};

struct PlanResult {
  PlanCounts counts;
  std::vector<PairResult> pairs;  // every suitable pair, priority order
  std::vector<Grasp> grasps;      // valid grasps, priority order
  std::vector<Rejection> rejected;  // with keep_rejected
  bool cancelled = false;
};

// Progress: fraction done in [0, 1]; called from the planner's threads, serialised.
using PlanProgress = std::function<void(double)>;

// Runs the planner. `cancel`, when given and set, stops early (result.cancelled). Throws
// dg::Error for bad options (a roll count or a grasp point count below 1, in those words) or a
// bad gripper.
PlanResult plan(const DualModel& model, const GripperParams& gripper, const PlannerOptions& options = {},
                const PlanProgress& progress = {}, const std::atomic<bool>* cancel = nullptr);

// The roll angle of roll index k of n, degrees: 360·k/n.
inline double rollDegrees(int k, int n) { return 360.0 * k / n; }

}  // namespace dg
