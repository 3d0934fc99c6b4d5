#include "render/highlight_scene.h"

#include <algorithm>
#include <cstdint>

#include "render/ids.h"
#include "render/palette.h"
#include "render/plane_scene.h"

namespace dg::render {
namespace {
bool has(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }
}  // namespace

float dualPointRadius(int nf) { return nf > 2000 ? 2.0f : nf > 300 ? 3.0f : 4.6f; }

// X-ray: each highlighted feature of the real view is also drawn thin over everything, so one
// hidden behind nearer geometry (the notch wall E of Fig. 1) still shows where it is; where it
// is in sight the depth-tested drawing covers the thin one.
void addHighlightEdge(Scene& real, const DualModel& m, int e) {
  const Edge& edge = m.edges[size_t(e)];
  const Vec3 &a = m.vertices.at(size_t(edge.vertices[0])).position, &b = m.vertices.at(size_t(edge.vertices[1])).position;
  addLine(real.lines, a, b, palette::kHighlight, 4.0f, makeId(IdKind::Edge, std::uint32_t(e)));
  addLine(real.xray_lines, a, b, palette::kHighlight, 2.0f, makeId(IdKind::Edge, std::uint32_t(e)));
}

void addHighlightVertex(Scene& real, const DualModel& m, int v) {
  addPoint(real.points, m.vertices[size_t(v)].position, palette::kHighlight, 5.5f, makeId(IdKind::Vertex, std::uint32_t(v)));
  addPoint(real.xray_points, m.vertices[size_t(v)].position, palette::kHighlight, 3.5f, makeId(IdKind::Vertex, std::uint32_t(v)));
}

void addHighlightFaceOutline(Scene& real, const DualModel& m, int f) {
  const std::uint32_t id = makeId(IdKind::Face, std::uint32_t(f));
  for (const auto& loop : m.faces[size_t(f)].loops)
    for (size_t k = 0; k < loop.size(); ++k)
      addLine(real.xray_lines, m.vertices.at(size_t(loop[k])).position, m.vertices.at(size_t(loop[(k + 1) % loop.size()])).position,
              palette::kHighlight, 2.0f, id);
}

void addHighlightDualPoint(Scene& dual, const Vec3& shown, float radius, int f) {
  addPoint(dual.points, shown, palette::kHighlight, radius + 3.0f, makeId(IdKind::DualPoint, std::uint32_t(f)));
}

void addHighlightDualEdge(Scene& dual, const Vec3& a, const Vec3& b, int e) {
  addLine(dual.lines, a, b, palette::kHighlight, 3.5f, makeId(IdKind::DualEdge, std::uint32_t(e)));
}

void addHighlightDualFace(Scene& dual, const std::vector<Vec3>& poly, int v) {
  const std::uint32_t id = makeId(IdKind::DualFace, std::uint32_t(v));
  Color fill = palette::kHighlight;
  fill[3] = 0.30f;
  addPolygonFan(dual.translucent, poly, fill, id);
  for (size_t i = 0; i < poly.size(); ++i)
    addLine(dual.lines, poly[i], poly[(i + 1) % poly.size()], palette::kHighlight, 3.0f, id);
}

HighlightScenes buildHighlightScenes(const DualModel& m, const Overlay& base, const std::vector<int>& faces,
                                     const std::vector<int>& vertices, const std::vector<int>& edges,
                                     const DualSceneOptions& o) {
  HighlightScenes h;
  if (o.plane) {  // the 2-D mode's highlight (render/plane_scene.h)
    addPlaneHighlight(h.real, h.dual, m, faces, edges, o);
    h.any = !faces.empty() || !edges.empty();
    return h;
  }
  const double r0 = dualCompressRadius(m, o);
  auto show = [&](const Vec3& p) { return compressDual(p, r0); };
  const int nf = int(m.faces.size());
  const float pr = dualPointRadius(nf);
  for (int f : faces) {
    if (f < 0 || f >= nf) continue;
    h.any = true;
    addHighlightFaceOutline(h.real, m, f);
    addHighlightDualPoint(h.dual, show(m.faces[size_t(f)].dual), pr + (has(base.fail_faces, f) ? 2.5f : 0.0f), f);
  }
  for (int e : edges) {
    if (e < 0 || e >= int(m.edges.size())) continue;
    h.any = true;
    if (has(base.fail_edges, e)) continue;  // drawn as a failure, which wins
    addHighlightEdge(h.real, m, e);
    if (o.dual_edges) {
      const std::array<Vec3, 2> dual = m.dualEdge(e);  // the model's dual edge (§3.1.2)
      addHighlightDualEdge(h.dual, show(dual[0]), show(dual[1]), e);
    }
  }
  for (int v : vertices) {
    if (v < 0 || v >= int(m.vertices.size())) continue;
    h.any = true;
    addHighlightVertex(h.real, m, v);
    std::vector<Vec3> poly;
    for (const Vec3& d : m.dualFace(v)) poly.push_back(show(d));  // the model's dual face (§3.1.2)
    addHighlightDualFace(h.dual, poly, v);
  }
  return h;
}

}  // namespace dg::render
