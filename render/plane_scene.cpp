#include "render/plane_scene.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "render/highlight_scene.h"
#include "render/ids.h"
#include "render/palette.h"

namespace dg::render {

namespace {

using namespace palette;

bool contains(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }

Color withAlpha(Color c, float a) {
  c[3] = a;
  return c;
}

// The point p moved into the polygon's plane along its normal.
Vec3 intoPlane(const Vec3& p, const PolygonSection& s, double offset) { return p - (s.normal.dot(p) - offset) * s.normal; }

double planeOffset(const DualModel& m, const PolygonSection& s) {
  return s.vertices.empty() ? 0.0 : s.normal.dot(s.point(m, s.vertices[0]));
}

// The dual view's extent: the farthest shown dual point of an edge (at least 1).
double dualRadius(const DualModel& m, const PolygonSection& s, double r0) {
  double r = 0;
  for (int f : s.edges) {
    const Vec3 p = compressDual(m.faces[size_t(f)].dual, r0);
    if (p.allFinite()) r = std::max(r, p.norm());
  }
  return r > 0 ? r : 1.0;
}

// The segment a–b of dual space as the dual view shows it: straight without compression, else
// sampled and compressed point by point, so it stays on its line's shown (bent) image.
std::vector<Vec3> shownSegment(const Vec3& a, const Vec3& b, double r0) {
  const int steps = r0 > 0 && std::max(a.norm(), b.norm()) > r0 ? 32 : 1;
  std::vector<Vec3> out;
  for (int k = 0; k <= steps; ++k) out.push_back(compressDual(a + (b - a) * (double(k) / steps), r0));
  return out;
}

void addPolyline(std::vector<LineInstance>& out, const std::vector<Vec3>& pts, const Color& c, float width, uint32_t id) {
  for (size_t k = 0; k + 1 < pts.size(); ++k) addLine(out, pts[k], pts[k + 1], c, width, id);
}

}  // namespace

std::array<Vec3, 2> polygonEdgeEnds(const DualModel& m, const PolygonSection& s, int face) {
  std::array<Vec3, 2> ends{Vec3::Zero(), Vec3::Zero()};
  int k = 0;
  for (int e : s.vertices) {
    const Edge& edge = m.edges[size_t(e)];
    if ((edge.faces[0] == face || edge.faces[1] == face) && k < 2) ends[size_t(k++)] = s.point(m, e);
  }
  return ends;
}

std::vector<Vec3> vertexDualLine(const DualModel& m, int edge, double r0, double radius) {
  const std::array<Vec3, 2> d = m.dualEdge(edge);  // the dual points of the vertex's two edges
  std::vector<Vec3> out;
  Vec3 dir = d[1] - d[0];
  if (!(dir.norm() > 0) || !d[0].allFinite() || !d[1].allFinite()) return out;
  dir.normalize();
  const Vec3 c = d[0] - dir * d[0].dot(dir);  // the line's point nearest the dual origin
  // How far out the line must run for its shown image to leave the view: the inverse of the
  // compression at `radius` (compressDual: |p| → r0(1 + ln(|p|/r0)) beyond r0).
  double reach = radius;
  if (r0 > 0 && radius > r0) reach = r0 * std::exp(std::min(radius / r0 - 1.0, 60.0));
  reach = std::max(reach, c.norm());
  const double half = std::sqrt(std::max(reach * reach - c.squaredNorm(), 0.0)) + d[0].norm() + d[1].norm();
  // Dense near the dual origin, where compression bends the image most.
  constexpr int kSteps = 96;
  for (int k = 0; k <= kSteps; ++k) {
    const double t = 2.0 * k / kSteps - 1.0;
    out.push_back(compressDual(c + dir * (half * t * t * t), r0));
  }
  return out;
}

void addPlaneHighlight(Scene& real, Scene& dual, const DualModel& m, const std::vector<int>& faces,
                       const std::vector<int>& edges, const DualSceneOptions& o) {
  const PolygonSection s = polygonSection(m);
  const double r0 = dualCompressRadius(m, o);
  const float pr = dualPointRadius(int(s.edges.size()));
  for (int f : faces) {
    if (f < 0 || f >= int(s.is_edge.size()) || !s.is_edge[size_t(f)]) continue;
    const auto ends = polygonEdgeEnds(m, s, f);
    addLine(real.lines, ends[0], ends[1], kHighlight, 6.0f, makeId(IdKind::Face, uint32_t(f)));
    addHighlightDualPoint(dual, compressDual(m.faces[size_t(f)].dual, r0), pr + 1.0f, f);
  }
  const double radius = 1.2 * dualRadius(m, s, r0);
  for (int e : edges) {
    if (e < 0 || e >= int(s.is_vertex.size()) || !s.is_vertex[size_t(e)]) continue;
    addPoint(real.points, s.point(m, e), kHighlight, 7.0f, makeId(IdKind::Edge, uint32_t(e)));
    addPolyline(dual.lines, vertexDualLine(m, e, r0, radius), withAlpha(kHighlight, 0.75f), 2.0f, makeId(IdKind::DualEdge, uint32_t(e)));
    const std::array<Vec3, 2> d = m.dualEdge(e);
    addPolyline(dual.lines, shownSegment(d[0], d[1], r0), kHighlight, 3.5f, makeId(IdKind::DualEdge, uint32_t(e)));
  }
}

Scene buildPlaneRealScene(const DualModel& m, const Overlay& ov, const RealSceneOptions& o) {
  Scene s;
  s.title = "Real view (2-D)";
  const PolygonSection sec = polygonSection(m);
  const double offset = planeOffset(m, sec);
  double r = 0;
  for (int e : sec.vertices) r = std::max(r, sec.point(m, e).norm());
  if (!(r > 0)) r = 1;
  s.radius = 1.4 * r;  // the axes' labels included
  // The polygon's inside: the cap facing the eye, laid just behind the plane so the edges and
  // vertices drawn in it stay in front. Id 0: the inside is not a feature with a dual.
  if (o.faces) {
    for (int c : sec.caps) {
      const Face& cap = m.faces[size_t(c)];
      if (cap.normal.dot(sec.normal) <= 0) continue;
      const Vec3 back = -sec.normal * (2e-3 * r);
      for (int t : cap.triangles) {
        const auto& idx = m.mesh.triangles.at(size_t(t));
        addTriangle(s.opaque, intoPlane(m.mesh.positions[size_t(idx[0])], sec, offset) + back,
                    intoPlane(m.mesh.positions[size_t(idx[1])], sec, offset) + back,
                    intoPlane(m.mesh.positions[size_t(idx[2])], sec, offset) + back, kFace, 0);
      }
    }
  }
  if (o.hull) {
    // The convex hull's edges in the plane (§5.6.2, Fig. 11): the side facets of the prism's hull.
    for (int h = 0; h < int(m.hull.size()); ++h) {
      const HullFacet& facet = m.hull[size_t(h)];
      if (std::abs(facet.normal.dot(sec.normal)) > 1e-6 || facet.polygon.empty()) continue;
      // Its two ends: the facet's corners moved into the plane, the two farthest apart.
      std::vector<Vec3> pts;
      for (const Vec3& p : facet.polygon) pts.push_back(intoPlane(p, sec, offset));
      Vec3 a = pts[0], b = pts[0];
      double best = -1;
      for (const Vec3& p : pts)
        for (const Vec3& q : pts)
          if ((p - q).norm() > best) best = (p - q).norm(), a = p, b = q;
      addLine(s.lines, a, b, kHullEdge, 2.0f, makeId(IdKind::Hull, uint32_t(h)));
      // A constructed edge (Def. 5.6.1) is "e" in Fig. 11.
      if (facet.face < 0 && o.labels) s.labels.push_back({0.5 * (a + b) + facet.normal * (0.07 * r), "e (constructed)", kHullEdge});
    }
  }
  int concave = 0;
  if (o.edges) {
    for (int f : sec.edges) {
      const auto ends = polygonEdgeEnds(m, sec, f);
      Color c = kEdge;
      if (ov.pair && ((*ov.pair)[0] == f || (*ov.pair)[1] == f)) c = kPairDark;
      if (contains(ov.fail_faces, f)) c = kFail;
      addLine(s.lines, ends[0], ends[1], c, 3.5f, makeId(IdKind::Face, uint32_t(f)));
    }
  }
  if (o.vertices) {
    for (int e : sec.vertices) {
      const bool reflex = !m.edges[size_t(e)].convex;
      concave += reflex;
      addPoint(s.points, sec.point(m, e), reflex ? kConcave : kVertex, 4.5f, makeId(IdKind::Edge, uint32_t(e)));
    }
  }
  if (o.axes) {
    // The polygon's plane is the model's x-y plane (core/polygon.h: z_model = the file's +z).
    const char* names[2] = {"x", "y"};
    for (int k = 0; k < 2; ++k) {
      const Vec3 tip = Vec3::Unit(k) * (1.25 * r);
      addLine(s.lines, Vec3::Zero(), tip, kAxis[k], 2.0f, makeId(IdKind::Axis, uint32_t(k)));
      s.labels.push_back({tip * 1.06, names[k], kAxis[k]});
    }
  }
  // The dualization origin, over everything (the viewer's handle rings it).
  addPoint(s.xray_points, Vec3::Zero(), {0.1f, 0.1f, 0.1f, 1}, 3.5f, makeId(IdKind::Axis, 5));
  if (o.labels && o.max_labels > 0) {
    for (int f : sec.edges) {
      const auto ends = polygonEdgeEnds(m, sec, f);
      // Just outside the edge's middle, so the name sits beside its line.
      Label l{0.5 * (ends[0] + ends[1]) + m.faces[size_t(f)].normal * (0.07 * r), m.faces[size_t(f)].name, kText};
      l.priority = float((ends[1] - ends[0]).norm());
      s.labels.push_back(std::move(l));
    }
  }
  Scene dual_unused;
  addPlaneHighlight(s, dual_unused, m, ov.highlight_faces, ov.highlight_edges, DualSceneOptions{});
  s.legend.push_back({kEdge, "edges (" + std::to_string(sec.edges.size()) + "): lines", LegendEntry::Shape::Line});
  s.legend.push_back({kVertex, "vertices (" + std::to_string(sec.vertices.size()) + ")", LegendEntry::Shape::Dot});
  if (concave > 0) s.legend.push_back({kConcave, "concave vertices (" + std::to_string(concave) + ")", LegendEntry::Shape::Dot});
  if (o.hull) s.legend.push_back({kHullEdge, "convex hull", LegendEntry::Shape::Line});
  s.legend.push_back({{0.1f, 0.1f, 0.1f, 1}, "dualization origin", LegendEntry::Shape::Dot});
  if (!ov.highlight_faces.empty() || !ov.highlight_edges.empty())
    s.legend.push_back({kHighlight, "highlighted", LegendEntry::Shape::Line});
  if (!ov.caption.empty()) s.notes.push_back(ov.caption);
  return s;
}

Scene buildPlaneDualScene(const DualModel& m, const Overlay& ov, const DualSceneOptions& o) {
  Scene s;
  s.title = "Dual view (2-D)";
  const PolygonSection sec = polygonSection(m);
  const double r0 = dualCompressRadius(m, o);
  auto show = [&](const Vec3& p) { return compressDual(p, r0); };
  const double radius = dualRadius(m, sec, r0);
  const float pr = dualPointRadius(int(sec.edges.size())) + 0.8f;
  int plus = 0;
  for (int f : sec.edges) {
    const Face& face = m.faces[size_t(f)];
    plus += face.sign > 0;
    addPoint(s.points, show(face.dual), face.sign > 0 ? kPlus : kMinus, pr, makeId(IdKind::DualPoint, uint32_t(f)));
  }
  if (o.dual_edges) {
    for (int e : sec.vertices) {
      const std::array<Vec3, 2> d = m.dualEdge(e);  // the model's dual edge (§3.1.2)
      addPolyline(s.lines, shownSegment(d[0], d[1], r0), kDualEdge, 1.8f, makeId(IdKind::DualEdge, uint32_t(e)));
    }
  }
  if (o.polar && !m.hull.empty()) {
    // The polar of the hull in the plane (§5.6.2, Thm. 5.6.2): the convex polygon through the
    // dual points of the hull's edges, around the dual origin, in angular order.
    std::vector<std::pair<double, int>> around;
    const Vec3 e1 = sec.normal.unitOrthogonal(), e2 = sec.normal.cross(e1);
    for (int h = 0; h < int(m.hull.size()); ++h) {
      const HullFacet& facet = m.hull[size_t(h)];
      if (std::abs(facet.normal.dot(sec.normal)) > 1e-6 || !facet.dual.allFinite()) continue;
      around.emplace_back(std::atan2(facet.dual.dot(e2), facet.dual.dot(e1)), h);
    }
    std::sort(around.begin(), around.end());
    std::vector<Vec3> poly;
    for (const auto& [angle, h] : around) {
      poly.push_back(show(m.hull[size_t(h)].dual));
      // The dual point of a constructed edge, e' in Fig. 11 (the real view labels e).
      if (m.hull[size_t(h)].face < 0 && o.labels) s.labels.push_back({poly.back(), "e'", kPolarEdge, 0, pr + 4, 0});
    }
    if (poly.size() >= 3) {
      for (size_t i = 0; i < poly.size(); ++i) {
        const uint32_t id = makeId(IdKind::Hull, uint32_t(around[i].second));
        addTriangle(s.translucent, Vec3::Zero(), poly[i], poly[(i + 1) % poly.size()], kPolar, id);
        addLine(s.lines, poly[i], poly[(i + 1) % poly.size()], kPolarEdge, 1.4f, id);
      }
    }
  }
  if (o.axes) {
    const char* names[2] = {"u", "v"};
    for (int k = 0; k < 2; ++k) {
      const Vec3 tip = Vec3::Unit(k) * (1.15 * radius);
      addLine(s.lines, -tip * 0.35, tip, kAxis[k], 2.0f, makeId(IdKind::Axis, uint32_t(k)));
      s.labels.push_back({tip * 1.06, names[k], kAxis[k]});
    }
  }
  addPoint(s.xray_points, Vec3::Zero(), {0.1f, 0.1f, 0.1f, 1}, 3.5f, makeId(IdKind::Axis, 5));
  // One label per dual point, naming every edge that has it (collinear edges share one: "B,C+").
  if (o.labels && o.max_labels > 0) {
    for (const std::vector<int>& group : sharedDualPoints(m)) {
      if (!sec.is_edge[size_t(group[0])]) continue;
      Label l{show(m.faces[size_t(group[0])].dual), dualPointLabel(m, group), kText, 0, pr + 4, 0};
      s.labels.push_back(std::move(l));
    }
  }
  Scene real_unused;
  addPlaneHighlight(real_unused, s, m, ov.highlight_faces, ov.highlight_edges, o);
  s.radius = radius * 1.2;
  s.legend.push_back({kPlus, "edge's dual point, sign + (" + std::to_string(plus) + ")", LegendEntry::Shape::Dot});
  s.legend.push_back({kMinus, "edge's dual point, sign - (" + std::to_string(int(sec.edges.size()) - plus) + ")",
                      LegendEntry::Shape::Dot});
  if (o.dual_edges) s.legend.push_back({kDualEdge, "dual lines of the vertices", LegendEntry::Shape::Line});
  if (o.polar && !m.hull.empty()) s.legend.push_back({withAlpha(kPolar, 0.6f), "cell around the origin (hull, 5.6.2)"});
  s.legend.push_back({{0.1f, 0.1f, 0.1f, 1}, "dual origin", LegendEntry::Shape::Dot});
  if (!ov.highlight_faces.empty() || !ov.highlight_edges.empty())
    s.legend.push_back({kHighlight, "highlighted", LegendEntry::Shape::Dot});
  for (std::string& n : compressionNotes(r0, true)) s.notes.push_back(std::move(n));
  return s;
}

}  // namespace dg::render
