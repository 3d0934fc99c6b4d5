// The polar of the hull that the dual view draws (§5.6): one face per hull vertex q, holding
// the dual points of the facets around q, which lie in q's dual plane (q·P' = 1), in convex
// counter-clockwise order seen from outside; together a closed polytope (Euler: V − E + F = 2).
#include <gtest/gtest.h>

#include <array>
#include <map>
#include <set>
#include <string>

#include "core/dual_model.h"
#include "hand_models.h"
#include "render/model_scene.h"

using namespace dg;

namespace {

void expectPolarOfHull(const DualModel& m) {
  const auto faces = render::polarFaces(m);
  // Hull vertices: polygon corners where three or more facets meet (a corner on two facets
  // only lies on an edge of the hull and is no vertex of it).
  std::map<std::array<double, 3>, int> facets_at;
  for (const HullFacet& h : m.hull)
    for (const Vec3& p : h.polygon) ++facets_at[{p.x(), p.y(), p.z()}];
  size_t vertices = 0;
  for (const auto& [p, n] : facets_at) vertices += n >= 3;
  ASSERT_EQ(faces.size(), vertices);
  size_t sides = 0;
  for (const auto& f : faces) {
    ASSERT_GE(f.size(), 3u);
    sides += f.size();
    // The hull vertex these facets share: the one corner common to all their polygons.
    auto cornersOf = [&](int h) {
      std::set<std::array<double, 3>> c;
      for (const Vec3& p : m.hull[size_t(h)].polygon) c.insert({p.x(), p.y(), p.z()});
      return c;
    };
    std::set<std::array<double, 3>> common = cornersOf(f[0]);
    for (int h : f) {
      const auto mine = cornersOf(h);
      std::set<std::array<double, 3>> keep;
      for (const auto& c : common)
        if (mine.count(c)) keep.insert(c);
      common = keep;
    }
    ASSERT_EQ(common.size(), 1u);
    const Vec3 q((*common.begin())[0], (*common.begin())[1], (*common.begin())[2]);
    for (int h : f) EXPECT_NEAR(q.dot(m.hull[size_t(h)].dual), 1.0, 1e-9);
    for (size_t k = 0; k < f.size(); ++k) {
      const Vec3 a = m.hull[size_t(f[k])].dual, b = m.hull[size_t(f[(k + 1) % f.size()])].dual,
                 c = m.hull[size_t(f[(k + 2) % f.size()])].dual;
      EXPECT_GT((b - a).cross(c - b).dot(q), 0) << "polar face turns right";
    }
  }
  ASSERT_EQ(sides % 2, 0u);
  EXPECT_EQ(int(m.hull.size()) - int(sides / 2) + int(faces.size()), 2);
}

}  // namespace

TEST(Polar, OfABoxIsAnOctahedron) {
  const DualModel m = dg::testing::boxModel(Vec3(-1, -2, -3), Vec3(3, 2, 1));
  expectPolarOfHull(m);
  EXPECT_EQ(render::polarFaces(m).size(), 8u);
  for (const auto& f : render::polarFaces(m)) EXPECT_EQ(f.size(), 3u);
}

TEST(Polar, OfBuiltModelsConvexOrNot) {
  for (const char* name : {"cube.obj", "convex-polyhedron.obj", "l-block.obj", "fig12-comb.obj"}) {
    SCOPED_TRACE(name);
    const DualModel m = loadDualModel(std::string(DUALGRASP_SOURCE_DIR) + "/assets/" + name);
    ASSERT_FALSE(m.hull.empty());
    ASSERT_EQ(m.hull[0].polygon_ids.size(), m.hull[0].polygon.size());  // polarFaces keys hull vertices by these
    expectPolarOfHull(m);
  }
}

TEST(Polar, OfANonConvexObjectsHull) {
  const DualModel m = dg::testing::lPrism();
  ASSERT_FALSE(m.convex);
  expectPolarOfHull(m);
}
