// Moving the dualization origin of a built model (core/dualization_origin.h, §3.2) gives the
// model a full rebuild with that origin gives: the same offsets, dual points P' = n/(d − n·o)
// and signs, the same model-frame positions, hull duals and table dual point, and the same
// suitable pairs and FPO sets — on every asset, a rigid-moved copy of each, and a part whose
// centroid lies on a face plane. The signs are also checked against the file-frame planes
// directly (the side of each face plane the origin is on), and a crossing of one face plane
// flips that face's sign and no other.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "mesh_factory.h"
#include "core/dual_model.h"
#include "core/dualization_origin.h"
#include "core/error.h"
#include "core/gripper.h"
#include "core/suitable_pairs.h"

using namespace dg;
using namespace dg::test;
namespace fs = std::filesystem;

namespace {

const fs::path kAssets = fs::path(DUALGRASP_SOURCE_DIR) / "assets";

// Rounding of the two computations (offsets of size ~diagonal, each a few operations apart).
constexpr double kRel = 1e-9;

void expectSameDuals(const DualModel& moved, const DualModel& full, const std::string& what) {
  SCOPED_TRACE(what);
  const double L = full.diagonal;
  ASSERT_EQ(moved.faces.size(), full.faces.size());
  EXPECT_LT((moved.frame.origin_in_file - full.frame.origin_in_file).norm(), kRel * L);
  EXPECT_NEAR(moved.frame.origin_shift, full.frame.origin_shift, kRel * L);
  for (size_t f = 0; f < full.faces.size(); ++f) {
    const Face &a = moved.faces[f], &b = full.faces[f];
    EXPECT_EQ(a.sign, b.sign) << "face " << b.name;
    EXPECT_NEAR(a.offset, b.offset, kRel * L) << "face " << b.name;
    // |P'| = 1/|d|: compare relative to the larger dual point.
    EXPECT_LT((a.dual - b.dual).norm(), kRel * L * b.dual.squaredNorm() + 1e-300) << "face " << b.name;
    EXPECT_EQ(a.loops, b.loops);
    EXPECT_EQ(a.on_hull, b.on_hull);
  }
  ASSERT_EQ(moved.vertices.size(), full.vertices.size());
  for (size_t v = 0; v < full.vertices.size(); ++v)
    EXPECT_LT((moved.vertices[v].position - full.vertices[v].position).norm(), kRel * L);
  ASSERT_EQ(moved.mesh.positions.size(), full.mesh.positions.size());
  for (size_t v = 0; v < full.mesh.positions.size(); ++v)
    EXPECT_LT((moved.mesh.positions[v] - full.mesh.positions[v]).norm(), kRel * L);
  ASSERT_EQ(moved.hull.size(), full.hull.size());
  for (size_t h = 0; h < full.hull.size(); ++h) {
    EXPECT_NEAR(moved.hull[h].offset, full.hull[h].offset, kRel * L);
    EXPECT_LT((moved.hull[h].dual - full.hull[h].dual).norm(), kRel * L * full.hull[h].dual.squaredNorm() + 1e-300);
  }
  EXPECT_LT((moved.table_dual - full.table_dual).norm(), kRel * L * full.table_dual.squaredNorm());
  EXPECT_EQ(moved.edges.size(), full.edges.size());

  // Criterion 1 and the FPO sets (§7.1.2) on both.
  const GripperParams g = defaultGripper(full.diagonal);
  const SuitablePairs pa = suitablePairs(moved, g), pb = suitablePairs(full, g);
  EXPECT_EQ(pa.ch, pb.ch);
  EXPECT_EQ(pa.d, pb.d);
  EXPECT_EQ(pa.s, pb.s);
  ASSERT_EQ(pa.pairs.size(), pb.pairs.size());
  for (size_t k = 0; k < pb.pairs.size(); ++k) {
    EXPECT_EQ(pa.pairs[k].fi, pb.pairs[k].fi);
    EXPECT_EQ(pa.pairs[k].fj, pb.pairs[k].fj);
    EXPECT_EQ(pa.pairs[k].set, pb.pairs[k].set);
    EXPECT_NEAR(pa.pairs[k].rank_key, pb.pairs[k].rank_key, 1e-6 * (1 + std::abs(pb.pairs[k].rank_key)));
  }
}

// Which side of face f's plane `o` is on, from the file-frame geometry alone: +1 when the
// outward normal points away from o (§3.1.1).
int signFromFile(const DualModel& m, int f, const Vec3& o) {
  const Face& F = m.faces[size_t(f)];
  const Vec3 n = m.frame.directionToFile(F.normal);
  const Vec3 p = m.frame.toFile(m.vertices[size_t(F.loops[0][0])].position);
  return n.dot(p - o) > 0 ? 1 : -1;
}

// Origins about the centroid: 14 directions at three radii, some outside the part.
std::vector<Vec3> trialOrigins(const DualModel& m) {
  std::vector<Vec3> out;
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 1);
  for (double r : {0.05, 0.2, 0.45})
    for (int k = 0; k < 14; ++k) out.push_back(m.frame.centroid_in_file + r * m.diagonal * Vec3(g(rng), g(rng), g(rng)).normalized());
  return out;
}

