// Criteria 1, 3 and 4 on hand-built models: the §6.1 sign rule and the (7.1.4) trap, slot
// walls, same-side pairs (FPO_s), pads, palm/finger interference, the table, and the exact
// interference test against an independent brute-force separating-axis oracle.
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>
#include <random>

#include <Eigen/Geometry>
#include <thread>

#include "core/error.h"
#include "core/polygon_boolean.h"
#include "core/validity.h"
#include "core/validity_fixtures.h"

using namespace dg;
using dg::testing::findFace;
using dg::testing::modelFromMesh;
using dg::testing::prism;

namespace {

GripperParams testGripper() {
  GripperParams g;
  g.name = "test";
  g.max_opening = 4.0;
  g.min_opening = 0.1;
  g.finger_length = 1.0;
  g.finger_width = 0.4;
  g.finger_thickness = 0.2;
  g.palm_depth = 0.5;
  g.palm_width = 0.4;
  g.pad_length = 0.4;
  return g;
}

// U profile: walls x ∈ [0,1] and [2,3], base y ∈ [0,1], slot x ∈ [1,2], y ∈ [1,3].
DualModel uModel() {
  return modelFromMesh(prism({{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}}, 2.0),
                       false);
}
// Stepped block: y ∈ [0,1] over x ∈ [0,3] and a column x ∈ [0,1] up to y = 2.
DualModel stepModel() {
  return modelFromMesh(prism({{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 2}, {0, 2}}, 2.0), false);
}
// Box x ∈ [0,3], y ∈ [0,3] with a bump x ∈ [3,3.5], y ∈ [1,1.5] on its right wall.
DualModel bumpModel() {
  return modelFromMesh(
      prism({{0, 0}, {3, 0}, {3, 1}, {3.5, 1}, {3.5, 1.5}, {3, 1.5}, {3, 3}, {0, 3}}, 2.0), false);
}

// Printed (7.1.4), for the trap test.
bool printed7_1_4(const Face& a, const Face& b) {
  const double s = a.dual.dot(b.dual) < 0 ? -1 : 1;
  if (s < 0) return a.sign > 0 && b.sign > 0;
  return a.sign * b.dual.norm() + b.sign * a.dual.norm() > 0;
}

// Independent oracle: closed triangle vs open box by the separating axis theorem (13 axes,
// Akenine-Möller), in the box's frame, plus containment by brute-force ray parity.
bool satTriangleBox(Vec3 v0, Vec3 v1, Vec3 v2, const Vec3& h) {
  const Vec3 f[3] = {v1 - v0, v2 - v1, v0 - v2};
  const Vec3 V[3] = {v0, v1, v2};
  auto separated = [&](const Vec3& a) {
    if (a.squaredNorm() < 1e-24) return false;
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& v : V) { lo = std::min(lo, a.dot(v)); hi = std::max(hi, a.dot(v)); }
    const double r = h.x() * std::abs(a.x()) + h.y() * std::abs(a.y()) + h.z() * std::abs(a.z());
    return lo >= r || hi <= -r;  // open box: touching separates
  };
  for (int i = 0; i < 3; ++i)
    if (separated(Vec3::Unit(i))) return false;
  if (separated(f[0].cross(-f[2]))) return false;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (separated(Vec3::Unit(i).cross(f[j]))) return false;
  return true;
}

bool bruteContains(const TriangleMesh& m, const Vec3& p) {
  const Vec3 d = Vec3(0.3141, 0.5926, 0.5358).normalized();
  int count = 0;
  for (const auto& t : m.triangles) {
    const Vec3 &a = m.positions[t[0]], &b = m.positions[t[1]], &c = m.positions[t[2]];
    const Vec3 e1 = b - a, e2 = c - a, h = d.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-15) continue;
    const Vec3 s = p - a;
    const double u = s.dot(h) / det;
    const Vec3 q = s.cross(e1);
    const double v = d.dot(q) / det, tt = e2.dot(q) / det;
    if (u > 0 && v > 0 && u + v < 1 && tt > 0) ++count;
  }
  return count % 2 == 1;
}

bool oracleIntersects(const TriangleMesh& m, const GripperBox& box, const Mat3& R, const Vec3& c) {
  const Vec3 h = box.halfExtents();
  const Vec3 bc = R * box.center() + c;
  for (const auto& t : m.triangles) {
    Vec3 v[3];
    for (int k = 0; k < 3; ++k) v[k] = R.transpose() * (m.positions[t[k]] - bc);
    if (satTriangleBox(v[0], v[1], v[2], h)) return true;
  }
  return bruteContains(m, bc);
}

}  // namespace

