#include "render/model_scene.h"
#include "render/highlight_scene.h"
#include "render/palette.h"
#include "render/plane_scene.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include <Eigen/Geometry>

#include "core/error.h"
#include "render/ids.h"

namespace dg::render {

namespace {

using namespace palette;  // render/palette.h: one place, so both views and the legends agree.

// The same face keeps its colour across runs; the palette leaves out the highlight's teal.
Color pastel(int i) { return kFacePalette[size_t(i) % std::size(kFacePalette)]; }

Color withAlpha(Color c, float a) {
  c[3] = a;
  return c;
}

bool contains(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }

double objectRadius(const DualModel& m) {
  double r = 0;
  for (const Vec3& p : m.mesh.positions) r = std::max(r, p.norm());
  for (const auto& v : m.vertices) r = std::max(r, v.position.norm());
  return r > 0 && std::isfinite(r) ? r : 1.0;
}

// Box faces as corner quads (outward when the corners follow the bit convention).
constexpr int kBoxFaces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                 {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};

struct Plane {
  Vec3 n;
  double d;
};

// The box's face planes with outward normals (toward away from the box centre).
std::array<Plane, 6> boxPlanes(const GripperBox& b) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : b.corners) c += p;
  c /= 8;
  std::array<Plane, 6> out;
  for (int f = 0; f < 6; ++f) {
    const auto& q = kBoxFaces[f];
    Vec3 n = (b.corners[q[2]] - b.corners[q[0]]).cross(b.corners[q[3]] - b.corners[q[1]]);
    if (n.norm() > 0) n.normalize();
    Vec3 mid = 0.25 * (b.corners[q[0]] + b.corners[q[1]] + b.corners[q[2]] + b.corners[q[3]]);
    if (n.dot(mid - c) < 0) n = -n;
    out[f] = {n, n.dot(mid)};
  }
  return out;
}

// The two faces of the box meeting along the edge between corners a and b (differ in one bit).
std::array<int, 2> boxEdgeFaces(int a, int b) {
  std::array<int, 2> r{-1, -1};
  int k = 0;
  for (int f = 0; f < 6 && k < 2; ++f) {
    bool ha = false, hb = false;
    for (int c : kBoxFaces[f]) ha |= c == a, hb |= c == b;
    if (ha && hb) r[k++] = f;
  }
  return r;
}

Vec3 projectToPlane(const Vec3& p, const Vec3& n, double d) { return p - (n.dot(p) - d) * n; }

// drawEdge's rule with its cosine taken once, for the loops that ask it of every edge.
struct EdgeRule {
  EdgeRule(const DualModel& m, int all_edges_up_to, double feature_angle_deg)
      : all(int(m.edges.size()) <= all_edges_up_to), cos_feature(std::cos(feature_angle_deg * std::numbers::pi / 180.0)) {}
  bool operator()(const DualModel& m, int e) const {
    if (all) return true;
    const Edge& edge = m.edges.at(size_t(e));
    const Vec3& a = m.faces.at(size_t(edge.faces[0])).normal;
    const Vec3& b = m.faces.at(size_t(edge.faces[1])).normal;
    return a.dot(b) <= cos_feature;
  }
  bool all;
  double cos_feature;
};

}  // namespace

bool drawEdge(const DualModel& model, int e, int all_edges_up_to, double feature_angle_deg) {
  return EdgeRule(model, all_edges_up_to, feature_angle_deg)(model, e);
}

Vec3 faceAnchor(const DualModel& model, int f) {
  const Face& face = model.faces.at(size_t(f));
  Vec3 c = Vec3::Zero();
  double area = 0, best = -1;
  Vec3 best_c = Vec3::Zero();
  auto tri = [&](int t) {
    const auto& idx = model.mesh.triangles.at(size_t(t));
    return std::array<Vec3, 3>{model.mesh.positions[idx[0]], model.mesh.positions[idx[1]],
                               model.mesh.positions[idx[2]]};
  };
  for (int t : face.triangles) {
    auto p = tri(t);
    double a = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    Vec3 tc = (p[0] + p[1] + p[2]) / 3.0;
    c += a * tc;
    area += a;
    if (a > best) best = a, best_c = tc;
  }
  if (!(area > 0)) {
    // No triangles: the mean of the outer loop's vertices.
    Vec3 m = Vec3::Zero();
    int n = 0;
    if (!face.loops.empty())
      for (int v : face.loops[0]) m += model.vertices.at(size_t(v)).position, ++n;
    return n ? Vec3(m / n) : Vec3(face.normal * face.offset);
  }
  c /= area;
  for (int t : face.triangles) {
    auto p = tri(t);
    Vec3 n = (p[1] - p[0]).cross(p[2] - p[0]);
    bool inside = true;
    for (int k = 0; k < 3 && inside; ++k)
      inside = (p[(k + 1) % 3] - p[k]).cross(c - p[k]).dot(n) >= 0;
    if (inside) return c;
  }
  return best_c;
}

