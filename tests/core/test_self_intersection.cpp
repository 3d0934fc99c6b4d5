// Self-intersection: the exact triangle-pair rules (shared vertex, shared edge, touching,
// coplanar), agreement with a brute-force search on random soups, and the refusal in prepareMesh.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <numbers>
#include <random>

#include "core/error.h"
#include "core/self_intersection.h"
#include "mesh_factory.h"

using namespace dg;
using dg::test::box;

namespace {

TriangleMesh soup(std::vector<Vec3> p, std::vector<std::array<int, 3>> t) { TriangleMesh m; m.positions = std::move(p); m.triangles = std::move(t); return m; }

TriangleMesh merged(TriangleMesh a, const TriangleMesh& b) {
  const int base = int(a.positions.size());
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  for (auto t : b.triangles) a.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  return a;
}


// A prism over the pentagram {5/2}: a closed 2-manifold whose side walls cross each other.
TriangleMesh starPrism() {
  TriangleMesh m;
  const int n = 5;
  for (int z = 0; z < 2; ++z)
    for (int i = 0; i < n; ++i) {
      const double a = 2 * std::numbers::pi * (2 * i) / n;
      m.positions.push_back(Vec3(std::cos(a), std::sin(a), z));
    }
  for (int i = 1; i + 1 < n; ++i) {
    m.triangles.push_back({0, i + 1, i});
    m.triangles.push_back({n, n + i, n + i + 1});
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.triangles.push_back({i, j, j + n});
    m.triangles.push_back({i, j + n, i + n});
  }
  return m;
}

// A cone over an n-gon: n long, thin triangles fanned from the apex and n from the base's
// centre, the shape of a gear's caps (every pair of a fan shares the fan's vertex and nearly
// every pair's boxes overlap). Closed and simple.
TriangleMesh fanCone(int n, double radius, double height) {
  TriangleMesh m;
  m.positions = {Vec3(0, 0, height), Vec3(0, 0, 0)};
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    m.positions.push_back(Vec3(radius * std::cos(a), radius * std::sin(a), 0));
  }
  for (int i = 0; i < n; ++i) {
    const int r0 = 2 + i, r1 = 2 + (i + 1) % n;
    m.triangles.push_back({0, r0, r1});
    m.triangles.push_back({1, r1, r0});
  }
  return m;
}

// The smallest pair (i, j) whose two triangles alone intersect, searched over all pairs.
std::optional<std::pair<int, int>> bruteForce(const TriangleMesh& m) {
  const int n = int(m.triangles.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (findSelfIntersection(soup(m.positions, {m.triangles[size_t(i)], m.triangles[size_t(j)]}))) return std::pair(i, j);
  return std::nullopt;
}

}  // namespace

TEST(SelfIntersection, ClosedSolidsHaveNone) {
  EXPECT_FALSE(findSelfIntersection(box(Vec3(0, 0, 0), Vec3(1, 2, 3))));
  EXPECT_FALSE(findSelfIntersection(test::uvSphere(40, 60)));
  std::mt19937 rng(5);
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(findSelfIntersection(dg::test::randomConvex(rng, 200)));
}

