// Figures of chapter 3: an object and its dual (Fig. 1), parallel faces (Fig. 5), a concave
// object's signed dual (Fig. 10/12), the hull from the dual (Fig. 11).
#include "render/figure_panels.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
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
  Overlay none;
  Scene real = buildRealScene(m, none, {});
  real.title = "Real space";
  Scene dual = buildDualScene(m, none, {});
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
  Overlay ov;
  ov.pair = std::array<int, 2>{c, f};
  ov.highlight_faces = {e, h};
  DualSceneOptions dopt;
  dopt.dual_faces = false;  // the lines through the origin read better without them
  Scene real = buildRealScene(m, ov, {});
  real.title = "Real space";
  outlineFace(real, m, c, kPairDark, 2.6f);
  outlineFace(real, m, f, kPairDark, 2.6f);
  outlineFace(real, m, e, kHighlight, 2.6f);
  outlineFace(real, m, h, kHighlight, 2.6f);
  dropGenericEntries(real);
  dropLegendEntry(real, "highlighted");
  real.legend.push_back({kHighlight, "pair E, H"});
  real.notes.push_back("outlines drawn through the object");
  Scene dual = buildDualScene(m, ov, dopt);
  dual.title = "Dual space";
  {
    // The second pair: its line through the dual origin and the two position vectors.
    const Vec3 a = shown(m, dopt, m.faces[size_t(e)].dual), b = shown(m, dopt, m.faces[size_t(h)].dual);
    const double r = dual.radius / 1.2;
    const Vec3 dir = a.normalized();
    addLine(dual.lines, -dir * r * 1.1, dir * r * 1.1, kHighlight, 1.2f, 0);
    addLine(dual.xray_lines, Vec3::Zero(), a, kHighlight, 2.8f, 0);
    addLine(dual.xray_lines, Vec3::Zero(), b, kHighlight, 2.8f, 0);
  }
  dropGenericEntries(dual);
  dropLegendEntry(dual, "highlighted");
  dropLegendEntry(dual, "pair:");
  dual.legend.push_back({kPair, "pair C, F: line through the origin", LegendEntry::Shape::Line});
  dual.legend.push_back({kHighlight, "pair E, H: line through the origin", LegendEntry::Shape::Line});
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

// ---------------------------------------------------------------- Fig. 10/12

Image figConcaveDual(Inputs& in) {
  const Loaded& l = in.load("fig12-comb.obj");
  const DualModel& m = l.model;
  Overlay none;
  Scene real = buildRealScene(m, none, {});
  real.title = "Real space";
  DualSceneOptions dopt;
  // The middle arm's faces C, D pass 5 from the centroid (|C'| = 0.2, the rest 0.03-0.085): a smaller
  // compression radius than the median rule keeps the middle of the dual readable.
  dopt.compress_radius = 0.05;
  Scene dual = buildDualScene(m, none, dopt);
  dual.title = "Dual space";
  FigurePanel cap = caption(
      "Fig. 10 / Fig. 12 - A non-convex object with its signed, non-simple dual (sec. 5.6.1, 6.1)",
      {"fig12-comb.obj: the dual faces (one per vertex) cross each other, so the dual of a concave object is not a simple",
       "polyhedron; only the cell around the dual origin (green) is the polar of the convex hull. Signs tell grasp-able pairs:",
       "A'F', A'D' (opposite sides, both +, as sec. 6.1 names them) and A'B', F'E' (same side, the farther face +); the slot walls B'C', E'D' face each other."});
  auto [left, right] = halves(cap);
  separateLabels(dual);
  return compose(in, {cap, panel(real, left, {{10, 65}, 0.95, 0.08, 0.14}),
                      panel(dual, right, {{10, 65}, 0.85, 0.08, 0.12})});
}

// ---------------------------------------------------------------- Fig. 11

Image figHull(Inputs& in) {
  const Loaded& l = in.load("l-block.obj");
  const DualModel& m = l.model;
  Overlay none;
  RealSceneOptions ro;
  ro.hull = true;
  Scene real = buildRealScene(m, none, ro);
  real.title = "Real space";
  DualSceneOptions dopt;
  dopt.dual_faces = false;
  // D and E pass 0.19 from the centroid (|D'| = 5.2, the hull planes' about 0.05): a smaller
  // compression radius keeps the polar large and D', E' in the picture.
  dopt.compress_radius = 0.03;
  Scene dual = buildDualScene(m, none, dopt);
  dual.title = "Dual space";
  // Highlight the polar: its edges wider, its faces denser, every hull facet's dual point named.
  for (auto& ln : dual.lines)
    if (idKind(ln.id) == IdKind::Hull) {
      ln.width = 3.0f;
      for (int k = 0; k < 4; ++k) ln.color[size_t(k)] = std::array<float, 4>{0.05f, 0.55f, 0.25f, 1}[size_t(k)];
    }
  for (auto& t : dual.translucent)
    if (idKind(t.id) == IdKind::Hull) t.color[3] = 0.32f;
  int constructed = 0;
  for (int h = 0; h < int(m.hull.size()); ++h) {
    const HullFacet& f = m.hull[size_t(h)];
    const Vec3 d = shown(m, dopt, f.dual);
    if (f.face < 0) {
      ++constructed;
      addPoint(dual.xray_points, d, kFail, 7.0f, 0);
      dual.labels.push_back({d, "e' (constructed)", kFail, 0, 10, 18});
      const Vec3 c = [&] {
        Vec3 s = Vec3::Zero();
        for (const Vec3& p : f.polygon) s += p;
        return Vec3(s / double(std::max<size_t>(1, f.polygon.size())));
      }();
      for (size_t k = 0; k < f.polygon.size(); ++k)
        addLine(real.xray_lines, f.polygon[k], f.polygon[(k + 1) % f.polygon.size()], kFail, 2.6f, 0);
      real.labels.push_back({c, "e (constructed)", kFail, 0, 10, 0});
    }
  }
  real.legend.push_back({kFail, "constructed hull facet", LegendEntry::Shape::Line});
  dual.legend.push_back({kFail, "its dual point e'", LegendEntry::Shape::Dot});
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

}  // namespace dg::render::figures
