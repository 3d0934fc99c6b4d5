// The steps of prepareMesh (core/mesh_steps.h) one at a time, on meshes checked by hand: a
// cube of side 2 (volume 8), two cubes, two tetrahedra sharing a corner, one lone triangle.
#include <gtest/gtest.h>

#include <string>

#include "core/mesh_steps.h"
#include "mesh_factory.h"

using namespace dg;
using namespace dg::mesh_steps;
using namespace dg::test;

namespace {

// Tetrahedron (a, b, c, d) with outward triangles when (b − a) × (c − a) · (d − a) > 0.
void addTetrahedron(TriangleMesh& m, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, int shared = -1) {
  int ia = shared;
  if (ia < 0) {
    ia = int(m.positions.size());
    m.positions.push_back(a);
  }
  const int ib = int(m.positions.size());
  m.positions.push_back(b);
  m.positions.push_back(c);
  m.positions.push_back(d);
  const int ic = ib + 1, id = ib + 2;
  m.triangles.insert(m.triangles.end(), {{ia, ic, ib}, {ia, ib, id}, {ia, id, ic}, {ib, ic, id}});
}

TriangleMesh twoCubes() {
  TriangleMesh m = box(Vec3(0, 0, 0), Vec3(1, 1, 1));  // volume 1, first in the file
  const TriangleMesh big = box(Vec3(5, 0, 0), Vec3(7, 2, 2));  // volume 8
  const int base = int(m.positions.size());
  m.positions.insert(m.positions.end(), big.positions.begin(), big.positions.end());
  for (auto t : big.triangles) m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  return m;
}

}  // namespace

// Step 1: points within the tolerance of an earlier welded point join it; ids by first
// occurrence, positions of the first point.
TEST(MeshSteps, WeldJoinsPointsWithinTheTolerance) {
  const double tol = 1e-3;
  const std::vector<Vec3> pts = {{0, 0, 0}, {0.4e-3, 0, 0}, {1, 1, 1}, {2e-3, 0, 0}, {1, 1, 1 + 0.9e-3}};
  std::vector<Vec3> welded;
  const std::vector<int> map = weldVertices(pts, tol, std::sqrt(3.0), welded);
  EXPECT_EQ(map, (std::vector<int>{0, 0, 1, 2, 1}));
  ASSERT_EQ(welded.size(), 3u);
  EXPECT_EQ(welded[0], pts[0]);
  EXPECT_EQ(welded[1], pts[2]);
  EXPECT_EQ(welded[2], pts[3]);
}

// Step 2: a triangle that repeats a welded vertex and one of zero area drop out and are counted.
TEST(MeshSteps, DegenerateTrianglesAreDropped) {
  const std::vector<Vec3> pos = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}};
  const TriangleList tris = {{0, 1, 2}, {0, 0, 2}, {0, 1, 3}};  // (0, 1, 3) is collinear
  int degenerate = 0;
  const TriangleList kept = weldedTriangles(tris, {0, 1, 2, 3}, pos, 1e-12, &degenerate);
  EXPECT_EQ(kept, (TriangleList{{0, 1, 2}}));
  EXPECT_EQ(degenerate, 2);
}

// Step 3: a lone triangle has three open edges; the message names the first one's midpoint.
TEST(MeshSteps, EdgeDefectsAreCountedAndLocated) {
  const TriangleList tri = {{0, 1, 2}};
  const std::vector<Vec3> pos = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}};
  const HalfEdges he = matchHalfEdges(tri, 3);
  EXPECT_EQ(he.defects.open, 3);
  EXPECT_EQ(he.defects.non_manifold, 0);
  EXPECT_EQ(manifoldDefects(he.defects, tri, pos),
            "not a closed 2-manifold solid: 0 non-manifold edges, 3 open edges (one at (1, 0, 0))");
  // The cube: every half-edge has its twin, and twins run the other way.
  const TriangleMesh c = box(Vec3(-1, -1, -1), Vec3(1, 1, 1));
  const HalfEdges ce = matchHalfEdges(c.triangles, int(c.positions.size()));
  EXPECT_EQ(ce.defects.count(), 0);
  for (int h = 0; h < 36; ++h) {
    const int t = ce.twin[size_t(h)];
    ASSERT_GE(t, 0);
    EXPECT_EQ(ce.twin[size_t(t)], h);
    EXPECT_EQ(halfEdgeFrom(c.triangles, t), halfEdgeTo(c.triangles, h));
    EXPECT_EQ(halfEdgeTo(c.triangles, t), halfEdgeFrom(c.triangles, h));
  }
}

