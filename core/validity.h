#pragma once
// The valid-grasp criteria of §4.2 in the dual domain (DESIGN.md, Validity):
//   1. suitable pairs, (7.1.2)–(7.1.4) with the sign rule of §6.1          → suitablePair()
//   3. pads on the intended faces (§5.4, §6.8) and no other gripper/object
//      contact (§5.5.1, (6.9.3), made exact with the §6.2 crossings)       → PoseChecker
//   4. no gripper/table contact (§5.5.2)                                     → PoseChecker
// Criterion 2 (the overlap polygon) is core/overlap.h. Every rejection carries a reason
// code and the offending features. Everything is in the model frame, in the mesh's units.
#include <array>

#include "core/dual_model.h"
#include "core/gripper.h"
#include "core/interference.h"

namespace dg {

enum class Reason {
  none,
  not_parallel,    // 1: dual points not on one line through the origin ((7.1.3))
  same_direction,  // 1: the two outward normals point the same way (incl. the (7.1.4) trap)
  facing,          // 1: the faces face each other (slot walls)
  too_wide,        // 1: spacing (6.1.1) above the maximum opening
  too_narrow,      // 1: spacing below the minimum opening
  rest_face,       // 1: a face lies in the table plane (§7.1.1)
  no_overlap,      // 2: the pair's projections do not overlap (the planner's overlap polygon)
  pad_off_face,    // 3: a pad does not lie on its face (enough)
  palm,            // 3: the palm meets the object
  finger,          // 3: a finger meets the object
  table,           // 4: the gripper reaches below the table plane
};
const char* reasonName(Reason r);
int reasonCriterion(Reason r);  // 1–4, 0 for none

struct PairVerdict {
  bool suitable = false;
  Reason reason = Reason::none;
  double angle = 0;       // radians between the lines of the two dual position vectors
  double s = 0;           // f'_i = s f'_j ((7.1.3)); s < 0: opposite sides of the origin
  double spacing = 0;     // |sgn_i/|f'_i| + sgn_j/|f'_j|| (6.1.1), mesh units
  bool opposite_sides = false;  // s < 0: the pair belongs to FPO_d
  Vec3 axis = Vec3::UnitX();    // grasp axis from face i to face j: −n_i (model frame)
};

// Criterion 1 for faces fi, fj of `model` with `gripper`: parallel within
// model.tolerances.parallel_angle, facing away from each other by the §6.1 sign rule (not the
// printed (7.1.4), which accepts two same-side + faces), neither the resting face (nor another
// face in the table plane), spacing within [min_opening, max_opening]. Checked in that order.
PairVerdict suitablePair(const DualModel& model, int fi, int fj, const GripperParams& gripper);

enum class Feature {
  none,
  object_vertex_inside,    // an object vertex inside a gripper part
  object_edge_crosses,     // an object edge crosses a face of a gripper part
  gripper_edge_pierces,    // an edge of a gripper part pierces an object face
  gripper_inside_object,   // a gripper part wholly inside the object
  pad_area,                // the pad ∩ face area is zero or below the required fraction
  gripper_below_table,     // a corner of a gripper part below the table plane
};
const char* featureName(Feature f);

// What a rejection points at. Ids are −1 where they do not apply.
struct Offense {
  Feature feature = Feature::none;
  GripperPart part = GripperPart::none;
  int vertex = -1;       // model vertex id (DualModel::vertices), when the mesh vertex is one
  int mesh_vertex = -1;  // DualModel::mesh vertex id
  int edge = -1;         // model edge id (DualModel::edges), when found
  std::array<int, 2> mesh_edge{-1, -1};
  int face = -1;         // model face id
  int triangle = -1;     // DualModel::mesh triangle id
  int gripper_face = -1;    // 0..5 of the part box: −x, +x, −y, +y, −z, +z
  int gripper_edge = -1;    // 0..11 of the part box (boxEdgeCorners)
  int gripper_corner = -1;  // 0..7 of the part box
  Vec3 point = Vec3::Zero();  // a witness point, model frame
  double value = 0;  // pad_area: the covered fraction; gripper_below_table: depth below
};

struct PoseVerdict {
  bool valid = false;
  Reason reason = Reason::none;
  int criterion = 0;
  Offense offense;
  std::array<double, 2> pad_fraction{0, 0};  // covered fraction of pad i, pad j (criterion 3a)
};

struct ValidityOptions {
  double pad_fraction = 0.1;  // each pad must lie at least this fraction on its face (§6.8)
  // Check the table (criterion 4). Off only for tests that study criterion 3 alone.
  bool check_table = true;
};

// Reusable checker for one model and one gripper: builds the triangle tree once. The model
// must outlive it. All methods are const and thread-safe.
class PoseChecker {
public:
  PoseChecker(const DualModel& model, const GripperParams& gripper,
              const ValidityOptions& options = {});

