// The steps of buildDualModel (core/dual_model_steps.h) one at a time, on models small enough to
// check by hand: the cube [−1, 1]³, the thesis's Fig. 1 object (a 60 × 40 × 10 block with a
// 20 × 30 notch, faces A … J) and the block with a square through-hole (assets/).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/dual_model_steps.h"
#include "mesh_factory.h"

using namespace dg;
using namespace dg::model_steps;
using namespace dg::test;

namespace {

// Steps 1–3 on a mesh given in its own frame (the steps' "centred" frame).
struct Steps {
  TriangleMesh mesh;
  double diagonal = 0;
  HalfEdges he;
  PlanarFaces faces;
  VertexTable table;
  FaceLoops loops;
  ModelVertices vertices;
};

Steps run(const TriangleMesh& m) {
  Steps s;
  s.mesh = m;
  s.diagonal = boundingDiagonal(m.positions);
  s.he = matchHalfEdges(m.triangles, int(m.positions.size()));
  s.faces = mergeCoplanarTriangles(s.mesh, s.he.twin, Tolerances{}, s.diagonal, 0.0);
  s.table = vertexTable(s.mesh, s.he, s.faces);
  s.loops = boundaryLoops(s.mesh, s.he.twin, s.faces);
  s.vertices = modelVertices(s.mesh, s.table, s.loops);
  return s;
}

TriangleMesh cube() { return box(Vec3(-1, -1, -1), Vec3(1, 1, 1)); }
TriangleMesh fig1Mesh() { return prismXZ(fig1Outline(-10, 10, -10), 0, 10); }

// The face whose fitted plane has outward normal n and offset d (centred frame), −1 if none.
int faceWithPlane(const PlanarFaces& faces, const Vec3& n, double d) {
  for (int f = 0; f < faces.size(); ++f)
    if (faces.plane[f].normal.dot(n) > 1 - 1e-12 && std::abs(faces.plane[f].offset - d) < 1e-9) return f;
  return -1;
}

}  // namespace

// Step 1 (§3.1): the cube's 12 triangles merge into its 6 faces, each of area 4 on a plane at
// distance 1; Fig. 1's 10 faces, where B and C (z = 20) are two faces of one plane class.
TEST(DualModelSteps, CoplanarMergeGivesTheFacesAndTheirPlanes) {
  const Steps c = run(cube());
  ASSERT_EQ(c.faces.size(), 6);
  EXPECT_EQ(c.faces.tri_face[0], 0);  // face ids follow the file's triangle order
  for (int f = 0; f < 6; ++f) {
    EXPECT_NEAR(c.faces.area[f], 4.0, 1e-12);
    EXPECT_NEAR(c.faces.plane[f].offset, 1.0, 1e-12);
    EXPECT_NEAR(c.faces.plane[f].normal.cwiseAbs().maxCoeff(), 1.0, 1e-12);
    EXPECT_EQ(c.faces.triangles[f].size(), 2u);
  }
  EXPECT_EQ(std::set<int>(c.faces.plane_class.begin(), c.faces.plane_class.end()).size(), 6u);

  const Steps g = run(fig1Mesh());
  ASSERT_EQ(g.faces.size(), 10);
  // Cross-section 60 × 40 minus the notch 20 × 30: 1800 on the caps A (y = 10) and J (y = 0).
  const int A = faceWithPlane(g.faces, Vec3(0, 1, 0), 10), J = faceWithPlane(g.faces, Vec3(0, -1, 0), 0);
  ASSERT_GE(A, 0);
  ASSERT_GE(J, 0);
  EXPECT_NEAR(g.faces.area[A], 1800, 1e-9);
  EXPECT_NEAR(g.faces.area[J], 1800, 1e-9);
  std::vector<int> bc;
  for (int f = 0; f < g.faces.size(); ++f)
    if (g.faces.plane[f].normal.z() > 1 - 1e-12 && std::abs(g.faces.plane[f].offset - 20) < 1e-9) bc.push_back(f);
  ASSERT_EQ(bc.size(), 2u);
  EXPECT_NEAR(g.faces.area[bc[0]], 200, 1e-9);  // 20 × 10 each
  EXPECT_NEAR(g.faces.area[bc[1]], 200, 1e-9);
  EXPECT_EQ(g.faces.plane_class[bc[0]], g.faces.plane_class[bc[1]]);
  EXPECT_EQ(std::set<int>(g.faces.plane_class.begin(), g.faces.plane_class.end()).size(), 9u);
  // Every decision cleared its threshold by a margin: right angles, exact planes.
  EXPECT_GT(g.faces.decision_margin, 0);
}

