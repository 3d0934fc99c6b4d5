// Roll intervals (core/roll_intervals.h) against dense sampling: 100 000 rolls over 360° at one
// grasp point of the Fig. 1 object and one of a corpus part; every interval end found by
// bisection from 36 samples must lie within 0.01° (plus the dense step) of the dense sampling's
// transition, and every end reported must itself be a valid roll.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "core/dual_model.h"
#include "core/planner.h"
#include "core/roll_intervals.h"

using namespace dg;

namespace {

struct DenseRun {
  double start, end;  // degrees, end may exceed 360 when the run wraps
};

// Maximal runs of valid samples among n evenly spaced rolls (wrapping through 0).
std::vector<DenseRun> denseRuns(const std::vector<bool>& v) {
  const int n = int(v.size());
  const double step = 360.0 / n;
  std::vector<DenseRun> out;
  int first_invalid = -1;
  for (int k = 0; k < n; ++k)
    if (!v[size_t(k)]) {
      first_invalid = k;
      break;
    }
  if (first_invalid < 0) return {{0, 360}};
  for (int s = 1; s <= n; ++s) {
    const int k = (first_invalid + s) % n;
    if (!v[size_t(k)] || v[size_t((k + n - 1) % n)]) continue;
    int len = 0;
    while (v[size_t((k + len) % n)]) ++len;
    double a = (first_invalid + s) * step;
    a -= 360.0 * std::floor(a / 360.0);
    out.push_back({a, a + (len - 1) * step});
  }
  std::sort(out.begin(), out.end(), [](const DenseRun& x, const DenseRun& y) { return x.start < y.start; });
  return out;
}

void compareWithDense(const DualModel& m, const PoseChecker& checker, int fi, int fj, const Vec3& point) {
  const RollIntervalOptions opt;  // 0.01°
  const std::vector<RollInterval> iv = rollIntervals(checker, m, fi, fj, point, 36, opt);
  const int N = 100000;
  const double step = 360.0 / N;
  std::vector<bool> dense(N);
  for (int k = 0; k < N; ++k)
    dense[size_t(k)] = checker.checkPose(graspPoseFor(m, fi, fj, point, (360.0 * k / N) * std::numbers::pi / 180.0), fi, fj).valid;
  const std::vector<DenseRun> runs = denseRuns(dense);
  ASSERT_EQ(iv.size(), runs.size());
  ASSERT_FALSE(iv.empty());
  // The true end lies between two dense samples and within 0.01° beyond the reported end.
  const double tol = opt.resolution_deg + step + 1e-9;
  for (size_t k = 0; k < iv.size(); ++k) {
    SCOPED_TRACE(testing::Message() << "interval " << k << ": [" << iv[k].start_deg << ", " << iv[k].end_deg
                                    << "], dense [" << runs[k].start << ", " << runs[k].end << "]");
    if (runs[k].start == 0 && runs[k].end == 360) {
      EXPECT_TRUE(iv[k].full);
      continue;
    }
    EXPECT_FALSE(iv[k].full);
    EXPECT_NEAR(iv[k].start_deg, runs[k].start, tol);
    EXPECT_NEAR(iv[k].end_deg, runs[k].end, tol);
    for (double end : {iv[k].start_deg, iv[k].end_deg})
      EXPECT_TRUE(checker.checkPose(graspPoseFor(m, fi, fj, point, end * std::numbers::pi / 180.0), fi, fj).valid) << end;
    EXPECT_GT(iv[k].length(), 0);
    EXPECT_LT(iv[k].length(), 360);
  }
}

}  // namespace

TEST(RollIntervals, Fig1AgainstDenseSampling) {
  const DualModel m = loadDualModel(std::string(DUALGRASP_SOURCE_DIR) + "/assets/fig1-offcentre-notch.obj");
  const GripperParams g = presetGripper("robotiq-2f-85");
  const PoseChecker checker(m, g);
  // Faces D (x = −30) and H (x = +30), through the file point (−30, 2, 3) on D: the table
  // (y = −15) and the palm limit the roll to an interval about roll 0 (approach from above).
  // (E, x = 25, and G, x = 5, the notch walls, have the same normals: pick by plane too.)
  int D = -1, H = -1;
  for (size_t f = 0; f < m.faces.size(); ++f) {
    const Vec3 n = m.frame.directionToFile(m.faces[f].normal);
    const double x = m.frame.toFile(m.vertices[size_t(m.faces[f].loops[0][0])].position).x();
    if (n.x() < -0.999 && std::abs(x + 30) < 1e-9) D = int(f);
    if (n.x() > 0.999 && std::abs(x - 30) < 1e-9) H = int(f);
  }
  ASSERT_GE(D, 0);
  ASSERT_GE(H, 0);
  const Vec3 p = m.frame.toModel(Vec3(-30, 2, 3));
  compareWithDense(m, checker, D, H, p);
  const auto iv = rollIntervals(checker, m, D, H, p, 36);
  ASSERT_EQ(iv.size(), 1u);
  EXPECT_TRUE(iv[0].contains(0));
  EXPECT_FALSE(iv[0].contains(180));  // from below: through the table
}

TEST(RollIntervals, CorpusPartAgainstDenseSampling) {
  const std::filesystem::path file = std::filesystem::path(DUALGRASP_CORPUS_DIR) / "trimesh/angle_block.STL";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "corpus not found at " << file;
  // angle_block is drawn in inches.
  const DualModel m = loadDualModel(file.string());
  const GripperParams g = presetGripper("robotiq-2f-85", "in");
  PlannerOptions po;
  po.rolls = 36;
  po.points_per_pair = 16;
  const PlanResult r = plan(m, g, po);
  // The first grasp point whose valid rolls are neither none nor all: both kinds of end.
  for (const Grasp& gr : r.grasps) {
    const PairResult& p = r.pairs[size_t(gr.pair)];
    int valid = 0;
    for (const Grasp& o : r.grasps) valid += o.pair == gr.pair && o.point == gr.point;
    if (valid == po.rolls) continue;
    const PoseChecker checker(m, g, po.validity);
    compareWithDense(m, checker, p.fi, p.fj, p.points[size_t(gr.point)]);
    return;
  }
  GTEST_SKIP() << "no grasp point with a partial roll range";
}

TEST(RollIntervals, ContainsWraps) {
  RollInterval r;
  r.start_deg = 350;
  r.end_deg = 370;
  EXPECT_TRUE(r.contains(355));
  EXPECT_TRUE(r.contains(5));
  EXPECT_TRUE(r.contains(-5));
  EXPECT_FALSE(r.contains(11));
  EXPECT_FALSE(r.contains(349));
}