TEST(SuitablePair, BoxOppositeFacesAndRejections) {
  const DualModel M = dg::testing::boxModel(Vec3(2, 1, 1.5));
  const int xm = findFace(M, -Vec3::UnitX(), Vec3(0, 0.5, 0.5));
  const int xp = findFace(M, Vec3::UnitX(), Vec3(2, 0.5, 0.5));
  const int yp = findFace(M, Vec3::UnitY(), Vec3(1, 1, 0.5));
  const int ym = findFace(M, -Vec3::UnitY(), Vec3(1, 0, 0.5));
  ASSERT_GE(xm, 0); ASSERT_GE(xp, 0); ASSERT_GE(yp, 0); ASSERT_EQ(ym, M.rest_face);
  GripperParams g = testGripper();
  PairVerdict v = suitablePair(M, xm, xp, g);
  EXPECT_TRUE(v.suitable) << reasonName(v.reason);
  EXPECT_TRUE(v.opposite_sides);
  EXPECT_NEAR(v.spacing, 2.0, 1e-12);
  EXPECT_NEAR((v.axis - Vec3::UnitX()).norm(), 0, 1e-12);  // from face i (−x) to face j
  EXPECT_EQ(suitablePair(M, yp, ym, g).reason, Reason::rest_face);
  EXPECT_EQ(suitablePair(M, xm, yp, g).reason, Reason::not_parallel);
  g.max_opening = 1.9;
  EXPECT_EQ(suitablePair(M, xm, xp, g).reason, Reason::too_wide);
  g.max_opening = 4;
  g.min_opening = 2.1;
  EXPECT_EQ(suitablePair(M, xm, xp, g).reason, Reason::too_narrow);
  EXPECT_THROW(suitablePair(M, 0, 99, g), Error);
}

TEST(SuitablePair, SlotWallsFacingEachOtherAreRejected) {
  const DualModel M = uModel();
  const int inner_left = findFace(M, Vec3::UnitX(), Vec3(1, 2, 1));    // normal into the slot
  const int inner_right = findFace(M, -Vec3::UnitX(), Vec3(2, 2, 1));
  const int outer_left = findFace(M, -Vec3::UnitX(), Vec3(0, 1, 1));
  const int outer_right = findFace(M, Vec3::UnitX(), Vec3(3, 1, 1));
  ASSERT_GE(inner_left, 0); ASSERT_GE(inner_right, 0);
  const GripperParams g = testGripper();
  const PairVerdict v = suitablePair(M, inner_left, inner_right, g);
  EXPECT_EQ(v.reason, Reason::facing);
  EXPECT_EQ(M.faces[inner_left].sign, -1);
  EXPECT_EQ(M.faces[inner_right].sign, -1);
  EXPECT_TRUE(suitablePair(M, outer_left, outer_right, g).suitable);
  // Inner left wall (+x) with outer right wall (+x): same direction.
  EXPECT_EQ(suitablePair(M, inner_left, outer_right, g).reason, Reason::same_direction);
}

TEST(SuitablePair, PrintedEquation714TrapIsRejected) {
  const DualModel M = stepModel();
  const int top_low = findFace(M, Vec3::UnitY(), Vec3(2, 1, 1));   // y = 1, x ∈ [1,3]
  const int top_high = findFace(M, Vec3::UnitY(), Vec3(0.5, 2, 1));  // y = 2
  ASSERT_GE(top_low, 0); ASSERT_GE(top_high, 0);
  const Face &a = M.faces[top_low], &b = M.faces[top_high];
  ASSERT_EQ(a.sign, 1); ASSERT_EQ(b.sign, 1);
  ASSERT_GT(a.dual.dot(b.dual), 0);  // same side of the origin
  EXPECT_TRUE(printed7_1_4(a, b));  // (7.1.4) as printed accepts the pair ...
  GripperParams g = testGripper();
  EXPECT_EQ(suitablePair(M, top_low, top_high, g).reason, Reason::same_direction);  // ... §6.1 not
}