void checkPart(const LoadedMesh& mesh, const std::string& what) {
  const DualModel base = buildDualModel(mesh);
  int tried = 0;
  for (const Vec3& o : trialOrigins(base)) {
    ModelOptions opt;
    opt.origin_in_file = o;
    DualModel moved = base;
    const bool clear = originClearance(base, o).clear();
    if (!clear) {
      EXPECT_THROW(moveDualizationOrigin(moved, o), Error);
      EXPECT_THROW(buildDualModel(mesh, opt), Error);
      continue;
    }
    ++tried;
    moveDualizationOrigin(moved, o);
    expectSameDuals(moved, buildDualModel(mesh, opt), what);
    for (size_t f = 0; f < moved.faces.size(); ++f) EXPECT_EQ(moved.faces[f].sign, signFromFile(base, int(f), o));
    // Moving on from a moved model, and back to the centroid, gives the default build again.
    moveDualizationOrigin(moved, std::nullopt);
    expectSameDuals(moved, base, what + ", back to the centroid");
  }
  EXPECT_GT(tried, 20) << what;
}

LoadedMesh rigidMoved(const LoadedMesh& l, unsigned seed) {
  std::mt19937 rng(seed);
  LoadedMesh out = l;
  out.mesh = transformed(l.mesh, randomRotation(rng), Vec3(120, -45, 300), 1.0);
  return out;
}

}  // namespace

TEST(DualizationOrigin, MatchesRebuildOnAssets) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(kAssets)) {
    if (e.path().extension() != ".obj") continue;
    const LoadedMesh l = loadMesh(e.path().string());
    checkPart(l, e.path().filename().string());
    checkPart(rigidMoved(l, 11), e.path().filename().string() + " moved");
    ++n;
  }
  EXPECT_GE(n, 7);
}

// The centroid on a face plane (the U-shape of test_dual_model.cpp: floor at f = h(√6 − 2)):
// back to the centroid, the origin is moved off the plane as the build moves it.
TEST(DualizationOrigin, CentroidOnAPlaneMovesAsTheBuildDoes) {
  const double h = 10, f = h * (std::sqrt(6.0) - 2);
  const std::vector<Vec2> u = {{-3, 0}, {3, 0}, {3, h}, {1, h}, {1, f}, {-1, f}, {-1, h}, {-3, h}};
  const LoadedMesh l = asLoaded(prismXZ(u, 0, 4));
  const DualModel base = buildDualModel(l);
  ASSERT_GT(base.frame.origin_shift, 0);
  DualModel m = base;
  const Vec3 chosen = base.frame.centroid_in_file + Vec3(0.5, 0.3, 1.0);
  moveDualizationOrigin(m, chosen);
  EXPECT_EQ(m.frame.origin_shift, 0);  // chosen, not moved
  ModelOptions opt;
  opt.origin_in_file = chosen;
  expectSameDuals(m, buildDualModel(l, opt), "chosen origin");
  moveDualizationOrigin(m, std::nullopt);
  expectSameDuals(m, base, "centroid, moved off the floor's plane");
  EXPECT_GT(m.frame.origin_shift, 0);
}

// Crossing one face plane flips that face's sign and no other (§3.2); an origin on the plane is
// refused with the distance, the face and the unit, and the model stays as it was.
TEST(DualizationOrigin, CrossingAPlaneFlipsItsSignAndOnePlaneIsRefused) {
  const DualModel base = loadDualModel((kAssets / "fig1-centred-notch.obj").string());
  // The notch wall E: a face not on the hull (its plane passes through the part).
  int wall = -1;
  for (size_t f = 0; f < base.faces.size(); ++f)
    if (base.faces[f].name == "E") wall = int(f);
  ASSERT_GE(wall, 0);
  const Face& E = base.faces[size_t(wall)];
  const Vec3 n = base.frame.directionToFile(E.normal);
  const Vec3 foot = base.frame.toFile(E.offset * E.normal);  // the centroid's foot on E's plane
  for (const double side : {-1.0, 1.0}) {
    DualModel m = base;
    const Vec3 o = foot + side * 0.01 * base.diagonal * n;
    moveDualizationOrigin(m, o);
    // Beyond the plane (along n) the outward normal points toward the origin: sign −.
    EXPECT_EQ(m.faces[size_t(wall)].sign, side > 0 ? -1 : 1);
    for (size_t f = 0; f < m.faces.size(); ++f) EXPECT_EQ(m.faces[f].sign, signFromFile(base, int(f), o));
  }
  DualModel m = base;
  const Vec3 on = foot + 1e-3 * base.tolerances.plane_clearance * base.diagonal * n;
  try {
    moveDualizationOrigin(m, on, "mm");
    FAIL() << "an origin on E's plane was accepted";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("of face E's plane"), std::string::npos) << msg;
    EXPECT_NE(msg.find(" mm"), std::string::npos) << msg;
    EXPECT_NE(msg.find("needs"), std::string::npos) << msg;
  }
  expectSameDuals(m, base, "after the refusal");
  EXPECT_THROW(moveDualizationOrigin(m, Vec3(std::nan(""), 0, 0)), Error);
}
