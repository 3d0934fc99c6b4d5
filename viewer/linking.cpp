#include "viewer/linking.h"

#include <algorithm>

#include "render/ids.h"
#include "viewer/numbers.h"
#include "core/feature_names.h"
#include "core/polygon.h"

namespace dg::viewer {

Link linkOf(const DualModel& m, std::uint32_t id) {
  using render::IdKind;
  Link l;
  const int k = int(render::idIndex(id));
  switch (render::idKind(id)) {
    case IdKind::Face:
    case IdKind::DualPoint:
    case IdKind::Overlap:
      if (k < int(m.faces.size())) l.face = k;
      break;
    case IdKind::Vertex:
    case IdKind::DualFace:
      if (k < int(m.vertices.size())) l.vertex = k;
      break;
    case IdKind::Edge:
    case IdKind::DualEdge:
      if (k < int(m.edges.size())) l.edge = k;
      break;
    default: break;
  }
  return l;
}

std::string faceLabel(const DualModel& m, int f) {
  if (f >= 0 && f < int(m.faces.size())) return m.faces[size_t(f)].name;
  return "f" + std::to_string(f);
}

std::string describeLink(const DualModel& m, const Link& l) {
  if (isPolygonFile(m.source) && (l.face >= 0 || l.edge >= 0)) {
    // A polygon (core/polygon.h): its edges are side faces, its vertices vertical edges.
    const PolygonSection s = polygonSection(m);
    if (l.face >= 0 && s.is_edge[size_t(l.face)]) {
      const Face& f = m.faces[size_t(l.face)];
      return "edge " + f.name + " of the polygon: its line's dual point " + f.name + "' = (" + num(f.dual.x()) + ", " +
             num(f.dual.y()) + "), sign " +
             (f.sign > 0 ? "+" : "-") + "\ndistance of the line from the origin 1/|" + f.name + "'| = " + num(planeDistance(f.dual));
    }
    if (l.edge >= 0 && s.is_vertex[size_t(l.edge)]) {
      const Edge& e = m.edges[size_t(l.edge)];
      const Vec3 q = s.point(m, l.edge);  // about the origin (model frame)
      return "vertex " + edgeLabel(m, l.edge) + " of the polygon at (" + num(q.x()) + ", " + num(q.y()) + ") from the origin (" +
             (e.convex ? "convex" : "concave") + ")\ndual line through " + faceLabel(m, e.faces[0]) + "' and " +
             faceLabel(m, e.faces[1]) + "' (Remark 2.3.4)";
    }
  }
  if (l.face >= 0) {
    const Face& f = m.faces[size_t(l.face)];
    return "face " + f.name + " (id " + std::to_string(l.face) + "): dual " + vec(f.dual) + ", sign " +
           (f.sign > 0 ? "+" : "-") + ", distance " + num(planeDistance(f.dual)) + (f.on_hull ? ", on hull" : "") +
           "\narea " + num(f.area) + (l.face == m.rest_face ? ", resting face" : "");
  }
  if (l.vertex >= 0) {
    const Vertex& v = m.vertices[size_t(l.vertex)];
    std::string fs;
    for (int f : v.faces) fs += (fs.empty() ? "" : " ") + faceLabel(m, f);
    return "vertex " + vertexLabel(m, l.vertex) + " (id " + std::to_string(l.vertex) + ") at " + vec(v.position) + "\ndual face through " + fs;
  }
  if (l.edge >= 0) {
    const Edge& e = m.edges[size_t(l.edge)];
    return "edge " + std::to_string(l.edge) + " (vertices " + std::to_string(e.vertices[0]) + "-" +
           std::to_string(e.vertices[1]) + ", " + (e.convex ? "convex" : "concave") + ")\ndual edge " +
           faceLabel(m, e.faces[0]) + "'-" + faceLabel(m, e.faces[1]) + "'";
  }
  return "";
}

void highlight(render::Overlay& ov, const Link& l) {
  if (l.face >= 0) ov.highlight_faces.push_back(l.face);
  if (l.vertex >= 0) ov.highlight_vertices.push_back(l.vertex);
  if (l.edge >= 0) ov.highlight_edges.push_back(l.edge);
}

// ---- highlight without rebuilding --------------------------------------------------------------

namespace {
bool has(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }
}  // namespace

std::vector<int> highlightedFaces(const render::Overlay& base, const std::vector<Link>& links) {
  std::vector<int> out;
  for (const Link& l : links)
    if (l.face >= 0 && !has(base.fail_faces, l.face)) out.push_back(l.face);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

render::HighlightScenes highlightScenes(const DualModel& m, const render::Overlay& base, const std::vector<Link>& links,
                                        const render::DualSceneOptions& o) {
  std::vector<int> faces, vertices, edges;
  for (const Link& l : links) {
    if (l.face >= 0 && !has(faces, l.face)) faces.push_back(l.face);
    if (l.vertex >= 0 && !has(vertices, l.vertex)) vertices.push_back(l.vertex);
    if (l.edge >= 0 && !has(edges, l.edge)) edges.push_back(l.edge);
  }
  return render::buildHighlightScenes(m, base, faces, vertices, edges, o);
}

std::vector<FaceRun> faceRuns(const render::Scene& real) {
  std::vector<FaceRun> runs;
  const auto& v = real.opaque;
  for (size_t i = 0; i < v.size();) {
    const std::uint32_t id = v[i].id;
    size_t j = i + 1;
    while (j < v.size() && v[j].id == id) ++j;
    if (render::idKind(id) == render::IdKind::Face) runs.push_back({int(render::idIndex(id)), int(i), int(j - i)});
    i = j;
  }
  std::stable_sort(runs.begin(), runs.end(), [](const FaceRun& a, const FaceRun& b) { return a.face < b.face; });
  return runs;
}

std::pair<size_t, size_t> runsOf(const std::vector<FaceRun>& runs, int f) {
  auto lo = std::lower_bound(runs.begin(), runs.end(), f, [](const FaceRun& r, int x) { return r.face < x; });
  auto hi = std::upper_bound(lo, runs.end(), f, [](int x, const FaceRun& r) { return x < r.face; });
  return {size_t(lo - runs.begin()), size_t(hi - runs.begin())};
}

}  // namespace dg::viewer