double dualCompressRadius(const DualModel& model, const DualSceneOptions& o) {
  if (!o.compress) return 0;
  if (o.compress_radius > 0) return o.compress_radius;
  std::vector<double> r;
  for (const Face& f : model.faces)
    if (f.dual.allFinite()) r.push_back(f.dual.norm());
  if (r.empty()) return 0;
  std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
  return 2.0 * r[r.size() / 2];
}

Vec3 compressDual(const Vec3& p, double r0) {
  double r = p.norm();
  if (r0 <= 0 || r <= r0 || !std::isfinite(r)) return p;
  return p * (r0 * (1.0 + std::log(r / r0)) / r);
}

std::vector<std::vector<int>> polarFaces(const DualModel& model) {
  // Hull vertices: the facet polygons' corners. Adjacent facets name a shared corner by the
  // same mesh point, so a table over the points merges them in linear time.
  std::vector<Vec3> verts;
  std::vector<std::vector<int>> around;  // facets at each hull vertex
  std::vector<int> index(model.mesh.positions.size(), -1);  // mesh point → hull vertex
  for (int h = 0; h < int(model.hull.size()); ++h) {
    const HullFacet& facet = model.hull[size_t(h)];
    if (facet.polygon_ids.size() != facet.polygon.size())
      throw Error("hull facet " + std::to_string(h) + " has no point ids for its polygon");
    for (size_t k = 0; k < facet.polygon.size(); ++k) {
      const int id = facet.polygon_ids[k];
      if (id < 0 || size_t(id) >= index.size())
        throw Error("hull facet " + std::to_string(h) + " names point " + std::to_string(id) + ", not in the mesh");
      int& slot = index[size_t(id)];
      if (slot < 0) {
        slot = int(verts.size());
        verts.push_back(facet.polygon[k]);
        around.emplace_back();
      }
      auto& list = around[size_t(slot)];
      if (!contains(list, h)) list.push_back(h);
    }
  }
  std::vector<std::vector<int>> faces;
  faces.reserve(verts.size());
  std::vector<std::pair<double, int>> by_angle;
  for (size_t v = 0; v < verts.size(); ++v) {
    auto& fs = around[v];
    if (fs.size() < 3 || !(verts[v].norm() > 0)) continue;
    // The dual points of the facets at hull vertex q lie in q's dual plane; order them by angle
    // about q's direction, counter-clockwise seen from outside (each angle computed once).
    Vec3 axis = verts[v].normalized();
    Vec3 e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
    Vec3 c = Vec3::Zero();
    for (int h : fs) c += model.hull[size_t(h)].dual;
    c /= double(fs.size());
    by_angle.clear();
    for (int h : fs) {
      const Vec3 d = model.hull[size_t(h)].dual - c;
      by_angle.emplace_back(std::atan2(d.dot(e2), d.dot(e1)), h);
    }
    std::sort(by_angle.begin(), by_angle.end());
    for (size_t i = 0; i < fs.size(); ++i) fs[i] = by_angle[i].second;
    faces.push_back(std::move(fs));
  }
  return faces;
}

// ------------------------------------------------------------------ real view

std::vector<int> largestFaces(const DualModel& m, int count) {
  std::vector<int> f(m.faces.size());
  for (size_t k = 0; k < f.size(); ++k) f[k] = int(k);
  if (count >= 0 && f.size() > size_t(count)) {
    std::stable_sort(f.begin(), f.end(), [&](int a, int b) { return m.faces[size_t(a)].area > m.faces[size_t(b)].area; });
    f.resize(size_t(count));
    std::sort(f.begin(), f.end());
  }
  return f;
}

std::vector<std::vector<int>> sharedDualPoints(const DualModel& m) {
  const int n = int(m.faces.size());
  // Equal within 1e-9 of their length: the same plane, read from the same coordinates.
  constexpr double kRel = 1e-9;
  double longest = 0;
  for (const Face& f : m.faces) longest = std::max(longest, f.dual.norm());
  // By x, each with its face (a sort of plain pairs; the groups found do not depend on how
  // equal x are ordered).
  std::vector<std::pair<double, int>> xs(static_cast<size_t>(n));
  std::vector<int> by_x(static_cast<size_t>(n)), parent(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) xs[size_t(k)] = {m.faces[size_t(k)].dual.x(), k}, parent[size_t(k)] = k;
  std::sort(xs.begin(), xs.end());
  for (int k = 0; k < n; ++k) by_x[size_t(k)] = xs[size_t(k)].second;
  auto root = [&](int k) {
    while (parent[size_t(k)] != k) k = parent[size_t(k)] = parent[size_t(parent[size_t(k)])];
    return k;
  };
  for (size_t i = 0; i < by_x.size(); ++i) {
    const Vec3& a = m.faces[size_t(by_x[i])].dual;
    for (size_t j = i + 1; j < by_x.size(); ++j) {
      const Vec3& b = m.faces[size_t(by_x[j])].dual;
      if (b.x() - a.x() > kRel * longest) break;
      if ((a - b).norm() <= kRel * std::max(a.norm(), b.norm())) {
        const int ra = root(by_x[i]), rb = root(by_x[j]);
        parent[size_t(std::max(ra, rb))] = std::min(ra, rb);
      }
    }
  }
  std::vector<std::vector<int>> groups;
  std::vector<int> slot(static_cast<size_t>(n), -1);
  for (int k = 0; k < n; ++k) {
    const int r = root(k);
    if (slot[size_t(r)] < 0) slot[size_t(r)] = int(groups.size()), groups.emplace_back();
    groups[size_t(slot[size_t(r)])].push_back(k);
  }
  return groups;
}

