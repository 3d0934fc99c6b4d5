// The planner of chapter 7 on closed forms worked out by hand (the derivations are in the
// comments), its invariance under a rigid motion and uniform scale of the input, and its
// independence of the thread count.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "core/dual_model.h"
#include "core/error.h"
#include "core/planner.h"
#include "gripper_fixture.h"
#include "mesh_factory.h"

using namespace dg;
using namespace dg::test;

namespace {

// Fig. 1's prism as the assets build it: outline x ∈ [−30, 30], z ∈ [−20, 20], y ∈ [−15, 15],
// the notch from x = e2 to e1 down to z = −10; faces identified by plane.
struct Fig1 {
  DualModel m;
  std::map<char, int> id;
};

Fig1 fig1(double e2, double e1) {
  Fig1 f;
  f.m = buildDualModel(asLoaded(prismXZ(fig1Outline(e2, e1, -10), -15, 15)));
  auto find = [&](const Vec3& n, const Vec3& p) {
    for (size_t k = 0; k < f.m.faces.size(); ++k) {
      const Face& F = f.m.faces[k];
      if (f.m.frame.directionToFile(F.normal).dot(n) > 1 - 1e-9 &&
          std::abs(F.normal.dot(f.m.frame.toModel(p)) - F.offset) < 1e-9)
        return int(k);
    }
    return -1;
  };
  f.id['A'] = find({0, 1, 0}, {0, 15, 0});
  f.id['J'] = find({0, -1, 0}, {0, -15, 0});
  f.id['D'] = find({-1, 0, 0}, {-30, 0, 0});
  f.id['E'] = find({-1, 0, 0}, {e1, 0, 0});
  f.id['F'] = find({0, 0, 1}, {0, 0, -10});
  f.id['G'] = find({1, 0, 0}, {e2, 0, 0});
  f.id['H'] = find({1, 0, 0}, {30, 0, 0});
  f.id['I'] = find({0, 0, -1}, {0, 0, -20});
  // B (right of the notch) and C (left) share the plane z = 20.
  for (size_t k = 0; k < f.m.faces.size(); ++k) {
    const Face& F = f.m.faces[k];
    if (f.m.frame.directionToFile(F.normal).z() > 0.999 && F.offset > 0) {
      Vec3 c = Vec3::Zero();
      for (int v : F.loops[0]) c += f.m.frame.toFile(f.m.vertices[v].position);
      f.id[c.x() / F.loops[0].size() > e1 - 1e-9 ? 'B' : 'C'] = int(k);
    }
  }
  return f;
}

std::pair<int, int> ordered(int a, int b) { return {std::min(a, b), std::max(a, b)}; }

struct Expect {
  char a, b;
  PairSet set;
  double width, area;
};

void checkPairs(const Fig1& f, const PlanResult& r, const std::vector<Expect>& expect) {
  ASSERT_EQ(r.pairs.size(), expect.size());
  for (size_t k = 0; k < expect.size(); ++k) {
    SCOPED_TRACE(std::string(1, expect[k].a) + expect[k].b);
    const PairResult& p = r.pairs[k];
    EXPECT_EQ(ordered(p.fi, p.fj), ordered(f.id.at(expect[k].a), f.id.at(expect[k].b)));
    EXPECT_EQ(p.set, expect[k].set);
    EXPECT_NEAR(p.verdict.spacing, expect[k].width, 1e-9);
    EXPECT_NEAR(p.overlap.area, expect[k].area, 1e-9 * expect[k].area);
  }
}

}  // namespace

