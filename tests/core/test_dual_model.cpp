// The object model and its signed dual (ch. 2, 3, 5.1, 5.6): closed forms from the thesis's
// Fig. 1, the theorems of ch. 2 as properties, Thm 5.1.1, the hull characterisation of §5.6.2,
// invariance under rigid motion and uniform scale, and the origin-clearance rule.
#include <gtest/gtest.h>

#include <map>
#include <numbers>
#include <random>
#include <set>

#include "core/dual_model.h"
#include "core/error.h"
#include "mesh_factory.h"
#include "temp_dir.h"

using namespace dg;
using namespace dg::test;

namespace {

DualModel fig1(double e2, double e1, double z1) {
  return buildDualModel(asLoaded(prismXZ(fig1Outline(e2, e1, z1), 0, 10), "fig1"));
}

// Face whose outward normal is n and whose plane passes through p (file frame = model frame
// up to the translation by the centroid when the rest face is the bottom).
int findFace(const DualModel& m, const Vec3& n_file, const Vec3& p_file) {
  for (size_t f = 0; f < m.faces.size(); ++f) {
    Vec3 n = m.frame.directionToFile(m.faces[f].normal);
    if (n.dot(n_file) > 1 - 1e-9) {
      Vec3 q = m.frame.toModel(p_file);
      if (std::abs(m.faces[f].normal.dot(q) - m.faces[f].offset) < 1e-9) return int(f);
    }
  }
  return -1;
}

}  // namespace

