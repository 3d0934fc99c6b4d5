// `dualgrasp figures [--out DIR] [--only TEXT]`: regenerates the analogues of the thesis figures
// for the bundled models (assets/) as PNGs, headless (EGL), each written whole or not at all.
// Same build, same machine -> same bytes. The list is figureList() below and screenshots/README.md.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/viewer_app.h"
#include "core/dual_model.h"
#include "core/error.h"
#include "core/face_inclusion.h"
#include "core/gripper.h"
#include "core/planner.h"
#include "core/validity.h"
#include "render/context.h"
#include "render/figure_jordan.h"
#include "render/figure_layout.h"
#include "render/ids.h"
#include "render/model_scene.h"
#include "render/plan_overlay.h"

namespace dg::app {

namespace {

namespace fs = std::filesystem;
using render::Color;
using render::FigurePanel;
using render::Image;
using render::Scene;
using render::Viewport;

constexpr int kWidth = 1600, kHeight = 900;
constexpr float kText = 2;  // text scale of every panel (captions use it too)

const Color kHighlight{0.00f, 0.72f, 0.85f, 1};
const Color kPalm{0.55f, 0.20f, 0.75f, 1};
const Color kFail{0.95f, 0.03f, 0.03f, 1};
const Color kTableDual{0.55f, 0.38f, 0.20f, 1};
const Color kInk{0.05f, 0.05f, 0.10f, 1};
const Color kPlane{0.55f, 0.20f, 0.75f, 0.18f};
constexpr Color kPair() { return {0.98f, 0.78f, 0.22f, 1}; }

Color alpha(Color c, float a) {
  c[3] = a;
  return c;
}

// ---------------------------------------------------------------- inputs

struct Loaded {
  DualModel model;
  GripperParams gripper;
  std::optional<PlanResult> plan;  // with every rejected pose; made on first use
};

// What the figures share: the renderer and each bundled model (and its plan) loaded once.
class Inputs {
public:
  explicit Inputs(render::Renderer& r) : renderer(r) {
    for (const std::string& p : bundledModels()) assets_[fs::path(p).filename().string()] = p;
  }
  render::Renderer& renderer;