// Off-centre notch (x ∈ [5, 25]): centroid (−5, 0, −5/3) (outline 2400 minus notch 600 at
// (15, 5)). Signed offsets d = n·x − n·c: B, C (z = 20): 65/3; I (z = −20, −z): 55/3;
// F (floor z = −10, +z): −25/3 (−); D (x = −30, −x): 25; E (x = 25, −x): −30 (−);
// G (x = 5, +x): 10; H (x = 30, +x): 35. Parallel pairs and criterion 1 (§6.1):
//   B–I, C–I: opposite sides, both + → FPO_ch, width 65/3 + 55/3 = 40;
//   D–G: opposite sides, both + → FPO_d (G is not on the hull), width 25 + 10 = 35;
//   F–I: same side (both on −w), F −, I + farther → valid, FPO_s, width |−25/3 + 55/3| = 10;
//   E–H: same side (+u), E −, H + farther → valid, FPO_s, width |−30 + 35| = 5;
//   E–G: same side, the farther E is − → facing (the notch walls); D–H: width 60 → too wide;
//   A–J: J is the resting face; B–C, B–F, C–F, D–E, G–H point the same way.
// Overlap areas (the projection of the smaller face lies inside the larger): B–I: B is 5 × 30
// = 150; C–I: 35 × 30 = 1050; D–G: G is 30 × 30 = 900; F–I: 20 × 30 = 600; E–H: 30 × 30 = 900.
// Order: ch by (7.1.10) key |d_i − d_j| = 10/3 for both, tie by face ids (B before C); then
// D–G; then FPO_s by key: F–I |−25/3 − 55/3| = 80/3, E–H |−30 − 35| = 65.
TEST(PlannerClosedForm, Fig1OffCentreNotch) {
  Fig1 f = fig1(5, 25);
  ASSERT_EQ(f.id.size(), 10u);
  PlanResult r = plan(f.m, testGripper(50), PlannerOptions{.rolls = 8, .points_per_pair = 4, .threads = 0, .keep_rejected = false, .validity = {}});
  EXPECT_EQ(r.counts.candidate_pairs, 45);
  EXPECT_EQ(r.counts.suitable_pairs, 5);
  EXPECT_EQ(r.counts.suitable_ch, 2);
  EXPECT_EQ(r.counts.suitable_d, 1);
  EXPECT_EQ(r.counts.suitable_s, 2);
  EXPECT_EQ(r.counts.rejected[Reason::facing], 1);
  EXPECT_EQ(r.counts.rejected[Reason::too_wide], 1);
  EXPECT_EQ(r.counts.rejected[Reason::rest_face], 1);
  EXPECT_EQ(r.counts.rejected[Reason::same_direction], 5);
  EXPECT_EQ(r.counts.rejected[Reason::not_parallel], 45 - 13);
  checkPairs(f, r,
             {{'B', 'I', PairSet::ch, 40, 150}, {'C', 'I', PairSet::ch, 40, 1050}, {'D', 'G', PairSet::d, 35, 900},
              {'F', 'I', PairSet::s, 10, 600}, {'E', 'H', PairSet::s, 5, 900}});
  EXPECT_EQ(r.counts.pairs_with_overlap, 5);
  EXPECT_EQ(r.counts.poses, r.counts.points * 8);
  EXPECT_GT(r.counts.valid, 0);
  // Valid grasps come in priority order and every pose is counted once.
  long long rejected_poses = 0;
  for (Reason x : {Reason::pad_off_face, Reason::palm, Reason::finger, Reason::table}) rejected_poses += r.counts.rejected[x];
  EXPECT_EQ(r.counts.valid + rejected_poses, r.counts.poses);
  for (size_t k = 1; k < r.grasps.size(); ++k) EXPECT_LE(r.grasps[k - 1].pair, r.grasps[k].pair);
}