// Equal planes by normal within the angle and offset within the tolerance; class ids in offset
// order.
TEST(DualModelSteps, PlaneClassesJoinEqualPlanesOnly) {
  const double tilt = 1e-2;
  const std::vector<PlaneFit> planes = {{Vec3(0, 0, 1), 1.0},
                                        {Vec3(0, 0, 1), 1.0 + 1e-9},
                                        {Vec3(0, 0, 1), 2.0},
                                        {Vec3(std::sin(tilt), 0, std::cos(tilt)), 1.5},
                                        {Vec3(0, 0, -1), 3.0}};
  const std::vector<int> cls = planeClasses(planes, 1e-3, 1e-6);
  EXPECT_EQ(cls, (std::vector<int>{0, 0, 2, 1, 3}));
}

// Step 2 (§3.1.2): at each cube corner the three faces, counter-clockwise seen from outside:
// (n_k × n_k+1)·p > 0 for the corner p. At Fig. 1's corners, three planes each.
TEST(DualModelSteps, VertexTableIsCyclicCounterClockwise) {
  const Steps c = run(cube());
  for (size_t v = 0; v < c.mesh.positions.size(); ++v) {
    const std::vector<int>& fs = c.table.faces[v];
    ASSERT_EQ(fs.size(), 3u);
    EXPECT_EQ(c.table.planes[v], 3);
    const Vec3& p = c.mesh.positions[v];
    for (size_t k = 0; k < 3; ++k) {
      const Vec3 a = c.faces.plane[fs[k]].normal, b = c.faces.plane[fs[(k + 1) % 3]].normal;
      EXPECT_NEAR(a.cross(b).dot(p), 1.0, 1e-12) << v;  // the third normal · p = 1
    }
  }
  const Steps g = run(fig1Mesh());
  for (size_t v = 0; v < g.mesh.positions.size(); ++v) {
    EXPECT_EQ(g.table.faces[v].size(), 3u);
    EXPECT_EQ(g.table.planes[v], 3);
  }
}

// Step 3: one loop per face on the cube (4 half-edges) and on Fig. 1 (8 on the caps, 4 on the
// sides); the through-hole block's faces z = ±20 have an outer loop and a hole. A point in
// the middle of a face (one plane) is no model vertex.
TEST(DualModelSteps, BoundaryLoopsAndModelVertices) {
  const Steps c = run(cube());
  for (int f = 0; f < 6; ++f) {
    ASSERT_EQ(c.loops[f].size(), 1u);
    EXPECT_EQ(c.loops[f][0].size(), 4u);
  }
  EXPECT_EQ(c.vertices.count, 8);
  for (int v = 0; v < 8; ++v) EXPECT_EQ(c.vertices.id[v], v);

  const Steps g = run(fig1Mesh());
  int caps = 0;
  for (int f = 0; f < g.faces.size(); ++f) {
    ASSERT_EQ(g.loops[f].size(), 1u);
    const size_t n = g.loops[f][0].size();
    EXPECT_TRUE(n == 4 || n == 8) << n;
    caps += n == 8;
  }
  EXPECT_EQ(caps, 2);
  EXPECT_EQ(g.vertices.count, 16);

  const Steps h = run(loadMesh(std::string(DUALGRASP_SOURCE_DIR) + "/assets/through-hole-block.obj").mesh);
  int holed = 0;
  for (int f = 0; f < h.faces.size(); ++f) {
    holed += h.loops[f].size() == 2;
    if (h.loops[f].size() == 2) {
      EXPECT_NEAR(std::abs(h.faces.plane[f].normal.z()), 1.0, 1e-12);
    }
  }
  EXPECT_EQ(holed, 2);
  EXPECT_EQ(h.vertices.count, 16);

  // The cube's top face fanned from its centre: the centre lies on one plane and drops out.
  TriangleMesh fan = cube();
  const int top = faceWithPlane(c.faces, Vec3(0, 1, 0), 1);
  ASSERT_GE(top, 0);
  std::vector<std::array<int, 3>> tris;
  std::vector<int> rim;
  for (size_t t = 0; t < fan.triangles.size(); ++t) {
    if (c.faces.tri_face[t] == top) continue;
    tris.push_back(fan.triangles[t]);
  }
  fan.positions.push_back(Vec3(0, 1, 0));
  const int centre = int(fan.positions.size()) - 1;
  // The top rim counter-clockwise seen from +y: (−1,1,−1) (−1,1,1) (1,1,1) (1,1,−1).
  const Vec3 ring[4] = {{-1, 1, -1}, {-1, 1, 1}, {1, 1, 1}, {1, 1, -1}};
  for (const Vec3& p : ring)
    for (size_t v = 0; v < fan.positions.size(); ++v)
      if ((fan.positions[v] - p).norm() == 0) rim.push_back(int(v));
  ASSERT_EQ(rim.size(), 4u);
  for (int k = 0; k < 4; ++k) tris.push_back({centre, rim[size_t(k)], rim[size_t((k + 1) % 4)]});
  fan.triangles = tris;
  const Steps s = run(fan);
  EXPECT_EQ(s.faces.size(), 6);
  EXPECT_EQ(s.table.planes[size_t(centre)], 1);
  EXPECT_FALSE(s.vertices.keep[size_t(centre)]);
  EXPECT_EQ(s.vertices.count, 8);
  EXPECT_EQ(s.vertices.dropped, 0);  // dropped counts points on two planes only
}