// Step 4: two tetrahedra touching at one corner: that corner is split into two vertices.
TEST(MeshSteps, PinchedVertexIsSplitPerFan) {
  TriangleMesh m;
  addTetrahedron(m, Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1));
  addTetrahedron(m, Vec3(0, 0, 0), Vec3(-1, 0, 0), Vec3(0, 0, -1), Vec3(0, -1, 0), 0);
  ASSERT_EQ(m.positions.size(), 7u);
  const HalfEdges he = matchHalfEdges(m.triangles, 7);
  ASSERT_EQ(he.defects.count(), 0);
  TriangleList tri = m.triangles;
  std::vector<Vec3> pos = m.positions;
  EXPECT_EQ(splitPinchedVertices(tri, pos, he), 1);
  ASSERT_EQ(pos.size(), 8u);
  EXPECT_EQ(pos[7], Vec3(0, 0, 0));
  // The first tetrahedron keeps vertex 0, the second uses the new vertex 7.
  for (size_t t = 0; t < 3; ++t) EXPECT_EQ(tri[t][0], 0);  // the triangles at the corner
  for (size_t t = 4; t < 7; ++t) EXPECT_EQ(tri[t][0], 7);
  // Without the split the two tetrahedra are one body; with it they are two.
  EXPECT_EQ(connectedBodies(tri, matchHalfEdges(tri, 8).twin).count, 2);
}

// Steps 5–8 on two cubes: two bodies in file order; volumes ×6 of 1 and 8; the larger first;
// an inward body extracted outward.
TEST(MeshSteps, BodiesMeasuredOrderedAndExtracted) {
  TriangleMesh m = twoCubes();
  for (size_t t = 12; t < 24; ++t) std::swap(m.triangles[t][1], m.triangles[t][2]);  // the big one inward
  const HalfEdges he = matchHalfEdges(m.triangles, int(m.positions.size()));
  const Bodies bodies = connectedBodies(m.triangles, he.twin);
  ASSERT_EQ(bodies.count, 2);
  for (size_t t = 0; t < 24; ++t) EXPECT_EQ(bodies.of[t], t < 12 ? 0 : 1);
  const std::vector<BodyMeasure> acc = measureBodies(m.triangles, m.positions, bodies);
  EXPECT_NEAR(acc[0].v6, 6.0, 1e-12);
  EXPECT_NEAR(acc[1].v6, -48.0, 1e-12);
  EXPECT_EQ(acc[1].triangles, 12);
  EXPECT_EQ(acc[1].vertices, 8);
  EXPECT_EQ(acc[1].lo, Vec3(5, 0, 0));
  EXPECT_EQ(acc[1].hi, Vec3(7, 2, 2));
  EXPECT_NEAR(acc[1].info().volume, 8.0, 1e-12);
  EXPECT_EQ(bodiesByVolume(acc), (std::vector<int>{1, 0}));
  // Equal volumes keep the file's order.
  std::vector<BodyMeasure> same(3);
  for (auto& b : same) b.v6 = 6;
  EXPECT_EQ(bodiesByVolume(same), (std::vector<int>{0, 1, 2}));

  TriangleMesh out;
  extractBody(m.triangles, m.positions, bodies, 1, acc[1].v6 < 0, out);
  ASSERT_EQ(out.triangles.size(), 12u);
  ASSERT_EQ(out.positions.size(), 8u);
  EXPECT_NEAR(signedVolume(out), 8.0, 1e-12);  // outward again
  EXPECT_EQ(out.triangles[0][0], 0);           // renumbered from 0 by first occurrence
}

// Step 8': the twins carried over to an extracted body are those a new matching finds on it,
// for the second body (renumbered triangles, flipped) and for the first (in place, as it is).
TEST(MeshSteps, BodyTwinsAreTheExtractedBodysOwn) {
  TriangleMesh m = twoCubes();
  for (size_t t = 12; t < 24; ++t) std::swap(m.triangles[t][1], m.triangles[t][2]);  // the big one inward
  const HalfEdges he = matchHalfEdges(m.triangles, int(m.positions.size()));
  const Bodies bodies = connectedBodies(m.triangles, he.twin);
  for (const int body : {0, 1}) {
    const bool flip = body == 1;
    TriangleMesh out;
    extractBody(m.triangles, m.positions, bodies, body, flip, out);
    const HalfEdges own = matchHalfEdges(out.triangles, int(out.positions.size()));
    ASSERT_EQ(own.defects.count(), 0);
    EXPECT_EQ(bodyTwins(he.twin, bodies, body, flip), own.twin) << "body " << body;
  }
}