TEST(SuitablePair, SameSidePairIsFound) {
  const DualModel M = stepModel();
  // The column x ∈ [0,1]: its walls x = 0 (−x) and x = 1 (+x, above the step) lie on the same
  // side of the centroid (x = 1.25).
  const int left = findFace(M, -Vec3::UnitX(), Vec3(0, 1, 1));
  const int step_wall = findFace(M, Vec3::UnitX(), Vec3(1, 1.5, 1));
  ASSERT_GE(left, 0); ASSERT_GE(step_wall, 0);
  const PairVerdict v = suitablePair(M, left, step_wall, testGripper());
  EXPECT_TRUE(v.suitable) << reasonName(v.reason);
  EXPECT_FALSE(v.opposite_sides);  // FPO_s
  EXPECT_GT(v.s, 0);
  EXPECT_NEAR(v.spacing, 1.0, 1e-12);
  EXPECT_NE(M.faces[left].sign, M.faces[step_wall].sign);
}

TEST(SuitablePair, SignRuleMatchesThePrimalGeometry) {
  // For every parallel pair of every fixture: not same_direction/facing ⇔ the normals are
  // opposite and each face's plane lies on the inner side of the other.
  int checked = 0;
  for (const DualModel& M : {uModel(), stepModel(), bumpModel(), dg::testing::boxModel(Vec3(1, 2, 3))}) {
    GripperParams g = testGripper();
    g.max_opening = 100;
    g.min_opening = 0;
    for (int i = 0; i < (int)M.faces.size(); ++i)
      for (int j = 0; j < (int)M.faces.size(); ++j) {
        if (i == j) continue;
        const PairVerdict v = suitablePair(M, i, j, g);
        if (v.reason == Reason::not_parallel) continue;
        const Face &a = M.faces[i], &b = M.faces[j];
        const Vec3 pb = b.offset * b.normal;  // a point of plane j
        const bool away = a.normal.dot(b.normal) < 0 && a.normal.dot(pb) - a.offset < 0;
        const bool ok = v.reason != Reason::same_direction && v.reason != Reason::facing;
        EXPECT_EQ(away, ok) << "pair " << i << "," << j << " " << reasonName(v.reason);
        ++checked;
      }
  }
  EXPECT_GT(checked, 20);
}

TEST(PoseCheck, ApproachFromAboveIsValidFromBelowHitsTheTable) {
  const DualModel M = dg::testing::boxModel(Vec3(2, 2, 2));
  const int xm = findFace(M, -Vec3::UnitX(), Vec3(0, 1, 1));
  const int xp = findFace(M, Vec3::UnitX(), Vec3(2, 1, 1));
  GripperParams g = testGripper();
  g.finger_length = 1.5;  // from below, the palm (y ∈ [−1.5, −1]) ends under the table y = −1
  PoseChecker checker(M, g);
  const GraspPose above = graspPoseFor(M, xm, xp, Vec3(0, 0.3, 0), 0.0);
  EXPECT_NEAR(above.width, 2.0, 1e-12);
  const Mat3 R = gripperRotation(above);
  EXPECT_NEAR(R.col(2).dot(-Vec3::UnitY()), 1.0, 1e-12);  // roll 0 approaches from above
  PoseVerdict v = checker.checkPose(above, xm, xp);
  EXPECT_TRUE(v.valid) << reasonName(v.reason);
  EXPECT_NEAR(v.pad_fraction[0], 1.0, 1e-9);
  GraspPose below = above;
  below.roll = std::numbers::pi;
  v = checker.checkPose(below, xm, xp);
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.reason, Reason::table);
  EXPECT_EQ(v.criterion, 4);
  EXPECT_EQ(v.offense.feature, Feature::gripper_below_table);
  EXPECT_EQ(v.offense.part, GripperPart::palm);
  EXPECT_GT(v.offense.value, 0);
  // Sideways approach: clear of the table and the box.
  below.roll = std::numbers::pi / 2;
  EXPECT_TRUE(checker.checkPose(below, xm, xp).valid);
  // The one-off call agrees.
  EXPECT_TRUE(dg::checkPose(M, g, above, xm, xp).valid);
}