TEST(SelfIntersection, PairRules) {
  // Two triangles sharing edge 0-1, folded onto each other (coplanar, same side) or not.
  const std::vector<Vec3> p = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 1, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, -1, 0),
                               Vec3(0.5, 1, 1e-300)};
  EXPECT_TRUE(findSelfIntersection(soup(p, {{0, 1, 2}, {1, 0, 3}})));   // folded
  EXPECT_FALSE(findSelfIntersection(soup(p, {{0, 1, 2}, {1, 0, 4}})));  // flat, opposite sides
  // Nearly folded but not coplanar (1e-300 off the plane): they meet only in the edge.
  EXPECT_FALSE(findSelfIntersection(soup(p, {{0, 1, 2}, {1, 0, 5}})));
  // Sharing one vertex: coplanar and overlapping, or apart.
  const std::vector<Vec3> q = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0), Vec3(1, 1, 0), Vec3(2, 1, 0),
                               Vec3(-1, -1, 0), Vec3(-2, 0, 0), Vec3(1, 0.2, -1), Vec3(1, 0.2, 1)};
  EXPECT_TRUE(findSelfIntersection(soup(q, {{0, 1, 2}, {0, 3, 4}})));
  EXPECT_FALSE(findSelfIntersection(soup(q, {{0, 1, 2}, {0, 5, 6}})));
  // Sharing a vertex and crossing (the far edge 7-8 pierces the first triangle).
  EXPECT_TRUE(findSelfIntersection(soup(q, {{0, 1, 2}, {0, 7, 8}})));
  // Sharing nothing: a triangle whose corner lies exactly on another's edge touches it.
  const std::vector<Vec3> r = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0.25, 0, 0), Vec3(0.25, -1, 1),
                               Vec3(0.25, -1, -1), Vec3(0.25, -1e-17, 0)};
  EXPECT_TRUE(findSelfIntersection(soup(r, {{0, 1, 2}, {3, 4, 5}})));
  // The same with the corner a hair outside: no contact (floating point alone cannot tell).
  EXPECT_FALSE(findSelfIntersection(soup(r, {{0, 1, 2}, {6, 4, 5}})));
  // Same position, different ids: a shared vertex (a split pinched vertex), not a contact.
  const std::vector<Vec3> s = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 0), Vec3(-1, 0, 0), Vec3(0, 0, 1)};
  EXPECT_FALSE(findSelfIntersection(soup(s, {{0, 1, 2}, {3, 4, 5}})));
}

// Brute force with the same rules on random soups of small triangles.
TEST(SelfIntersection, MatchesBruteForceOnRandomSoups) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1), d(-0.15, 0.15);
  for (int trial = 0; trial < 30; ++trial) {
    TriangleMesh m;
    const int n = 60;
    for (int i = 0; i < n; ++i) {
      const Vec3 c(u(rng), u(rng), u(rng));
      for (int k = 0; k < 3; ++k) m.positions.push_back(c + Vec3(d(rng), d(rng), d(rng)));
      m.triangles.push_back({3 * i, 3 * i + 1, 3 * i + 2});
    }
    const auto fast = findSelfIntersection(m);
    std::optional<std::pair<int, int>> brute;
    for (int i = 0; i < n && !brute; ++i)
      for (int j = i + 1; j < n && !brute; ++j)
        if (findSelfIntersection(soup(m.positions, {m.triangles[size_t(i)], m.triangles[size_t(j)]}))) brute = {i, j};
    ASSERT_EQ(bool(fast), bool(brute)) << trial;
    if (fast) {
      EXPECT_EQ(fast->triangle_a, brute->first);
      EXPECT_EQ(fast->triangle_b, brute->second);
    }
  }
}