// Centred notch (x ∈ [−10, 10]): centroid (0, 0, −5/3) in the notch. D: 30 (+), E (x = 10, −x):
// −10 (−), G (x = −10, +x): −10 (−), H: 30 (+). E–G: opposite sides, both − → facing (§6.1:
// "negative if the faces face each other"). D–G: same side, the farther D is + → FPO_s, width
// |30 − 10| = 20; E–H likewise, width 20. FPO_ch: B–I, C–I (B, C: 20 × 30 = 600 each). FPO_s
// keys: F–I 80/3, D–G |30 + 10| = 40, E–H 40 (tie: D before E by id). Overlaps: D–G and E–H
// are the 30 × 30 walls (900), F–I the 20 × 30 floor (600).
TEST(PlannerClosedForm, Fig1CentredNotch) {
  Fig1 f = fig1(-10, 10);
  PlanResult r = plan(f.m, testGripper(50), PlannerOptions{.rolls = 4, .points_per_pair = 2, .threads = 0, .keep_rejected = false, .validity = {}});
  EXPECT_EQ(r.counts.suitable_pairs, 5);
  EXPECT_EQ(r.counts.suitable_ch, 2);
  EXPECT_EQ(r.counts.suitable_d, 0);
  EXPECT_EQ(r.counts.suitable_s, 3);
  EXPECT_EQ(r.counts.rejected[Reason::facing], 1);
  // D–G and E–H tie on the key; the planner breaks ties by face ids.
  const bool dg_first = ordered(f.id['D'], f.id['G']) < ordered(f.id['E'], f.id['H']);
  std::vector<Expect> e = {{'B', 'I', PairSet::ch, 40, 600}, {'C', 'I', PairSet::ch, 40, 600}, {'F', 'I', PairSet::s, 10, 600},
                           {'D', 'G', PairSet::s, 20, 900}, {'E', 'H', PairSet::s, 20, 900}};
  if (!dg_first) std::swap(e[3], e[4]);
  if (ordered(f.id['B'], f.id['I']) > ordered(f.id['C'], f.id['I'])) std::swap(e[0], e[1]);
  checkPairs(f, r, e);
}

// A box resting on a face, gripper wider than the box: exactly the two horizontal pairs.
TEST(PlannerClosedForm, BoxHasExactlyTwoSuitablePairs) {
  DualModel m = buildDualModel(asLoaded(box({-10, -5, -20}, {10, 5, 20})));
  PlanResult r = plan(m, testGripper(50), PlannerOptions{.rolls = 4, .points_per_pair = 2, .threads = 0, .keep_rejected = false, .validity = {}});
  EXPECT_EQ(r.counts.candidate_pairs, 15);
  EXPECT_EQ(r.counts.suitable_pairs, 2);
  EXPECT_EQ(r.counts.rejected[Reason::rest_face], 1);
  EXPECT_EQ(r.counts.rejected[Reason::not_parallel], 12);
  for (const PairResult& p : r.pairs) {
    EXPECT_EQ(p.set, PairSet::ch);
    EXPECT_NEAR(std::abs(p.verdict.axis.y()), 0, 1e-12);  // both horizontal
  }
  // Widths 20 and 40, ordered by (7.1.10): both keys are 0 for a centred box; ids break the tie.
  std::vector<double> widths = {r.pairs[0].verdict.spacing, r.pairs[1].verdict.spacing};
  std::sort(widths.begin(), widths.end());
  EXPECT_NEAR(widths[0], 20, 1e-9);
  EXPECT_NEAR(widths[1], 40, 1e-9);
  // A narrower gripper loses the 40 pair to too_wide.
  PlanResult n = plan(m, testGripper(30), PlannerOptions{.rolls = 4, .points_per_pair = 2, .threads = 0, .keep_rejected = false, .validity = {}});
  EXPECT_EQ(n.counts.suitable_pairs, 1);
  EXPECT_EQ(n.counts.rejected[Reason::too_wide], 1);
}

