#pragma once
// The parallel-jaw gripper of §4.1 and DESIGN.md: parameters, presets of real grippers, the
// gripper frame at a grasp point, the part boxes (palm, two swept fingers), the outside model
// G_o, the inside model G_i, the pads, and both models as signed dual models (§6.9).
//
// Gripper frame (all gripper-frame coordinates below): origin at the grasp point c, midway
// between the two face planes; x = grasp axis (from face i to face j, the normal of the pair's
// faces), z = approach (palm → fingertips), y = z × x. The pads are centred on c: pad i lies in
// the plane x = −width/2 (on face i), pad j in x = +width/2, both over |y| ≤ finger_width/2,
// |z| ≤ pad_length/2; the fingertips are at z = +pad_length/2.
#include <array>
#include <span>
#include <string>
#include <vector>

#include "core/dual_space.h"

namespace dg {

// Dimensions of a parallel-jaw gripper, all in the mesh's length units (§4.1, Fig. 2).
struct GripperParams {
  std::string name = "custom";
  double max_opening = 0;       // largest pad separation (the grip width tolerance of §4.1)
  double min_opening = 0;       // smallest pad separation the fingers reach
  double finger_length = 0;     // along z, palm face to fingertip
  double finger_width = 0;      // along y
  double finger_thickness = 0;  // along x
  double palm_depth = 0;        // along z
  double palm_width = 0;        // along y (its x extent is max_opening + 2 finger_thickness)
  double pad_length = 0;        // along z, at the fingertip; pad width = finger_width
  // Distance along z from the flange (the robot's mounting face) back to the pad centre, the
  // tool-centre offset of the pad frame. Not part of the collision model (a coupling between
  // flange and palm is not modelled). 0: not given, taken as the palm's back face
  // (finger_length + palm_depth − pad_length/2, see flangeToPad).
  double flange_to_pad = 0;
};

// The flange → pad-centre distance to use: flange_to_pad when given, else the palm's back face.
double flangeToPad(const GripperParams& g);

// Every length of GripperParams with its JSON key, in file order (for I/O and scaling).
struct GripperLength {
  const char* key;
  double GripperParams::*member;
};
std::span<const GripperLength> gripperLengths();

// Throws dg::Error(source, problem) for a non-finite, missing (zero) or negative dimension,
// max_opening < min_opening, or pad_length > finger_length. min_opening may be 0. A given
// flange_to_pad must be finite and put the flange behind the palm face (≥ finger_length −
// pad_length/2).
void validateGripper(const GripperParams& g, const std::string& source);

// A named real gripper; dimensions in millimetres. `source` says where each number comes from.
struct GripperPreset {
  std::string name;
  GripperParams mm;
  std::string source;
};

// The built-in presets (at least two), in a fixed order.
const std::vector<GripperPreset>& gripperPresets();

// Scale factor from a length unit to millimetres: mm → 1, cm → 10, m → 1000, in → 25.4.
// Throws dg::Error for any other name.
double millimetresPerUnit(const std::string& unit);

// The preset `name` converted to the mesh's unit `mesh_unit` (mm|cm|m|in). Throws dg::Error
// for an unknown preset (the message lists the known ones) or unit.
GripperParams presetGripper(const std::string& name, const std::string& mesh_unit = "mm");

// Every length (flange_to_pad included) multiplied by `factor` (unit conversion).
GripperParams scaledGripper(const GripperParams& g, double factor);

// Defaults that scale with the object: max opening = 0.6 × bbox diagonal, min = 0, finger
// length 0.4 d, width 0.1 d, thickness 0.05 d, palm depth 0.15 d, palm width 0.1 d, pad length
// 0.1 d (mesh units). Name "default".
GripperParams defaultGripper(double diagonal);

// One line describing the gripper (name and every dimension), for printing.
std::string describeGripper(const GripperParams& g);

// A gripper pose: grasp point c (model frame), grasp axis x (unit, from face i to face j),
// roll θ (radians) about x, and the current width (pad separation = the pair's spacing).
struct GraspPose {
  Vec3 center = Vec3::Zero();
  Vec3 axis = Vec3::UnitX();
  double roll = 0;
  double width = 0;
  // Roll 0's approach when the axis is vertical (model frame, horizontal unit vector): the
  // model's DualModel::level_reference, so that roll angles move with the part.
  Vec3 level_reference = Vec3(0, 0, -1);
  // Angle between face j's plane and the pad at +x (radians): up to the parallel tolerance of
  // criterion 1; the contact allowance on finger j's pad face covers it (core/validity.cpp).
  double tilt = 0;
};

// Rotation gripper frame → model frame, columns (x, y, z). Roll 0 is the approach nearest to
// −y (from above, y being the model's up axis): z0 = normalized(−e_y projected ⊥ x). When the
// axis is within kVerticalAxis of vertical, where that projection is too short to give a
// direction that the input's rounding cannot turn, z0 is `level_reference` projected ⊥ x. Roll θ
// turns z about x counter-clockwise (right-handed about +x): z = cos θ z0 + sin θ (x × z0).
inline constexpr double kVerticalAxis = 1e-3;  // radians: 10× the default parallel tolerance
Mat3 gripperRotation(const Vec3& axis, double roll, const Vec3& level_reference);
inline Mat3 gripperRotation(const GraspPose& pose) {
  return gripperRotation(pose.axis, pose.roll, pose.level_reference);
}

// Homogeneous 4×4 transform gripper frame → model frame.
Mat4 gripperToModel(const GraspPose& pose);

// An axis-aligned box in the gripper frame.
struct GripperBox {
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  Vec3 center() const { return 0.5 * (lo + hi); }
  Vec3 halfExtents() const { return 0.5 * (hi - lo); }
};

enum class GripperPart { none = -1, palm = 0, finger_i = 1, finger_j = 2 };
const char* gripperPartName(GripperPart p);

// The gripper at one width, in the gripper frame (§4.1, DESIGN.md).
struct GripperGeometry {
  // The body the interference test uses: palm and the two fingers swept from fully open to the
  // current width, i.e. finger i spans x ∈ [−(max/2 + t), −width/2], finger j the mirror.
  std::array<GripperBox, 3> parts;  // indexed by GripperPart
  GripperBox outside;  // G_o: the box around palm and fingers (x extent max_opening + 2t)
  GripperBox inside;   // G_i: the slot |x| < width/2 from the palm face, open past G_o at the
                       // tip (+z) and the sides (±y)
  std::array<GripperBox, 2> pads;  // zero-thickness rectangles at x = ∓width/2
  double palm_face_z = 0;          // z of the palm's inner (fingertip-side) face
};

// Body = G_o − G_i exactly when finger_width == palm_width; otherwise the parts are the exact
// body and G_o − G_i contains it (so "outside G_o or inside G_i" still proves clearance).
GripperGeometry gripperGeometry(const GripperParams& g, double width);

// One plane of a gripper model in the model frame, as a signed dual point (§3.1.1, §6.9).
struct GripperPlane {
  Vec3 normal = Vec3::UnitX();  // outward unit normal (model frame)
  double offset = 0;            // n·x on the plane (signed distance of the plane from origin)
  Vec3 dual = Vec3::Zero();     // P' = n/d; zero when the plane passes through the origin
  int sign = 1;                 // +1 when d > 0
  bool dual_valid = true;       // false when |d| is too small for a finite dual point
};

// Signed primal side of q for a gripper plane: > 0 beyond the plane (outside the convex model),
// in length units. Uses the dual predicate (q·P' − 1)·d when the dual point is finite; for a
// plane through the origin it falls back to the primal form n·q − d of the same predicate.
// Inline: the interference search evaluates it for every vertex of every candidate triangle.
inline double planeSide(const GripperPlane& plane, const Vec3& q) {
  if (plane.dual_valid) return intersectionValue(q, plane.dual) * plane.offset;
  // The plane passes through the origin: no finite dual point. Same predicate, primal form.
  return plane.normal.dot(q) - plane.offset;
}

// The gripper dualized in the frame being checked (§6.9): 6 planes of G_o and 6 of G_i, in the
// model frame, dualized from the model origin. Order in each: −x, +x, −y, +y, −z, +z.
struct GripperDualModel {
  std::array<GripperPlane, 6> outside;  // G_o
  std::array<GripperPlane, 6> inside;   // G_i
};

// The six planes of a gripper-frame box placed in the model frame by R (rotation gripper →
// model) and c (the gripper frame's origin in the model frame).
// `diagonal` sets the scale below which a plane counts as through the origin (1e-12 × diagonal).
std::array<GripperPlane, 6> boxPlanes(const GripperBox& box, const Mat3& R, const Vec3& c,
                                      double diagonal);

GripperDualModel dualizeGripper(const GripperParams& g, const GraspPose& pose, double diagonal);

}  // namespace dg