// Step 4 (§3.2): Fig. 1's centroid by hand (x 0, y 5, z −5/3) and volume 1800 × 10; convexity
// from the faces; the clearance search's first point.
TEST(DualModelSteps, OriginCentroidConvexityAndClearance) {
  const Steps g = run(fig1Mesh());
  double volume = 0;
  const Vec3 centroid = volumeCentroid(g.mesh, &volume);
  EXPECT_NEAR(volume, 18000, 1e-8);
  EXPECT_NEAR((centroid - Vec3(0, 5, -5.0 / 3)).norm(), 0, 1e-12);
  EXPECT_FALSE(noReflexEdge(g.mesh, g.he.twin, 1e-9));
  EXPECT_FALSE(facesFormConvexSurface(g.mesh, g.he.twin, g.faces, g.loops, centroid, 1e-9));

  const Steps c = run(cube());
  const Vec3 cc = volumeCentroid(c.mesh, &volume);
  EXPECT_NEAR(volume, 8, 1e-12);
  EXPECT_NEAR(cc.norm(), 0, 1e-15);
  EXPECT_TRUE(noReflexEdge(c.mesh, c.he.twin, 1e-9));
  EXPECT_TRUE(facesFormConvexSurface(c.mesh, c.he.twin, c.faces, c.loops, cc, 1e-9));
  EXPECT_NEAR(minPlaneClearance(c.faces.plane, cc), 1.0, 1e-12);

  // A plane through the centroid (x = 0): the first direction, (−1, −1, −1)/√3, at the first
  // radius 2 × 0.1 clears it by 0.2/√3 > 0.1.
  std::vector<PlaneFit> planes = c.faces.plane;
  planes.push_back({Vec3(1, 0, 0), 0.0});
  EXPECT_NEAR(minPlaneClearance(planes, cc), 0.0, 1e-15);
  const std::vector<HullFacet> hull = convexHull(c.mesh.positions);
  const std::optional<Vec3> o = clearOrigin(planes, cc, hull, 0.1, c.diagonal);
  ASSERT_TRUE(o.has_value());
  EXPECT_NEAR((*o - Vec3(-1, -1, -1) * (0.2 / std::sqrt(3.0))).norm(), 0, 1e-15);
  // No point within a quarter diagonal clears a plane set that pins every point.
  planes.push_back({Vec3(0, 1, 0), 0.0});
  planes.push_back({Vec3(0, 0, 1), 0.0});
  planes.push_back({Vec3(1, 1, 0).normalized(), 0.0});
  planes.push_back({Vec3(1, -1, 0).normalized(), 0.0});
  planes.push_back({Vec3(0, 1, 1).normalized(), 0.0});
  planes.push_back({Vec3(0, 1, -1).normalized(), 0.0});
  planes.push_back({Vec3(1, 0, 1).normalized(), 0.0});
  planes.push_back({Vec3(1, 0, -1).normalized(), 0.0});
  EXPECT_FALSE(clearOrigin(planes, cc, hull, 0.1, c.diagonal).has_value());
}