TEST(Planner, SameResultsForAnyThreadCount) {
  Fig1 f = fig1(5, 25);
  PlannerOptions o{.rolls = 12, .points_per_pair = 6, .threads = 1, .keep_rejected = true, .validity = {}};
  PlanResult a = plan(f.m, testGripper(50), o);
  o.threads = 5;
  PlanResult b = plan(f.m, testGripper(50), o);
  ASSERT_EQ(a.grasps.size(), b.grasps.size());
  ASSERT_EQ(a.rejected.size(), b.rejected.size());
  for (size_t k = 0; k < a.grasps.size(); ++k) {
    EXPECT_EQ(a.grasps[k].pair, b.grasps[k].pair);
    EXPECT_EQ(a.grasps[k].point, b.grasps[k].point);
    EXPECT_EQ(a.grasps[k].roll_index, b.grasps[k].roll_index);
    EXPECT_EQ(a.grasps[k].pose_file, b.grasps[k].pose_file);
  }
  for (size_t k = 0; k < a.rejected.size(); ++k) EXPECT_EQ(a.rejected[k].verdict.reason, b.rejected[k].verdict.reason);
  EXPECT_EQ(a.counts.rejected, b.counts.rejected);
}

// A rigid motion M and uniform scale s of the input file: the same pairs and valid grasps, with
// every pose_file moved by exactly that motion (rotation R·R_a, translation s·R·t_a + t).
TEST(Planner, InvariantUnderRigidMotionAndScale) {
  std::mt19937 rng(17);
  TriangleMesh shape = prismXZ(fig1Outline(5, 25, -10), -15, 15);
  DualModel a = buildDualModel(asLoaded(shape));
  PlannerOptions o;
  o.rolls = 12;
  o.points_per_pair = 6;
  PlanResult ra = plan(a, testGripper(50), o);
  for (int trial = 0; trial < 3; ++trial) {
    Mat3 R = randomRotation(rng);
    const double s = std::uniform_real_distribution<double>(0.1, 10)(rng);
    const Vec3 t(13 * s, -4 * s, 7 * s);
    ModelOptions same_rest;
    same_rest.rest_face = a.rest_face;
    DualModel b = buildDualModel(asLoaded(transformed(shape, R, t, s)), same_rest);
    GripperParams g = scaledGripper(testGripper(50), s);
    PlanResult rb = plan(b, g, o);
    ASSERT_EQ(ra.pairs.size(), rb.pairs.size());
    for (size_t k = 0; k < ra.pairs.size(); ++k) {
      EXPECT_EQ(ra.pairs[k].fi, rb.pairs[k].fi);
      EXPECT_EQ(ra.pairs[k].fj, rb.pairs[k].fj);
      EXPECT_NEAR(rb.pairs[k].overlap.area, s * s * ra.pairs[k].overlap.area, 1e-9 * s * s * ra.pairs[k].overlap.area);
    }
    ASSERT_EQ(ra.grasps.size(), rb.grasps.size());
    for (size_t k = 0; k < ra.grasps.size(); ++k) {
      const Mat4& pa = ra.grasps[k].pose_file;
      const Mat4& pb = rb.grasps[k].pose_file;
      EXPECT_LT((pb.block<3, 3>(0, 0) - R * pa.block<3, 3>(0, 0)).norm(), 1e-9);
      EXPECT_LT((pb.block<3, 1>(0, 3) - (s * R * pa.block<3, 1>(0, 3) + t)).norm(), 1e-8 * s * 50);
    }
  }
}

TEST(Planner, BadOptionsAreRefused) {
  Fig1 f = fig1(5, 25);
  EXPECT_THROW(plan(f.m, testGripper(50), PlannerOptions{.rolls = 0, .points_per_pair = 16, .threads = 0, .keep_rejected = false, .validity = {}}), Error);
  EXPECT_THROW(plan(f.m, testGripper(50), PlannerOptions{.rolls = 36, .points_per_pair = 0, .threads = 0, .keep_rejected = false, .validity = {}}), Error);
  GripperParams bad = testGripper(50);
  bad.min_opening = 60;
  EXPECT_THROW(plan(f.m, bad), Error);
}

TEST(Planner, CancelStopsEarly) {
  Fig1 f = fig1(5, 25);
  std::atomic<bool> cancel{true};
  PlanResult r = plan(f.m, testGripper(50), PlannerOptions{}, {}, &cancel);
  EXPECT_TRUE(r.cancelled);
  EXPECT_EQ(r.counts.poses, 0);
}