TEST(SelfIntersection, PrepareMeshRefusesWithThePlace) {
  // A box's corner pushed through the opposite face.
  TriangleMesh pushed = box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  for (Vec3& v : pushed.positions)
    if (v == Vec3(1, 1, 1)) v = Vec3(0.4, 0.4, -0.5);
  try {
    prepareMesh(pushed, "pushed.obj");
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pushed.obj: the surface intersects itself near ("), std::string::npos) << e.what();
  }
  // One shell passing through itself: a prism over a pentagram (caps fanned from a corner).
  EXPECT_THROW(prepareMesh(starPrism(), "star"), Error);
  // Separate bodies are separate solids: the one used is checked, overlapping or touching
  // neighbours (parts of an assembly) are not refused.
  EXPECT_EQ(prepareMesh(merged(box(Vec3(0, 0, 0), Vec3(2, 2, 2)), box(Vec3(1, 1, 1), Vec3(3, 3, 3))), "two").bodies.size(),
            2u);
  EXPECT_EQ(prepareMesh(merged(box(Vec3(0, 0, 0), Vec3(1, 1, 1)), box(Vec3(1, 1, 1), Vec3(2, 2, 2))), "kiss").bodies.size(), 2u);
  EXPECT_EQ(prepareMesh(merged(box(Vec3(0, 0, 0), Vec3(3, 3, 3)), box(Vec3(1, 1, 1), Vec3(2, 2, 2))), "nested").bodies.size(), 2u);
}

// The cost on a large mesh, printed (the README and BENCHMARKS quote it).
TEST(SelfIntersection, MillionTriangleSphere) {
#if defined(__SANITIZE_ADDRESS__)
  const TriangleMesh m = test::uvSphere(100, 200);  // instrumented: a smaller sphere keeps the job short
#else
  const TriangleMesh m = test::uvSphere(500, 1000);  // ~1 M triangles
#endif
  const auto t0 = std::chrono::steady_clock::now();
  bool complete = false;
  EXPECT_FALSE(findSelfIntersection(m, 0, &complete));
  EXPECT_TRUE(complete);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("self-intersection test of %zu triangles: %.3f s\n", m.triangles.size(), s);
}

// Cost against the import on the biggest corpus meshes, printed (no bound: timings on a shared
// machine, and under sanitizers, vary too much to assert on).
// Real solids of the corpus are simple polyhedra: the search finds no crossing and completes
// (its cost against the import is in `dualgrasp bench model`, docs/BENCHMARKS.md).
TEST(SelfIntersection, CorpusSolidsDoNotIntersectThemselves) {
  const std::string corpus = DUALGRASP_CORPUS_DIR;
  if (!std::filesystem::exists(corpus)) GTEST_SKIP() << "no corpus at " << corpus;
  for (const char* f : {"trimesh/ADIS16480.STL", "common-3d-test-models/rocker-arm.obj", "trimesh/featuretype.STL",
                        "trimesh/box.STL", "libigl-tutorial-data/fandisk.off", "trimesh/idler_riser.STL"}) {
    const std::string path = corpus + "/" + f;
    if (!std::filesystem::exists(path)) continue;
    // loadMesh welds, prepares and runs the search with the input's contact tolerance; it throws
    // on a crossing.
    LoadedMesh loaded;
    EXPECT_NO_THROW(loaded = loadMesh(path)) << f;
    EXPECT_TRUE(loaded.self_intersection_checked) << f << ": the search stopped at its budget";
  }
}

// Fans of long triangles from one vertex: the search stays complete and fast (it used to stop at
// a budget of pair tests there), with and without a planted crossing.
TEST(SelfIntersection, FansOfLongTriangles) {
  const int n = 10000;
  const TriangleMesh cone = fanCone(n, 50, 100);
  auto t0 = std::chrono::steady_clock::now();
  bool complete = false;
  EXPECT_FALSE(findSelfIntersection(cone, 0, &complete));
  EXPECT_TRUE(complete);  // no budget reached on fans
  std::printf("fan cone of %zu triangles: %.3f s\n", cone.triangles.size(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  // A rim vertex moved on along the rim past its two neighbours: its fan triangles fold over
  // their neighbours' (crossings only between triangles that share the apex or the centre).
  TriangleMesh folded = cone;
  const int k = 2 + n / 3;
  const double a = 2 * std::numbers::pi * (n / 3 + 2.5) / n;
  folded.positions[size_t(k)] = Vec3(50 * std::cos(a), 50 * std::sin(a), 0);
  const auto hit = findSelfIntersection(folded);
  ASSERT_TRUE(hit);
  EXPECT_TRUE(findSelfIntersection(soup(folded.positions, {folded.triangles[size_t(hit->triangle_a)],
                                                           folded.triangles[size_t(hit->triangle_b)]})));
  // The base's centre lifted to half height and moved out beyond the apex cone's side: the base
  // fan pierces the apex fan (crossings between triangles that share nothing).
  TriangleMesh pierced = cone;
  pierced.positions[1] = Vec3(40, 0, 50);
  EXPECT_TRUE(findSelfIntersection(pierced));
}

// Small fans with random rims (some folding over themselves) against the search over all pairs.
TEST(SelfIntersection, FansMatchBruteForce) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-1.5, 1.5);
  int with = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 60;
    TriangleMesh m = fanCone(n, 50, trial % 2 ? 100 : 3);
    for (int moved = 0; moved < trial % 4; ++moved) {
      const int k = 2 + int(rng() % unsigned(n));
      const double a = 2 * std::numbers::pi * (k - 2 + jitter(rng)) / n;
      m.positions[size_t(k)] = Vec3(50 * std::cos(a), 50 * std::sin(a), jitter(rng));
    }
    const auto fast = findSelfIntersection(m);
    const auto brute = bruteForce(m);
    ASSERT_EQ(bool(fast), bool(brute)) << trial;
    if (fast) {
      ++with;
      EXPECT_EQ(fast->triangle_a, brute->first) << trial;
      EXPECT_EQ(fast->triangle_b, brute->second) << trial;
    }
  }
  EXPECT_GT(with, 3);  // the moved vertices made crossings in several trials
}