std::string dualPointLabel(const DualModel& m, const std::vector<int>& faces) {
  // Names of one sign, then the sign: "B,C+"; both signs (opposite normals, opposite sides of
  // the origin) "B+,E-".
  std::vector<int> sorted = faces;
  std::sort(sorted.begin(), sorted.end(), [&](int a, int b) {
    const std::string &x = m.faces[size_t(a)].name, &y = m.faces[size_t(b)].name;
    return x.size() != y.size() ? x.size() < y.size() : x < y;  // A … Z, AA …
  });
  std::string out;
  for (int sign : {+1, -1}) {
    std::string names;
    for (int f : sorted)
      if (m.faces[size_t(f)].sign == sign) names += (names.empty() ? "" : ",") + m.faces[size_t(f)].name;
    if (names.empty()) continue;
    out += (out.empty() ? "" : ",") + names + (sign > 0 ? "+" : "-");
  }
  return out;
}

Scene buildRealScene(const DualModel& m, const Overlay& ov, const RealSceneOptions& o) {
  if (o.plane) return buildPlaneRealScene(m, ov, o);
  Scene s;
  s.title = "Real view";
  const double r = objectRadius(m);
  s.radius = r * 1.15;
  std::vector<int> pair;
  if (ov.pair) pair = {(*ov.pair)[0], (*ov.pair)[1]};
  const int nf = int(m.faces.size());

  if (o.faces) {
    s.opaque.reserve(s.opaque.size() + 3 * m.mesh.triangles.size());  // one growth, no copies
    for (int f = 0; f < nf; ++f) {
      const Face& face = m.faces[size_t(f)];
      Color c = o.face_colors ? pastel(f) : kFace;
      if (contains(pair, f)) c = kPair;
      if (contains(ov.highlight_faces, f)) c = kHighlightFace;
      if (contains(ov.fail_faces, f)) c = kFailFace;
      for (int t : face.triangles) {
        const auto& idx = m.mesh.triangles.at(size_t(t));
        TriangleVertex v[3];
        for (int k = 0; k < 3; ++k) {
          const Vec3& p = m.mesh.positions.at(size_t(idx[size_t(k)]));
          for (int j = 0; j < 3; ++j) {
            v[k].position[j] = float(p[j]);
            v[k].normal[j] = float(face.normal[j]);
          }
          for (int j = 0; j < 4; ++j) v[k].color[j] = c[size_t(j)];
          v[k].id = makeId(IdKind::Face, uint32_t(f));
        }
        s.opaque.insert(s.opaque.end(), v, v + 3);
      }
    }
  }
  bool any_concave = false;
  int shown_edges = 0;
  if (o.edges) {
    const float w = m.edges.size() > 20000 ? 1.2f : 1.6f;
    const EdgeRule drawn(m, o.all_edges_up_to, o.feature_angle_deg);
    for (int e = 0; e < int(m.edges.size()); ++e) {
      const Edge& edge = m.edges[size_t(e)];
      const Vec3& a = m.vertices.at(size_t(edge.vertices[0])).position;
      const Vec3& b = m.vertices.at(size_t(edge.vertices[1])).position;
      const bool fail = contains(ov.fail_edges, e), high = contains(ov.highlight_edges, e);
      if (!fail && !high && !drawn(m, e)) continue;
      ++shown_edges;
      any_concave |= !edge.convex;
      if (fail) addLine(s.lines, a, b, kFail, 4.5f, makeId(IdKind::Edge, e));
      else if (high) addHighlightEdge(s, m, e);
      else if (!edge.convex) addLine(s.lines, a, b, kConcave, 2.4f, makeId(IdKind::Edge, e));
      else addLine(s.lines, a, b, kEdge, w, makeId(IdKind::Edge, e));
    }
  }
  if (o.vertices && int(m.vertices.size()) <= o.max_vertex_points) {
    for (int v = 0; v < int(m.vertices.size()); ++v)
      addPoint(s.points, m.vertices[size_t(v)].position, kVertex, 2.6f, makeId(IdKind::Vertex, v));
  }
  for (int v : ov.fail_vertices)
    if (v >= 0 && v < int(m.vertices.size()))
      addPoint(s.xray_points, m.vertices[size_t(v)].position, kFail, 6.0f, makeId(IdKind::Vertex, v));
  for (int v : ov.highlight_vertices)
    if (v >= 0 && v < int(m.vertices.size()))
      addHighlightVertex(s, m, v);
  for (int f : ov.highlight_faces)
    if (f >= 0 && f < nf) addHighlightFaceOutline(s, m, f);

  if (o.table && m.table_dual.allFinite() && m.table_dual.norm() > 0) {
    // Table plane: y = −1/|table_dual| (its dual point lies on −v, §5.5.2), nudged below the
    // resting face so the two never fight in depth.
    const double y = -1.0 / m.table_dual.norm() - 2e-3 * r;
    const double ext = 1.5 * r;  // the plane runs out of the picture; it does not set the zoom
    const uint32_t id = makeId(IdKind::Table, 0);
    Vec3 c0(-ext, y, -ext), c1(ext, y, -ext), c2(ext, y, ext), c3(-ext, y, ext);
    addTriangle(s.translucent, c0, c2, c1, kTable, id);
    addTriangle(s.translucent, c0, c3, c2, kTable, id);
    const int n = 8;
    for (int i = 0; i <= n; ++i) {
      double t = -ext + 2 * ext * i / n;
      addLine(s.lines, Vec3(t, y, -ext), Vec3(t, y, ext), kGrid, 1.0f, id);
      addLine(s.lines, Vec3(-ext, y, t), Vec3(ext, y, t), kGrid, 1.0f, id);
    }
  }
  if (o.axes) {
    const char* names[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
      Vec3 tip = Vec3::Unit(k) * (1.35 * r);
      addLine(s.lines, Vec3::Zero(), tip, kAxis[k], 2.4f, makeId(IdKind::Axis, uint32_t(k)));
      s.labels.push_back({tip * 1.06, names[k], kAxis[k]});
    }
    addPoint(s.xray_points, Vec3::Zero(), {0.1f, 0.1f, 0.1f, 1}, 3.5f, makeId(IdKind::Axis, 5));
  }
  if (o.hull) {
    for (int h = 0; h < int(m.hull.size()); ++h) {
      const auto& poly = m.hull[size_t(h)].polygon;
      addPolygonFan(s.translucent, poly, kHull, makeId(IdKind::Hull, h));
      for (size_t i = 0; i < poly.size(); ++i)
        addLine(s.lines, poly[i], poly[(i + 1) % poly.size()], kHullEdge, 1.2f, makeId(IdKind::Hull, h));
    }
  }
  // Overlay: overlap polygon on each face, grasp points, grasp axis, gripper.
  for (const OverlapPolygon& op : ov.overlap) {
    if (op.face < 0 || op.face >= nf) continue;
    const Face& face = m.faces[size_t(op.face)];
    Decal d;
    d.color = kOverlap;
    d.normal = face.normal;
    d.id = makeId(IdKind::Overlap, uint32_t(op.face));
    for (const auto& loop : op.loops) {
      std::vector<Vec3> l;
      for (const Vec3& p : loop) l.push_back(projectToPlane(p, face.normal, face.offset));
      d.loops.push_back(std::move(l));
    }
    s.decals.push_back(std::move(d));
  }
  if (ov.grasp_axis) {
    const Vec3 a = (*ov.grasp_axis)[0], b = (*ov.grasp_axis)[1];
    Vec3 dir = (b - a);
    const double ext = 0.12 * r;
    if (dir.norm() > 0) dir.normalize();
    addLine(o.see_through ? s.xray_lines : s.lines, a - ext * dir, b + ext * dir, kGrasp, 2.6f, makeId(IdKind::Axis, 3));
  }
  // Depth-tested unless see-through: a grasp point on a face hidden from the eye is hidden too,
  // so no point seems to lie on the nearer face.
  for (int i = 0; i < int(ov.grasp_points.size()); ++i) {
    bool cur = i == ov.current_point;
    addPoint(o.see_through ? s.xray_points : s.points, ov.grasp_points[size_t(i)], cur ? kGrasp : withAlpha(kGrasp, 1),
             cur ? 6.5f : 4.0f, makeId(IdKind::GraspPoint, uint32_t(i)));
  }
  bool has_go = false, has_gi = false, has_pad = false, has_body = false;
  for (int g = 0; g < int(ov.gripper.size()); ++g) {
    const GripperBox& b = ov.gripper[size_t(g)];
    const bool fail = contains(ov.fail_gripper, g);
    const uint32_t id = makeId(IdKind::Gripper, uint32_t(g));
    const bool body = b.part == GripperBox::Part::Palm || b.part == GripperBox::Part::Finger;
    Color fill = b.part == GripperBox::Part::Outside ? kGo : b.part == GripperBox::Part::Inside ? kGi : body ? kBody : kPad;
    Color edge = b.part == GripperBox::Part::Outside ? kGoEdge : b.part == GripperBox::Part::Inside ? kGiEdge : body ? kBodyEdge : kPadEdge;
    if (fail) fill = withAlpha(kFail, b.part == GripperBox::Part::Pad ? 1.0f : 0.45f), edge = kFail;
    has_body |= body;
    has_go |= b.part == GripperBox::Part::Outside;
    has_gi |= b.part == GripperBox::Part::Inside;
    has_pad |= b.part == GripperBox::Part::Pad;
    auto& tris = b.part == GripperBox::Part::Pad ? s.opaque : s.translucent;
    for (const auto& q : kBoxFaces) {
      addTriangle(tris, b.corners[q[0]], b.corners[q[1]], b.corners[q[2]], fill, id);
      addTriangle(tris, b.corners[q[0]], b.corners[q[2]], b.corners[q[3]], fill, id);
    }
    for (int a = 0; a < 8; ++a)
      for (int bit = 1; bit < 8; bit <<= 1)
        if (!(a & bit)) addLine(s.lines, b.corners[a], b.corners[a | bit], edge, fail ? 2.5f : 1.4f, id);
    for (const Vec3& p : b.corners) s.radius = std::max(s.radius, p.norm() * 1.05);
  }
  // Face labels (A, B, …), shown only where the face is visible.
  // Face labels (A, B, …), shown only where the face is visible; on a part with more faces
  // than max_labels only the largest carry one (the layout then drops those without room).
  if (o.labels && o.max_labels > 0) {
    const std::vector<int> chosen = largestFaces(m, o.max_labels);
    for (int f : chosen) {
      Label l{faceAnchor(m, f), m.faces[size_t(f)].name, kText, makeId(IdKind::Face, uint32_t(f))};
      l.priority = float(m.faces[size_t(f)].area);
      s.labels.push_back(std::move(l));
    }
    if (int(chosen.size()) < nf)
      s.notes.push_back("labels on the " + std::to_string(chosen.size()) + " largest of " +
                        std::to_string(nf) + " faces");
  } else if (o.labels) {
    s.notes.push_back("face labels off: " + std::to_string(nf) + " faces");
  }
  // Legend.
  s.legend.push_back({o.face_colors ? pastel(0) : kFace, "faces (" + std::to_string(nf) + ")"});
  if (shown_edges == int(m.edges.size()) || !o.edges) {
    s.legend.push_back({kEdge, "edges (" + std::to_string(m.edges.size()) + ")", LegendEntry::Shape::Line});
  } else {
    char buf[96];
    std::snprintf(buf, sizeof buf, "feature edges (%d of %zu, >= %.0f deg)", shown_edges,
                  m.edges.size(), o.feature_angle_deg);
    s.legend.push_back({kEdge, buf, LegendEntry::Shape::Line});
  }
  if (any_concave) s.legend.push_back({kConcave, "concave edges", LegendEntry::Shape::Line});
  if (o.axes) s.legend.push_back({{0.1f, 0.1f, 0.1f, 1}, "origin (model frame)", LegendEntry::Shape::Dot});
  if (o.hull) s.legend.push_back({withAlpha(kHull, 0.5f), "convex hull"});
  if (ov.pair)
    s.legend.push_back({kPair, "pair " + m.faces.at(size_t((*ov.pair)[0])).name + ", " +
                                   m.faces.at(size_t((*ov.pair)[1])).name});
  if (!ov.overlap.empty()) s.legend.push_back({kOverlap, "overlap polygon"});
  if (!ov.grasp_points.empty()) s.legend.push_back({kGrasp, "grasp points", LegendEntry::Shape::Dot});
  if (ov.grasp_axis) s.legend.push_back({kGrasp, "grasp axis", LegendEntry::Shape::Line});
  if (has_body) s.legend.push_back({withAlpha(kBody, 0.8f), "gripper: palm, fingers"});
  if (has_go) s.legend.push_back({withAlpha(kGo, 0.6f), "G_o (outside model)"});
  if (has_gi) s.legend.push_back({withAlpha(kGi, 0.7f), "G_i (inside model)"});
  if (has_pad) s.legend.push_back({kPad, "pads"});
  if (!ov.fail_vertices.empty() || !ov.fail_edges.empty() || !ov.fail_faces.empty() ||
      !ov.fail_gripper.empty())
    s.legend.push_back({kFail, "failing features"});
  if (!ov.highlight_faces.empty() || !ov.highlight_vertices.empty() || !ov.highlight_edges.empty())
    s.legend.push_back({kHighlight, "highlighted"});
  if (!ov.caption.empty()) s.notes.push_back(ov.caption);
  return s;
}