  const Loaded& load(const std::string& name) {
    auto& slot = models_[name];
    if (!slot) {
      auto it = assets_.find(name);
      if (it == assets_.end())
        throw Error(name, "bundled model not found (looked in assets/ and $DUALGRASP_ASSETS)");
      slot = std::make_unique<Loaded>(Loaded{loadDualModel(it->second), {}, {}});
      slot->gripper = defaultGripper(slot->model.diagonal);
    }
    return *slot;
  }
  const PlanResult& plan(const std::string& name) {
    const Loaded& l = load(name);
    Loaded& m = *models_[name];
    if (!m.plan) {
      PlannerOptions po;
      po.keep_rejected = true;
      m.plan = dg::plan(l.model, l.gripper, po);
    }
    return *m.plan;
  }

private:
  std::map<std::string, std::string> assets_;  // file name → path
  std::map<std::string, std::unique_ptr<Loaded>> models_;
};

// ---------------------------------------------------------------- panels

struct View {
  render::Rotation rotation{35, 22};
  double zoom = 1;
  double shift_x = 0, shift_y = 0;  // fractions of the half-size (see shiftCamera)
};

Viewport area(int x, int y, int w, int h) { return Viewport{x, y, w, h}; }

FigurePanel panel(Scene scene, const Viewport& rect, const View& v) {
  FigurePanel p;
  p.scene = std::move(scene);
  p.rect = rect;
  p.text_scale = kText;
  const double aspect = double(rect.width) / rect.height;
  p.camera = render::fitCamera(v.rotation, p.scene.radius, aspect, v.zoom);
  render::shiftCamera(p.camera, aspect, v.shift_x, v.shift_y);
  return p;
}

FigurePanel planarPanel(Scene scene, const Viewport& rect, const Vec2& lo, const Vec2& hi) {
  FigurePanel p;
  p.scene = std::move(scene);
  p.rect = rect;
  p.text_scale = kText;
  p.camera = render::planarCamera(lo, hi, double(rect.width) / rect.height);
  return p;
}

FigurePanel caption(const std::string& title, const std::vector<std::string>& lines) {
  // A caption that does not fit is a mistake in this file: fail rather than crop it.
  const int room = kWidth - 40;
  if (render::textWidth(title, kText + 1) > room) throw Error("figures", "caption title too long: " + title);
  for (const std::string& l : lines)
    if (render::textWidth(l, kText) > room) throw Error("figures", "caption line too long: " + l);
  FigurePanel p;
  p.scene = render::captionScene(title, lines);
  p.rect = area(0, 0, kWidth, render::captionHeight(int(lines.size()), kText));
  p.text_scale = kText;
  p.camera = render::planarCamera(Vec2(-1, -1), Vec2(1, 1), double(p.rect.width) / p.rect.height);
  return p;
}

// Caption on top, two panels side by side under it.
std::array<Viewport, 2> halves(const FigurePanel& cap) {
  const int top = cap.rect.height, h = kHeight - top, w = kWidth / 2;
  return {area(0, top, w, h), area(w, top, kWidth - w, h)};
}

Image compose(Inputs& in, std::vector<FigurePanel> panels) {
  render::FigureOptions fo;
  fo.width = kWidth;
  fo.height = kHeight;
  return render::renderFigure(in.renderer, panels, fo);
}

// Display position of a dual-space point in the dual scene built with `o`.
Vec3 shown(const DualModel& m, const render::DualSceneOptions& o, const Vec3& p) {
  return render::compressDual(p, render::dualCompressRadius(m, o));
}

// Removes the legend entries whose text starts with `prefix`.
void dropLegendEntry(Scene& s, const std::string& prefix) {
  s.legend.erase(std::remove_if(s.legend.begin(), s.legend.end(),
                                [&](const render::LegendEntry& e) { return e.text.rfind(prefix, 0) == 0; }),
                 s.legend.end());
}

// The entries every real view has (faces, edges, origin): left out where the legend is long.
void dropGenericEntries(Scene& s) {
  for (const char* p : {"faces (", "edges (", "feature edges", "concave edges", "origin (model frame)", "dual edges", "dual origin"})
    dropLegendEntry(s, p);
}

std::string fmt(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}

std::string words(const char* id) {
  std::string s = id;
  std::replace(s.begin(), s.end(), '_', ' ');
  return s;
}

// The verdict in at most two short lines (tile captions).
std::vector<std::string> shortVerdict(const DualModel& m, const PoseVerdict& v) {
  if (v.valid) return {"valid"};
  std::vector<std::string> out{"criterion " + std::to_string(v.criterion) + ": " + words(reasonName(v.reason))};
  const Offense& o = v.offense;
  std::string second = o.feature != Feature::none ? words(featureName(o.feature)) : "";
  if (o.part != GripperPart::none) second += std::string(second.empty() ? "" : ", ") + words(gripperPartName(o.part));
  if (o.vertex >= 0) second += ", vertex " + std::to_string(o.vertex);
  else if (o.face >= 0 && o.face < int(m.faces.size())) second += ", face " + m.faces[size_t(o.face)].name;
  if (!second.empty()) out.push_back(second);
  return out;
}

// Outline of face f as x-ray lines (seen through the object).
void outlineFace(Scene& s, const DualModel& m, int f, const Color& c, float width) {
  for (const auto& loop : m.faces.at(size_t(f)).loops)
    for (size_t k = 0; k < loop.size(); ++k)
      render::addLine(s.xray_lines, m.vertices[size_t(loop[k])].position,
                      m.vertices[size_t(loop[(k + 1) % loop.size()])].position, c, width, 0);
}

// Dual points can nearly coincide (H' and E' of Fig. 1): a label to the right of a point that
// lies within `fraction` × the scene radius of an earlier labelled point moves to its left.
void separateLabels(Scene& s, double fraction = 0.035) {
  std::vector<Vec3> placed;
  for (render::Label& l : s.labels) {
    if (l.offset_x <= 0) continue;
    bool near = false;
    for (const Vec3& p : placed) near |= (p - l.position).norm() < fraction * s.radius;
    placed.push_back(l.position);
    if (near) l.offset_x = -float(render::textWidth(l.text, kText)) - l.offset_x;
  }
}

// ---------------------------------------------------------------- Fig. 1

Image figObjectAndDual(Inputs& in) {
  const Loaded& l = in.load("fig1-offcentre-notch.obj");
  const DualModel& m = l.model;
  FigurePanel cap = caption(
      "Fig. 1 - An object and its dual representation (sec. 3.1)",
      {"fig1-offcentre-notch.obj: faces A-J, 16 vertices, origin at the volume centroid. Each face plane ax + by + cz = 1 becomes",
       "its dual point (a, b, c), signed + when the outward normal points away from the origin (E-, F-). Coplanar B and C share one",
       "dual point; each edge gives a dual edge, each vertex a dual face (the polygon through the dual points of its faces)."});
  auto [left, right] = halves(cap);
  render::Overlay none;
  Scene real = render::buildRealScene(m, none, {});
  real.title = "Real space";
  Scene dual = render::buildDualScene(m, none, {});
  dual.title = "Dual space";
  separateLabels(dual);
  return compose(in, {cap, panel(real, left, {{35, 24}, 0.90, 0.08, 0.14}),
                      panel(dual, right, {{35, 24}, 1.05, 0.0, 0.2})});
}

// ---------------------------------------------------------------- Fig. 5

Image figParallelFaces(Inputs& in) {
  const Loaded& l = in.load("convex-polyhedron.obj");
  const DualModel& m = l.model;
  auto face = [&](const std::string& name) {
    for (int f = 0; f < int(m.faces.size()); ++f)
      if (m.faces[size_t(f)].name == name) return f;
    throw Error(m.source, "no face " + name);
  };
  // Two pairs of the hexagon's parallel sides, their lines through the origin off the axes.
  const int c = face("C"), f = face("F"), e = face("E"), h = face("H");
  const PairVerdict vcf = suitablePair(m, c, f, l.gripper), veh = suitablePair(m, e, h, l.gripper);
  const Color kPairDark{0.80f, 0.55f, 0.0f, 1};
  render::Overlay ov;
  ov.pair = std::array<int, 2>{c, f};
  ov.highlight_faces = {e, h};
  render::DualSceneOptions dopt;
  dopt.dual_faces = false;  // the lines through the origin read better without them
  Scene real = render::buildRealScene(m, ov, {});
  real.title = "Real space";
  outlineFace(real, m, c, kPairDark, 2.6f);
  outlineFace(real, m, f, kPairDark, 2.6f);
  outlineFace(real, m, e, kHighlight, 2.6f);
  outlineFace(real, m, h, kHighlight, 2.6f);
  dropGenericEntries(real);
  dropLegendEntry(real, "highlighted");
  real.legend.push_back({kHighlight, "pair E, H"});
  real.notes.push_back("outlines drawn through the object");
  Scene dual = render::buildDualScene(m, ov, dopt);
  dual.title = "Dual space";
  {
    // The second pair: its line through the dual origin and the two position vectors.
    const Vec3 a = shown(m, dopt, m.faces[size_t(e)].dual), b = shown(m, dopt, m.faces[size_t(h)].dual);
    const double r = dual.radius / 1.2;
    const Vec3 dir = a.normalized();
    render::addLine(dual.lines, -dir * r * 1.1, dir * r * 1.1, kHighlight, 1.2f, 0);
    render::addLine(dual.xray_lines, Vec3::Zero(), a, kHighlight, 2.8f, 0);
    render::addLine(dual.xray_lines, Vec3::Zero(), b, kHighlight, 2.8f, 0);
  }
  dropGenericEntries(dual);
  dropLegendEntry(dual, "highlighted");
  dropLegendEntry(dual, "pair:");
  dual.legend.push_back({kPair(), "pair C, F: line through the origin", render::LegendEntry::Shape::Line});
  dual.legend.push_back({kHighlight, "pair E, H: line through the origin", render::LegendEntry::Shape::Line});
  FigurePanel cap = caption(
      "Fig. 5 - Parallel faces and their representation (sec. 5.3, Cor. 2.3.6, (7.1.3))",
      {"convex-polyhedron.obj: the hexagon's opposite sides C, F and E, H are parallel, so their dual points lie on one line",
       "through the dual origin, on opposite sides of it and both + (the faces face away from each other). The spacing (6.1.1)",
       "is 1/|C'| + 1/|F'| = " + fmt("%.1f", vcf.spacing) + " and 1/|E'| + 1/|H'| = " + fmt("%.1f", veh.spacing) +
           "; D, G (on the w axis) and A, B (on the v axis) are parallel pairs too."});
  auto [left, right] = halves(cap);
  separateLabels(dual);
  return compose(in, {cap, panel(real, left, {{30, 30}, 0.95, 0.06, 0.16}),
                      panel(dual, right, {{30, 30}, 1.0, 0.05, 0.14})});
}

// ---------------------------------------------------------------- Fig. 8, 9

render::PlanOverlay overlayFor(const Loaded& l, const PlanResult& p, const PoseChecker& checker,
                               const Rejection& r) {
  render::PlanOverlayChoice ch;
  ch.pair = r.pair;
  ch.point = r.point;
  ch.roll_deg = r.roll_deg;
  return render::planOverlay(l.model, p, checker, ch);
}

// A translucent square of half-size `half` in the plane through c with normal n.
void addPlaneSquare(Scene& s, const Vec3& c, const Vec3& n, const Vec3& along, double half,
                    const Color& fill, const Color& edge) {
  const Vec3 a = (along - along.dot(n) * n).normalized(), b = n.cross(a);
  const Vec3 p[4] = {c + half * (a + b), c + half * (-a + b), c + half * (-a - b), c + half * (a - b)};
  render::addTriangle(s.translucent, p[0], p[1], p[2], fill, 0);
  render::addTriangle(s.translucent, p[0], p[2], p[3], fill, 0);
  for (int k = 0; k < 4; ++k) render::addLine(s.lines, p[k], p[(k + 1) % 4], edge, 1.4f, 0);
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
std::string poseName(const render::PlanOverlay& po) {
  return po.overlay.caption.substr(0, po.overlay.caption.find(':'));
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
    const GraspPose pose = graspPoseFor(m, pr.fi, pr.fj, pr.points[size_t(r.point)], r.roll_deg * M_PI / 180);
    const size_t n = verticesBeyond(m, palmPlane(l.gripper, pose).second).size();
    if (n >= 1 && n < fewest) fewest = n, rej = &r;
  }
  if (!rej) throw Error(m.source, "no pose of the plan is rejected for the palm");
  render::PlanOverlay po = overlayFor(l, p, checker, *rej);
  const GraspPose& pose = *po.pose;
  const auto [on, palm_dual] = palmPlane(l.gripper, pose);
  const std::vector<int> beyond = verticesBeyond(m, palm_dual);
  const Mat3 R = gripperRotation(pose);
  render::Overlay ov = po.overlay;
  ov.highlight_vertices = beyond;
  ov.caption.clear();
  render::DualSceneOptions dopt;
  dopt.dual_faces = false;
  dopt.polar = false;
  Scene real = render::buildRealScene(m, ov, {});
  real.title = "Real space";
  addPlaneSquare(real, on, R.col(2), R.col(0), 0.32 * m.diagonal, kPlane, kPalm);
  dropGenericEntries(real);
  dropLegendEntry(real, "highlighted");
  dropLegendEntry(real, "grasp points");
  real.legend.push_back({alpha(kPlane, 0.6f), "palm plane"});
  real.legend.push_back({kHighlight, "vertices beyond it", render::LegendEntry::Shape::Dot});
  // The dual view shows the object's dual and the palm plane alone (the gripper's twelve dual
  // points would hide the test).
  render::Overlay dov = ov;
  dov.gripper.clear();
  dov.fail_gripper.clear();
  Scene dual = render::buildDualScene(m, dov, dopt);
  dual.title = "Dual space";
  const Vec3 pd = shown(m, dopt, palm_dual);
  render::addLine(dual.xray_lines, Vec3::Zero(), pd, kPalm, 3.0f, 0);
  render::addPoint(dual.xray_points, pd, kPalm, 7.0f, 0);
  dual.labels.push_back({pd, "palm'", kPalm, 0, 10, -10});
  dual.radius = std::max(dual.radius, pd.norm() * 1.2);
  dropGenericEntries(dual);
  dropLegendEntry(dual, "highlighted");
  dropLegendEntry(dual, "pair:");
  dual.legend.push_back({kPalm, "palm plane's dual point, position vector", render::LegendEntry::Shape::Line});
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
  render::PlanOverlay po = overlayFor(l, p, checker, *rej);
  const Offense& off = rej->verdict.offense;
  render::Overlay ov = po.overlay;
  ov.caption.clear();
  render::DualSceneOptions dopt;
  dopt.dual_faces = false;
  dopt.polar = false;
  Scene real = render::buildRealScene(m, ov, {});
  real.title = "Real space";
  // The dual view: the object's dual, the table's dual point and the failing part's corner
  // alone (the whole gripper's dual points would hide the test).
  render::Overlay dov = ov;
  dov.gripper.clear();
  dov.fail_gripper.clear();
  Scene dual = render::buildDualScene(m, dov, dopt);
  dual.title = "Dual space";
  const Vec3 td = shown(m, dopt, m.table_dual);
  render::addLine(dual.xray_lines, Vec3::Zero(), td, kTableDual, 3.5f, 0);
  // The corner below the table and its dual plane: the triangle through the dual points of the
  // three box planes meeting at it, and where the table's position vector crosses that plane.
  std::string corner_note;
  if (!ov.fail_gripper.empty() && off.gripper_corner >= 0) {
    const render::GripperBox& box = ov.gripper[size_t(ov.fail_gripper.back())];
    const int ci = off.gripper_corner;
    const Vec3 q = box.corners[size_t(ci)];
    render::addPoint(real.xray_points, q, kFail, 7.0f, 0);
    const std::string tag = "corner Q below the table";
    real.labels.push_back({q, tag, kFail, 0, -float(render::textWidth(tag, kText)) - 12, 0});
    std::vector<Vec3> tri;
    for (int bit = 1; bit < 8; bit <<= 1) {
      // The box face that holds corner ci and every corner with the same value of this bit.
      const Vec3 other = box.corners[size_t(ci ^ bit)];
      Vec3 n = (q - other).normalized();
      const double d = n.dot(q);
      if (std::abs(d) > 1e-9 * m.diagonal) tri.push_back(shown(m, dopt, dualPoint(n, d)));
    }
    for (const Vec3& t : tri) render::addPoint(dual.xray_points, t, kFail, 5.0f, 0);
    if (tri.size() == 3) {
      render::addTriangle(dual.translucent, tri[0], tri[1], tri[2], alpha(kFail, 0.30f), 0);
      render::addTriangle(dual.translucent, tri[0], tri[2], tri[1], alpha(kFail, 0.30f), 0);
      for (int k = 0; k < 3; ++k) render::addLine(dual.xray_lines, tri[size_t(k)], tri[size_t((k + 1) % 3)], kFail, 2.0f, 0);
      for (const Vec3& t : tri) dual.radius = std::max(dual.radius, t.norm() * 1.1);
    }
    const double t = q.dot(m.table_dual);
    if (t > 1) {
      const Vec3 x = shown(m, dopt, m.table_dual / t);
      render::addPoint(dual.xray_points, x, kFail, 6.0f, 0);
      const std::string meet = "meets Q's dual plane";
      dual.labels.push_back({x, meet, kFail, 0, -float(render::textWidth(meet, kText)) - 12, 0});
    }
    corner_note = "corner Q of the " + words(gripperPartName(off.part)) + fmt(" is %.1f below the table", off.value);
  }
  dropGenericEntries(real);
  dropLegendEntry(real, "grasp points");
  real.legend.push_back({kFail, "corner Q below the table", render::LegendEntry::Shape::Dot});
  dropGenericEntries(dual);
  dropLegendEntry(dual, "pair:");
  dropLegendEntry(dual, "failing");
  dual.legend.push_back({kTableDual, "table's position vector", render::LegendEntry::Shape::Line});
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

// ---------------------------------------------------------------- Fig. 10/12

Image figConcaveDual(Inputs& in) {
  const Loaded& l = in.load("fig12-comb.obj");
  const DualModel& m = l.model;
  render::Overlay none;
  Scene real = render::buildRealScene(m, none, {});
  real.title = "Real space";
  render::DualSceneOptions dopt;
  // The slot walls F, H pass 5 from the centroid (|F'| = 0.2, the rest 0.03-0.085): a smaller
  // compression radius than the median rule keeps the middle of the dual readable.
  dopt.compress_radius = 0.05;
  Scene dual = render::buildDualScene(m, none, dopt);
  dual.title = "Dual space";
  FigurePanel cap = caption(
      "Fig. 10 / Fig. 12 - A non-convex object with its signed, non-simple dual (sec. 5.6.1, 6.1)",
      {"fig12-comb.obj: the dual faces (one per vertex) cross each other, so the dual of a concave object is not a simple",
       "polyhedron; only the cell around the dual origin (green) is the polar of the convex hull. Signs tell grasp-able pairs:",
       "B'L', F'H' (opposite sides, both +) and B'D', J'L' (same side, the farther face +); the slot walls D'F', H'J' face each other."});
  auto [left, right] = halves(cap);
  separateLabels(dual);
  return compose(in, {cap, panel(real, left, {{10, 65}, 0.95, 0.08, 0.14}),
                      panel(dual, right, {{10, 65}, 0.85, 0.08, 0.12})});
}

// ---------------------------------------------------------------- Fig. 11

Image figHull(Inputs& in) {
  const Loaded& l = in.load("l-block.obj");
  const DualModel& m = l.model;
  render::Overlay none;
  render::RealSceneOptions ro;
  ro.hull = true;
  Scene real = render::buildRealScene(m, none, ro);
  real.title = "Real space";
  render::DualSceneOptions dopt;
  dopt.dual_faces = false;
  // D and E pass 0.19 from the centroid (|D'| = 5.2, the hull planes' about 0.05): a smaller
  // compression radius keeps the polar large and D', E' in the picture.
  dopt.compress_radius = 0.03;
  Scene dual = render::buildDualScene(m, none, dopt);
  dual.title = "Dual space";
  // Highlight the polar: its edges wider, its faces denser, every hull facet's dual point named.
  for (auto& ln : dual.lines)
    if (render::idKind(ln.id) == render::IdKind::Hull) {
      ln.width = 3.0f;
      for (int k = 0; k < 4; ++k) ln.color[size_t(k)] = std::array<float, 4>{0.05f, 0.55f, 0.25f, 1}[size_t(k)];
    }
  for (auto& t : dual.translucent)
    if (render::idKind(t.id) == render::IdKind::Hull) t.color[3] = 0.32f;
  int constructed = 0;
  for (int h = 0; h < int(m.hull.size()); ++h) {
    const HullFacet& f = m.hull[size_t(h)];
    const Vec3 d = shown(m, dopt, f.dual);
    if (f.face < 0) {
      ++constructed;
      render::addPoint(dual.xray_points, d, kFail, 7.0f, 0);
      dual.labels.push_back({d, "e' (constructed)", kFail, 0, 10, 18});
      const Vec3 c = [&] {
        Vec3 s = Vec3::Zero();
        for (const Vec3& p : f.polygon) s += p;
        return Vec3(s / double(std::max<size_t>(1, f.polygon.size())));
      }();
      for (size_t k = 0; k < f.polygon.size(); ++k)
        render::addLine(real.xray_lines, f.polygon[k], f.polygon[(k + 1) % f.polygon.size()], kFail, 2.6f, 0);
      real.labels.push_back({c, "e (constructed)", kFail, 0, 10, 0});
    }
  }
  real.legend.push_back({kFail, "constructed hull facet", render::LegendEntry::Shape::Line});
  dual.legend.push_back({kFail, "its dual point e'", render::LegendEntry::Shape::Dot});
  dropLegendEntry(dual, "dual edges");
  FigurePanel cap = caption(
      "Fig. 11 - Finding the convex hull from its dual representation (sec. 5.6.2, Thm. 5.6.2)",
      {"l-block.obj and its convex hull: " + std::to_string(m.hull.size()) + " facets, " + std::to_string(constructed) +
           " constructed (e, across the inner corner). Filling dual space from the dual origin, the first",
       "dual planes met bound a convex cell, the polar of the hull (green): its corners are the hull planes' dual points, whose",
       "position vectors meet no dual vertex - the faces on the hull and e'. The inner walls D-, E- lie outside the cell."});
  auto [left, right] = halves(cap);
  separateLabels(dual);
  return compose(in, {cap, panel(real, left, {{40, 28}, 0.95, 0.08, 0.14}),
                      panel(dual, right, {{40, 28}, 1.0, 0.05, 0.15})});
}

// ---------------------------------------------------------------- Fig. 17

Image figJordan(Inputs& in) {
  const Loaded& l = in.load("fig1-offcentre-notch.obj");
  const DualModel& m = l.model;
  // The top face: the non-convex outline of the notch.
  int top = -1;
  for (int f = 0; f < int(m.faces.size()); ++f)
    if (m.faces[size_t(f)].normal.y() > 0.99 && m.faces[size_t(f)].loops.size() == 1 &&
        m.faces[size_t(f)].loops[0].size() > 4)
      top = f;
  if (top < 0) throw Error(m.source, "no non-convex top face");
  const FaceInclusion inc(m);
  const double y = m.frame.toModel(Vec3(0, 15, 0)).y();
  // P1 in the notch (outside: an even count), P2 on the face (odd): the first candidates, in the
  // file frame, that show a count of two and of one or three.
  auto pick = [&](const std::vector<Vec3>& file_points, bool odd) {
    for (const Vec3& fp : file_points) {
      Vec3 q = m.frame.toModel(fp);
      q.y() = y;
      InclusionTrace tr;
      const Inclusion v = inc.locate(top, q, tr);
      if (odd ? (v == Inclusion::Inside && tr.count % 2 == 1) : (v == Inclusion::Outside && tr.count == 2)) return tr;
    }
    throw Error(m.source, "no test point with the wanted crossing count");
  };
  std::vector<render::JordanQuery> qs;
  qs.push_back({"P1", pick({{15, 15, 5}, {15, 15, 12}, {12, 15, 0}, {18, 15, 8}, {10, 15, 15}}, false),
                {0.88f, 0.10f, 0.10f, 1}});
  qs.push_back({"P2", pick({{-18, 15, 6}, {-15, 15, -8}, {-20, 15, 10}, {15, 15, -15}, {27, 15, 0}}, true),
                {0.05f, 0.60f, 0.30f, 1}});
  const FacePicture pic = inc.picture(top);
  FigurePanel cap = caption(
      "Fig. 17 - Applying the Jordan curve corollary in dual space (sec. 6.8, (6.8.1), sec. 6.7)",
      {"Face " + m.faces[size_t(top)].name + " of fig1-offcentre-notch.obj (the notched top) rotated into its plane (6.4.3). A test point P is on the face when its",
       "half-line along y' crosses an odd number of edges. In the 2-D dual each edge line is a point e', P is the line P'; the half-line's",
       "points are the lines through (1/p_x, 0) swept from P' to the u axis, and a crossing is counted where one passes an e' on its edge."});
  auto [left, right] = halves(cap);
  const render::JordanFigure jf = render::buildJordanFigure(m, pic, qs, double(left.width) / left.height);
  return compose(in, {cap, planarPanel(jf.face, left, jf.face_lo, jf.face_hi),
                      planarPanel(jf.dual, right, jf.dual_lo, jf.dual_hi)});
}

// ---------------------------------------------------------------- Fig. 3: overlap polygon

Scene overlapPlaneScene(const DualModel& m, const PairResult& pr, Vec2& lo, Vec2& hi, double aspect) {
  const OverlapPolygon& op = pr.overlap;
  Scene s;
  s.title = "In face " + m.faces[size_t(pr.fi)].name + "'s plane";
  const Color ci{0.12f, 0.38f, 0.92f, 1}, cj{0.96f, 0.45f, 0.08f, 1}, cov{0.05f, 0.68f, 0.45f, 0.80f},
      cg{0.85f, 0.08f, 0.60f, 1};
  lo = Vec2::Constant(1e300), hi = Vec2::Constant(-1e300);
  auto at = [](const Vec2& p) { return Vec3(p.x(), p.y(), 0); };
  // The plane as seen from outside face i, the model's x axis (else z) pointing right.
  const Vec3 n = op.normal;
  Vec3 ax = Vec3::UnitX() - n.x() * n;
  if (ax.norm() < 1e-6) ax = Vec3::UnitZ() - n.z() * n;
  ax.normalize();
  const Vec3 ay = n.cross(ax);
  auto flat = [&](const Vec3& p) { return Vec2((p - op.origin).dot(ax), (p - op.origin).dot(ay)); };
  for (const PlanePolygon& piece : op.pieces) {
    render::Decal d;
    d.color = cov;
    d.normal = Vec3::UnitZ();
    for (const auto& loop : piece.loops) {
      std::vector<Vec3> l3;
      for (const Vec2& p : loop) l3.push_back(at(flat(op.to3d(p))));
      d.loops.push_back(std::move(l3));
    }
    s.decals.push_back(std::move(d));
  }
  for (int which = 0; which < 2; ++which) {
    const int f = which == 0 ? pr.fi : pr.fj;
    for (const auto& loop : m.faces[size_t(f)].loops)
      for (size_t k = 0; k < loop.size(); ++k) {
        const Vec2 a = flat(m.vertices[size_t(loop[k])].position);
        const Vec2 b = flat(m.vertices[size_t(loop[(k + 1) % loop.size()])].position);
        lo = lo.cwiseMin(a), hi = hi.cwiseMax(a);
        render::addLine(s.lines, at(a), at(b), which == 0 ? ci : cj, which == 0 ? 5.0f : 2.0f, 0);
      }
  }
  // Room for the legend on the left and top, then the panel's aspect.
  Vec2 size = hi - lo;
  hi.y() += 0.40 * size.y();
  lo -= 0.10 * size, hi += 0.10 * size;
  size = hi - lo;
  if (size.x() < size.y() * aspect) {
    const double e = 0.5 * (size.y() * aspect - size.x());
    lo.x() -= e, hi.x() += e;
  } else {
    const double e = 0.5 * (size.x() / aspect - size.y());
    lo.y() -= e, hi.y() += e;
  }
  for (size_t k = 0; k < pr.points.size(); ++k) {
    const Vec2 g = flat(pr.points[k]);
    render::addPoint(s.xray_points, at(g), cg, k == 0 ? 7.0f : 5.0f, 0);
    s.labels.push_back({at(g), std::to_string(k), cg, 0, 8, -10});
  }
  // The pseudo-centres (7.2.3)-(7.2.4) of the pieces: the mean of their vertices.
  for (const PlanePolygon& piece : op.pieces) {
    Vec2 c = Vec2::Zero();
    int count = 0;
    for (const auto& loop : piece.loops)
      for (const Vec2& p : loop) c += p, ++count;
    if (!count) continue;
    c /= count;
    const bool on = op.contains(c);
    c = flat(op.to3d(c));
    render::addPoint(s.xray_points, at(c), kInk, 6.0f, 0);
    render::addPoint(s.xray_points, at(c), {1, 1, 1, 1}, 3.5f, 0);
    s.labels.push_back({at(c), on ? "pseudo-centre" : "pseudo-centre: not on OP", kInk, 0, 10, 12});
  }
  s.legend.push_back({ci, "face " + m.faces[size_t(pr.fi)].name + " (i)", render::LegendEntry::Shape::Line});
  s.legend.push_back({cj, "face " + m.faces[size_t(pr.fj)].name + " (j) projected (5.3.1)", render::LegendEntry::Shape::Line});
  s.legend.push_back({cov, "overlap polygon OP_ij (7.1.11)"});
  s.legend.push_back({cg, "grasp points OPP_ij (sec. 7.2), in order", render::LegendEntry::Shape::Dot});
  s.notes.push_back(fmt("area %.0f", op.area) + fmt(" of face i's %.0f", m.faces[size_t(pr.fi)].area));
  return s;
}

Image figOverlap(Inputs& in) {
  const Loaded& l = in.load("through-hole-block.obj");
  const DualModel& m = l.model;
  const PlanResult& p = in.plan("through-hole-block.obj");
  // The pair whose overlap polygon has a hole (the two faces the through-hole pierces).
  int best = -1;
  for (int k = 0; k < int(p.pairs.size()) && best < 0; ++k)
    for (const PlanePolygon& piece : p.pairs[size_t(k)].overlap.pieces)
      if (piece.loops.size() > 1) best = k;
  if (best < 0) throw Error(m.source, "no pair with a holed overlap polygon");
  const PairResult& pr = p.pairs[size_t(best)];
  const PoseChecker checker(m, l.gripper);
  render::PlanOverlayChoice ch;
  ch.pair = best;
  render::PlanOverlay po = render::planOverlay(m, p, checker, ch);
  render::Overlay ov = po.overlay;
  ov.gripper.clear();
  ov.fail_gripper.clear();
  ov.fail_vertices.clear();
  ov.fail_edges.clear();
  ov.fail_faces.clear();
  ov.grasp_axis.reset();
  ov.caption.clear();
  Scene real = render::buildRealScene(m, ov, {});
  real.title = "Real space";
  dropGenericEntries(real);
  FigurePanel cap = caption(
      "Fig. 3 - Face overlap: the overlap polygon of a pair (sec. 5.3, criterion 2, (7.1.11))",
      {"through-hole-block.obj, pair " + m.faces[size_t(pr.fi)].name + ", " + m.faces[size_t(pr.fj)].name +
           ": face j projected perpendicularly onto face i's plane and intersected with face i. The overlap polygon",
       "may be non-convex, have holes or several pieces - here the ring around the through-hole. The pseudo-centre (mean of the",
       "vertices) falls in the hole, so the grasp points are the nearest point to the centroid's projection and vertex-triple centres."});
  auto [left, right] = halves(cap);
  Vec2 lo, hi;
  Scene flat = overlapPlaneScene(m, pr, lo, hi, double(right.width) / right.height);
  return compose(in, {cap, panel(real, left, {{30, 25}, 0.85, 0.10, 0.12}), planarPanel(flat, right, lo, hi)});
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
        const GraspPose pose = graspPoseFor(m, pr.fi, pr.fj, pr.points[size_t(q)], rollDegrees(r, kRolls) * M_PI / 180);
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
       "Grey: G_o, yellow: the slot G_i, dark red: pads, red: the failing part and the object feature it meets, green: overlap."});
  std::vector<FigurePanel> panels{cap};
  const int top = cap.rect.height, tw = kWidth / 3, th = (kHeight - top) / 2;
  double radius = 0;  // one camera for all six tiles: the largest scene's
  for (int r = 0; r < kRolls; ++r) {
    render::PlanOverlayChoice ch;
    ch.pair = best_pair;
    ch.point = best_point;
    ch.roll_deg = rollDegrees(r, kRolls);
    const render::PlanOverlay po = render::planOverlay(m, p, checker, ch);
    render::Overlay ov = po.overlay;
    ov.caption.clear();
    render::RealSceneOptions ro;
    ro.labels = false;
    ro.axes = false;
    Scene s = render::buildRealScene(m, ov, ro);
    s.title = "roll " + fmt("%.0f", ch.roll_deg) + " deg: " + (po.verdict && po.verdict->valid ? "valid" : "rejected");
    s.legend.clear();
    s.notes.clear();
    if (po.verdict && !po.verdict->valid) s.notes = shortVerdict(m, *po.verdict);
    const Viewport vp = area((r % 3) * tw, top + (r / 3) * th, r % 3 == 2 ? kWidth - 2 * tw : tw,
                             r / 3 == 1 ? kHeight - top - th : th);
    // Looking roughly along the grasp axis shows the roll as a turn in the picture.
    const Vec3 ax = po.pose ? po.pose->axis : Vec3::UnitZ();
    const double az = std::atan2(ax.x(), ax.z()) * 180 / M_PI + 25;
    radius = std::max(radius, s.radius);
    panels.push_back(panel(s, vp, {{az, 20}, 1.25, 0.0, 0.16}));
  }
  for (size_t k = 1; k < panels.size(); ++k) {
    FigurePanel& t = panels[k];
    const double aspect = double(t.rect.width) / t.rect.height;
    const render::Rotation rot = t.camera.rotation;
    t.camera = render::fitCamera(rot, radius, aspect, 1.25);
    render::shiftCamera(t.camera, aspect, 0.0, 0.16);
  }
  return compose(in, panels);
}

// ---------------------------------------------------------------- the list

struct FigureSpec {
  const char* file;
  const char* what;
  Image (*make)(Inputs&);
};

const std::vector<FigureSpec>& figureList() {
  static const std::vector<FigureSpec> list = {
      {"fig01-object-and-dual.png", "Fig. 1: an object and its dual (fig1-offcentre-notch)", figObjectAndDual},
      {"fig03-overlap-polygon.png", "Fig. 3: the overlap polygon of a pair, with a hole (through-hole-block)", figOverlap},
      {"fig05-parallel-faces.png", "Fig. 5: parallel faces, dual points on a line through the origin", figParallelFaces},
      {"fig08-palm-check.png", "Fig. 8: palm check, the palm plane's dual point and position vector", figPalm},
      {"fig09-table-check.png", "Fig. 9: table check, the table's dual point and a corner below it", figTable},
      {"fig10-12-concave-dual.png", "Fig. 10/12: a concave object's non-simple signed dual (fig12-comb)", figConcaveDual},
      {"fig11-hull-from-dual.png", "Fig. 11: the convex hull from the dual, the polar highlighted (l-block)", figHull},
      {"fig17-jordan-count.png", "Fig. 17: the Jordan count in the 2-D dual of a non-convex face", figJordan},
      {"roll-sweep.png", "Fig. 2 at six roll angles, each pose's verdict", figRollSweep},
  };
  return list;
}

// The output folder exists (created if missing) and takes files; dg::Error otherwise.
void prepareOutput(const std::string& out) {
  const fs::path dir(out);
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw Error(out, "exists and is not a folder");
  fs::create_directories(dir, ec);
  if (ec) throw Error(out, "cannot create the output folder: " + ec.message());
  if (::access(dir.c_str(), W_OK) != 0) throw Error(out, "the output folder is not writable");
}

}  // namespace

