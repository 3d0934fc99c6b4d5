// The origin worker (viewer/origin_job.h): the latest request wins — a burst of requests ends
// with the outcome of the last one, equal (up to rounding) to the same work done from a copy of
// the base, though the worker moves its own models on in place — and a refused origin
// comes back as its line, with the unit, and no model.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "core/dualization_origin.h"
#include "core/suitable_pairs.h"
#include "viewer/origin_job.h"

namespace dg::viewer {
namespace {

const std::string kAssets = std::string(DUALGRASP_SOURCE_DIR) + "/assets/";

std::optional<OriginOutcome> waitFor(OriginJob& job, long long serial) {
  for (int i = 0; i < 4000; ++i) {
    if (std::optional<OriginOutcome> out = job.take(); out && out->request.serial == serial) return out;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return std::nullopt;
}

TEST(ViewerOriginJob, LatestRequestWinsAndMatchesTheWorkInPlace) {
  auto base = std::make_shared<const DualModel>(loadDualModel(kAssets + "fig12-comb.obj"));
  const GripperParams g = defaultGripper(base->diagonal);
  OriginJob job;
  job.prepare(base);  // copies ahead, given way to by the requests below
  OriginRequest r{base, std::nullopt, "mm", g, DisplayToggles{}, 0};
  const int n = 40;
  for (int k = 1; k <= n; ++k) {
    r.serial = k;
    r.origin_in_file = base->frame.centroid_in_file + Vec3(0.002 * k, 0.001 * k, 0) * base->diagonal;
    job.submit(r);
  }
  const std::optional<OriginOutcome> last = waitFor(job, n);
  ASSERT_TRUE(last);
  EXPECT_FALSE(job.busy());
  ASSERT_TRUE(last->model) << last->error;
  ASSERT_TRUE(last->dual_scene);
  ASSERT_TRUE(last->counts);  // the latest request always gets its counts
  EXPECT_LT((last->model->frame.origin_in_file - *r.origin_in_file).norm(), 1e-12 * base->diagonal);
  const OriginOutcome here = computeOrigin(r);
  ASSERT_TRUE(here.model);
  for (size_t f = 0; f < base->faces.size(); ++f) {
    EXPECT_EQ(last->model->faces[f].sign, here.model->faces[f].sign);
    // The worker may have moved one of its own models on (rounding of a few ulps per move).
    const Vec3 d = here.model->faces[f].dual;
    EXPECT_LT((last->model->faces[f].dual - d).norm(), 1e-10 * d.norm());
  }
  ASSERT_TRUE(here.counts);
  EXPECT_EQ(last->counts->ch, here.counts->ch);
  EXPECT_EQ(last->counts->d, here.counts->d);
  EXPECT_EQ(last->counts->s, here.counts->s);
  // Nothing older lands after it.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_FALSE(job.take());
}

// A drag's steps come without FPO counts; the counts asked for on their own afterwards are a
// full rebuild's at that origin (core/suitable_pairs.h on a model loaded with it), and come back
// with the caller's generation; a dual scene written into the worker's reused storage equals a
// fresh build for each step's origin.
TEST(ViewerOriginJob, DragStepsWithoutCountsThenCountsOnTheirOwn) {
  const std::string path = kAssets + "fig12-comb.obj";
  auto base = std::make_shared<const DualModel>(loadDualModel(path));
  const GripperParams g = defaultGripper(base->diagonal);
  OriginJob job;
  OriginRequest r{base, std::nullopt, "mm", g, DisplayToggles{}, 0};
  r.counts = false;
  std::optional<OriginOutcome> out;
  for (int k = 1; k <= 4; ++k) {
    r.serial = k;
    r.origin_in_file = base->frame.centroid_in_file + Vec3(0.003 * k, -0.002 * k, 0.001 * k) * base->diagonal;
    job.submit(r);
    out = waitFor(job, k);  // each step taken before the next: the worker reuses its scenes
    ASSERT_TRUE(out && out->model) << (out ? out->error : "no outcome");
    EXPECT_FALSE(out->counts);
    ASSERT_TRUE(out->dual_scene);
    const render::Scene fresh = render::buildDualScene(*out->model, {}, dualSceneOptions(DisplayToggles{}));
    ASSERT_EQ(out->dual_scene->points.size(), fresh.points.size());
    for (size_t i = 0; i < fresh.points.size(); ++i)
      for (int j = 0; j < 3; ++j) EXPECT_EQ(out->dual_scene->points[i].center[j], fresh.points[i].center[j]);
    ASSERT_EQ(out->dual_scene->translucent.size(), fresh.translucent.size());
    EXPECT_EQ(out->dual_scene->labels.size(), fresh.labels.size());
  }
  job.submitCounts({out->model, g, 77});
  std::optional<CountsOutcome> c;
  for (int i = 0; i < 4000 && !c; ++i) {
    c = job.takeCounts();
    if (!c) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(c);
  EXPECT_EQ(c->request.generation, 77);
  EXPECT_FALSE(c->request.model) << "the worker keeps no hold on the counted model";
  ModelOptions opt;
  opt.origin_in_file = r.origin_in_file;
  const SuitablePairs fpo = suitablePairs(loadDualModel(path, opt), g);
  EXPECT_EQ(c->counts.ch, fpo.ch);
  EXPECT_EQ(c->counts.d, fpo.d);
  EXPECT_EQ(c->counts.s, fpo.s);
  EXPECT_FALSE(job.busy());
}

TEST(ViewerOriginJob, RefusalComesBackWithItsUnit) {
  auto base = std::make_shared<const DualModel>(loadDualModel(kAssets + "cube.obj"));
  const Face& f = base->faces[0];
  const Vec3 on_plane = base->frame.toFile(f.offset * f.normal);  // the origin's foot on face A's plane
  OriginJob job;
  job.submit({base, on_plane, "cm", defaultGripper(base->diagonal), std::nullopt, 7});
  const std::optional<OriginOutcome> out = waitFor(job, 7);
  ASSERT_TRUE(out);
  EXPECT_FALSE(out->model);
  EXPECT_NE(out->error.find("face " + f.name + "'s plane"), std::string::npos) << out->error;
  EXPECT_NE(out->error.find(" cm"), std::string::npos) << out->error;
}

TEST(ViewerOriginJob, TakeWithinWaitsForTheStepInWorkAndNotWhenThereIsNone) {
  const auto base = std::make_shared<const DualModel>(loadDualModel(kAssets + "fig1-offcentre-notch.obj"));
  OriginJob job;
  // Nothing in flight: no wait, nothing taken (a generous bound: the limit is a minute).
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(job.takeWithin(std::chrono::minutes(1)).has_value());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20));
  // A request sent: its outcome is taken by the wait, whatever the worker's speed.
  const Vec3 at = base->frame.centroid_in_file + Vec3(0.01, 0.005, 0) * base->diagonal;
  OriginRequest r{base, at, "mm", defaultGripper(base->diagonal), std::nullopt, 1};
  r.counts = false;
  job.submit(r);
  const std::optional<OriginOutcome> out = job.takeWithin(std::chrono::minutes(1));
  ASSERT_TRUE(out.has_value());
  EXPECT_EQ(out->request.serial, 1);
  ASSERT_TRUE(out->model) << out->error;
  EXPECT_LT((out->model->frame.origin_in_file - at).norm(), 1e-12 * base->diagonal);
  EXPECT_FALSE(job.take().has_value());  // taken once
}

}  // namespace
}  // namespace dg::viewer
