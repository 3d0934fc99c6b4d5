// convexHull (§5.6) on the inputs that used to defeat it: a flat facet holding thousands of
// points (qhull's own merging is quadratic there) and facets with points inside their polygon.
// Checked against brute force: every point inside every facet plane, every facet supported by
// its points, each polygon convex, counter-clockwise, around all of the facet's points and with
// the area of its triangles.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include "core/dual_model.h"
#include "core/hull.h"
#include "mesh_factory.h"

using namespace dg;
using namespace dg::test;

namespace {

// Tips of `teeth` teeth (radius 100, two per tooth), roots (radius 90) and a centre on both caps
// of a 20-high plate: every cap holds 2·teeth hull vertices and teeth + 1 points inside.
std::vector<Vec3> gearPoints(int teeth) {
  std::vector<Vec3> p;
  for (double z : {0.0, 20.0}) {
    p.push_back(Vec3(0, 0, z));
    for (int i = 0; i < teeth; ++i)
      for (auto [phase, r] : {std::pair{0.0, 90.0}, {0.2, 100.0}, {0.5, 100.0}}) {
        const double a = 2 * std::numbers::pi * (i + phase) / teeth;
        p.push_back(Vec3(r * std::cos(a), r * std::sin(a), z));
      }
  }
  return p;
}

void checkHull(const std::vector<Vec3>& pts, const std::vector<HullFacet>& hull, double tol) {
  double total = 0;
  for (const HullFacet& h : hull) {
    EXPECT_NEAR(h.normal.norm(), 1, 1e-12);
    double beyond = -1e300;
    for (const Vec3& p : pts) beyond = std::max(beyond, h.normal.dot(p) - h.offset);
    EXPECT_LE(beyond, tol);
    for (int i : h.points) EXPECT_NEAR(h.normal.dot(pts[size_t(i)]), h.offset, tol);
    // Convex and counter-clockwise about the outward normal.
    const size_t n = h.polygon.size();
    ASSERT_GE(n, 3u);
    for (size_t k = 0; k < n; ++k) {
      const Vec3 e1 = h.polygon[(k + 1) % n] - h.polygon[k], e2 = h.polygon[(k + 2) % n] - h.polygon[(k + 1) % n];
      EXPECT_GT(e1.cross(e2).dot(h.normal), 0) << "polygon turns right at " << (k + 1) % n;
    }
    double tri_area = 0;
    for (const auto& t : h.triangles)
      tri_area += 0.5 * (pts[size_t(t[1])] - pts[size_t(t[0])]).cross(pts[size_t(t[2])] - pts[size_t(t[0])]).norm();
    EXPECT_NEAR(h.area, tri_area, 1e-9 * (1 + tri_area));
    total += h.area;
    // The polygon is the boundary of the facet's points: none of them lies outside it.
    for (int i : h.points)
      for (size_t k = 0; k < n; ++k)
        EXPECT_GE((h.polygon[(k + 1) % n] - h.polygon[k]).cross(pts[size_t(i)] - h.polygon[k]).dot(h.normal), -tol);
  }
  EXPECT_GT(total, 0);
}

}  // namespace

TEST(Hull, GearCapsAreOneFacetEachAndFast) {
  const std::vector<Vec3> pts = gearPoints(4000);  // 16 000 tips: qhull's merging took seconds
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<HullFacet> hull = convexHull(pts);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(seconds, 2.0);
  int caps = 0;
  for (const HullFacet& h : hull)
    if (std::abs(std::abs(h.normal.z()) - 1) < 1e-12) {
      ++caps;
      // The cap's boundary is its 8000 tips; roots and the centre lie inside it.
      EXPECT_EQ(h.polygon_ids.size(), 8000u);
      for (int i : h.polygon_ids) EXPECT_NEAR(pts[size_t(i)].head<2>().norm(), 100, 1e-9);
      const double pitch = 2 * std::numbers::pi / 4000;  // tips alternate 0.3 and 0.7 pitch apart
      EXPECT_NEAR(h.area, 0.5 * 100 * 100 * 4000 * (std::sin(0.3 * pitch) + std::sin(0.7 * pitch)), 1e-6);
    }
  EXPECT_EQ(caps, 2);
  std::vector<Vec3> small = gearPoints(60);
  checkHull(small, convexHull(small), 1e-9);
}