// The hull (§5.6): the cube's from its own faces (one facet per face, area 4); Fig. 1's from
// qhull with the faces assigned by the dual predicate: B and C share the facet z = 20 (the
// notch's mouth lies in it too), E, F, G lie inside; the L-block's hull bridges its inner corner
// with the one constructed facet (Def. 5.6.1), in no face's plane.
TEST(DualModelSteps, HullFacetsHoldTheirFaces) {
  const Steps c = run(cube());
  std::vector<HullFacet> ch = hullOfConvexFaces(c.mesh, c.faces);
  ASSERT_EQ(ch.size(), 6u);
  assignHullFaces(ch, c.mesh, c.faces, Vec3::Zero(), Tolerances{}, c.diagonal, true);
  std::set<int> seen;
  for (const HullFacet& h : ch) {
    ASSERT_EQ(h.faces.size(), 1u);
    EXPECT_EQ(h.face, h.faces[0]);
    EXPECT_NEAR(h.area, 4.0, 1e-12);
    EXPECT_NEAR(h.offset, 1.0, 1e-12);
    seen.insert(h.face);
  }
  EXPECT_EQ(seen.size(), 6u);

  const Steps g = run(fig1Mesh());
  const Vec3 centroid = volumeCentroid(g.mesh, nullptr);
  std::vector<HullFacet> gh = convexHull(g.mesh.positions);
  assignHullFaces(gh, g.mesh, g.faces, centroid, Tolerances{}, g.diagonal, false);
  ASSERT_EQ(gh.size(), 6u);
  int constructed = 0;
  std::set<int> on_hull;
  for (const HullFacet& h : gh) {
    constructed += h.face < 0;
    on_hull.insert(h.faces.begin(), h.faces.end());
    if (h.normal.z() > 1 - 1e-9) {
      EXPECT_EQ(h.faces.size(), 2u);  // B and C
      EXPECT_GE(h.face, 0);
    }
  }
  EXPECT_EQ(constructed, 0);  // the notch's mouth lies in the plane of B and C
  EXPECT_EQ(on_hull.size(), 7u);  // A, B, C, D, H, I, J
  for (double x : {-10.0, 10.0}) EXPECT_EQ(on_hull.count(faceWithPlane(g.faces, Vec3(x > 0 ? -1 : 1, 0, 0), -10)), 0u);
  EXPECT_EQ(on_hull.count(faceWithPlane(g.faces, Vec3(0, 0, 1), -10)), 0u);  // the floor F

  const Steps l = run(loadMesh(std::string(DUALGRASP_SOURCE_DIR) + "/assets/l-block.obj").mesh);
  const Vec3 lc = volumeCentroid(l.mesh, nullptr);
  std::vector<HullFacet> lh = convexHull(l.mesh.positions);
  assignHullFaces(lh, l.mesh, l.faces, lc, Tolerances{}, l.diagonal, false);
  int lconstructed = 0;
  for (const HullFacet& h : lh)
    if (h.face < 0) {
      ++lconstructed;
      EXPECT_TRUE(h.faces.empty());
      for (const PlaneFit& p : l.faces.plane) EXPECT_LT(p.normal.dot(h.normal), 1 - 1e-6);
    }
  EXPECT_EQ(lconstructed, 1);
}

