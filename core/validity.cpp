#include "core/validity.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

#include <Eigen/Geometry>

#include "core/error.h"
#include "core/polygon_boolean.h"

namespace dg {

const char* reasonName(Reason r) {
  switch (r) {
    case Reason::none: return "none";
    case Reason::not_parallel: return "not_parallel";
    case Reason::same_direction: return "same_direction";
    case Reason::facing: return "facing";
    case Reason::too_wide: return "too_wide";
    case Reason::too_narrow: return "too_narrow";
    case Reason::rest_face: return "rest_face";
    case Reason::no_overlap: return "no_overlap";
    case Reason::pad_off_face: return "pad_off_face";
    case Reason::palm: return "palm";
    case Reason::finger: return "finger";
    case Reason::table: return "table";
  }
  return "none";
}

int reasonCriterion(Reason r) {
  switch (r) {
    case Reason::none: return 0;
    case Reason::no_overlap: return 2;
    case Reason::pad_off_face:
    case Reason::palm:
    case Reason::finger: return 3;
    case Reason::table: return 4;
    default: return 1;
  }
}

const char* featureName(Feature f) {
  switch (f) {
    case Feature::object_vertex_inside: return "object_vertex_inside";
    case Feature::object_edge_crosses: return "object_edge_crosses";
    case Feature::gripper_edge_pierces: return "gripper_edge_pierces";
    case Feature::gripper_inside_object: return "gripper_inside_object";
    case Feature::pad_area: return "pad_area";
    case Feature::gripper_below_table: return "gripper_below_table";
    default: return "none";
  }
}

namespace {

void checkFace(const DualModel& model, int f) {
  if (f < 0 || f >= static_cast<int>(model.faces.size()))
    throw Error(model.source, "face id " + std::to_string(f) + " out of range");
}

bool inTablePlane(const DualModel& model, int f) {
  if (f == model.rest_face) return true;
  if (model.rest_hull_facet >= 0 && model.rest_hull_facet < static_cast<int>(model.hull.size())) {
    const auto& fs = model.hull[model.rest_hull_facet].faces;
    return std::find(fs.begin(), fs.end(), f) != fs.end();
  }
  return false;
}

struct PositionHash {
  size_t operator()(const Vec3& p) const {
    size_t h = 1469598103934665603ull;
    for (int k = 0; k < 3; ++k) {
      const double v = p[k] == 0 ? 0.0 : p[k];  // −0 and +0 hash alike
      h = (h ^ std::hash<double>{}(v)) * 1099511628211ull;
    }
    return h;
  }
};

}  // namespace

PairVerdict suitablePair(const DualModel& model, int fi, int fj, const GripperParams& gripper) {
  checkFace(model, fi);
  checkFace(model, fj);
  PairVerdict v;
  const Face& A = model.faces[fi];
  const Face& B = model.faces[fj];
  v.axis = -A.normal;
  if (fi == fj) {
    v.reason = Reason::not_parallel;
    return v;
  }
  const Vec3& a = A.dual;
  const Vec3& b = B.dual;
  const double la = a.norm(), lb = b.norm();
  // Angle between the lines of the two position vectors (Thm 2.3.5, Cor. 2.3.6), robust
  // near 0 and π.
  const double dot = a.dot(b);
  v.angle = std::atan2(a.cross(b).norm(), std::abs(dot));
  v.s = (dot < 0 ? -1.0 : 1.0) * la / lb;  // f'_i = s f'_j (7.1.3)
  v.opposite_sides = v.s < 0;
  // Spacing (6.1.1)/(7.1.2): |sgn_i/|f'_i| + sgn_j/|f'_j||.
  v.spacing = std::abs(A.sign / la + B.sign / lb);
  // A face's fitted normal is uncertain by about 2e / (its size) from the input's rounding e
  // (core/precision.h); the parallel tolerance widens by that, so the same pair is parallel
  // wherever the part sits in its file (no change for double-precision input near its origin).
  const double e = model.precision.positionError();
  const double slack = 2 * e * (1 / std::sqrt(std::max(A.area, 1e-300)) + 1 / std::sqrt(std::max(B.area, 1e-300)));
  if (!(v.angle <= model.tolerances.parallel_angle + std::min(slack, 0.01))) {
    v.reason = Reason::not_parallel;
    return v;
  }
  // §6.1 sign rule (DESIGN.md): (7.1.4) as printed accepts two same-side + faces.
  if (v.s < 0) {
    // Opposite sides: both + face away; both − face each other; mixed point the same way.
    if (A.sign != B.sign) v.reason = Reason::same_direction;
    else if (A.sign < 0) v.reason = Reason::facing;
  } else {
    // Same side: equal signs point the same way; with different signs the + face must be the
    // farther one (the shorter dual vector), otherwise they face each other.
    if (A.sign == B.sign) v.reason = Reason::same_direction;
    else {
      const double l_plus = A.sign > 0 ? la : lb, l_minus = A.sign > 0 ? lb : la;
      if (!(l_plus < l_minus)) v.reason = Reason::facing;
    }
  }
  if (v.reason != Reason::none) return v;
  if (inTablePlane(model, fi) || inTablePlane(model, fj)) {
    v.reason = Reason::rest_face;
    return v;
  }
  if (v.spacing > gripper.max_opening) v.reason = Reason::too_wide;
  else if (v.spacing < gripper.min_opening) v.reason = Reason::too_narrow;
  v.suitable = v.reason == Reason::none;
  return v;
}

GraspPose graspPoseFor(const DualModel& model, int fi, int fj, const Vec3& point, double roll) {
  checkFace(model, fi);
  checkFace(model, fj);
  const Face& A = model.faces[fi];
  const Face& B = model.faces[fj];
  GraspPose p;
  p.axis = -A.normal;
  p.roll = roll;
  p.level_reference = model.level_reference;
  const Vec3& x = p.axis;
  // Positions along x where the grasp line through `point` meets the two planes (face i:
  // n_i·q = d_i with n_i = −x; face j: n_j·q = d_j with n_j ≈ x). Measured at the point, not
  // at the origin: criterion 1 accepts planes up to the parallel tolerance apart, and a pad
  // placed with the spacing of (6.1.1) would then miss a slightly tilted face by the tilt times
  // the point's distance from the origin's line (§5.4 wants the pad in the face's plane).
  const double xp = x.dot(point);
  const double ti = xp + (A.offset - A.normal.dot(point)) / A.normal.dot(x);
  const double nx = B.normal.dot(x);
  const double tj = std::abs(nx) > 0.5 ? xp + (B.offset - B.normal.dot(point)) / nx : ti;
  p.tilt = std::atan2(B.normal.cross(x).norm(), std::abs(nx));
  const double mid = 0.5 * (ti + tj);
  p.center = point + (mid - x.dot(point)) * x;
  p.width = std::max(0.0, tj - ti);
  return p;
}

bool insideGripperBody(const GripperDualModel& g, const Vec3& q, double eps) {
  // planeSide(f, q) < 0 ⇔ (sgn f' = + and the position vector of f' does not meet q') or
  // (sgn f' = − and it does): q on the inner side of f, the per-plane test of (6.9.1).
  bool in_outside = true;
  for (const auto& f : g.outside) in_outside = in_outside && planeSide(f, q) < -eps;
  if (!in_outside) return false;  // outside G_o: clear, first line of (6.9.3)
  bool in_inside = true;
  for (const auto& f : g.inside) in_inside = in_inside && planeSide(f, q) < eps;
  return !in_inside;  // inside G_i: clear, second line of (6.9.3)
}

namespace {
std::vector<Vec3> hullDuals(const DualModel& m) {
  std::vector<Vec3> d;
  for (const auto& h : m.hull)
    if (std::isfinite(h.dual.squaredNorm()) && h.dual.squaredNorm() > 0) d.push_back(h.dual);
  return d;
}
}  // namespace

PoseChecker::PoseChecker(const DualModel& model, const GripperParams& gripper,
                         const ValidityOptions& options)
    : model_(model),
      gripper_(gripper),
      options_(options),
      tree_(model.mesh, model.diagonal, hullDuals(model)) {
  validateGripper(gripper_, "gripper " + gripper_.name);
  const double diag = model.diagonal > 0 ? model.diagonal : 1.0;
  eps_ = model.tolerances.on_plane * diag;
  pad_eps_ = std::max(model.tolerances.on_plane, model.tolerances.coplanar_offset) * diag;
  // Mesh vertex → model vertex by position (the builder copies positions; exact match).
  std::unordered_map<Vec3, int, PositionHash> where;
  for (int v = 0; v < static_cast<int>(model.vertices.size()); ++v)
    where.emplace(model.vertices[v].position, v);
  mesh_to_vertex_.assign(model.mesh.positions.size(), -1);
  for (size_t i = 0; i < model.mesh.positions.size(); ++i) {
    auto it = where.find(model.mesh.positions[i]);
    if (it != where.end()) mesh_to_vertex_[i] = it->second;
  }
}

std::array<GripperBox, 3> PoseChecker::partBoxes(double width, double tilt) const {
  const GripperGeometry G = gripperGeometry(gripper_, width);
  std::array<GripperBox, 3> b = G.parts;
  for (auto& box : b) {
    box.lo += Vec3::Constant(eps_);
    box.hi -= Vec3::Constant(eps_);
  }
  // Contact on the pad planes is allowed (§4.2, criterion 3): finger i's inner face is +x,
  // finger j's is −x.
  // Face j may be tilted against the pad by up to the parallel tolerance (criterion 1): across
  // the finger's inner face it then rises by the tilt times that face's half-diagonal.
  const GripperBox& fj = G.parts[2];
  const double reach = 0.5 * Vec3(0, fj.hi.y() - fj.lo.y(), fj.hi.z() - fj.lo.z()).norm();
  b[1].hi.x() = G.parts[1].hi.x() - pad_eps_;
  b[2].lo.x() = G.parts[2].lo.x() + pad_eps_ + std::sin(std::clamp(tilt, 0.0, 1.0)) * reach;
  return b;
}

std::array<double, 2> PoseChecker::padFractions(const GraspPose& pose, int fi, int fj) const {
  checkFace(model_, fi);
  checkFace(model_, fj);
  const Mat3 R = gripperRotation(pose);
  const Vec3 x = R.col(0), y = R.col(1), z = R.col(2);
  const GripperGeometry G = gripperGeometry(gripper_, pose.width);
  std::array<double, 2> out{0, 0};
  const int faces[2] = {fi, fj};
  for (int k = 0; k < 2; ++k) {
    const Face& F = model_.faces[faces[k]];
    const GripperBox& pad = G.pads[k];
    // The pad must lie in the face's plane (§5.4: equal position vectors of pad and face).
    const Vec3 pad_point = R * pad.center() + pose.center;
    const Vec3 pad_normal = k == 0 ? Vec3(-x) : x;  // outward from the object at the pad
    const double along = F.normal.dot(pad_normal);
    if (!(std::abs(F.normal.dot(pad_point) - F.offset) <= pad_eps_) ||
        !(along >= std::cos(model_.tolerances.parallel_angle) - 1e-12))
      continue;  // fraction stays 0
    auto to2 = [&](const Vec3& p) {
      const Vec3 d = p - pose.center;
      return BgPoint(d.dot(y), d.dot(z));
    };
    BgPolygon pad_poly;
    bg::append(pad_poly.outer(), BgPoint(pad.lo.y(), pad.lo.z()));
    bg::append(pad_poly.outer(), BgPoint(pad.lo.y(), pad.hi.z()));
    bg::append(pad_poly.outer(), BgPoint(pad.hi.y(), pad.hi.z()));
    bg::append(pad_poly.outer(), BgPoint(pad.hi.y(), pad.lo.z()));
    bg::correct(pad_poly);
    const double pad_area = bg::area(pad_poly);
    if (!(pad_area > 0)) continue;
    double covered = 0;
    if (!F.loops.empty()) {
      // The face polygon with its holes, in the face plane (§6.8's point-on-face, as area). The
      // holes are disjoint and inside the outer loop, so pad ∩ face = pad ∩ outer minus each
      // pad ∩ hole, and a loop whose bounding box misses the pad's adds nothing: a face with
      // many holes (a board's drill pattern) costs what the few under the pad cost.
      for (size_t l = 0; l < F.loops.size(); ++l) {
        BgPolygon ring;
        double lo_y = 1e300, hi_y = -1e300, lo_z = 1e300, hi_z = -1e300;
        for (int vid : F.loops[l]) {
          const BgPoint p = to2(model_.vertices[vid].position);
          lo_y = std::min(lo_y, p.x()), hi_y = std::max(hi_y, p.x());
          lo_z = std::min(lo_z, p.y()), hi_z = std::max(hi_z, p.y());
          bg::append(ring.outer(), p);
        }
        if (hi_y < pad.lo.y() || lo_y > pad.hi.y() || hi_z < pad.lo.z() || lo_z > pad.hi.z()) continue;
        bg::correct(ring);
        BgMulti inter;
        bg::intersection(pad_poly, ring, inter);
        covered += (l == 0 ? 1.0 : -1.0) * bg::area(inter);
      }
    } else {
      // No loops (a model built without them): the face's triangles are disjoint, sum them.
      for (int t : F.triangles) {
        BgPolygon tri;
        for (int c = 0; c < 3; ++c)
          bg::append(tri.outer(), to2(model_.mesh.positions[model_.mesh.triangles[t][c]]));
        bg::correct(tri);
        BgMulti inter;
        bg::intersection(pad_poly, tri, inter);
        covered += bg::area(inter);
      }
    }
    out[k] = std::clamp(covered / pad_area, 0.0, 1.0);
  }
  return out;
}

bool PoseChecker::belowTable(const GraspPose& pose, Offense* offense) const {
  const Vec3& t = model_.table_dual;
  const double tn = t.norm();
  if (!(tn > 0) || !std::isfinite(tn)) return false;  // no table recorded
  const Mat3 R = gripperRotation(pose);
  const GripperGeometry G = gripperGeometry(gripper_, pose.width);
  // §5.5.2: a gripper vertex Q is below the table exactly when the position vector of the
  // table's dual point meets Q's dual plane, Q·t' − 1 > 0 (the table plane never passes
  // through the origin). The lowest point of the body is a corner of one of its parts.
  for (int p = 0; p < 3; ++p) {
    const GripperBox& b = G.parts[p];
    for (int k = 0; k < 8; ++k) {
      const Vec3 l((k & 1) ? b.hi.x() : b.lo.x(), (k & 2) ? b.hi.y() : b.lo.y(),
                   (k & 4) ? b.hi.z() : b.lo.z());
      const Vec3 q = R * l + pose.center;
      const double depth = intersectionValue(q, t) / tn;  // length below the table plane
      if (depth > eps_) {
        if (offense) {
          *offense = Offense{};
          offense->feature = Feature::gripper_below_table;
          offense->part = static_cast<GripperPart>(p);
          offense->gripper_corner = k;
          offense->point = q;
          offense->value = depth;
        }
        return true;
      }
    }
  }
  return false;
}

void PoseChecker::fillFeatureIds(const InterferenceHit& hit, Offense* o) const {
  o->triangle = hit.triangle;
  o->point = hit.point;
  if (hit.triangle >= 0 && hit.triangle < static_cast<int>(model_.triangle_face.size()))
    o->face = model_.triangle_face[hit.triangle];
  switch (hit.kind) {
    case HitKind::vertex_inside:
      o->feature = Feature::object_vertex_inside;
      o->mesh_vertex = hit.mesh_vertex;
      o->vertex = mesh_to_vertex_[hit.mesh_vertex];
      break;
    case HitKind::edge_crosses_face: {
      o->feature = Feature::object_edge_crosses;
      o->mesh_edge = hit.mesh_edge;
      o->gripper_face = hit.box_face;
      const int a = mesh_to_vertex_[hit.mesh_edge[0]], b = mesh_to_vertex_[hit.mesh_edge[1]];
      if (a >= 0 && b >= 0)
        for (int e = 0; e < static_cast<int>(model_.edges.size()); ++e) {
          const auto& ev = model_.edges[e].vertices;
          if ((ev[0] == a && ev[1] == b) || (ev[0] == b && ev[1] == a)) { o->edge = e; break; }
        }
      break;
    }
    case HitKind::box_edge_pierces:
      o->feature = Feature::gripper_edge_pierces;
      o->gripper_edge = hit.box_edge;
      break;
    case HitKind::box_inside_object:
      o->feature = Feature::gripper_inside_object;
      break;
    default: break;
  }
}

bool PoseChecker::partInterferes(int part, const GripperBox& box, const Mat3& R, const Vec3& c,
                                 Offense* offense) const {
  // Fast path (§5.5.1, also applied to the fingers): the part's inner face plane — the palm's
  // fingertip-side face, a finger's pad-side face — with no object vertex behind it leaves the
  // whole object on the far side, clear of the part. This settles the fingers for every hull
  // pair (FPO_ch) and every pair of a convex object, and the palm when no vertex passes it.
  static constexpr int kInnerFace[3] = {5, 1, 0};  // +z, +x, −x
  const PlacedBox placed = tree_.place(box, R, c);  // its planes serve both steps
  if (tree_.vertexBehind(placed.planes[kInnerFace[part]]) < 0) return false;
  InterferenceHit hit;
  if (!tree_.intersects(placed, &hit)) return false;
  if (offense) {
    *offense = Offense{};
    offense->part = static_cast<GripperPart>(part);
    fillFeatureIds(hit, offense);
  }
  return true;
}

bool PoseChecker::interferes(const GraspPose& pose, Offense* offense) const {
  const Mat3 R = gripperRotation(pose);
  const auto boxes = partBoxes(pose.width, pose.tilt);
  for (int p = 0; p < 3; ++p)
    if (partInterferes(p, boxes[p], R, pose.center, offense)) return true;
  return false;
}

PoseVerdict PoseChecker::checkPose(const GraspPose& pose, int fi, int fj) const {
  PoseVerdict v;
  auto reject = [&](Reason r) {
    v.valid = false;
    v.reason = r;
    v.criterion = reasonCriterion(r);
    return v;
  };
  // 3a: both pads on their faces, each covering > 0 and ≥ the required fraction (§5.4, §6.8).
  v.pad_fraction = padFractions(pose, fi, fj);
  for (int k = 0; k < 2; ++k) {
    const double f = v.pad_fraction[k];
    if (!(f > 0) || f < options_.pad_fraction) {
      v.offense.feature = Feature::pad_area;
      v.offense.part = k == 0 ? GripperPart::finger_i : GripperPart::finger_j;
      v.offense.face = k == 0 ? fi : fj;
      v.offense.value = f;
      return reject(Reason::pad_off_face);
    }
  }
  // 4: the table (cheap, before the interference search).
  if (options_.check_table && belowTable(pose, &v.offense)) return reject(Reason::table);
  // 3b: no other contact.
  if (interferes(pose, &v.offense))
    return reject(v.offense.part == GripperPart::palm ? Reason::palm : Reason::finger);
  v.valid = true;
  v.reason = Reason::none;
  v.criterion = 0;
  return v;
}

PoseVerdict checkPose(const DualModel& model, const GripperParams& gripper, const GraspPose& pose,
                      int fi, int fj, const ValidityOptions& options) {
  return PoseChecker(model, gripper, options).checkPose(pose, fi, fj);
}

}  // namespace dg