// A cube with points scattered on its faces and inside it: six facets, each a
// square whatever qhull's triangulation, with the face points among the facet's points.
TEST(Hull, CubeWithPointsOnAndInsideItsFacesGivesSixSquares) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec3> pts;
  for (int x : {-1, 1})
    for (int y : {-1, 1})
      for (int z : {-1, 1}) pts.push_back(Vec3(x, y, z));
  for (int i = 0; i < 300; ++i) {
    Vec3 p(u(rng), u(rng), u(rng));
    pts.push_back(0.9 * p);               // inside
    p[i % 3] = (i / 3) % 2 ? 1.0 : -1.0;  // on a face
    pts.push_back(p);
  }
  const std::vector<HullFacet> hull = convexHull(pts);
  ASSERT_EQ(hull.size(), 6u);
  for (const HullFacet& h : hull) {
    EXPECT_EQ(h.polygon.size(), 4u);
    EXPECT_NEAR(h.area, 4, 1e-12);
  }
  checkHull(pts, hull, 1e-9);
  // The order follows the point lists: the same hull from the same points, facet for facet.
  const std::vector<HullFacet> again = convexHull(pts);
  for (size_t i = 0; i < hull.size(); ++i) EXPECT_EQ(hull[i].points, again[i].points);
  for (size_t i = 1; i < hull.size(); ++i) EXPECT_LT(hull[i - 1].points, hull[i].points);
}

// The support walk agrees with brute force on a random polytope in every direction.
TEST(Hull, SupportWalkFindsTheMaximum) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  std::vector<Vec3> pts;
  for (int i = 0; i < 2000; ++i) pts.push_back(Vec3(g(rng), 2 * g(rng), 0.5 * g(rng)));
  const std::vector<HullFacet> hull = convexHull(pts);
  const HullSupport support(pts, hull);
  for (int k = 0; k < 200; ++k) {
    const Vec3 d = Vec3(g(rng), g(rng), g(rng)).normalized();
    double best = -1e300;
    for (const Vec3& p : pts) best = std::max(best, d.dot(p));
    EXPECT_NEAR(d.dot(pts[size_t(support.support(d))]), best, 1e-12);
  }
}

namespace {

// A latitude-longitude ellipsoid: each band's quads are planar (two triangles, one face), the
// poles fanned, so faces are triangles and quads with well-separated planes.
TriangleMesh ellipsoid(int rings, int segs, const Vec3& axes) {
  TriangleMesh m;
  m.positions.push_back(Vec3(0, axes.y(), 0));
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segs; ++s) {
      const double th = std::numbers::pi * r / rings, ph = 2 * std::numbers::pi * s / segs;
      m.positions.push_back(Vec3(axes.x() * std::sin(th) * std::cos(ph), axes.y() * std::cos(th),
                                 axes.z() * std::sin(th) * std::sin(ph)));
    }
  m.positions.push_back(Vec3(0, -axes.y(), 0));
  const int south = int(m.positions.size()) - 1;
  auto at = [&](int r, int s) { return 1 + (r - 1) * segs + (s % segs); };
  for (int s = 0; s < segs; ++s) m.triangles.push_back({0, at(1, s + 1), at(1, s)});
  for (int r = 1; r + 1 < rings; ++r)
    for (int s = 0; s < segs; ++s) {
      m.triangles.push_back({at(r, s), at(r, s + 1), at(r + 1, s + 1)});
      m.triangles.push_back({at(r, s), at(r + 1, s + 1), at(r + 1, s)});
    }
  for (int s = 0; s < segs; ++s) m.triangles.push_back({south, at(rings - 1, s), at(rings - 1, s + 1)});
  return m;
}

// The hull a convex model takes from its own faces against qhull on the same points (the model
// frame): facet for facet the same plane, points, boundary and area, and every face in exactly
// the facet of its own plane.
void expectHullFromFacesMatchesQhull(const TriangleMesh& mesh, const std::string& what) {
  SCOPED_TRACE(what);
  const DualModel m = buildDualModel(asLoaded(mesh, what));
  ASSERT_TRUE(m.convex);
  ASSERT_TRUE(m.hull_from_faces);
  const std::vector<HullFacet> q = convexHull(m.mesh.positions);
  ASSERT_EQ(m.hull.size(), q.size());
  std::vector<int> facet_of(m.faces.size(), -1);
  for (size_t i = 0; i < q.size(); ++i) {
    const HullFacet &a = m.hull[i], &b = q[i];
    EXPECT_EQ(a.points, b.points);
    EXPECT_LT((a.normal - b.normal).norm(), 1e-9);
    EXPECT_NEAR(a.offset, b.offset, 1e-9 * m.diagonal);
    EXPECT_NEAR(a.area, b.area, 1e-9 * (1 + b.area));
    // The same boundary, from wherever each starts.
    ASSERT_EQ(a.polygon_ids.size(), b.polygon_ids.size());
    auto from = std::find(a.polygon_ids.begin(), a.polygon_ids.end(), b.polygon_ids[0]);
    ASSERT_NE(from, a.polygon_ids.end());
    std::vector<int> turned(from, a.polygon_ids.end());
    turned.insert(turned.end(), a.polygon_ids.begin(), from);
    EXPECT_EQ(turned, b.polygon_ids);
    ASSERT_FALSE(a.faces.empty());
    EXPECT_GE(a.face, 0);
    for (int f : a.faces) {
      EXPECT_EQ(facet_of[size_t(f)], -1) << "face " << f << " in two facets";
      facet_of[size_t(f)] = int(i);
      EXPECT_LT((m.faces[size_t(f)].normal - a.normal).norm(), 1e-9);
      EXPECT_TRUE(m.faces[size_t(f)].on_hull);
    }
  }
  for (size_t f = 0; f < m.faces.size(); ++f) EXPECT_GE(facet_of[f], 0) << "face " << f << " in no facet";
  // Facets merged within the coplanar tolerance hold their points within it, not exactly.
  checkHull(m.mesh.positions, m.hull, 2 * m.tolerances.coplanar_offset * m.diagonal);
}

}  // namespace