  // Criteria 3 and 4 for the pair (fi, fj) at `pose` (pose.width = the pair's spacing).
  // Order: 3a pads, 4 table, 3b interference (palm, finger i, finger j); the first failure is
  // reported. Interference is interior ∩ interior within tolerance (see partBoxes).
  PoseVerdict checkPose(const GraspPose& pose, int fi, int fj) const;

  // Criterion 3a alone: covered fraction of each pad by its face (Boost.Geometry, in the face
  // plane). The face's loops are used (holes included), else its triangles.
  std::array<double, 2> padFractions(const GraspPose& pose, int fi, int fj) const;

  // Criterion 3b alone for any pose (also non-grasp poses, for oracles): does the body meet
  // the object's interior? Fills `offense` with the first witness (palm, finger i, finger j).
  bool interferes(const GraspPose& pose, Offense* offense = nullptr) const;

  // Criterion 4 alone: true when a part corner lies below the table plane by more than the
  // contact tolerance (tested with the table's dual point, §5.5.2).
  bool belowTable(const GraspPose& pose, Offense* offense = nullptr) const;

  // The part boxes the interference test uses (gripper frame): palm, finger i, finger j, each
  // shrunk by the contact tolerance — tolerances.on_plane × diagonal on every face, and on the
  // pad planes max(on_plane, coplanar_offset) × diagonal, since merged faces are planar only
  // to coplanar_offset.
  std::array<GripperBox, 3> partBoxes(double width, double tilt = 0) const;

  const GripperParams& gripper() const { return gripper_; }
  const InterferenceChecker& tree() const { return tree_; }

private:
  bool partInterferes(int part, const GripperBox& box, const Mat3& R, const Vec3& c,
                      Offense* offense) const;
  void fillFeatureIds(const InterferenceHit& hit, Offense* offense) const;

  const DualModel& model_;
  GripperParams gripper_;
  ValidityOptions options_;
  InterferenceChecker tree_;
  double eps_ = 0, pad_eps_ = 0;
  std::vector<int> mesh_to_vertex_;  // mesh vertex → model vertex (or −1)
};

// One-off call: builds a PoseChecker (the tree) and checks one pose. Prefer the class for
// many poses.
PoseVerdict checkPose(const DualModel& model, const GripperParams& gripper, const GraspPose& pose,
                      int fi, int fj, const ValidityOptions& options = {});

// The grasp pose for pair (fi, fj) through `point` (model frame, e.g. a point of the overlap
// polygon): the centre is `point` moved onto the mid-plane between the faces, width = spacing.
GraspPose graspPoseFor(const DualModel& model, int fi, int fj, const Vec3& point, double roll);

// (6.9.3) for one point and the gripper's signed dual model: true when q lies in the body
// G_o − G_i (inside G_o and not inside G_i), with margin `eps` (length units) toward "outside".
bool insideGripperBody(const GripperDualModel& g, const Vec3& q, double eps = 0);

}  // namespace dg