namespace {

// A comb: a prism (thickness h along z) over an outline of a spine (y in [−1, 0]) and `teeth`
// needle-thin teeth (width w, pitch p, length len along +y), caps triangulated as strips, turned
// by `turn` so that the teeth lie diagonally across their boxes. The teeth's long faces are
// parallel slabs a gap p − w apart whose boxes all overlap: the flanks of a gear of many thin
// teeth in a general form. Tooth `bent`'s tip is moved along +x by `shift`. One closed shell;
// `owner` gets each triangle's tooth (−1 for the spine).
struct Comb {
  TriangleMesh mesh;
  std::vector<int> owner;
};
Comb comb(int teeth, double p, double w, double len, double h, const Mat3& turn, int bent = -1,
          double shift = 0) {
  std::vector<double> xs{-p};
  for (int i = 0; i < teeth; ++i) xs.insert(xs.end(), {i * p, i * p + w});
  xs.push_back(teeth * p);
  const int nx = int(xs.size());
  // 2-D points: b(j) = (xs[j], −1), t(j) = (xs[j], 0), then each tooth's tips (left, right).
  std::vector<Vec2> pts;
  for (int j = 0; j < nx; ++j) pts.emplace_back(xs[size_t(j)], -1);
  for (int j = 0; j < nx; ++j) pts.emplace_back(xs[size_t(j)], 0);
  for (int i = 0; i < teeth; ++i) {
    const double s = i == bent ? shift : 0;
    pts.emplace_back(i * p + s, len);
    pts.emplace_back(i * p + w + s, len);
  }
  auto b = [](int j) { return j; };
  auto t = [nx](int j) { return nx + j; };
  auto tipL = [nx](int i) { return 2 * nx + 2 * i; };
  auto tipR = [nx](int i) { return 2 * nx + 2 * i + 1; };
  auto toothOf = [](int j) { return j % 2 == 1 ? (j - 1) / 2 : -1; };  // segment j..j+1 under a tooth
  // Cap quads, counter-clockwise about +z, with their owners.
  std::vector<std::array<int, 4>> quads;
  std::vector<int> quad_owner;
  for (int j = 0; j + 1 < nx; ++j) {
    quads.push_back({b(j), b(j + 1), t(j + 1), t(j)});
    quad_owner.push_back(-1);
    if (const int i = toothOf(j); i >= 0) {
      quads.push_back({t(j), t(j + 1), tipR(i), tipL(i)});
      quad_owner.push_back(i);
    }
  }
  // The outline, counter-clockwise: along the spine's bottom, up its right end, back along the
  // top with an excursion up each tooth.
  std::vector<std::pair<int, int>> outline;  // point, owner of the edge from it to the next
  for (int j = 0; j + 1 < nx; ++j) outline.emplace_back(b(j), -1);
  outline.emplace_back(b(nx - 1), -1);
  for (int j = nx - 1; j > 0; --j) {
    const int i = toothOf(j - 1);
    if (i >= 0) {
      outline.emplace_back(t(j), i);
      outline.emplace_back(tipR(i), i);
      outline.emplace_back(tipL(i), i);
    } else {
      outline.emplace_back(t(j), -1);
    }
  }
  outline.emplace_back(t(0), -1);
  Comb c;
  const int n = int(pts.size());
  for (int z = 0; z < 2; ++z)
    for (const Vec2& q : pts) c.mesh.positions.push_back(turn * Vec3(q.x(), q.y(), z * h));
  auto add = [&](int a, int bb, int cc, int owner) {
    c.mesh.triangles.push_back({a, bb, cc});
    c.owner.push_back(owner);
  };
  for (size_t k = 0; k < quads.size(); ++k) {
    const auto& q = quads[k];
    add(q[0], q[2], q[1], quad_owner[k]);  // bottom, facing −z
    add(q[0], q[3], q[2], quad_owner[k]);
    add(n + q[0], n + q[1], n + q[2], quad_owner[k]);  // top, facing +z
    add(n + q[0], n + q[2], n + q[3], quad_owner[k]);
  }
  for (size_t k = 0; k < outline.size(); ++k) {
    const int a = outline[k].first, bb = outline[(k + 1) % outline.size()].first;
    add(a, bb, n + bb, outline[k].second);  // side quad, facing outward
    add(a, n + bb, n + a, outline[k].second);
  }
  return c;
}

Mat3 diagonalTurn() { return Eigen::AngleAxisd(0.9, Vec3(1, 2, 3).normalized()).toRotationMatrix(); }

}  // namespace