// Fig. 1 as the text reads it: a centred notch whose floor lies below the centroid, so the
// centroid is in the notch and E, F, G carry −. Centroid by hand: outline 60 × 40 minus the
// notch 20 × 30 centred at (0, 5): z_c = −600·5/1800 = −5/3, x_c = 0, y_c = 5.
TEST(Fig1, CentredNotchSignsAndTables) {
  DualModel m = fig1(-10, 10, -10);
  ASSERT_EQ(m.faces.size(), 10u);
  ASSERT_EQ(m.vertices.size(), 16u);
  EXPECT_EQ(m.edges.size(), 24u);
  EXPECT_FALSE(m.convex);
  EXPECT_NEAR(m.frame.centroid_in_file.z(), -5.0 / 3.0, 1e-12);
  EXPECT_NEAR(m.frame.centroid_in_file.x(), 0.0, 1e-12);
  EXPECT_NEAR(m.frame.centroid_in_file.y(), 5.0, 1e-12);
  for (const Vertex& v : m.vertices) EXPECT_EQ(v.faces.size(), 3u);
  const int A = findFace(m, {0, 1, 0}, {0, 10, 0}), J = findFace(m, {0, -1, 0}, {0, 0, 0});
  const int E = findFace(m, {-1, 0, 0}, {10, 0, 0}), F = findFace(m, {0, 0, 1}, {0, 0, -10});
  const int G = findFace(m, {1, 0, 0}, {-10, 0, 0}), H = findFace(m, {1, 0, 0}, {30, 0, 0});
  const int D = findFace(m, {-1, 0, 0}, {-30, 0, 0}), I = findFace(m, {0, 0, -1}, {0, 0, -20});
  ASSERT_TRUE(A >= 0 && J >= 0 && E >= 0 && F >= 0 && G >= 0 && H >= 0 && D >= 0 && I >= 0);
  EXPECT_EQ(m.faces[E].sign, -1);
  EXPECT_EQ(m.faces[F].sign, -1);
  EXPECT_EQ(m.faces[G].sign, -1);
  for (int f : {A, J, H, D, I}) EXPECT_EQ(m.faces[f].sign, 1) << m.faces[f].name;
  // Dual points (§3.1.1): E' = n/d = (−1,0,0)/(−10), F' = (0,0,1)/(−10 + 5/3).
  EXPECT_NEAR((m.frame.directionToFile(m.faces[E].dual) - Vec3(0.1, 0, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((m.frame.directionToFile(m.faces[F].dual) - Vec3(0, 0, 1 / (-10 + 5.0 / 3))).norm(), 0, 1e-12);
  // B and C: coplanar (z = 20), distinct faces with equal dual points.
  std::vector<int> bc;
  for (size_t f = 0; f < m.faces.size(); ++f)
    if (m.frame.directionToFile(m.faces[f].normal).z() > 0.999 && m.faces[f].offset > 0) bc.push_back(int(f));
  ASSERT_EQ(bc.size(), 2u);
  EXPECT_NEAR((m.faces[bc[0]].dual - m.faces[bc[1]].dual).norm(), 0, 1e-12);
  // Resting on J: +y up, J's dual on the −v axis, A's on +v.
  EXPECT_EQ(m.rest_face, J);
  EXPECT_NEAR(m.table_dual.x(), 0, 1e-12);
  EXPECT_NEAR(m.table_dual.z(), 0, 1e-12);
  EXPECT_NEAR(m.table_dual.y(), -1.0 / 5.0, 1e-12);
  EXPECT_GT(m.faces[A].dual.y(), 0);
  // Hull (§5.6.2): E, F, G are inside the hull; the notch's mouth is a constructed facet.
  for (int f : {E, F, G}) EXPECT_FALSE(m.faces[f].on_hull);
  for (int f : {A, J, H, D, I, bc[0], bc[1]}) EXPECT_TRUE(m.faces[f].on_hull);
  int constructed = 0;
  for (const HullFacet& h : m.hull) constructed += h.face < 0;
  EXPECT_EQ(m.hull.size(), 6u);
  EXPECT_EQ(constructed, 0);  // the mouth lies in the plane of B and C: no constructed facet
  // Concave edges: the notch floor corners (E–F and F–G); the mouth corners are convex.
  int concave = 0;
  for (const Edge& e : m.edges) concave += !e.convex;
  EXPECT_EQ(concave, 2);
}

// The face list's reading: an off-centre notch (x ∈ [5, 25]); x_c = −600·15/1800 = −5, so G
// (x = 5, normal +x, d = 10) carries + while E and F stay −.
TEST(Fig1, OffCentreNotchSigns) {
  DualModel m = fig1(5, 25, -10);
  ASSERT_EQ(m.faces.size(), 10u);
  EXPECT_NEAR(m.frame.centroid_in_file.x(), -5.0, 1e-12);
  const int E = findFace(m, {-1, 0, 0}, {25, 0, 0}), F = findFace(m, {0, 0, 1}, {0, 0, -10});
  const int G = findFace(m, {1, 0, 0}, {5, 0, 0});
  EXPECT_EQ(m.faces[E].sign, -1);
  EXPECT_EQ(m.faces[F].sign, -1);
  EXPECT_EQ(m.faces[G].sign, 1);
  EXPECT_NEAR(m.faces[G].offset, 10, 1e-12);
}

// Edges follow from the vertex table (§3.1.2): two vertices sharing two faces span an edge.
TEST(Fig1, EdgesFromVertexTable) {
  DualModel m = fig1(5, 25, -10);
  std::set<std::pair<int, int>> from_table;
  for (size_t a = 0; a < m.vertices.size(); ++a)
    for (size_t b = a + 1; b < m.vertices.size(); ++b) {
      std::set<int> fa(m.vertices[a].faces.begin(), m.vertices[a].faces.end()), common;
      for (int f : m.vertices[b].faces)
        if (fa.count(f)) common.insert(f);
      if (common.size() >= 2) from_table.insert({int(a), int(b)});
    }
  std::set<std::pair<int, int>> edges;
  for (const Edge& e : m.edges) edges.insert({std::min(e.vertices[0], e.vertices[1]), std::max(e.vertices[0], e.vertices[1])});
  EXPECT_EQ(edges, from_table);
  // Each vertex lies on the planes of its faces, and its dual face lies in its dual plane.
  for (size_t v = 0; v < m.vertices.size(); ++v)
    for (const Vec3& d : m.dualFace(int(v))) EXPECT_NEAR(m.vertices[v].position.dot(d), 1.0, 1e-12);
}

// (2.3.5) angles, (2.3.8) inverse distance, (2.3.9) perpendicular dual lines, on random planes.
TEST(Theorems, DualPropertiesOnRandomPlanes) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(0.1, 10);
  for (int i = 0; i < 2000; ++i) {
    Vec3 n1 = Vec3(g(rng), g(rng), g(rng)).normalized(), n2 = Vec3(g(rng), g(rng), g(rng)).normalized();
    double d1 = u(rng) * (g(rng) < 0 ? -1 : 1), d2 = u(rng);
    Vec3 p1 = dualPoint(n1, d1), p2 = dualPoint(n2, d2);
    // (2.3.5): the angle between the planes' normals (as the planes are written, A x = D with
    // the normal scaled by the sign of D) equals the angle between the dual position vectors.
    Vec3 m1 = n1 * (d1 > 0 ? 1 : -1), m2 = n2 * (d2 > 0 ? 1 : -1);
    EXPECT_NEAR(std::acos(std::clamp(m1.dot(m2), -1.0, 1.0)),
                std::acos(std::clamp(p1.normalized().dot(p2.normalized()), -1.0, 1.0)), 1e-7);
    // (2.3.8): |P'| = 1 / distance.
    EXPECT_NEAR(planeDistance(p1), std::abs(d1), 1e-12 * std::abs(d1));
    // (2.3.9): the line of intersection is perpendicular to the dual line P1'P2'.
    Vec3 dir = n1.cross(n2);
    if (dir.norm() > 1e-3) {
      EXPECT_NEAR(dir.normalized().dot((p1 - p2).normalized()), 0, 1e-9);
    }
    // The basic predicate: Q·P' − 1 > 0 exactly when Q and the origin are on opposite sides.
    Vec3 q(g(rng) * 5, g(rng) * 5, g(rng) * 5);
    bool opposite = (n1.dot(q) - d1) * (0 - d1) < 0;
    if (std::abs(n1.dot(q) - d1) > 1e-9) {
      EXPECT_EQ(positionVectorIntersects(p1, q), opposite);
    }
  }
}

// Thm 5.1.1: a convex object around the origin has a convex dual: every dual point lies on the
// origin side of every vertex's dual plane, and the dual face of a vertex lies in that plane.
TEST(Theorems, ConvexObjectsHaveConvexDuals) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    DualModel m = buildDualModel(asLoaded(randomConvex(rng, 12 + trial, Vec3(3, 2, 1))));
    EXPECT_TRUE(m.convex);
    for (const Face& f : m.faces) {
      EXPECT_EQ(f.sign, 1);
      EXPECT_TRUE(f.on_hull);
    }
    for (const Vertex& v : m.vertices) {
      for (const Face& f : m.faces) EXPECT_LE(v.position.dot(f.dual) - 1, 1e-9);
      for (int f : v.faces) EXPECT_NEAR(v.position.dot(m.faces[f].dual), 1, 1e-9);
    }
    // The dual points are in convex position: each is a vertex of their own hull.
    std::vector<Vec3> duals;
    for (const Face& f : m.faces) duals.push_back(f.dual);
    auto dh = convexHull(duals);
    std::set<int> on;
    for (const auto& h : dh)
      for (int p : h.points) on.insert(p);
    EXPECT_EQ(on.size(), duals.size());
  }
}

