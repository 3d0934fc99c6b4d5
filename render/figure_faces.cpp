// Figures in a face's plane: the Jordan count in the 2-D dual (Fig. 17) and the overlap
// polygon of a pair (Fig. 3).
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
#include "render/figure_jordan.h"
#include "render/ids.h"
#include "render/plan_overlay.h"

namespace dg::render::figures {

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
  std::vector<JordanQuery> qs;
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
  const JordanFigure jf = buildJordanFigure(m, pic, qs, double(left.width) / left.height);
  return compose(in, {cap, planarPanel(jf.face, left, jf.face_lo, jf.face_hi),
                      planarPanel(jf.dual, right, jf.dual_lo, jf.dual_hi)});
}

// ---------------------------------------------------------------- Fig. 3: overlap polygon

Scene overlapPlaneScene(const DualModel& m, const PairResult& pr, Vec2& lo, Vec2& hi, double aspect) {
  const dg::OverlapPolygon& op = pr.overlap;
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
    Decal d;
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
        addLine(s.lines, at(a), at(b), which == 0 ? ci : cj, which == 0 ? 5.0f : 2.0f, 0);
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
    addPoint(s.xray_points, at(g), cg, k == 0 ? 7.0f : 5.0f, 0);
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
    addPoint(s.xray_points, at(c), kInk, 6.0f, 0);
    addPoint(s.xray_points, at(c), {1, 1, 1, 1}, 3.5f, 0);
    s.labels.push_back({at(c), on ? "pseudo-centre" : "pseudo-centre: not on OP", kInk, 0, 10, 12});
  }
  s.legend.push_back({ci, "face " + m.faces[size_t(pr.fi)].name + " (i)", LegendEntry::Shape::Line});
  s.legend.push_back({cj, "face " + m.faces[size_t(pr.fj)].name + " (j) projected (5.3.1)", LegendEntry::Shape::Line});
  s.legend.push_back({cov, "overlap polygon OP_ij (7.1.11)"});
  s.legend.push_back({cg, "grasp points OPP_ij (sec. 7.2), in order", LegendEntry::Shape::Dot});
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
  PlanOverlayChoice ch;
  ch.pair = best;
  PlanOverlay po = checkedPlanOverlay(m, p, checker, ch);
  Overlay ov = po.overlay;
  ov.gripper.clear();
  ov.fail_gripper.clear();
  ov.fail_vertices.clear();
  ov.fail_edges.clear();
  ov.fail_faces.clear();
  ov.grasp_axis.reset();
  ov.caption.clear();
  Scene real = buildRealScene(m, ov, {});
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

}  // namespace dg::render::figures
