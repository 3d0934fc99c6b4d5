#include "render/figure_panels.h"

#include <algorithm>
#include <cstdio>

#include "core/feature_names.h"
#include "core/error.h"

namespace dg::render {

const FigureInputs::Loaded& FigureInputs::load(const std::string& name) {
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

const PlanResult& FigureInputs::plan(const std::string& name) {
  const Loaded& l = load(name);
  Loaded& m = *models_[name];
  if (!m.plan) {
    PlannerOptions po;
    po.keep_rejected = true;
    m.plan = dg::plan(l.model, l.gripper, po);
  }
  return *m.plan;
}

namespace figures {

Color alpha(Color c, float a) {
  c[3] = a;
  return c;
}

Viewport area(int x, int y, int w, int h) { return Viewport{x, y, w, h}; }

FigurePanel panel(Scene scene, const Viewport& rect, const View& v) {
  FigurePanel p;
  p.scene = std::move(scene);
  p.rect = rect;
  p.text_scale = kTextScale;
  const double aspect = double(rect.width) / rect.height;
  p.camera = fitCamera(v.rotation, p.scene.radius, aspect, v.zoom);
  shiftCamera(p.camera, aspect, v.shift_x, v.shift_y);
  return p;
}

FigurePanel planarPanel(Scene scene, const Viewport& rect, const Vec2& lo, const Vec2& hi) {
  FigurePanel p;
  p.scene = std::move(scene);
  p.rect = rect;
  p.text_scale = kTextScale;
  p.camera = planarCamera(lo, hi, double(rect.width) / rect.height);
  return p;
}

FigurePanel caption(const std::string& title, const std::vector<std::string>& lines) {
  // A caption that does not fit is a mistake in this file: fail rather than crop it.
  const int room = kWidth - 40;
  if (textWidth(title, kTextScale + 1) > room) throw Error("figures", "caption title too long: " + title);
  for (const std::string& l : lines)
    if (textWidth(l, kTextScale) > room) throw Error("figures", "caption line too long: " + l);
  FigurePanel p;
  p.scene = captionScene(title, lines);
  p.rect = area(0, 0, kWidth, captionHeight(int(lines.size()), kTextScale));
  p.text_scale = kTextScale;
  p.camera = planarCamera(Vec2(-1, -1), Vec2(1, 1), double(p.rect.width) / p.rect.height);
  return p;
}

// Caption on top, two panels side by side under it.
std::array<Viewport, 2> halves(const FigurePanel& cap) {
  const int top = cap.rect.height, h = kHeight - top, w = kWidth / 2;
  return {area(0, top, w, h), area(w, top, kWidth - w, h)};
}

Image compose(Inputs& in, std::vector<FigurePanel> panels) {
  FigureOptions fo;
  fo.width = kWidth;
  fo.height = kHeight;
  return renderFigure(in.renderer, panels, fo);
}

// Display position of a dual-space point in the dual scene built with `o`.
Vec3 shown(const DualModel& m, const DualSceneOptions& o, const Vec3& p) {
  return compressDual(p, dualCompressRadius(m, o));
}

// Removes the legend entries whose text starts with `prefix`.
void dropLegendEntry(Scene& s, const std::string& prefix) {
  s.legend.erase(std::remove_if(s.legend.begin(), s.legend.end(),
                                [&](const LegendEntry& e) { return e.text.rfind(prefix, 0) == 0; }),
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
  if (o.vertex >= 0) second += ", vertex " + vertexLabel(m, o.vertex);
  else if (o.face >= 0 && o.face < int(m.faces.size())) second += ", face " + m.faces[size_t(o.face)].name;
  if (!second.empty()) out.push_back(second);
  return out;
}

PlanOverlay checkedPlanOverlay(const DualModel& m, const PlanResult& p, const PoseChecker& checker,
                               const PlanOverlayChoice& choice) {
  const std::optional<GraspPose> pose = choicePose(m, p, choice);
  std::optional<PoseVerdict> verdict;
  if (pose) {
    const PairResult& pr = p.pairs[size_t(choice.pair)];
    verdict = checker.checkPose(*pose, pr.fi, pr.fj);
  }
  return planOverlay(m, p, checker.gripper(), choice, verdict);
}

// Outline of face f as x-ray lines (seen through the object).
void outlineFace(Scene& s, const DualModel& m, int f, const Color& c, float width) {
  for (const auto& loop : m.faces.at(size_t(f)).loops)
    for (size_t k = 0; k < loop.size(); ++k)
      addLine(s.xray_lines, m.vertices[size_t(loop[k])].position,
                      m.vertices[size_t(loop[(k + 1) % loop.size()])].position, c, width, 0);
}

// Dual points can nearly coincide (H' and E' of Fig. 1): a label to the right of a point that
// lies within `fraction` × the scene radius of an earlier labelled point moves to its left.
void separateLabels(Scene& s, double fraction) {
  std::vector<Vec3> placed;
  for (Label& l : s.labels) {
    if (l.offset_x <= 0) continue;
    bool near = false;
    for (const Vec3& p : placed) near |= (p - l.position).norm() < fraction * s.radius;
    placed.push_back(l.position);
    if (near) l.offset_x = -float(textWidth(l.text, kTextScale)) - l.offset_x;
  }
}

}  // namespace figures
// ---------------------------------------------------------------- the list

const std::vector<FigureSpec>& figureList() {
  using namespace figures;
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

}  // namespace dg::render
