// Criterion 1 and the FPO sets (core/suitable_pairs.h) against the rule applied to all
// n(n−1)/2 pairs of FC one by one (suitablePair, the oracle), on the box, the Fig. 1 object and
// random convex and curved parts; and the priority order of §7.1.2 with (7.1.10).
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>

#include "core/dual_model.h"
#include "core/suitable_pairs.h"
#include "gripper_fixture.h"
#include "mesh_factory.h"

using namespace dg;
using namespace dg::test;

namespace {

// Every pair tested: the sets and the rejection reasons.
void expectSameAsEveryPair(const DualModel& m, const GripperParams& g) {
  const SuitablePairs fpo = suitablePairs(m, g);
  const int n = int(m.faces.size());
  long long ch = 0, d = 0, s = 0;
  std::map<Reason, long long> rejected;
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const PairVerdict v = suitablePair(m, i, j, g);
      if (!v.suitable) {
        ++rejected[v.reason];
        continue;
      }
      pairs.push_back({i, j});
      const Face &a = m.faces[size_t(i)], &b = m.faces[size_t(j)];
      ++(a.on_hull && b.on_hull ? ch : v.opposite_sides ? d : s);
    }
  EXPECT_EQ(fpo.candidate_pairs, (long long)n * (n - 1) / 2);
  EXPECT_EQ(fpo.ch, ch);
  EXPECT_EQ(fpo.d, d);
  EXPECT_EQ(fpo.s, s);
  EXPECT_EQ(fpo.rejected.at(Reason::not_parallel), rejected[Reason::not_parallel]);
  for (const auto& [r, k] : rejected) EXPECT_EQ(fpo.rejected.at(r), k) << int(r);
  std::vector<std::pair<int, int>> got;
  for (const SuitablePair& p : fpo.pairs) got.push_back({p.fi, p.fj});
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, pairs);
  // Priority order: FPO_ch, FPO_d − FPO_ch, FPO_s; within a set by (7.1.10) up to the tie.
  const double tie = m.tolerances.on_plane * m.diagonal;
  for (size_t k = 1; k < fpo.pairs.size(); ++k) {
    const SuitablePair &p = fpo.pairs[k - 1], &q = fpo.pairs[k];
    EXPECT_LE(int(p.set), int(q.set));
    if (p.set == q.set) {
      EXPECT_LE(p.rank_key, q.rank_key + tie);
    }
  }
}

}  // namespace

// The box 40 × 10 × 30 (x, y, z) rests on its bottom (y, the lowest centroid height 5): the
// pairs x and z, both on the hull (FPO_ch), spacing |d_i + d_j| = 40 and 30, rank key
// |d_i − d_j| = 0 for both (symmetric about the centroid); not the vertical pair, whose face is
// the resting face (§4.2).
TEST(SuitablePairs, BoxClosedForm) {
  const DualModel m = buildDualModel(asLoaded(box(Vec3(-20, -5, -15), Vec3(20, 5, 15)), "box"));
  const SuitablePairs fpo = suitablePairs(m, testGripper(100));
  ASSERT_EQ(fpo.pairs.size(), 2u);
  EXPECT_EQ(fpo.ch, 2);
  EXPECT_EQ(fpo.d + fpo.s, 0);
  std::vector<double> spacing;
  for (const SuitablePair& p : fpo.pairs) {
    EXPECT_LT(p.fi, p.fj);
    EXPECT_NEAR(p.rank_key, 0, 1e-9);
    spacing.push_back(p.verdict.spacing);
  }
  std::sort(spacing.begin(), spacing.end());
  EXPECT_NEAR(spacing[0], 30, 1e-9);
  EXPECT_NEAR(spacing[1], 40, 1e-9);
  // Equal keys: ordered by face ids.
  EXPECT_LT(std::make_pair(fpo.pairs[0].fi, fpo.pairs[0].fj), std::make_pair(fpo.pairs[1].fi, fpo.pairs[1].fj));
  EXPECT_EQ(fpo.candidate_pairs, 15);
  expectSameAsEveryPair(m, testGripper(100));
  expectSameAsEveryPair(m, testGripper(35));  // the x pair (40 apart) no longer fits
  EXPECT_EQ(suitablePairs(m, testGripper(35)).pairs.size(), 1u);
}

TEST(SuitablePairs, SameAsTestingEveryPair) {
  expectSameAsEveryPair(buildDualModel(asLoaded(prismXZ(fig1Outline(-10, 10, -10), 0, 10), "fig1")), testGripper(100));
  expectSameAsEveryPair(buildDualModel(asLoaded(prismXZ(fig1Outline(5, 25, -10), 0, 10), "fig1")), testGripper(45));
  std::mt19937 rng(5);
  for (int k = 0; k < 4; ++k) {
    const DualModel m = buildDualModel(asLoaded(transformed(randomConvex(rng, 60), randomRotation(rng), Vec3(3, -2, 1), 10)));
    expectSameAsEveryPair(m, testGripper(15));
  }
  expectSameAsEveryPair(loadDualModel(std::string(DUALGRASP_SOURCE_DIR) + "/assets/fig12-comb.obj"), testGripper(80));
}
