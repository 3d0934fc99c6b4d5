// The 2-D mode's scenes (render/plane_scene.h) of the Fig. 1 section (assets/fig1-section.poly):
// one dual point per edge in w = 0 and nothing of the caps, one shared labelled dual point for
// the collinear B and C ("B,C+", the 3-D label rule), one dual line per vertex, and a rendered
// snapshot whose ID pass shows every edge and every dual point where they project.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "core/dual_model.h"
#include "core/feature_names.h"
#include "core/polygon.h"
#include "render/ids.h"
#include "render/plane_scene.h"
#include "render/snapshot.h"
#include "render_fixture.h"

using namespace dg;
using namespace dg::render;
using dg::testing::gl;

namespace {

const DualModel& section() {
  static const DualModel m = loadDualModel(DUALGRASP_SOURCE_DIR "/assets/fig1-section.poly");
  return m;
}

template <class T>
std::map<IdKind, int> kinds(const std::vector<T>& items) {
  std::map<IdKind, int> n;
  for (const T& i : items) ++n[idKind(i.id)];
  return n;
}

TEST(PlaneScene, DualViewShowsOneSignedPointPerEdgeAndOneLinePerVertex) {
  const DualModel& m = section();
  DualSceneOptions o;
  o.plane = true;
  const Scene s = buildDualScene(m, {}, o);
  const PolygonSection sec = polygonSection(m);
  ASSERT_EQ(sec.edges.size(), 8u);
  EXPECT_EQ(kinds(s.points)[IdKind::DualPoint], 8) << "the caps' dual points must be left out";
  std::set<uint32_t> dual_lines;  // a dual line bent by the compression is a polyline: count ids
  for (const LineInstance& l : s.lines)
    if (idKind(l.id) == IdKind::DualEdge) dual_lines.insert(l.id);
  EXPECT_EQ(dual_lines.size(), 8u) << "one dual line per vertex";
  for (uint32_t id : dual_lines) EXPECT_TRUE(sec.is_vertex[idIndex(id)]);
  for (const PointInstance& p : s.points)
    if (idKind(p.id) == IdKind::DualPoint) {
      EXPECT_TRUE(sec.is_edge[idIndex(p.id)]);
      EXPECT_NEAR(p.center[2], 0.0f, 1e-7f) << "a 2-D dual point lies in w = 0";
    }
  // Labels: one per distinct dual point, B and C sharing "B,C+", the signs of Fig. 1.
  std::multiset<std::string> texts;
  for (const Label& l : s.labels) texts.insert(l.text);
  for (const char* want : {"B,C+", "D+", "E-", "F-", "G+", "H+", "I+"}) EXPECT_EQ(texts.count(want), 1u) << want;
  EXPECT_EQ(texts.count("B+"), 0u);
  EXPECT_EQ(texts.count("C+"), 0u);
  EXPECT_EQ(texts.count("top+") + texts.count("bottom+") + texts.count("top-") + texts.count("bottom-"), 0u);
}

TEST(PlaneScene, RealViewShowsTheEdgesAsLinesAndTheVerticesAsPoints) {
  const DualModel& m = section();
  RealSceneOptions o;
  o.plane = true;
  const Scene s = buildRealScene(m, {}, o);
  EXPECT_EQ(kinds(s.lines)[IdKind::Face], 8);
  EXPECT_EQ(kinds(s.points)[IdKind::Edge], 8);
  // The notch floor's two corners are the concave vertices.
  int concave = 0;
  for (const int e : polygonSection(m).vertices) concave += !m.edges[size_t(e)].convex;
  EXPECT_EQ(concave, 2);
  for (const TriangleVertex& v : s.opaque) EXPECT_EQ(v.id, 0u) << "the inside is no feature with a dual";
  std::set<std::string> names;
  for (const Label& l : s.labels) names.insert(l.text);
  for (const char* n : {"B", "C", "D", "E", "F", "G", "H", "I"}) EXPECT_TRUE(names.count(n)) << n;
  EXPECT_FALSE(names.count("top"));
}

// The whole dual line of a vertex Q is {u : Q·u = 1} (Remark 2.3.4): uncompressed, every sample
// satisfies it, and it reaches beyond the two dual points of the vertex's edges.
TEST(PlaneScene, VertexDualLineIsTheDualOfThePoint) {
  const DualModel& m = section();
  const PolygonSection sec = polygonSection(m);
  for (int e : sec.vertices) {
    const Vec3 q = sec.point(m, e);
    const std::vector<Vec3> line = vertexDualLine(m, e, 0.0, 0.5);
    ASSERT_GE(line.size(), 10u);
    double reach = 0;
    for (const Vec3& u : line) {
      EXPECT_NEAR(q.dot(u), 1.0, 1e-9) << edgeLabel(m, e);
      reach = std::max(reach, u.norm());
    }
    for (const Vec3& d : m.dualEdge(e)) EXPECT_GE(reach, d.norm());
  }
}

TEST(PlaneScene, SnapshotIdPassShowsEveryEdgeAndDualPointWhereTheyProject) {
  DG_REQUIRE_GL();
  const DualModel& m = section();
  SnapshotOptions o;
  o.width = 1000;
  o.height = 500;
  usePlaneView(o);
  ASSERT_TRUE(o.real.plane && o.dual.plane && o.orthographic);
  Snapshot s = renderSnapshot(*gl().renderer, m, {}, o);
  dg::testing::keep(s.frame.color, "plane_fig1_section");
  const PolygonSection sec = polygonSection(m);
  const double r0 = dualCompressRadius(m, o.dual);
  std::set<uint32_t> seen;
  for (uint32_t id : s.frame.ids.ids) seen.insert(id);
  for (int f : sec.edges) {
    EXPECT_TRUE(seen.count(makeId(IdKind::Face, uint32_t(f)))) << m.faces[size_t(f)].name;
    Vec2 px;
    ASSERT_TRUE(s.dual->project(compressDual(m.faces[size_t(f)].dual, r0), px));
    const uint32_t id = s.frame.ids.ids[size_t(std::lround(px.y())) * size_t(s.frame.ids.width) + size_t(std::lround(px.x()))];
    // B and C share one point: either id may be on top.
    const bool shared = m.faces[size_t(f)].name == "B" || m.faces[size_t(f)].name == "C";
    if (shared) EXPECT_EQ(idKind(id), IdKind::DualPoint);
    else EXPECT_EQ(id, makeId(IdKind::DualPoint, uint32_t(f))) << m.faces[size_t(f)].name;
  }
  for (int c : sec.caps) {
    EXPECT_FALSE(seen.count(makeId(IdKind::Face, uint32_t(c))));
    EXPECT_FALSE(seen.count(makeId(IdKind::DualPoint, uint32_t(c))));
  }
  // The real view looks at the plane from the file's +z, x to the right: vertex H/I (30, -20)
  // lies right of and below vertex C/D (-30, 20).
  const auto at = [&](const char* a, const char* b) {
    for (int e : sec.vertices) {
      const std::string l = edgeLabel(m, e);
      if (l == std::string(a) + "/" + b || l == std::string(b) + "/" + a) {
        Vec2 px;
        s.real->project(sec.point(m, e), px);
        return px;
      }
    }
    ADD_FAILURE() << a << "/" << b;
    return Vec2(0, 0);
  };
  const Vec2 hi = at("H", "I"), cd = at("C", "D");
  EXPECT_GT(hi.x(), cd.x() + 100);
  EXPECT_GT(hi.y(), cd.y() + 50);
}

}  // namespace