// §5.6.2: a face plane is a hull plane exactly when its dual point's position vector
// intersects no dual vertex — checked against every mesh vertex and against qhull's planes.
TEST(Hull, DualCharacterisationMatchesQhull) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 40; ++trial) {
    // A random star-shaped outline: concave, with faces inside and on the hull.
    std::vector<Vec2> outline;
    const int n = 5 + trial % 9;
    for (int i = 0; i < n; ++i) {
      double a = 2 * std::numbers::pi * (i + 0.3 * u(rng)) / n, r = 5 + 5 * u(rng);
      outline.push_back({r * std::cos(a), r * std::sin(a)});
    }
    DualModel m = buildDualModel(asLoaded(prismXZ(outline, -2, 3 + u(rng))));
    auto hull = convexHull(m.mesh.positions);
    for (const Face& f : m.faces) {
      bool any_beyond = false;
      for (const Vec3& p : m.mesh.positions) any_beyond |= p.dot(f.dual) - 1 > 1e-9;
      EXPECT_EQ(f.on_hull, !any_beyond) << f.name;
      bool qhull_plane = false;
      for (const auto& h : hull)
        qhull_plane |= h.normal.dot(f.normal) > 1 - 1e-9 && std::abs(h.offset - f.offset) < 1e-9;
      EXPECT_EQ(f.on_hull, qhull_plane) << f.name;
    }
  }
}