// Needle-thin parallel slabs (the teeth of a comb turned diagonally, 5 000 teeth 0.002 wide and
// 0.002 apart, 100 long): every tooth's box overlaps every other's, so a box hierarchy alone
// tests pairs by the ten million. The search must still finish complete (no budget cuts it
// short), find no crossing where there is none — also with one tooth bent to within a tenth of
// the gap of its neighbour — and find a bent tooth that passes through its neighbour, reporting
// a pair of those two teeth and a place between them.
TEST(SelfIntersection, NeedleThinParallelSlabs) {
  const int n = 5000, k = 2345;
  const double p = 0.004, w = 0.002, len = 100, h = 5;
  const Mat3 turn = diagonalTurn();
  const Comb clear = comb(n, p, w, len, h, turn);
  auto t0 = std::chrono::steady_clock::now();
  bool complete = false;
  EXPECT_FALSE(findSelfIntersection(clear.mesh, 0, &complete));
  EXPECT_TRUE(complete);
  std::printf("comb of %d needle-thin teeth, %zu triangles: %.3f s\n", n, clear.mesh.triangles.size(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());

  const Comb close = comb(n, p, w, len, h, turn, k, 0.9 * (p - w));  // tip 0.0002 from the next tooth
  complete = false;
  EXPECT_FALSE(findSelfIntersection(close.mesh, 0, &complete));
  EXPECT_TRUE(complete);

  const double shift = p + 0.5 * w;  // the tip half inside the next tooth's tip
  const Comb crossed = comb(n, p, w, len, h, turn, k, shift);
  complete = false;
  const auto hit = findSelfIntersection(crossed.mesh, 0, &complete);
  EXPECT_TRUE(complete);
  ASSERT_TRUE(hit);
  std::array<int, 2> owners{crossed.owner[size_t(hit->triangle_a)], crossed.owner[size_t(hit->triangle_b)]};
  std::sort(owners.begin(), owners.end());
  EXPECT_EQ(owners[0], k);
  EXPECT_EQ(owners[1], k + 1);
  // The place, turned back into the comb's frame: within the two teeth's span.
  const Vec3 at = turn.transpose() * hit->point;
  const double eps = 1e-9 * len;
  EXPECT_GE(at.x(), k * p - eps);
  EXPECT_LE(at.x(), (k + 1) * p + w + shift + eps);
  EXPECT_GE(at.y(), -eps);
  EXPECT_LE(at.y(), len + eps);
  EXPECT_GE(at.z(), -eps);
  EXPECT_LE(at.z(), h + eps);
  EXPECT_TRUE(findSelfIntersection(soup(crossed.mesh.positions, {crossed.mesh.triangles[size_t(hit->triangle_a)],
                                                                  crossed.mesh.triangles[size_t(hit->triangle_b)]})));

  // The same shell through prepareMesh: one body, refused with the place; the near miss passes,
  // checked completely.
  try {
    prepareMesh(crossed.mesh, "comb.stl");
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("comb.stl: the surface intersects itself near ("), std::string::npos) << e.what();
  }
  const LoadedMesh loaded = prepareMesh(close.mesh, "close.stl");
  EXPECT_EQ(loaded.bodies.size(), 1u);
  EXPECT_TRUE(loaded.self_intersection_checked);
}

// A small comb against the search over all pairs: the same smallest pair, bent or not.
TEST(SelfIntersection, ParallelSlabsMatchBruteForce) {
  const double p = 0.004, w = 0.002;
  for (const auto& [bent, shift] : std::vector<std::pair<int, double>>{{-1, 0.0}, {2, 0.9 * (p - w)}, {2, p + 0.5 * w}, {1, 2.3 * p}}) {
    const Comb c = comb(6, p, w, 10, 1, diagonalTurn(), bent, shift);
    const auto fast = findSelfIntersection(c.mesh);
    const auto brute = bruteForce(c.mesh);
    ASSERT_EQ(bool(fast), bool(brute)) << bent << " " << shift;
    EXPECT_EQ(bool(fast), shift > p - w) << bent << " " << shift;
    if (fast) {
      EXPECT_EQ(fast->triangle_a, brute->first);
      EXPECT_EQ(fast->triangle_b, brute->second);
    }
  }
}