TEST(PoseCheck, PadFractionsAndPadOffFace) {
  const DualModel M = dg::testing::boxModel(Vec3(2, 2, 2));  // centred: y, z ∈ [−1, 1]
  const int xm = findFace(M, -Vec3::UnitX(), Vec3(0, 1, 1));
  const int xp = findFace(M, Vec3::UnitX(), Vec3(2, 1, 1));
  GripperParams g = testGripper();
  ValidityOptions opt;
  opt.check_table = false;
  PoseChecker checker(M, g, opt);
  // Roll π/2: approach along model ... the pad spans y over its length (z_g) — find which.
  GraspPose p = graspPoseFor(M, xm, xp, Vec3(0, 0, 0.9), 0.0);
  // Roll 0: gripper z = −y, gripper y = z × x = −y × x = +z (model). The pad spans model z
  // over ±finger_width/2 = ±0.2 around 0.9: covered [0.7, 1.0] of [0.7, 1.1] = 3/4.
  std::array<double, 2> f = checker.padFractions(p, xm, xp);
  EXPECT_NEAR(f[0], 0.75, 1e-9);
  EXPECT_NEAR(f[1], 0.75, 1e-9);
  p = graspPoseFor(M, xm, xp, Vec3(0, 0, 1.17), 0.0);  // covered 0.03 of 0.4 = 7.5 % < 10 %
  PoseVerdict v = checker.checkPose(p, xm, xp);
  EXPECT_EQ(v.reason, Reason::pad_off_face);
  EXPECT_EQ(v.criterion, 3);
  EXPECT_NEAR(v.offense.value, 0.075, 1e-9);
  p = graspPoseFor(M, xm, xp, Vec3(0, 0, 1.5), 0.0);  // entirely off
  v = checker.checkPose(p, xm, xp);
  EXPECT_EQ(v.reason, Reason::pad_off_face);
  EXPECT_EQ(v.offense.value, 0.0);
  // A pose whose pads are not in the face planes at all.
  p = graspPoseFor(M, xm, xp, Vec3(0, 0, 0), 0.0);
  p.width = 1.5;
  EXPECT_EQ(checker.checkPose(p, xm, xp).reason, Reason::pad_off_face);
}

TEST(PoseCheck, PadOnFaceWithHoleUsesTheLoops) {
  // Box with a hand-made hole in face −x's loops: the pad over the hole covers nothing.
  DualModel M = dg::testing::boxModel(Vec3(2, 2, 2));
  const int xm = findFace(M, -Vec3::UnitX(), Vec3(0, 1, 1));
  const int xp = findFace(M, Vec3::UnitX(), Vec3(2, 1, 1));
  // Hole: square |y|, |z| ≤ 0.5 in plane x = −1 (model), as extra vertices.
  std::vector<int> hole;
  for (auto [yy, zz] : std::vector<std::pair<double, double>>{{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}}) {
    M.vertices.push_back(Vertex{.position = Vec3(-1, yy, zz)});
    hole.push_back(static_cast<int>(M.vertices.size()) - 1);
  }
  M.faces[xm].loops.push_back(hole);
  ValidityOptions opt;
  opt.check_table = false;
  PoseChecker checker(M, testGripper(), opt);
  const auto f = checker.padFractions(graspPoseFor(M, xm, xp, Vec3(0, 0, 0), 0.0), xm, xp);
  EXPECT_NEAR(f[0], 0.0, 1e-12);
  EXPECT_NEAR(f[1], 1.0, 1e-9);
  const auto g = checker.padFractions(graspPoseFor(M, xm, xp, Vec3(0, 0, 0.5), 0.0), xm, xp);
  EXPECT_NEAR(g[0], 0.5, 1e-9);  // model z ∈ [0.3, 0.7]: half over the hole
}