// A rigid motion and uniform scale of the input: same faces, signs, vertex table and hull
// flags; areas scale by s², offsets by s, dual points (as file-frame vectors) by R/s.
TEST(Invariance, RigidMotionAndScale) {
  std::mt19937 rng(5);
  std::vector<TriangleMesh> shapes = {prismXZ(fig1Outline(5, 25, -10), 0, 10), prismXZ(fig1Outline(-10, 10, -10), 0, 10),
                                      randomConvex(rng, 20, Vec3(2, 1, 1))};
  for (const TriangleMesh& shape : shapes) {
    DualModel a = buildDualModel(asLoaded(shape));
    for (int trial = 0; trial < 5; ++trial) {
      Mat3 R = randomRotation(rng);
      double s = std::uniform_real_distribution<double>(0.01, 100)(rng);
      Vec3 t(3 * s, -7 * s, 2 * s);
      // Prisms rest equally well on top and bottom, and that tie keeps the file's own −y, so
      // the moved copy is told the same resting face; the random convex shape has no tie.
      ModelOptions same_rest;
      same_rest.rest_face = a.rest_face;
      DualModel b = buildDualModel(asLoaded(transformed(shape, R, t, s)), same_rest);
      if (&shape == &shapes.back()) {
        EXPECT_EQ(buildDualModel(asLoaded(transformed(shape, R, t, s))).rest_face, a.rest_face);
      }
      ASSERT_EQ(a.faces.size(), b.faces.size());
      ASSERT_EQ(a.vertices.size(), b.vertices.size());
      ASSERT_EQ(a.edges.size(), b.edges.size());
      EXPECT_EQ(a.rest_face, b.rest_face);
      for (size_t f = 0; f < a.faces.size(); ++f) {
        EXPECT_EQ(a.faces[f].sign, b.faces[f].sign);
        EXPECT_EQ(a.faces[f].on_hull, b.faces[f].on_hull);
        EXPECT_EQ(a.faces[f].loops, b.faces[f].loops);
        EXPECT_NEAR(b.faces[f].area, s * s * a.faces[f].area, 1e-9 * s * s * a.faces[f].area);
        EXPECT_NEAR(b.faces[f].offset, s * a.faces[f].offset, 1e-9 * s * (1 + std::abs(a.faces[f].offset)));
        Vec3 da = R * a.frame.directionToFile(a.faces[f].dual) / s, db = b.frame.directionToFile(b.faces[f].dual);
        EXPECT_LT((da - db).norm(), 1e-8 * da.norm());
      }
      for (size_t v = 0; v < a.vertices.size(); ++v) EXPECT_EQ(a.vertices[v].faces, b.vertices[v].faces);
    }
  }
}

// §3.2 / §7.2: a face plane through the centroid moves the origin; no inf or NaN follows.
// U-shape: outline x ∈ [−3, 3], z ∈ [0, h] minus the notch x ∈ [−1, 1], z ∈ [f, h]; its centroid
// height is (2h² + f²)/(4h + 2f), which equals the floor f when f = h(√6 − 2).
TEST(Origin, PlaneThroughCentroidMovesOrigin) {
  const double h = 10, f = h * (std::sqrt(6.0) - 2);
  std::vector<Vec2> u = {{-3, 0}, {3, 0}, {3, h}, {1, h}, {1, f}, {-1, f}, {-1, h}, {-3, h}};
  DualModel m = buildDualModel(asLoaded(prismXZ(u, 0, 4)));
  EXPECT_NEAR(m.frame.centroid_in_file.z(), f, 1e-9);
  EXPECT_GT(m.frame.origin_shift, 0);
  EXPECT_LT(m.frame.origin_shift, 0.1 * m.diagonal);
  for (const Face& face : m.faces) {
    EXPECT_GE(std::abs(face.offset), m.tolerances.plane_clearance * m.diagonal * (1 - 1e-9));
    EXPECT_TRUE(face.dual.allFinite());
  }
  // An explicit origin on a face plane is refused.
  ModelOptions opt;
  opt.origin_in_file = Vec3(0, 2, f);
  EXPECT_THROW(buildDualModel(asLoaded(prismXZ(u, 0, 4)), opt), Error);
}

TEST(RestFace, ExplicitChoiceAndRefusal) {
  LoadedMesh l = asLoaded(prismXZ(fig1Outline(5, 25, -10), 0, 10));
  DualModel m = buildDualModel(l);
  ModelOptions opt;
  // A side face on the hull: the object rests on it, its outward normal becomes −y.
  int side = -1, inner = -1;
  for (size_t f = 0; f < m.faces.size(); ++f) {
    if (m.faces[f].on_hull && std::abs(m.faces[f].normal.y()) < 0.5) side = int(f);
    if (!m.faces[f].on_hull) inner = int(f);
  }
  ASSERT_GE(side, 0);
  opt.rest_face = side;
  DualModel r = buildDualModel(l, opt);
  EXPECT_EQ(r.rest_face, side);
  EXPECT_NEAR(r.faces[side].normal.y(), -1, 1e-12);
  opt.rest_face = inner;
  EXPECT_THROW(buildDualModel(l, opt), Error);
  opt.rest_face = 99;
  EXPECT_THROW(buildDualModel(l, opt), Error);
}

TEST(Names, FaceLabels) {
  EXPECT_EQ(faceName(0), "A");
  EXPECT_EQ(faceName(25), "Z");
  EXPECT_EQ(faceName(26), "AA");
  EXPECT_EQ(faceName(27), "AB");
  EXPECT_EQ(faceName(26 + 26 * 26), "AAA");
}

