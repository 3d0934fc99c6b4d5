// The planner's overlay (render/plan_overlay.h) on the bundled Fig. 1 model: the pair's ids in
// the ID pass where they are expected, the gripper moving with --roll, the caption and the
// failing features agreeing with PoseChecker, bad indices refused.
#include <gtest/gtest.h>

#include <set>

#include "core/planner.h"
#include "render/ids.h"
#include "render/plan_overlay.h"
#include "render/snapshot.h"
#include "render_fixture.h"

using namespace dg;
using namespace dg::render;
using dg::testing::gl;

namespace {

struct Planned {
  DualModel model;
  GripperParams gripper;
  PlanResult plan;
};

const Planned& fig1() {
  static Planned p = [] {
    Planned x;
    x.model = loadDualModel(std::string(DUALGRASP_SOURCE_DIR) + "/assets/fig1-offcentre-notch.obj");
    x.gripper = defaultGripper(x.model.diagonal);
    x.plan = dg::plan(x.model, x.gripper);
    return x;
  }();
  return p;
}

SnapshotOptions options() {
  SnapshotOptions o;
  o.width = 640;
  o.height = 320;
  return o;
}

// The first pair (priority order) that has grasp points.
int pairWithPoints(const PlanResult& plan) {
  for (int k = 0; k < int(plan.pairs.size()); ++k)
    if (!plan.pairs[size_t(k)].points.empty()) return k;
  return -1;
}

}  // namespace

TEST(PlanOverlay, OutOfRangeIndicesAreRefused) {
  const Planned& p = fig1();
  PoseChecker checker(p.model, p.gripper);
  PlanOverlayChoice c;
  c.pair = int(p.plan.pairs.size());
  EXPECT_THROW(planOverlay(p.model, p.plan, checker, c), Error);
  c.pair = -1;
  EXPECT_THROW(planOverlay(p.model, p.plan, checker, c), Error);
  c.pair = pairWithPoints(p.plan);
  ASSERT_GE(c.pair, 0);
  c.point = int(p.plan.pairs[size_t(c.pair)].points.size());
  EXPECT_THROW(planOverlay(p.model, p.plan, checker, c), Error);
}

TEST(PlanOverlay, VerdictMatchesThePoseChecker) {
  const Planned& p = fig1();
  PoseChecker checker(p.model, p.gripper);
  int checked = 0;
  for (int k = 0; k < int(p.plan.pairs.size()); ++k) {
    const PairResult& pr = p.plan.pairs[size_t(k)];
    if (pr.points.empty()) continue;
    for (double roll : {0.0, 90.0, 180.0}) {
      PlanOverlayChoice c{k, 0, roll};
      PlanOverlay po = planOverlay(p.model, p.plan, checker, c);
      ASSERT_TRUE(po.verdict && po.pose);
      const PoseVerdict v = checkPose(p.model, p.gripper, graspPoseFor(p.model, pr.fi, pr.fj, pr.points[0], roll * M_PI / 180), pr.fi, pr.fj);
      EXPECT_EQ(po.verdict->valid, v.valid);
      EXPECT_EQ(po.verdict->reason, v.reason);
      EXPECT_EQ(po.overlay.caption.find(v.valid ? "valid" : reasonName(v.reason)) != std::string::npos, true)
          << po.overlay.caption;
      if (!v.valid && v.offense.vertex >= 0) {
        EXPECT_EQ(po.overlay.fail_vertices, std::vector<int>{v.offense.vertex});
      }
      if (!v.valid && v.offense.part != GripperPart::none) {
        EXPECT_EQ(po.overlay.fail_gripper.size(), 1u);
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
}

// The pair's faces show their overlap polygon in the real view and their dual points (drawn
// over everything) at the projected dual points in the dual view.
TEST(PlanOverlay, PairIdsAppearInTheIdPass) {
  DG_REQUIRE_GL();
  const Planned& p = fig1();
  PoseChecker checker(p.model, p.gripper);
  const int k = pairWithPoints(p.plan);
  ASSERT_GE(k, 0);
  const PairResult& pr = p.plan.pairs[size_t(k)];
  PlanOverlay po = planOverlay(p.model, p.plan, checker, {k, 0, 0});
  po.overlay.gripper.clear();  // keep the pads from covering the faces in this check
  SnapshotOptions o = options();
  o.dual.labels = false;
  Snapshot snap = renderSnapshot(*gl().renderer, p.model, po.overlay, o);
  const IdImage& ids = snap.frame.ids;
  long overlap_px = 0;
  for (int y = 0; y < ids.height; ++y)
    for (int x = 0; x < ids.width / 2; ++x) {
      const uint32_t id = ids.at(x, y);
      overlap_px += id == makeId(IdKind::Overlap, uint32_t(pr.fi)) || id == makeId(IdKind::Overlap, uint32_t(pr.fj));
      // No overlap id of any other face.
      if (idKind(id) == IdKind::Overlap) {
        ASSERT_TRUE(idIndex(id) == uint32_t(pr.fi) || idIndex(id) == uint32_t(pr.fj));
      }
    }
  EXPECT_GT(overlap_px, 20);
  ASSERT_TRUE(snap.dual);
  const double r0 = dualCompressRadius(p.model, o.dual);
  for (int f : {pr.fi, pr.fj}) {
    Vec2 px;
    ASSERT_TRUE(snap.dual->project(compressDual(p.model.faces[size_t(f)].dual, r0), px));
    EXPECT_EQ(ids.at(int(px.x()), int(px.y())), makeId(IdKind::DualPoint, uint32_t(f))) << "face " << f;
  }
}

// Rolling the gripper about the grasp axis moves its pixels.
TEST(PlanOverlay, RollChangesTheGripperPixels) {
  DG_REQUIRE_GL();
  const Planned& p = fig1();
  PoseChecker checker(p.model, p.gripper);
  const int k = pairWithPoints(p.plan);
  ASSERT_GE(k, 0);
  SnapshotOptions o = options();
  o.view = ViewMode::Real;
  auto gripperPixels = [&](double roll) {
    PlanOverlay po = planOverlay(p.model, p.plan, checker, {k, 0, roll});
    Snapshot snap = renderSnapshot(*gl().renderer, p.model, po.overlay, o);
    std::set<long> px;
    for (int y = 0; y < snap.frame.ids.height; ++y)
      for (int x = 0; x < snap.frame.ids.width; ++x)
        if (idKind(snap.frame.ids.at(x, y)) == IdKind::Gripper) px.insert(long(y) * snap.frame.ids.width + x);
    dg::testing::keep(snap.frame.color, "plan_roll_" + std::to_string(int(roll)));
    return px;
  };
  const auto a = gripperPixels(0), b = gripperPixels(90), a2 = gripperPixels(0);
  ASSERT_GT(a.size(), 100u);
  ASSERT_GT(b.size(), 100u);
  EXPECT_EQ(a, a2);  // deterministic
  long differ = 0;
  for (long q : a) differ += !b.count(q);
  for (long q : b) differ += !a.count(q);
  EXPECT_GT(differ, long(a.size() / 5));
}