// Many holes (a drill pattern) in face −x of a box: the pad fraction, computed loop by loop with
// the loops that miss the pad skipped, equals Boost.Geometry's intersection of the pad with the
// whole polygon with holes, for random grasp points and rolls.
TEST(PoseCheck, PadFractionOverManyHolesMatchesTheWholePolygon) {
  DualModel M = dg::testing::boxModel(Vec3(2, 2, 2));
  const int xm = findFace(M, -Vec3::UnitX(), Vec3(0, 1, 1));
  const int xp = findFace(M, Vec3::UnitX(), Vec3(2, 1, 1));
  // 7 × 7 holes of side 0.12 on a 0.25 grid, in plane x = −1 of the model frame.
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j) {
      std::vector<int> hole;
      for (auto [dy, dz] : std::vector<std::pair<double, double>>{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        M.vertices.push_back(Vertex{.position = Vec3(-1, 0.25 * i + 0.06 * dy, 0.25 * j + 0.06 * dz)});
        hole.push_back(static_cast<int>(M.vertices.size()) - 1);
      }
      M.faces[xm].loops.push_back(hole);
    }
  ValidityOptions opt;
  opt.check_table = false;
  const GripperParams gripper = testGripper();
  PoseChecker checker(M, gripper, opt);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.9, 0.9), roll(0, 2 * std::numbers::pi);
  int partial = 0;
  for (int n = 0; n < 200; ++n) {
    const GraspPose pose = graspPoseFor(M, xm, xp, Vec3(0, u(rng), u(rng)), roll(rng));
    const double got = checker.padFractions(pose, xm, xp)[0];
    // The oracle: pad rectangle and the whole face polygon in the pad's plane coordinates.
    const Mat3 R = gripperRotation(pose);
    const GripperBox pad = gripperGeometry(gripper, pose.width).pads[0];  // a copy: the geometry is a temporary
    auto to2 = [&](const Vec3& p) {
      const Vec3 d = p - pose.center;
      return BgPoint(d.dot(R.col(1)), d.dot(R.col(2)));
    };
    BgPolygon pad_poly, face;
    for (auto [a, b] : std::vector<std::pair<double, double>>{{pad.lo.y(), pad.lo.z()}, {pad.lo.y(), pad.hi.z()},
                                                               {pad.hi.y(), pad.hi.z()}, {pad.hi.y(), pad.lo.z()}})
      bg::append(pad_poly.outer(), BgPoint(a, b));
    bg::correct(pad_poly);
    const Face& F = M.faces[xm];
    for (size_t l = 0; l < F.loops.size(); ++l) {
      if (l > 0) face.inners().emplace_back();
      auto& ring = l == 0 ? face.outer() : face.inners().back();
      for (int vid : F.loops[l]) bg::append(ring, to2(M.vertices[vid].position));
    }
    bg::correct(face);
    BgMulti inter;
    bg::intersection(pad_poly, face, inter);
    const double want = bg::area(inter) / bg::area(pad_poly);
    ASSERT_NEAR(got, want, 1e-9) << "pose " << n;
    partial += want > 0.01 && want < 0.99;
  }
  EXPECT_GT(partial, 100);  // the pads really straddle holes
}

TEST(PoseCheck, PalmAndFingerInterference) {
  const GripperParams g = testGripper();
  {
    // Step block, walls x = 0 and x = 3 at y = 0.5, from above: the palm face sits at
    // y = 0.5 + 1 − 0.2 = 1.3 < 2, inside the column x ∈ [0,1].
    const DualModel M = stepModel();
    const int l = findFace(M, -Vec3::UnitX(), Vec3(0, 0.5, 1));
    const int r = findFace(M, Vec3::UnitX(), Vec3(3, 0.5, 1));
    ASSERT_TRUE(suitablePair(M, l, r, g).suitable);
    PoseChecker checker(M, g);
    const Vec3 at = Vec3(1.5, 0.5, 1.0) - M.frame.origin_in_file;
    const PoseVerdict v = checker.checkPose(graspPoseFor(M, l, r, at, 0.0), l, r);
    EXPECT_EQ(v.reason, Reason::palm);
    EXPECT_EQ(v.offense.part, GripperPart::palm);
    EXPECT_NE(v.offense.feature, Feature::none);
    EXPECT_GE(v.offense.face, 0);
  }
  {
    // Bump on the right wall: finger j passes through it from above, clear sideways.
    const DualModel M = bumpModel();
    const int l = findFace(M, -Vec3::UnitX(), Vec3(0, 0.5, 1));
    const int r = findFace(M, Vec3::UnitX(), Vec3(3, 0.5, 1));
    GripperParams tall = g;
    tall.finger_length = 3.0;  // palm above the box
    PoseChecker checker(M, tall);
    const Vec3 at = Vec3(1.5, 0.5, 1.0) - M.frame.origin_in_file;
    PoseVerdict v = checker.checkPose(graspPoseFor(M, l, r, at, 0.0), l, r);
    EXPECT_EQ(v.reason, Reason::finger);
    EXPECT_EQ(v.offense.part, GripperPart::finger_j);
    const Vec3 w = v.offense.point + M.frame.origin_in_file;  // witness on the bump
    EXPECT_GE(w.x(), 3.0 - 1e-9);
    EXPECT_LE(w.y(), 1.5 + 1e-9);
    v = checker.checkPose(graspPoseFor(M, l, r, at, std::numbers::pi / 2), l, r);
    EXPECT_TRUE(v.valid) << reasonName(v.reason);
  }
}