// Step 5 (§3.2): the cube rests on its −y facet (every facet equally low: the file's own down);
// Fig. 1 rests on J (y = 0), 5 below the centroid; the floor F is on no hull facet.
TEST(DualModelSteps, RestFacetIsTheStableLowestOne) {
  const Steps c = run(cube());
  std::vector<HullFacet> ch = hullOfConvexFaces(c.mesh, c.faces);
  assignHullFaces(ch, c.mesh, c.faces, Vec3::Zero(), Tolerances{}, c.diagonal, true);
  const int r = stableRestFacet(ch, Vec3::Zero(), 1e-9);
  ASSERT_GE(r, 0);
  EXPECT_NEAR((ch[size_t(r)].normal - Vec3(0, -1, 0)).norm(), 0, 1e-12);
  EXPECT_EQ(hullFacetOfFace(ch, ch[size_t(r)].face), r);

  const Steps g = run(fig1Mesh());
  const Vec3 centroid = volumeCentroid(g.mesh, nullptr);
  std::vector<HullFacet> gh = convexHull(g.mesh.positions);
  assignHullFaces(gh, g.mesh, g.faces, centroid, Tolerances{}, g.diagonal, false);
  const int gr = stableRestFacet(gh, centroid, 1e-9);
  ASSERT_GE(gr, 0);
  EXPECT_EQ(gh[size_t(gr)].face, faceWithPlane(g.faces, Vec3(0, -1, 0), 0));
  EXPECT_NEAR(gh[size_t(gr)].offset - gh[size_t(gr)].normal.dot(centroid), 5.0, 1e-9);
  EXPECT_EQ(hullFacetOfFace(gh, faceWithPlane(g.faces, Vec3(0, 0, 1), -10)), -1);
}

// Step 6 (§3.2): +y = −rest normal, x the file's x in the table plane (z when x is vertical).
TEST(DualModelSteps, ModelRotationClosedForms) {
  EXPECT_NEAR((modelRotation(Vec3(0, -1, 0)) - Mat3::Identity()).norm(), 0, 1e-15);
  Mat3 onZ;
  onZ << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  EXPECT_NEAR((modelRotation(Vec3(0, 0, -1)) - onZ).norm(), 0, 1e-15);
  Mat3 onX;
  onX << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  EXPECT_NEAR((modelRotation(Vec3(-1, 0, 0)) - onX).norm(), 0, 1e-15);
  const Vec3 n = Vec3(0.3, -0.9, 0.2).normalized();
  const Mat3 R = modelRotation(n);
  EXPECT_NEAR((R * R.transpose() - Mat3::Identity()).norm(), 0, 1e-14);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
  EXPECT_NEAR((R * n - Vec3(0, -1, 0)).norm(), 0, 1e-14);
  // x is the file's x projected onto the table plane: in the plane of e_x and y.
  EXPECT_NEAR(R.row(0).dot(Vec3::UnitX().cross(Vec3(-n))), 0.0, 1e-15);
  EXPECT_GT(R.row(0).x(), 0);
}

