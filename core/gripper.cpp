#include "core/gripper.h"

#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "core/error.h"

namespace dg {

std::span<const GripperLength> gripperLengths() {
  static constexpr GripperLength kLengths[] = {
      {"max_opening", &GripperParams::max_opening},
      {"min_opening", &GripperParams::min_opening},
      {"finger_length", &GripperParams::finger_length},
      {"finger_width", &GripperParams::finger_width},
      {"finger_thickness", &GripperParams::finger_thickness},
      {"palm_depth", &GripperParams::palm_depth},
      {"palm_width", &GripperParams::palm_width},
      {"pad_length", &GripperParams::pad_length},
  };
  return kLengths;
}

namespace {


std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

void validateGripper(const GripperParams& g, const std::string& source) {
  for (const auto& l : gripperLengths()) {
    const double v = g.*(l.member);
    if (!std::isfinite(v)) throw Error(source, std::string("gripper ") + l.key + " is not finite");
    if (v < 0)
      throw Error(source, std::string("gripper ") + l.key + " is negative (" + fmt(v) + ")");
    // min_opening 0 is a gripper whose fingers close fully; every other length must be > 0.
    if (v == 0 && l.member != &GripperParams::min_opening)
      throw Error(source, std::string("gripper ") + l.key + " is missing or zero");
  }
  if (g.max_opening < g.min_opening)
    throw Error(source, "gripper max_opening (" + fmt(g.max_opening) +
                            ") is smaller than min_opening (" + fmt(g.min_opening) + ")");
  if (g.pad_length > g.finger_length)
    throw Error(source, "gripper pad_length (" + fmt(g.pad_length) +
                            ") is longer than finger_length (" + fmt(g.finger_length) + ")");
  if (!std::isfinite(g.flange_to_pad) || g.flange_to_pad < 0)
    throw Error(source, "gripper flange_to_pad must be a finite length >= 0 (0: the palm's back face)");
  const double palm_face = g.finger_length - 0.5 * g.pad_length;
  if (g.flange_to_pad > 0 && g.flange_to_pad < palm_face)
    throw Error(source, "gripper flange_to_pad (" + fmt(g.flange_to_pad) +
                            ") puts the flange in front of the palm face (finger_length - pad_length/2 = " +
                            fmt(palm_face) + ")");
}

double flangeToPad(const GripperParams& g) {
  return g.flange_to_pad > 0 ? g.flange_to_pad : g.finger_length + g.palm_depth - 0.5 * g.pad_length;
}

const std::vector<GripperPreset>& gripperPresets() {
  // Function-local constant table (no mutable global state).
  static const std::vector<GripperPreset> presets = [] {
    std::vector<GripperPreset> p;
    {
      GripperPreset r;
      r.name = "robotiq-2f-85";
      // Stroke 85 mm: Robotiq 2F-85 product specifications. The other numbers are
      // approximations read off the 2F-85 technical drawing (instruction manual §6.1) with the
      // standard fingertip pads; the fingers are modelled parallel (the real linkage arcs).
      // Flange → pad centre 127 mm: the back of this palm (38 + 100 − 22/2), i.e. the same
      // drawing-based approximation; no datasheet TCP number is used.
      r.mm = {"robotiq-2f-85", 85.0, 0.0, 38.0, 22.0, 9.0, 100.0, 75.0, 22.0, 127.0};
      r.source = "stroke 85 mm (Robotiq 2F-85 specifications); finger 38x22x9, pad 22, "
                 "palm 100 deep x 75 wide approximate (technical drawing); flange to pad centre "
                 "127 = palm back of these approximate dimensions, not a datasheet value: "
                 "measure it with your coupling";
      p.push_back(r);
    }
    {
      GripperPreset r;
      r.name = "robotiq-2f-140";
      // Stroke 140 mm: Robotiq 2F-140 product specifications; other numbers approximate,
      // from the 2F-140 technical drawing (instruction manual §6.1).
      // Flange → pad centre 145 mm: the back of this palm (50 + 110 − 30/2), not a datasheet
      // number.
      r.mm = {"robotiq-2f-140", 140.0, 0.0, 50.0, 27.0, 10.0, 110.0, 75.0, 30.0, 145.0};
      r.source = "stroke 140 mm (Robotiq 2F-140 specifications); finger 50x27x10, pad 30, "
                 "palm 110 deep x 75 wide approximate (technical drawing); flange to pad centre "
                 "145 = palm back of these approximate dimensions, not a datasheet value: "
                 "measure it with your coupling";
      p.push_back(r);
    }
    {
      GripperPreset r;
      r.name = "franka-hand";
      // Stroke 80 mm (2 × 40 mm): Franka Emika Hand datasheet. Palm depth 58.4 mm and finger
      // length 45 mm: flange → finger base 0.0584 m and flange → TCP 0.1034 m in the
      // franka_description hand model. Finger width/thickness, pad and palm width approximate.
      // Flange → pad centre 94.4 mm: flange → TCP 103.4 mm (the fingertip centre in
      // franka_description) less half the 18 mm pad.
      r.mm = {"franka-hand", 80.0, 0.0, 45.0, 20.0, 10.0, 58.4, 60.0, 18.0, 94.4};
      r.source = "stroke 80 mm (Franka Hand datasheet); palm depth 58.4, finger length 45 "
                 "(franka_description); finger 20x10, pad 18, palm width 60 approximate; flange "
                 "to pad centre 94.4 = flange to TCP 103.4 (franka_description; the TCP taken at the "
                 "fingertips, as the finger length is) - pad 18/2";
      p.push_back(r);
    }
    return p;
  }();
  return presets;
}

double millimetresPerUnit(const std::string& unit) {
  if (unit == "mm") return 1.0;
  if (unit == "cm") return 10.0;
  if (unit == "m") return 1000.0;
  if (unit == "in") return 25.4;
  throw Error("unknown length unit '" + unit + "' (expected mm, cm, m or in)");
}

GripperParams scaledGripper(const GripperParams& g, double factor) {
  GripperParams s = g;
  for (const auto& l : gripperLengths()) s.*(l.member) = g.*(l.member) * factor;
  s.flange_to_pad = g.flange_to_pad * factor;
  return s;
}

GripperParams presetGripper(const std::string& name, const std::string& mesh_unit) {
  const double mm_per_unit = millimetresPerUnit(mesh_unit);
  std::string known;
  for (const auto& p : gripperPresets()) {
    if (p.name == name) return scaledGripper(p.mm, 1.0 / mm_per_unit);
    known += (known.empty() ? "" : ", ") + p.name;
  }
  throw Error("unknown gripper preset '" + name + "' (known: " + known + ")");
}

GripperParams defaultGripper(double diagonal) {
  const double d = diagonal > 0 && std::isfinite(diagonal) ? diagonal : 1.0;
  GripperParams g;
  g.name = "default";
  g.max_opening = 0.6 * d;
  g.min_opening = 0.0;
  g.finger_length = 0.4 * d;
  g.finger_width = 0.1 * d;
  g.finger_thickness = 0.05 * d;
  g.palm_depth = 0.15 * d;
  g.palm_width = 0.1 * d;
  g.pad_length = 0.1 * d;
  return g;
}

std::string describeGripper(const GripperParams& g) {
  std::string s = "gripper " + g.name + ":";
  for (const auto& l : gripperLengths()) s += std::string(" ") + l.key + "=" + fmt(g.*(l.member));
  s += " flange_to_pad=" + fmt(flangeToPad(g));
  return s;
}

Mat3 gripperRotation(const Vec3& axis, double roll, const Vec3& level_reference) {
  const Vec3 x = axis.normalized();
  // Roll 0: approach from above, the direction nearest to −y (DESIGN.md, model +y is up).
  Vec3 ref(0, -1, 0);
  Vec3 z0 = ref - ref.dot(x) * x;
  if (z0.norm() < std::sin(kVerticalAxis)) {
    // Vertical grasp axis: every approach is horizontal; the model's own level reference.
    ref = level_reference;
    z0 = ref - ref.dot(x) * x;
    for (const Vec3& fallback : {Vec3(0, 0, -1), Vec3(-1, 0, 0)})
      if (z0.norm() < 1e-6) z0 = fallback - fallback.dot(x) * x;  // a reference along x itself
  }
  z0.normalize();
  const Vec3 z = std::cos(roll) * z0 + std::sin(roll) * x.cross(z0);
  const Vec3 y = z.cross(x);
  Mat3 R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  return R;
}

Mat4 gripperToModel(const GraspPose& pose) {
  Mat4 T = Mat4::Identity();
  T.topLeftCorner<3, 3>() = gripperRotation(pose);
  T.topRightCorner<3, 1>() = pose.center;
  return T;
}

const char* gripperPartName(GripperPart p) {
  switch (p) {
    case GripperPart::palm: return "palm";
    case GripperPart::finger_i: return "finger_i";
    case GripperPart::finger_j: return "finger_j";
    default: return "none";
  }
}

GripperGeometry gripperGeometry(const GripperParams& g, double width) {
  GripperGeometry G;
  const double tip = 0.5 * g.pad_length;           // pads centred on the grasp point
  const double palm_face = tip - g.finger_length;  // palm's inner face
  const double palm_back = palm_face - g.palm_depth;
  const double xo = 0.5 * g.max_opening + g.finger_thickness;
  const double w2 = 0.5 * width;
  const double fy = 0.5 * g.finger_width, py = 0.5 * g.palm_width;
  const double oy = std::max(fy, py);
  G.palm_face_z = palm_face;
  G.parts[0] = {Vec3(-xo, -py, palm_back), Vec3(xo, py, palm_face)};
  G.parts[1] = {Vec3(-xo, -fy, palm_face), Vec3(-w2, fy, tip)};
  G.parts[2] = {Vec3(w2, -fy, palm_face), Vec3(xo, fy, tip)};
  G.outside = {Vec3(-xo, -oy, palm_back), Vec3(xo, oy, tip)};
  // G_i opens past G_o on the tip and the sides (§4.1): extend it by the whole gripper size.
  const double open = g.finger_length + g.palm_depth + 2 * oy + xo;
  G.inside = {Vec3(-w2, -oy - open, palm_face), Vec3(w2, oy + open, tip + open)};
  G.pads[0] = {Vec3(-w2, -fy, -tip), Vec3(-w2, fy, tip)};
  G.pads[1] = {Vec3(w2, -fy, -tip), Vec3(w2, fy, tip)};
  return G;
}

std::array<GripperPlane, 6> boxPlanes(const GripperBox& box, const Mat3& R, const Vec3& c,
                                      double diagonal) {
  std::array<GripperPlane, 6> planes;
  const double min_offset = 1e-12 * (diagonal > 0 ? diagonal : 1.0);
  for (int k = 0; k < 6; ++k) {
    const int axis = k / 2;
    const bool pos = k % 2 == 1;
    Vec3 n = (pos ? 1.0 : -1.0) * R.col(axis);
    Vec3 local_point = box.center();
    local_point[axis] = pos ? box.hi[axis] : box.lo[axis];
    const Vec3 p = R * local_point + c;
    GripperPlane& P = planes[k];
    P.normal = n;
    P.offset = n.dot(p);
    P.sign = dualSign(P.offset);
    P.dual_valid = std::abs(P.offset) > min_offset;
    P.dual = P.dual_valid ? dualPoint(n, P.offset) : Vec3::Zero();
  }
  return planes;
}

GripperDualModel dualizeGripper(const GripperParams& g, const GraspPose& pose, double diagonal) {
  const GripperGeometry G = gripperGeometry(g, pose.width);
  const Mat3 R = gripperRotation(pose);
  GripperDualModel D;
  D.outside = boxPlanes(G.outside, R, pose.center, diagonal);
  D.inside = boxPlanes(G.inside, R, pose.center, diagonal);
  return D;
}

}  // namespace dg