TEST(Interference, EachWitnessKind) {
  // Unit cube mesh centred at the origin as the "object".
  const TriangleMesh cube = prism({{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}}, 1.0);
  TriangleMesh m = cube;
  for (auto& p : m.positions) p.z() -= 0.5;
  InterferenceChecker tree(m, std::sqrt(3.0));
  const Mat3 I = Mat3::Identity();
  InterferenceHit hit;
  // Object wholly inside a big box: a vertex inside.
  EXPECT_TRUE(tree.intersects({Vec3::Constant(-2), Vec3::Constant(2)}, I, Vec3::Zero(), &hit));
  EXPECT_EQ(hit.kind, HitKind::vertex_inside);
  // Box wholly inside the object: containment.
  EXPECT_TRUE(tree.intersects({Vec3::Constant(-0.1), Vec3::Constant(0.1)}, I, Vec3(0.1, 0, 0), &hit));
  EXPECT_EQ(hit.kind, HitKind::box_inside_object);
  EXPECT_FALSE(tree.surfaceIntersects({Vec3::Constant(-0.1), Vec3::Constant(0.1)}, I, Vec3::Zero()));
  // A thin slab through the middle of the cube, wider than it: object edges cross its faces.
  EXPECT_TRUE(tree.intersects({Vec3(-2, -2, -0.05), Vec3(2, 2, 0.05)}, I, Vec3::Zero(), &hit));
  EXPECT_EQ(hit.kind, HitKind::edge_crosses_face);
  // A long thin bar piercing the cube through two opposite faces: box edges pierce faces.
  EXPECT_TRUE(tree.intersects({Vec3(-2, -0.05, -0.05), Vec3(2, 0.05, 0.05)}, I, Vec3::Zero(), &hit));
  EXPECT_EQ(hit.kind, HitKind::box_edge_pierces);
  // Touching face to face is not interference; a gap is not either.
  EXPECT_FALSE(tree.intersects({Vec3(0.5, -1, -1), Vec3(1, 1, 1)}, I, Vec3::Zero()));
  EXPECT_FALSE(tree.intersects({Vec3(0.6, -1, -1), Vec3(1, 1, 1)}, I, Vec3::Zero()));
  EXPECT_TRUE(tree.intersects({Vec3(0.49, -1, -1), Vec3(1, 1, 1)}, I, Vec3::Zero()));
  // vertexBehind: the whole cube lies beyond x = −0.6 (normal +x) but not beyond x = −0.4.
  GripperPlane p;
  p.normal = Vec3::UnitX();
  p.offset = -0.6;
  p.dual = dualPoint(p.normal, p.offset);
  p.sign = -1;
  EXPECT_EQ(tree.vertexBehind(p), -1);
  p.offset = -0.4;
  p.dual = dualPoint(p.normal, p.offset);
  EXPECT_GE(tree.vertexBehind(p), 0);
  // A plane through the origin: no dual point, primal fallback.
  p.offset = 0;
  p.dual_valid = false;
  p.dual = Vec3::Zero();
  EXPECT_GE(tree.vertexBehind(p), 0);
}

TEST(Interference, AgreesWithBruteForceSatOracleOnRandomBoxes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  int disagreements = 0, hits = 0, total = 0;
  for (const DualModel& M : {uModel(), stepModel(), bumpModel()}) {
    InterferenceChecker tree(M.mesh, M.diagonal);
    for (int k = 0; k < 3000; ++k) {
      const Vec3 c = 2.0 * Vec3(U(rng), U(rng), U(rng));
      const Mat3 R = Eigen::Quaterniond(Eigen::Vector4d(U(rng), U(rng), U(rng), U(rng)).normalized()).toRotationMatrix();
      const Vec3 h(0.05 + 0.6 * std::abs(U(rng)), 0.05 + 0.6 * std::abs(U(rng)), 0.05 + 2 * std::abs(U(rng)));
      const GripperBox box{-h, h};
      const bool mine = tree.intersects(box, R, c);
      const bool ref = oracleIntersects(M.mesh, box, R, c);
      disagreements += mine != ref;
      hits += ref;
      ++total;
    }
  }
  EXPECT_EQ(disagreements, 0);
  EXPECT_GT(hits, total / 5);
  EXPECT_LT(hits, total * 4 / 5);
}