// ------------------------------------------------------------------ dual view

Scene buildDualScene(const DualModel& m, const Overlay& ov, const DualSceneOptions& o) {
  Scene s;
  buildDualScene(s, m, ov, o);
  return s;
}

void buildDualScene(Scene& s, const DualModel& m, const Overlay& ov, const DualSceneOptions& o) {
  if (o.plane) return void(s = buildPlaneDualScene(m, ov, o));
  // Every part is written again from the model; only the vectors' storage is kept (a drag of the
  // origin builds this scene at every step: a fresh 100 k-face scene is mostly page faults).
  for (auto* v : {&s.opaque, &s.translucent}) v->clear();
  for (auto* v : {&s.lines, &s.xray_lines}) v->clear();
  for (auto* v : {&s.points, &s.xray_points}) v->clear();
  s.decals.clear();
  s.labels.clear();
  s.legend.clear();
  s.notes.clear();
  s.title = "Dual view";
  const double r0 = dualCompressRadius(m, o);
  auto show = [&](const Vec3& p) { return compressDual(p, r0); };
  const int nf = int(m.faces.size());
  std::vector<int> pair;
  if (ov.pair) pair = {(*ov.pair)[0], (*ov.pair)[1]};
  double radius = 0;
  auto grow = [&](const Vec3& p) {
    if (p.allFinite()) radius = std::max(radius, p.norm());
  };

  const float pr = dualPointRadius(nf);
  {
    s.points.reserve(s.points.size() + size_t(nf));
    for (int f = 0; f < nf; ++f) {
      const Face& face = m.faces[size_t(f)];
      Vec3 p = show(face.dual);
      grow(p);
      Color c = face.sign > 0 ? kPlus : kMinus;
      float rad = pr;
      if (contains(ov.fail_faces, f)) c = kFail, rad = pr + 2.5f;
      addPoint(s.points, p, c, rad, makeId(IdKind::DualPoint, uint32_t(f)));
      if (contains(ov.highlight_faces, f))
        addHighlightDualPoint(s, p, rad, f);
    }
  }
  if (o.dual_edges) {
    const float w = m.edges.size() > 20000 ? 0.9f : 1.4f;
    const EdgeRule drawn(m, o.all_edges_up_to, o.feature_angle_deg);
    for (int e = 0; e < int(m.edges.size()); ++e) {
      const bool keep = contains(ov.fail_edges, e) || contains(ov.highlight_edges, e) || drawn(m, e);
      if (!keep) continue;
      const std::array<Vec3, 2> dual = m.dualEdge(e);  // the model's dual edge (§3.1.2)
      Vec3 a = show(dual[0]), b = show(dual[1]);
      if (contains(ov.fail_edges, e)) addLine(s.lines, a, b, kFail, 4.0f, makeId(IdKind::DualEdge, e));
      else if (contains(ov.highlight_edges, e)) addHighlightDualEdge(s, a, b, e);
      else addLine(s.lines, a, b, kDualEdge, w, makeId(IdKind::DualEdge, e));
    }
  }
  const bool dual_faces = o.dual_faces && int(m.vertices.size()) <= o.max_dual_faces;
  if (o.dual_faces && !dual_faces)
    s.notes.push_back("dual faces off: " + std::to_string(m.vertices.size()) + " vertices");
  if (dual_faces) {
    for (int v = 0; v < int(m.vertices.size()); ++v) {
      std::vector<Vec3> poly;
      for (const Vec3& d : m.dualFace(v)) poly.push_back(show(d));
      addPolygonFan(s.translucent, poly, kDualFace, makeId(IdKind::DualFace, uint32_t(v)));
    }
  }
  for (int v : ov.highlight_vertices) {
    if (v < 0 || v >= int(m.vertices.size())) continue;
    std::vector<Vec3> poly;
    for (const Vec3& d : m.dualFace(v)) poly.push_back(show(d));  // the model's dual face (§3.1.2)
    addHighlightDualFace(s, poly, v);
  }
  for (int v : ov.fail_vertices) {
    if (v < 0 || v >= int(m.vertices.size())) continue;
    std::vector<Vec3> poly;
    for (const Vec3& d : m.dualFace(v)) poly.push_back(show(d));
    addPolygonFan(s.translucent, poly, withAlpha(kFail, 0.30f), makeId(IdKind::DualFace, uint32_t(v)));
    for (size_t i = 0; i < poly.size(); ++i)
      addLine(s.lines, poly[i], poly[(i + 1) % poly.size()], kFail, 3.0f, makeId(IdKind::DualFace, uint32_t(v)));
  }
  if (o.polar && !m.hull.empty()) {
    const auto faces = polarFaces(m);
    // Polar edges number about the hull's edges; dense hulls keep only the feature ones.
    size_t polar_edges = 0;
    for (const auto& pf : faces) polar_edges += pf.size();
    const bool all = polar_edges / 2 <= size_t(o.all_edges_up_to);
    const double cos_feature = std::cos(o.feature_angle_deg * std::numbers::pi / 180.0);
    size_t fan_vertices = 0;
    for (const auto& pf : faces) fan_vertices += pf.size() > 2 ? 3 * (pf.size() - 2) : 0;
    s.translucent.reserve(s.translucent.size() + fan_vertices);
    std::vector<Vec3> poly;
    for (const auto& pf : faces) {
      poly.clear();
      for (int h : pf) poly.push_back(show(m.hull[size_t(h)].dual));
      // Polar faces are convex (the polar of a convex polytope is convex): a fan from one
      // corner needs n − 2 triangles.
      const uint32_t id = makeId(IdKind::Hull, uint32_t(pf[0]));
      for (size_t i = 1; i + 1 < poly.size(); ++i) addTriangle(s.translucent, poly[0], poly[i], poly[i + 1], kPolar, id);
      for (size_t i = 0; i < pf.size(); ++i) {
        int a = pf[i], b = pf[(i + 1) % pf.size()];
        // Each polar edge is shared by two polar faces, once in each direction: draw it once.
        if (a >= b) continue;
        if (!all && m.hull[size_t(a)].normal.dot(m.hull[size_t(b)].normal) > cos_feature) continue;
        addLine(s.lines, poly[i], poly[(i + 1) % pf.size()], kPolarEdge, 1.2f, makeId(IdKind::Hull, uint32_t(a)));
      }
    }
  }
  if (o.table && m.table_dual.allFinite() && m.table_dual.norm() > 0) {
    // The table plane's dual point (on −v, §5.5.2) coincides with the resting face's: mark it
    // with a diamond in the u-w plane around it rather than a second point on top.
    Vec3 t = show(m.table_dual);
    grow(t);
    const double k = 0.06 * std::max(t.norm(), 1e-9);
    const Vec3 c[4] = {t + Vec3(k, 0, 0), t + Vec3(0, 0, k), t - Vec3(k, 0, 0), t - Vec3(0, 0, k)};
    for (int i = 0; i < 4; ++i) addLine(s.lines, c[i], c[(i + 1) % 4], kTableDual, 2.2f, makeId(IdKind::Table, 0));
    if (o.labels) s.labels.push_back({t, "table", kTableDual, 0, 8, 16});
  }
  // Gripper dual model (§6.9): the dual points of the face planes of G_o and G_i, and the dual
  // edges of their box edges.
  bool has_gripper_dual = false;
  for (int g = 0; g < int(ov.gripper.size()); ++g) {
    const GripperBox& b = ov.gripper[size_t(g)];
    // The dual model is G_o's and G_i's (§6.9); of the body only a failing part is shown.
    if (b.part == GripperBox::Part::Pad) continue;
    if ((b.part == GripperBox::Part::Palm || b.part == GripperBox::Part::Finger) && !contains(ov.fail_gripper, g)) continue;
    const auto planes = boxPlanes(b);
    std::array<std::optional<Vec3>, 6> dual;
    const double clear = 1e-9 * std::max(m.diagonal, 1e-12);
    for (int f = 0; f < 6; ++f)
      if (std::abs(planes[size_t(f)].d) > clear) dual[size_t(f)] = show(dualPoint(planes[size_t(f)].n, planes[size_t(f)].d));
    const bool fail = contains(ov.fail_gripper, g);
    const Color pc = fail ? kFail : b.part == GripperBox::Part::Outside ? Color{0.50f, 0.22f, 0.72f, 1} : Color{0.80f, 0.60f, 0.05f, 1};
    const uint32_t id = makeId(IdKind::Gripper, uint32_t(g));
    for (int f = 0; f < 6; ++f)
      if (dual[size_t(f)]) {
        addPoint(s.points, *dual[size_t(f)], pc, pr - 0.5f, id);
        grow(*dual[size_t(f)]);
        has_gripper_dual = true;
      }
    for (int a = 0; a < 8; ++a)
      for (int bit = 1; bit < 8; bit <<= 1)
        if (!(a & bit)) {
          auto fs = boxEdgeFaces(a, a | bit);
          if (fs[0] >= 0 && fs[1] >= 0 && dual[size_t(fs[0])] && dual[size_t(fs[1])])
            addLine(s.lines, *dual[size_t(fs[0])], *dual[size_t(fs[1])], withAlpha(pc, 1), 1.0f, id);
        }
  }
  if (radius <= 0) radius = 1;
  // The pair (Cor. 2.3.6): parallel planes have dual points on one line through the dual
  // origin; draw that line and the two position vectors.
  if (ov.pair) {
    const int fa = (*ov.pair)[0], fb = (*ov.pair)[1];
    if (fa >= 0 && fb >= 0 && fa < nf && fb < nf) {
      Vec3 a = show(m.faces[size_t(fa)].dual), b = show(m.faces[size_t(fb)].dual);
      Vec3 dir = a.norm() > 0 ? Vec3(a.normalized()) : Vec3::UnitX();
      addLine(s.lines, -dir * radius * 1.1, dir * radius * 1.1, withAlpha(kPair, 1), 1.2f, makeId(IdKind::Axis, 4));
      addLine(s.xray_lines, Vec3::Zero(), a, {0.80f, 0.55f, 0.0f, 1}, 2.8f, makeId(IdKind::DualPoint, uint32_t(fa)));
      addLine(s.xray_lines, Vec3::Zero(), b, {0.80f, 0.55f, 0.0f, 1}, 2.8f, makeId(IdKind::DualPoint, uint32_t(fb)));
      for (int f : {fa, fb}) {
        const Face& face = m.faces[size_t(f)];
        addPoint(s.xray_points, show(face.dual), kPair, pr + 3.2f, makeId(IdKind::DualPoint, uint32_t(f)));
        addPoint(s.xray_points, show(face.dual), face.sign > 0 ? kPlus : kMinus, pr, makeId(IdKind::DualPoint, uint32_t(f)));
      }
    }
  }
  if (o.axes) {
    const char* names[3] = {"u", "v", "w"};
    const double len = 1.15 * radius;
    for (int k = 0; k < 3; ++k) {
      Vec3 tip = Vec3::Unit(k) * len;
      addLine(s.lines, -tip * 0.35, tip, kAxis[k], 2.0f, makeId(IdKind::Axis, uint32_t(k)));
      s.labels.push_back({tip * 1.06, names[k], kAxis[k]});
    }
    addPoint(s.xray_points, Vec3::Zero(), {0.1f, 0.1f, 0.1f, 1}, 3.5f, makeId(IdKind::Axis, 5));
  }
  // One label per dual point, naming every face that has it (coplanar faces share one, §3.1.1:
  // "B,C+"); the max_labels largest groups by face area when there are more.
  if (o.labels && o.max_labels > 0) {
    std::vector<std::vector<int>> groups = sharedDualPoints(m);
    std::vector<double> area(groups.size(), 0);
    for (size_t g = 0; g < groups.size(); ++g)
      for (int f : groups[g]) area[g] += m.faces[size_t(f)].area;
    std::vector<size_t> order(groups.size());
    for (size_t g = 0; g < order.size(); ++g) order[g] = g;
    // Largest first, equal areas in group order; only the first max_labels are sorted.
    auto larger = [&](size_t a, size_t b) { return area[a] > area[b] || (area[a] == area[b] && a < b); };
    const size_t keep = std::min(order.size(), size_t(o.max_labels));
    std::partial_sort(order.begin(), order.begin() + std::ptrdiff_t(keep), order.end(), larger);
    order.resize(keep);
    for (size_t g : order) {
      const std::vector<int>& faces = groups[g];
      Label l{show(m.faces[size_t(faces[0])].dual), dualPointLabel(m, faces), kText,
              makeId(IdKind::DualPoint, uint32_t(faces[0])), pr + 4, 0};
      for (size_t k = 1; k < faces.size(); ++k) l.also_anchors.push_back(makeId(IdKind::DualPoint, uint32_t(faces[k])));
      l.priority = float(area[g]);
      s.labels.push_back(std::move(l));
    }
    if (order.size() < groups.size())
      s.notes.push_back("labels on the " + std::to_string(order.size()) + " largest of " +
                        std::to_string(groups.size()) + " dual points");
  } else if (o.labels) {
    s.notes.push_back("dual point labels off: " + std::to_string(nf) + " faces");
  }
  s.radius = radius * 1.2;
  s.legend.push_back({kPlus, "dual point, sign +", LegendEntry::Shape::Dot});
  s.legend.push_back({kMinus, "dual point, sign -", LegendEntry::Shape::Dot});
  if (o.dual_edges) s.legend.push_back({kDualEdge, "dual edges", LegendEntry::Shape::Line});
  if (dual_faces) s.legend.push_back({withAlpha(kDualFace, 0.5f), "dual faces (one per vertex)"});
  if (o.polar && !m.hull.empty()) s.legend.push_back({withAlpha(kPolar, 0.6f), "polar of the hull"});
  if (o.table) s.legend.push_back({kTableDual, "table plane (diamond)", LegendEntry::Shape::Line});
  if (o.axes) s.legend.push_back({{0.1f, 0.1f, 0.1f, 1}, "dual origin", LegendEntry::Shape::Dot});
  if (ov.pair) s.legend.push_back({kPair, "pair: line through the origin", LegendEntry::Shape::Line});
  if (has_gripper_dual) s.legend.push_back({{0.50f, 0.22f, 0.72f, 1}, "gripper dual points", LegendEntry::Shape::Dot});
  if (!ov.fail_vertices.empty() || !ov.fail_edges.empty() || !ov.fail_faces.empty())
    s.legend.push_back({kFail, "failing features"});
  if (!ov.highlight_faces.empty() || !ov.highlight_vertices.empty() || !ov.highlight_edges.empty())
    s.legend.push_back({kHighlight, "highlighted", LegendEntry::Shape::Dot});
  for (std::string& n : compressionNotes(r0)) s.notes.push_back(std::move(n));
}

std::vector<std::string> compressionNotes(double r0, bool lines_bend) {
  if (!(r0 > 0)) return {"no radial compression (true scale)"};
  char buf[128];
  std::snprintf(buf, sizeof buf, "radial compression beyond r0 = %.3g:", r0);
  std::vector<std::string> out = {buf, "|p| -> r0(1 + ln(|p|/r0)), directions kept"};
  if (lines_bend) {
    out.back() += ";";
    out.push_back("so dual lines bend beyond r0");
  }
  return out;
}

}  // namespace dg::render