// A gear prism whose caps are fanned from one centre each (the bench's generated plate, the
// valence of a centre is the outline's length): every side quad is one face, the centres lie on
// one plane only and are dropped, each rim point has three faces, and the two reflex points of
// each tooth carry the concave edges. Counts by hand: outline n = 4·teeth points.
TEST(Topology, CapsFannedFromOneCentre) {
  const int teeth = 5000, n = 4 * teeth;
  const double phase[4] = {0.0, 0.2, 0.5, 0.7}, radius[4] = {90, 100, 100, 90};
  TriangleMesh g;
  for (int z = 0; z < 2; ++z)
    for (int i = 0; i < n; ++i) {
      const double a = 2 * std::numbers::pi * (i / 4 + phase[i % 4]) / teeth;
      g.positions.emplace_back(radius[i % 4] * std::cos(a), radius[i % 4] * std::sin(a), 20.0 * z);
    }
  g.positions.emplace_back(0, 0, 0);
  g.positions.emplace_back(0, 0, 20);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    g.triangles.push_back({2 * n, j, i});
    g.triangles.push_back({2 * n + 1, n + i, n + j});
    g.triangles.push_back({i, j, n + j});
    g.triangles.push_back({i, n + j, n + i});
  }
  const DualModel m = buildDualModel(asLoaded(g, "gear"));
  ASSERT_EQ(m.faces.size(), size_t(n + 2));
  ASSERT_EQ(m.vertices.size(), size_t(2 * n));
  ASSERT_EQ(m.edges.size(), size_t(3 * n));
  int caps = 0;
  for (const Face& f : m.faces) {
    if (f.triangles.size() == size_t(n)) {
      ++caps;
      ASSERT_EQ(f.loops.size(), 1u);
      EXPECT_EQ(f.loops[0].size(), size_t(n));
    } else {
      EXPECT_EQ(f.triangles.size(), 2u);
      EXPECT_EQ(f.loops[0].size(), 4u);
    }
  }
  EXPECT_EQ(caps, 2);
  for (const Vertex& v : m.vertices) EXPECT_EQ(v.faces.size(), 3u);
  EXPECT_EQ(std::count_if(m.edges.begin(), m.edges.end(), [](const Edge& e) { return !e.convex; }), n / 2);
  EXPECT_FALSE(m.convex);
}

namespace {


}  // namespace

// loadDualModel runs the self-intersection search beside the build and hands the build the
// half-edge twins of prepareMesh: on a body large enough for that path (25 280 triangles) it
// builds the model that buildDualModel(loadMesh(...)) builds, and a self-intersecting body (the
// north pole pushed out through the south cap) is refused with loadMesh's own message.
TEST(DualModel, LoadDualModelMatchesLoadMeshThenBuild) {
  TempDir dir;
  const std::string clear = dir.file("sphere.stl").string();
  writeBinaryStl(uvSphere(80, 160, 50), clear);
  const DualModel a = loadDualModel(clear), b = buildDualModel(loadMesh(clear));
  ASSERT_EQ(a.faces.size(), b.faces.size());
  ASSERT_GT(a.faces.size(), 1000u);
  for (size_t f = 0; f < a.faces.size(); ++f) {
    EXPECT_EQ(a.faces[f].loops, b.faces[f].loops) << f;
    EXPECT_EQ(a.faces[f].neighbors, b.faces[f].neighbors) << f;
    EXPECT_EQ(a.faces[f].dual, b.faces[f].dual) << f;
  }
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (size_t v = 0; v < a.vertices.size(); ++v) EXPECT_EQ(a.vertices[v].faces, b.vertices[v].faces) << v;
  ASSERT_EQ(a.edges.size(), b.edges.size());
  for (size_t e = 0; e < a.edges.size(); ++e) EXPECT_EQ(a.edges[e].faces, b.edges[e].faces) << e;
  EXPECT_EQ(a.hull.size(), b.hull.size());
  EXPECT_TRUE(a.self_intersection_checked);

  TriangleMesh pierced = uvSphere(80, 160, 50);
  pierced.positions[0] = Vec3(0, 0, -60);  // the north pole's fan now crosses the south cap
  const std::string bad = dir.file("pierced.stl").string();
  writeBinaryStl(pierced, bad);
  std::string expected;
  try {
    loadMesh(bad);
  } catch (const Error& e) {
    expected = e.what();
  }
  ASSERT_NE(expected.find("intersects itself"), std::string::npos) << expected;
  try {
    loadDualModel(bad);
    ADD_FAILURE() << "a self-intersecting body was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), expected);
  }
}