TEST(Interference, FarFromTheOriginTheBoundsStayConservative) {
  // The tree keeps its node bounds in float, rounded outward. Far from the origin a float step
  // (1/32 at 3e5) is far larger than the gaps tested here (1e-6, far above double rounding):
  // penetrations and gaps of 1e-6 must still be told apart, exactly as the oracle does.
  const Vec3 T(1e5 + 0.3, -2e5 + 0.7, 3e5 + 0.1);
  // The bump box of bumpModel in its file frame: x ∈ [0, 3] (bump to 3.5 at y ∈ [1, 1.5]), z ∈ [0, 2].
  TriangleMesh m = prism({{0, 0}, {3, 0}, {3, 1}, {3.5, 1}, {3.5, 1.5}, {3, 1.5}, {3, 3}, {0, 3}}, 2.0);
  for (auto& p : m.positions) p += T;
  const InterferenceChecker tree(m, boundingDiagonal(m.positions));
  const Mat3 I = Mat3::Identity();
  const double d = 1e-6;
  // A slab over the top face (z = 2) dipping d into it, then lifted d clear of it.
  for (const double z0 : {2 - d, 2 + d}) {
    const GripperBox slab{Vec3(0.5, 0.5, z0), Vec3(1.5, 1.5, z0 + 1)};
    EXPECT_EQ(tree.intersects(slab, I, T), z0 < 2) << z0;
    EXPECT_EQ(oracleIntersects(m, slab, I, T), z0 < 2) << z0;
  }
  // A bar beside the bump's tip (x = 3.5), reaching d into it and starting d clear of it.
  for (const double x1 : {3.5 - d, 3.5 + d}) {
    const GripperBox bar{Vec3(x1, 1.1, 0.5), Vec3(x1 + 1, 1.4, 1.5)};
    EXPECT_EQ(tree.intersects(bar, I, T), x1 < 3.5) << x1;
    EXPECT_EQ(oracleIntersects(m, bar, I, T), x1 < 3.5) << x1;
  }
  // vertexBehind on a plane d above the bottom (z = 0) finds a bottom vertex; d below, none.
  for (const double z : {d, -d}) {
    GripperPlane p;
    p.normal = Vec3::UnitZ();
    p.offset = T.z() + z;
    p.sign = dualSign(p.offset);
    p.dual = dualPoint(p.normal, p.offset);
    const int v = tree.vertexBehind(p);
    if (z > 0) {
      ASSERT_GE(v, 0);
      EXPECT_NEAR(m.positions[v].z(), T.z(), 1e-9);
    } else {
      EXPECT_EQ(v, -1);
    }
  }
  // Random rotated boxes in and about the part: the tree agrees with the brute-force oracle, and a
  // box placed once (place) answers as the box given by its pose.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  int hits = 0;
  for (int k = 0; k < 2000; ++k) {
    const Mat3 R = Eigen::Quaterniond(Eigen::Vector4d(U(rng), U(rng), U(rng), U(rng)).normalized()).toRotationMatrix();
    const Vec3 h(0.05 + 0.3 * std::abs(U(rng)), 0.05 + 0.3 * std::abs(U(rng)), 0.05 + std::abs(U(rng)));
    const Vec3 c = T + Vec3(1.75 + 3 * U(rng), 1.5 + 2.6 * U(rng), 1 + 2 * U(rng));
    const GripperBox box{-h, h};
    const bool ref = oracleIntersects(m, box, R, c);
    EXPECT_EQ(tree.intersects(box, R, c), ref) << k;
    const PlacedBox placed = tree.place(box, R, c);
    EXPECT_EQ(tree.intersects(placed), ref) << k;
    const auto planes = boxPlanes(box, R, c, boundingDiagonal(m.positions));
    for (int f = 0; f < 6; ++f) {
      EXPECT_EQ(placed.planes[f].offset, planes[f].offset);
      EXPECT_EQ(placed.planes[f].dual, planes[f].dual);
    }
    hits += ref;
  }
  EXPECT_GT(hits, 400);
  EXPECT_LT(hits, 1600);
}

