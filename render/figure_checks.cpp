// Figures of the pose checks (§5.5): the palm (Fig. 8), the table (Fig. 9), and Fig. 2 at six
// roll angles with each pose's verdict.
#include "render/figure_panels.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "core/dual_model.h"
#include "core/error.h"
#include "core/face_inclusion.h"
#include "core/gripper.h"
#include "core/planner.h"
#include "core/validity.h"
#include "render/ids.h"
#include "render/plan_overlay.h"

namespace dg::render::figures {

// ---------------------------------------------------------------- Fig. 8, 9

PlanOverlay overlayFor(const Loaded& l, const PlanResult& p, const PoseChecker& checker,
                               const Rejection& r) {
  PlanOverlayChoice ch;
  ch.pair = r.pair;
  ch.point = r.point;
  ch.roll_deg = r.roll_deg;
  return checkedPlanOverlay(l.model, p, checker, ch);
}

// A translucent square of half-size `half` in the plane through c with normal n.
void addPlaneSquare(Scene& s, const Vec3& c, const Vec3& n, const Vec3& along, double half,
                    const Color& fill, const Color& edge) {
  const Vec3 a = (along - along.dot(n) * n).normalized(), b = n.cross(a);
  const Vec3 p[4] = {c + half * (a + b), c + half * (-a + b), c + half * (-a - b), c + half * (a - b)};
  addTriangle(s.translucent, p[0], p[1], p[2], fill, 0);
  addTriangle(s.translucent, p[0], p[2], p[3], fill, 0);
  for (int k = 0; k < 4; ++k) addLine(s.lines, p[k], p[(k + 1) % 4], edge, 1.4f, 0);
}

// The palm plane of `pose` (§5.5.1): the palm's inner face, z = palm_face_z in the gripper
// frame; a point on it and its dual point (model frame).
std::pair<Vec3, Vec3> palmPlane(const GripperParams& g, const GraspPose& pose) {
  const Mat3 R = gripperRotation(pose);
  const Vec3 zg = R.col(2);
  const Vec3 on = pose.center + R * Vec3(0, 0, gripperGeometry(g, pose.width).palm_face_z);
  return {on, dualPoint(zg, zg.dot(on))};
}

// Object vertices beyond the plane of `dual`: their dual planes meet its position vector.
std::vector<int> verticesBeyond(const DualModel& m, const Vec3& dual) {
  std::vector<int> out;
  for (int v = 0; v < int(m.vertices.size()); ++v)
    if (m.vertices[size_t(v)].position.dot(dual) - 1 > 0) out.push_back(v);
  return out;
}

// The head of a plan overlay caption: "pair 0 (B, I; ch), point 0 of 6, roll 260 deg".
std::string poseName(const PlanOverlay& po) {
  return po.overlay.caption.substr(0, po.overlay.caption.find(':'));
}

// The two panels' scenes of a check figure (Figs. 8, 9): the real scene of the pose's overlay,
// and the dual scene of the object alone — no dual faces, no polar, none of the gripper's
// twelve dual points (they would hide the one test the figure shows).
struct CheckScenes {
  DualSceneOptions dopt;
  Scene real, dual;
};
CheckScenes checkScenes(const DualModel& m, const Overlay& ov) {
  CheckScenes c;
  c.dopt.dual_faces = false;
  c.dopt.polar = false;
  c.real = buildRealScene(m, ov, {});
  c.real.title = "Real space";
  Overlay dov = ov;
  dov.gripper.clear();
  dov.fail_gripper.clear();
  c.dual = buildDualScene(m, dov, c.dopt);
  c.dual.title = "Dual space";
  return c;
}

Image figPalm(Inputs& in) {
  const Loaded& l = in.load("fig1-offcentre-notch.obj");
  const DualModel& m = l.model;
  const PlanResult& p = in.plan("fig1-offcentre-notch.obj");
  const PoseChecker checker(m, l.gripper);
  // The palm rejection with the fewest vertices beyond the palm plane: the palm just reaching
  // the object, as in Fig. 8b (first in priority order on ties).
  const Rejection* rej = nullptr;
  size_t fewest = SIZE_MAX;
  for (const Rejection& r : p.rejected) {
    if (r.verdict.reason != Reason::palm) continue;
    const PairResult& pr = p.pairs[size_t(r.pair)];
    const GraspPose pose = graspPoseFor(m, pr.fi, pr.fj, pr.points[size_t(r.point)], r.roll_deg * std::numbers::pi / 180);
    const size_t n = verticesBeyond(m, palmPlane(l.gripper, pose).second).size();
    if (n >= 1 && n < fewest) fewest = n, rej = &r;
  }
  if (!rej) throw Error(m.source, "no pose of the plan is rejected for the palm");
  PlanOverlay po = overlayFor(l, p, checker, *rej);
  const GraspPose& pose = *po.pose;
  const auto [on, palm_dual] = palmPlane(l.gripper, pose);
  const std::vector<int> beyond = verticesBeyond(m, palm_dual);
  const Mat3 R = gripperRotation(pose);
  Overlay ov = po.overlay;
  ov.highlight_vertices = beyond;
  ov.caption.clear();
  auto [dopt, real, dual] = checkScenes(m, ov);
  addPlaneSquare(real, on, R.col(2), R.col(0), 0.32 * m.diagonal, kPlane, kPalm);
  dropGenericEntries(real);
  dropLegendEntry(real, "highlighted");
  dropLegendEntry(real, "grasp points");
  real.legend.push_back({alpha(kPlane, 0.6f), "palm plane"});
  real.legend.push_back({kHighlight, "vertices beyond it", LegendEntry::Shape::Dot});
  // The dual view shows the object's dual and the palm plane alone.
  const Vec3 pd = shown(m, dopt, palm_dual);
  addLine(dual.xray_lines, Vec3::Zero(), pd, kPalm, 3.0f, 0);
  addPoint(dual.xray_points, pd, kPalm, 7.0f, 0);
  dual.labels.push_back({pd, "palm'", kPalm, 0, 10, -10});
  dual.radius = std::max(dual.radius, pd.norm() * 1.2);
  dropGenericEntries(dual);
  dropLegendEntry(dual, "highlighted");
  dropLegendEntry(dual, "pair:");
  dual.legend.push_back({kPalm, "palm plane's dual point, position vector", LegendEntry::Shape::Line});
  dual.legend.push_back({kHighlight, "dual faces of the vertices beyond"});
  FigurePanel cap = caption(
      "Fig. 8 - Checking for intersections with the gripper's palm (sec. 5.5.1)",
      {"A pose of the plan rejected because the palm meets the object: " + poseName(po) + ".",
       "A vertex V lies beyond the palm plane exactly when the position vector of the palm's dual point P' meets V's dual plane",
       "(V.P' - 1 > 0): here " + std::to_string(beyond.size()) + " vertices (cyan; in the dual view their dual faces). Their edges are then cut with the palm's face."});
  auto [left, right] = halves(cap);
  separateLabels(dual);
  return compose(in, {cap, panel(real, left, {{50, 28}, 0.95, 0.10, 0.16}),
                      panel(dual, right, {{50, 28}, 1.15, 0.05, 0.18})});
}

Image figTable(Inputs& in) {
  const Loaded& l = in.load("fig1-offcentre-notch.obj");
  const DualModel& m = l.model;
  const PlanResult& p = in.plan("fig1-offcentre-notch.obj");
  const PoseChecker checker(m, l.gripper);
  // Fig. 9a: a table rejection whose corner lies a clear but moderate depth below the table
  // (nearest 0.3 × the table's distance from the origin, first on ties), so the crossing on the
  // table's position vector stands apart from both T' and the dual origin.
  const double want = 0.3 / m.table_dual.norm();
  const Rejection* rej = nullptr;
  for (const Rejection& r : p.rejected)
    if (r.verdict.reason == Reason::table &&
        (!rej || std::abs(r.verdict.offense.value - want) < std::abs(rej->verdict.offense.value - want)))
      rej = &r;
  if (!rej) throw Error(m.source, "no pose of the plan is rejected for the table");
  PlanOverlay po = overlayFor(l, p, checker, *rej);
  const Offense& off = rej->verdict.offense;
  Overlay ov = po.overlay;
  ov.caption.clear();
  // The dual view: the object's dual, the table's dual point and the failing part's corner.
  auto [dopt, real, dual] = checkScenes(m, ov);
  const Vec3 td = shown(m, dopt, m.table_dual);
  addLine(dual.xray_lines, Vec3::Zero(), td, kTableDual, 3.5f, 0);
  // The corner below the table and its dual plane: the triangle through the dual points of the
  // three box planes meeting at it, and where the table's position vector crosses that plane.
  std::string corner_note;
  if (!ov.fail_gripper.empty() && off.gripper_corner >= 0) {
    const GripperBox& box = ov.gripper[size_t(ov.fail_gripper.back())];
    const int ci = off.gripper_corner;
    const Vec3 q = box.corners[size_t(ci)];
    addPoint(real.xray_points, q, kFail, 7.0f, 0);
    const std::string tag = "corner Q below the table";
    real.labels.push_back({q, tag, kFail, 0, -float(textWidth(tag, kTextScale)) - 12, 0});
    std::vector<Vec3> tri;
    for (int bit = 1; bit < 8; bit <<= 1) {
      // The box face that holds corner ci and every corner with the same value of this bit.
      const Vec3 other = box.corners[size_t(ci ^ bit)];
      Vec3 n = (q - other).normalized();
      const double d = n.dot(q);
      if (std::abs(d) > 1e-9 * m.diagonal) tri.push_back(shown(m, dopt, dualPoint(n, d)));
    }
    for (const Vec3& t : tri) addPoint(dual.xray_points, t, kFail, 5.0f, 0);
    if (tri.size() == 3) {
      addTriangle(dual.translucent, tri[0], tri[1], tri[2], alpha(kFail, 0.30f), 0);
      addTriangle(dual.translucent, tri[0], tri[2], tri[1], alpha(kFail, 0.30f), 0);
      for (int k = 0; k < 3; ++k) addLine(dual.xray_lines, tri[size_t(k)], tri[size_t((k + 1) % 3)], kFail, 2.0f, 0);
      for (const Vec3& t : tri) dual.radius = std::max(dual.radius, t.norm() * 1.1);
    }
    const double t = q.dot(m.table_dual);
    if (t > 1) {
      const Vec3 x = shown(m, dopt, m.table_dual / t);
      addPoint(dual.xray_points, x, kFail, 6.0f, 0);
      const std::string meet = "meets Q's dual plane";
      dual.labels.push_back({x, meet, kFail, 0, -float(textWidth(meet, kTextScale)) - 12, 0});
    }
    corner_note = "corner Q of the " + words(gripperPartName(off.part)) + fmt(" is %.1f below the table", off.value);
  }
  dropGenericEntries(real);
  dropLegendEntry(real, "grasp points");
  real.legend.push_back({kFail, "corner Q below the table", LegendEntry::Shape::Dot});
  dropGenericEntries(dual);
  dropLegendEntry(dual, "pair:");
  dropLegendEntry(dual, "failing");
  dual.legend.push_back({kTableDual, "table's position vector", LegendEntry::Shape::Line});
  dual.legend.push_back({alpha(kFail, 0.6f), "dual plane of Q, through its planes' dual points"});
  separateLabels(dual);
  FigurePanel cap = caption(
      "Fig. 9 - Checking for intersection with the table top (sec. 5.5.2)",
      {"A pose of the plan rejected for the table: " + poseName(po) + "; " + corner_note + ".",
       "The table plane's dual point T' lies on the -v axis. A gripper corner Q is below the table exactly when the table's",
       "position vector meets Q's dual plane (Q.T' - 1 > 0): the segment from the dual origin to T' crosses the red triangle's plane."});
  auto [left, right] = halves(cap);
  return compose(in, {cap, panel(real, left, {{35, 16}, 0.95, 0.06, 0.08}),
                      panel(dual, right, {{35, 16}, 1.1, 0.05, 0.16})});
}

// ---------------------------------------------------------------- roll sweep

Image figRollSweep(Inputs& in) {
  const Loaded& l = in.load("fig1-offcentre-notch.obj");
  const DualModel& m = l.model;
  const PlanResult& p = in.plan("fig1-offcentre-notch.obj");
  const PoseChecker checker(m, l.gripper);
  constexpr int kRolls = 6;
  // The grasp point whose six rolls show the most different verdicts (first in priority order).
  int best_pair = -1, best_point = -1, best_kinds = 0;
  for (int k = 0; k < int(p.pairs.size()); ++k) {
    const PairResult& pr = p.pairs[size_t(k)];
    for (int q = 0; q < int(pr.points.size()); ++q) {
      std::set<Reason> kinds;
      for (int r = 0; r < kRolls; ++r) {
        const GraspPose pose = graspPoseFor(m, pr.fi, pr.fj, pr.points[size_t(q)], rollDegrees(r, kRolls) * std::numbers::pi / 180);
        kinds.insert(checker.checkPose(pose, pr.fi, pr.fj).reason);
      }
      if (int(kinds.size()) > best_kinds) best_kinds = int(kinds.size()), best_pair = k, best_point = q;
    }
  }
  if (best_pair < 0) throw Error(m.source, "the plan has no grasp point");
  const PairResult& pr = p.pairs[size_t(best_pair)];
  FigurePanel cap = caption(
      "Fig. 2 at six roll angles: the gripper turned about the grasp axis (sec. 4.1, ch. 7)",
      {"fig1-offcentre-notch.obj, pair " + std::to_string(best_pair) + " (" + m.faces[size_t(pr.fi)].name + ", " +
           m.faces[size_t(pr.fj)].name + "), grasp point " + std::to_string(best_point) +
           ": the planner tries roll angles over 360 deg and checks each pose with criteria 3 and 4.",
       "Grey: the palm and the two fingers, dark: pads, red: the failing part and the object feature it meets, green: overlap."});
  std::vector<FigurePanel> panels{cap};
  const int top = cap.rect.height, tw = kWidth / 3, th = (kHeight - top) / 2;
  double radius = 0;  // one camera for all six tiles: the largest scene's
  for (int r = 0; r < kRolls; ++r) {
    PlanOverlayChoice ch;
    ch.pair = best_pair;
    ch.point = best_point;
    ch.roll_deg = rollDegrees(r, kRolls);
    const PlanOverlay po = checkedPlanOverlay(m, p, checker, ch);
    Overlay ov = po.overlay;
    ov.caption.clear();
    RealSceneOptions ro;
    ro.labels = false;
    ro.axes = false;
    Scene s = buildRealScene(m, ov, ro);
    s.title = "roll " + fmt("%.0f", ch.roll_deg) + " deg: " + (po.verdict && po.verdict->valid ? "valid" : "rejected");
    s.legend.clear();
    s.notes.clear();
    if (po.verdict && !po.verdict->valid) s.notes = shortVerdict(m, *po.verdict);
    const Viewport vp = area((r % 3) * tw, top + (r / 3) * th, r % 3 == 2 ? kWidth - 2 * tw : tw,
                             r / 3 == 1 ? kHeight - top - th : th);
    // Looking roughly along the grasp axis shows the roll as a turn in the picture.
    const Vec3 ax = po.pose ? po.pose->axis : Vec3::UnitZ();
    const double az = std::atan2(ax.x(), ax.z()) * 180 / std::numbers::pi + 25;
    radius = std::max(radius, s.radius);
    panels.push_back(panel(s, vp, {{az, 20}, 1.25, 0.0, 0.16}));
  }
  for (size_t k = 1; k < panels.size(); ++k) {
    FigurePanel& t = panels[k];
    const double aspect = double(t.rect.width) / t.rect.height;
    const Rotation rot = t.camera.rotation;
    t.camera = fitCamera(rot, radius, aspect, 1.25);
    shiftCamera(t.camera, aspect, 0.0, 0.16);
  }
  return compose(in, panels);
}

}  // namespace dg::render::figures