TEST(Hull, ConvexBodiesTakeTheirHullFromTheirFaces) {
  std::mt19937 rng(11);
  expectHullFromFacesMatchesQhull(box(Vec3(-1, -2, -3), Vec3(4, 5, 6)), "box");
  expectHullFromFacesMatchesQhull(ellipsoid(12, 20, Vec3(60, 45, 30)), "ellipsoid");
  for (int k = 0; k < 6; ++k) {
    const TriangleMesh c = randomConvex(rng, 40 + 30 * k, Vec3(1 + k, 2, 0.5 + 0.3 * k));
    expectHullFromFacesMatchesQhull(transformed(c, randomRotation(rng), Vec3(3, -7, 11), 0.5 + k),
                                    "random convex " + std::to_string(k));
  }
}

// A reflex edge anywhere sends the hull to qhull: an L-shaped prism, and an ellipsoid with one
// vertex pushed in (a dent far smaller than the object, larger than the tolerances).
TEST(Hull, ABodyWithAReflexEdgeRunsQhull) {
  const TriangleMesh l = prismXZ({{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 3}, {0, 3}}, 0, 2);
  const DualModel lm = buildDualModel(asLoaded(l, "L"));
  EXPECT_FALSE(lm.convex);
  EXPECT_FALSE(lm.hull_from_faces);
  TriangleMesh dented = ellipsoid(12, 20, Vec3(60, 45, 30));
  const size_t k = 1 + 5 * 20 + 7;  // ring 6 of 12, segment 7
  dented.positions[k] *= 0.9;
  const DualModel dm = buildDualModel(asLoaded(dented, "dented"));
  EXPECT_FALSE(dm.convex);
  EXPECT_FALSE(dm.hull_from_faces);
  checkHull(dm.mesh.positions, dm.hull, 2 * dm.tolerances.coplanar_offset * dm.diagonal);
  // The dent's vertex lies inside the hull, on none of its facets.
  const Vec3 dent = dm.frame.toModel(dented.positions[k]);
  for (const HullFacet& h : dm.hull) EXPECT_LT(h.normal.dot(dent) - h.offset, -1e-6 * dm.diagonal);
}

// NormalGrid's promise: near(n) visits every cell holding a normal within the angle of n (its
// members, read as the grid stores them, include all of them), for angles from far below the
// grid's finest cells (2^-17) to half a radian, on random normals plus the axes and clusters
// of nearly equal normals. Brute force decides which normals are within the angle.
TEST(NormalGrid, NearVisitsEveryNormalWithinTheAngle) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> jitter(-1, 1);
  std::vector<Vec3> normals;
  for (int i = 0; i < 400; ++i) normals.push_back(Vec3(g(rng), g(rng), g(rng)).normalized());
  for (int k = 0; k < 3; ++k)
    for (double s : {-1.0, 1.0}) normals.push_back(s * Vec3::Unit(k));
  for (int c = 0; c < 20; ++c) {  // clusters: a normal and neighbours a few angles away
    const Vec3 n = normals[size_t(c)];
    for (int i = 0; i < 10; ++i)
      normals.push_back((n + 1e-6 * Vec3(jitter(rng), jitter(rng), jitter(rng))).normalized());
  }
  for (double angle : {1e-9, 1e-6, 4.47e-3, 0.05, 0.5}) {
    const NormalGrid grid(normals, angle);
    const double cos_angle = std::cos(angle);
    for (size_t q = 0; q < normals.size(); q += 3) {
      std::set<int> seen;
      grid.near(normals[q], [&](int c) {
        for (int k = grid.start[size_t(c)]; k < grid.end[size_t(c)]; ++k) seen.insert(grid.members[size_t(k)]);
      });
      for (size_t i = 0; i < normals.size(); ++i) {
        if (normals[q].dot(normals[i]) >= cos_angle) {
          ASSERT_TRUE(seen.count(int(i))) << "angle " << angle << ": normal " << i << " missed near " << q;
        }
      }
    }
    // Each normal sits in exactly one cell, and members of a cell are in increasing order.
    std::vector<int> all(grid.members);
    std::sort(all.begin(), all.end());
    for (size_t i = 0; i < all.size(); ++i) ASSERT_EQ(all[i], int(i));
    for (size_t c = 0; c < grid.start.size(); ++c)
      EXPECT_TRUE(std::is_sorted(grid.members.begin() + grid.start[c], grid.members.begin() + grid.end[c]));
  }
}