void addFiguresCommand(CLI::App& root) {
  struct Args {
    std::string out = "screenshots", only;
    std::vector<std::string> backends{"egl"};
    bool list = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = root.add_subcommand(
      "figures", "Regenerate the thesis figures for the bundled models as PNGs (headless, EGL)");
  cmd->add_option("--out", a->out, "Folder to write the PNGs to (created if missing)")->capture_default_str();
  cmd->add_option("--only", a->only, "Only the figures whose file name contains this text");
  cmd->add_option("--backend", a->backends, "Context backends to try in order (egl, glfw)")->delimiter(',');
  cmd->add_flag("--list", a->list, "Print the figure files and what each shows, render nothing");
  cmd->footer("Example: dualgrasp figures --out screenshots --only fig1");
  cmd->callback([a] {
    const auto& list = figureList();
    if (a->list) {
      for (const FigureSpec& f : list) std::cout << f.file << "  " << f.what << "\n";
      return;
    }
    std::vector<const FigureSpec*> chosen;
    for (const FigureSpec& f : list)
      if (a->only.empty() || std::string(f.file).find(a->only) != std::string::npos) chosen.push_back(&f);
    if (chosen.empty()) throw Error("--only", "'" + a->only + "' matches no figure (see --list)");
    prepareOutput(a->out);
    render::ContextOptions co;
    co.backends = a->backends;
    co.visible = false;
    auto context = render::createContext(co);
    render::Renderer renderer;
    Inputs in(renderer);
    for (const FigureSpec* f : chosen) {
      const Image img = f->make(in);
      const std::string path = (fs::path(a->out) / f->file).string();
      render::writePng(path, img);
      std::cout << "wrote " << path << "\n";
    }
  });
}

}  // namespace dg::app