// Steps 7 and 8 (§3.1.1, §3.1.2): the cube's face table (dual point n/1, sign +, a loop of 4
// model vertices) and its 12 convex edges; Fig. 1's 24 edges, of which the two at the notch's
// floor are concave; the through-hole block's outer loops come first.
TEST(DualModelSteps, FaceTableAndEdges) {
  Steps c = run(cube());
  const std::vector<Face> faces = modelFaces(c.mesh, c.he.twin, c.faces, c.loops, c.vertices, Mat3::Identity(), Vec3::Zero());
  ASSERT_EQ(faces.size(), 6u);
  for (size_t f = 0; f < 6; ++f) {
    EXPECT_EQ(faces[f].name, faceName(int(f)));
    EXPECT_EQ(faces[f].sign, 1);
    EXPECT_NEAR((faces[f].dual - faces[f].normal).norm(), 0, 1e-12);
    ASSERT_EQ(faces[f].loops.size(), 1u);
    EXPECT_EQ(faces[f].loops[0].size(), 4u);
    for (int v : faces[f].loops[0]) EXPECT_NEAR(faces[f].normal.dot(c.mesh.positions[size_t(v)]), 1.0, 1e-12);
    for (int g : faces[f].neighbors[0]) EXPECT_NEAR(faces[f].normal.dot(faces[size_t(g)].normal), 0.0, 1e-12);
  }
  const std::vector<Vertex> vertices = modelVertexTable(c.mesh.positions, c.table, c.vertices);
  const std::vector<Edge> edges = modelEdges(faces, vertices);
  EXPECT_EQ(edges.size(), 12u);
  for (const Edge& e : edges) {
    EXPECT_TRUE(e.convex);
    EXPECT_LT(e.faces[0], e.faces[1]);
    EXPECT_NEAR((vertices[size_t(e.vertices[0])].position - vertices[size_t(e.vertices[1])].position).norm(), 2.0, 1e-12);
  }

  Steps g = run(fig1Mesh());
  const Vec3 centroid = volumeCentroid(g.mesh, nullptr);
  const std::vector<Face> gf = modelFaces(g.mesh, g.he.twin, g.faces, g.loops, g.vertices, Mat3::Identity(), centroid);
  const std::vector<Edge> ge = modelEdges(gf, modelVertexTable(g.mesh.positions, g.table, g.vertices));
  EXPECT_EQ(ge.size(), 24u);
  EXPECT_EQ(std::count_if(ge.begin(), ge.end(), [](const Edge& e) { return !e.convex; }), 2);
  // About the centroid (z = −5/3) the notch's floor z = −10 has the sign − and dual point
  // (0, 0, 1)/(−10 + 5/3).
  for (const Face& f : gf)
    if (f.normal.z() > 1 - 1e-12 && f.offset < 0) {
      EXPECT_EQ(f.sign, -1);
      EXPECT_NEAR((f.dual - Vec3(0, 0, 1 / (-10 + 5.0 / 3))).norm(), 0, 1e-12);
    }

  Steps h = run(loadMesh(std::string(DUALGRASP_SOURCE_DIR) + "/assets/through-hole-block.obj").mesh);
  const std::vector<Face> hf = modelFaces(h.mesh, h.he.twin, h.faces, h.loops, h.vertices, Mat3::Identity(), Vec3::Zero());
  auto loopArea = [&](const Face& f, const std::vector<int>& loop) {
    Vec3 s = Vec3::Zero();
    for (size_t k = 0; k < loop.size(); ++k)
      s += h.mesh.positions[size_t(loop[k])].cross(h.mesh.positions[size_t(loop[(k + 1) % loop.size()])]);
    return 0.5 * s.dot(f.normal);
  };
  int holed = 0;
  for (const Face& f : hf)
    if (f.loops.size() == 2) {
      ++holed;
      // 50 × 30 outside (counter-clockwise), the 16 × 16 hole clockwise.
      EXPECT_NEAR(loopArea(f, f.loops[0]), 50 * 30, 1e-9);
      EXPECT_NEAR(loopArea(f, f.loops[1]), -16 * 16, 1e-9);
    }
  EXPECT_EQ(holed, 2);
}

// Step 9 (§5.6.2, (7.1.6)): in the built model every cube face is on the hull, the resting
// face's normal is −e_y exactly and the table's dual point is (0, −1/1, 0); Fig. 1's E, F, G
// are off the hull and the table's dual point is (0, −1/5, 0), 5 being the centroid's height.
TEST(DualModelSteps, HullInTheModelFrameAndOnHullFlags) {
  const DualModel c = buildDualModel(asLoaded(cube(), "cube"));
  for (const Face& f : c.faces) EXPECT_TRUE(f.on_hull);
  ASSERT_GE(c.rest_face, 0);
  EXPECT_EQ(c.faces[size_t(c.rest_face)].normal, Vec3(0, -1, 0));
  EXPECT_NEAR((c.table_dual - Vec3(0, -1, 0)).norm(), 0, 1e-12);
  EXPECT_EQ(c.hull[size_t(c.rest_hull_facet)].face, c.rest_face);
  EXPECT_NEAR(c.level_reference.y(), 0.0, 1e-15);
  EXPECT_NEAR(c.level_reference.norm(), 1.0, 1e-12);
  for (const HullFacet& h : c.hull)
    for (const Vec3& p : h.polygon) EXPECT_NEAR(h.normal.dot(p), h.offset, 1e-12);  // moved along

  const DualModel g = buildDualModel(asLoaded(fig1Mesh(), "fig1"));
  int off = 0;
  for (const Face& f : g.faces) off += !f.on_hull;
  EXPECT_EQ(off, 3);
  for (const Face& f : g.faces)
    if (!f.on_hull) {
      EXPECT_EQ(f.sign, -1) << f.name;  // E, F, G: the centroid is in the notch
    }
  EXPECT_NEAR((g.table_dual - Vec3(0, -0.2, 0)).norm(), 0, 1e-12);
}
