// The streamed model document: byte for byte the tree's dump(1), and without the vertex lists.
#include <gtest/gtest.h>

#include <numbers>
#include <sstream>

#include "app/model_json.h"
#include "core/dual_model.h"

using namespace dg;

TEST(ModelJsonStream, EqualsTheTreeDump) {
  for (const char* f : {"cube.obj", "fig1-offcentre-notch.obj", "through-hole-block.obj", "fig12-comb.obj"}) {
    SCOPED_TRACE(f);
    const DualModel m = loadDualModel(std::string(DUALGRASP_SOURCE_DIR) + "/assets/" + f);
    std::ostringstream out;
    app::writeModelJson(out, m);
    EXPECT_EQ(out.str(), app::modelJson(m).dump(1) + "\n");
    std::ostringstream brief;
    app::writeModelJson(brief, m, app::ModelJsonOptions{false});
    app::Json b = app::Json::parse(brief.str());
    app::Json full = app::modelJson(m);
    full.erase("vertices");
    full.erase("edges");
    EXPECT_EQ(b, full);
  }
}

TEST(ModelJsonStream, ThousandsOfFacesEqualTheTreeDump) {
  // An ellipsoid of latitude rings, every other ring turned by half a step, so that nearly every
  // triangle is its own face: a document of tens of thousands of elements, far beyond the
  // writer's 64 KB buffer, still byte for byte the tree's dump.
  const int rings = 60, per_ring = 200;
  TriangleMesh mesh;
  mesh.positions.push_back(Vec3(0, 0, 30));
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < per_ring; ++s) {
      const double th = std::numbers::pi * r / rings, ph = 2 * std::numbers::pi * (s + 0.5 * (r % 2)) / per_ring;
      mesh.positions.push_back(Vec3(60 * std::sin(th) * std::cos(ph), 45 * std::sin(th) * std::sin(ph), 30 * std::cos(th)));
    }
  mesh.positions.push_back(Vec3(0, 0, -30));
  const int south = int(mesh.positions.size()) - 1;
  auto at = [&](int r, int s) { return 1 + (r - 1) * per_ring + (s % per_ring); };
  for (int s = 0; s < per_ring; ++s) mesh.triangles.push_back({0, at(1, s), at(1, s + 1)});
  for (int r = 1; r + 1 < rings; ++r)
    for (int s = 0; s < per_ring; ++s) {
      // Each band's quads split along the diagonal that follows the half-step turn.
      const int a = at(r, s), b = at(r, s + 1), c = at(r + 1, s), d = at(r + 1, s + 1);
      if (r % 2) {
        mesh.triangles.push_back({a, c, d});
        mesh.triangles.push_back({a, d, b});
      } else {
        mesh.triangles.push_back({a, c, b});
        mesh.triangles.push_back({b, c, d});
      }
    }
  for (int s = 0; s < per_ring; ++s) mesh.triangles.push_back({south, at(rings - 1, s + 1), at(rings - 1, s)});
  const DualModel m = buildDualModel(prepareMesh(mesh, "ellipsoid"));
  ASSERT_GT(m.faces.size(), 20000u);
  ASSERT_GT(m.edges.size(), 30000u);
  std::ostringstream out;
  app::writeModelJson(out, m);
  EXPECT_EQ(out.str(), app::modelJson(m).dump(1) + "\n");
}