TEST(Interference, GripperBodyTest693MatchesThePartBoxes) {
  // With finger_width == palm_width the body is exactly G_o − G_i: (6.9.3) on the signed dual
  // models must agree with "inside one of the three part boxes", also when a gripper plane
  // passes through the model origin (dual point undefined → primal fallback, no NaN).
  GripperParams g = testGripper();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int trial = 0; trial < 2; ++trial) {
    GraspPose pose;
    pose.axis = Vec3(U(rng), U(rng), U(rng)).normalized();
    pose.roll = 1.0;
    pose.width = 1.3;
    pose.center = trial == 0 ? Vec3(0.3, -0.2, 0.1) : Vec3::Zero();
    if (trial == 1) pose.center = -gripperRotation(pose) * Vec3(0, 0, 0.2);  // z = 0.2 plane (tip) through origin
    const GripperDualModel D = dualizeGripper(g, pose, 5.0);
    bool any_invalid = false;
    for (const auto& pl : D.outside) {
      EXPECT_TRUE(pl.dual.allFinite());
      any_invalid = any_invalid || !pl.dual_valid;
    }
    EXPECT_EQ(any_invalid, trial == 1);
    const GripperGeometry G = gripperGeometry(g, pose.width);
    const Mat3 R = gripperRotation(pose);
    int inside = 0;
    for (int k = 0; k < 20000; ++k) {
      const Vec3 l(1.5 * U(rng), 0.4 * U(rng), -0.8 + 1.2 * U(rng));
      bool in_part = false;
      for (const auto& b : G.parts)
        in_part = in_part || ((l - b.lo).minCoeff() > 1e-9 && (b.hi - l).minCoeff() > 1e-9);
      bool near = false;
      for (const auto& b : G.parts)
        near = near || ((l - b.lo).cwiseAbs().minCoeff() < 1e-7 || (b.hi - l).cwiseAbs().minCoeff() < 1e-7);
      if (near) continue;
      const bool body = insideGripperBody(D, R * l + pose.center);
      EXPECT_EQ(body, in_part) << l.transpose();
      inside += in_part;
    }
    EXPECT_GT(inside, 1000);
  }
}

TEST(PoseCheck, ConstChecksAgreeAcrossThreads) {
  const DualModel M = bumpModel();
  GripperParams g = testGripper();
  g.finger_length = 3.0;
  const PoseChecker checker(M, g);
  const int l = findFace(M, -Vec3::UnitX(), Vec3(0, 0.5, 1));
  const int r = findFace(M, Vec3::UnitX(), Vec3(3, 0.5, 1));
  const Vec3 at = Vec3(1.5, 0.5, 1.0) - M.frame.origin_in_file;
  std::vector<int> serial, parallel(64 * 4);
  for (int k = 0; k < 64 * 4; ++k)
    serial.push_back(static_cast<int>(checker.checkPose(graspPoseFor(M, l, r, at, k * 0.1), l, r).reason));
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int k = t * 64; k < (t + 1) * 64; ++k)
        parallel[k] = static_cast<int>(checker.checkPose(graspPoseFor(M, l, r, at, k * 0.1), l, r).reason);
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(serial, parallel);
  int valid = 0, finger = 0;
  for (int r0 : serial) { valid += r0 == (int)Reason::none; finger += r0 == (int)Reason::finger; }
  EXPECT_GT(valid, 0);
  EXPECT_GT(finger, 0);
}

// On the models the real builder makes from the project's assets: every suitable pair, posed at
// the pseudo-centre of face i's loop from above and sideways, gets a verdict with ids in range;
// the cube's side pairs are valid from above.
TEST(PoseCheck, BuiltAssetModels) {
  const std::string dir = std::string(DUALGRASP_SOURCE_DIR) + "/assets/";
  for (const char* name : {"cube.obj", "l-block.obj", "through-hole-block.obj", "fig12-comb.obj"}) {
    const DualModel M = loadDualModel(dir + name);
    const GripperParams g = defaultGripper(M.diagonal);
    const PoseChecker checker(M, g);
    int suitable = 0, valid = 0;
    for (int i = 0; i < (int)M.faces.size(); ++i)
      for (int j = 0; j < (int)M.faces.size(); ++j) {
        if (i == j || !suitablePair(M, i, j, g).suitable) continue;
        ++suitable;
        Vec3 c = Vec3::Zero();
        for (int v : M.faces[i].loops[0]) c += M.vertices[v].position;
        c /= M.faces[i].loops[0].size();
        for (double roll : {0.0, std::numbers::pi / 2, std::numbers::pi}) {
          const PoseVerdict v = checker.checkPose(graspPoseFor(M, i, j, c, roll), i, j);
          valid += v.valid;
          if (!v.valid) {
            EXPECT_LT(v.offense.face, (int)M.faces.size());
            EXPECT_LT(v.offense.vertex, (int)M.vertices.size());
            EXPECT_LT(v.offense.edge, (int)M.edges.size());
            EXPECT_TRUE(v.offense.point.allFinite());
          }
        }
      }
    std::printf("%s: %d suitable pairs, %d of %d poses valid\n", name, suitable, valid, 3 * suitable);
    EXPECT_GT(suitable, 0) << name;
    if (std::string(name) == "cube.obj") {
      EXPECT_GT(valid, 0) << name;
    }
  }
}
