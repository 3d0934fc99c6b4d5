// The pose overlay (render/plan_overlay.h) on the bundled Fig. 1 model: the pair's ids in the
// ID pass where they are expected, the gripper moving with the roll and drawn within its
// projected body, only the failing part red, the failing features those of core's verdict,
// G_o and G_i an optional layer with G_i inside G_o, bad indices refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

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

// The overlay as its callers make it: core's verdict at the chosen pose, drawn.
PlanOverlay checked(const Planned& p, const PoseChecker& checker, const PlanOverlayChoice& c,
                    const PoseOverlayOptions& o = {}) {
  const std::optional<GraspPose> pose = choicePose(p.model, p.plan, c);
  std::optional<PoseVerdict> v;
  if (pose) {
    const PairResult& pr = p.plan.pairs[size_t(c.pair)];
    v = checker.checkPose(*pose, pr.fi, pr.fj);
  }
  return planOverlay(p.model, p.plan, p.gripper, c, v, o);
}

// Distance in pixels from q to the convex hull of `pts` (0 inside).
double distanceToHull(std::vector<Vec2> pts, const Vec2& q) {
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) { return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x(); };
  std::vector<Vec2> h(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); h[k++] = pts[i++])
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
  for (size_t i = pts.size() - 1, t = k + 1; i-- > 0; h[k++] = pts[i])
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
  h.resize(k - 1);  // counter-clockwise in (x, y), no repeated first point
  bool inside = h.size() >= 3;
  double d = 1e300;
  for (size_t i = 0; i < h.size(); ++i) {
    const Vec2 &a = h[i], &b = h[(i + 1) % h.size()];
    inside &= cross(a, b, q) >= 0;
    const Vec2 ab = b - a;
    const double t = std::clamp((q - a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
    d = std::min(d, (a + t * ab - q).norm());
  }
  return inside ? 0.0 : d;
}

// Each box's corners in image pixels of the view.
std::vector<std::vector<Vec2>> projectBoxes(const ViewTransform& view, const std::vector<render::GripperBox>& boxes) {
  std::vector<std::vector<Vec2>> out;
  for (const render::GripperBox& b : boxes) {
    std::vector<Vec2> px;
    for (const Vec3& c : b.corners) {
      Vec2 q;
      EXPECT_TRUE(view.project(c, q));
      px.push_back(q);
    }
    out.push_back(px);
  }
  return out;
}

// Lines are drawn up to 2.5 px wide and multisampled: a pixel of a box may reach this far past
// its projected outline.
constexpr double kLineReachPx = 3.0;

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
  EXPECT_THROW(checked(p, checker, c), Error);
  c.pair = -1;
  EXPECT_THROW(checked(p, checker, c), Error);
  c.pair = pairWithPoints(p.plan);
  ASSERT_GE(c.pair, 0);
  c.point = int(p.plan.pairs[size_t(c.pair)].points.size());
  EXPECT_THROW(checked(p, checker, c), Error);
}

// The overlay draws core's verdict: the caption names it, the offending vertex is the one
// failing vertex, and the gripper part in red is the one core names (the pad for a pad off its
// face, else the palm or finger), none for a valid pose.
TEST(PlanOverlay, FailuresAreThoseOfTheVerdict) {
  const Planned& p = fig1();
  PoseChecker checker(p.model, p.gripper);
  int checked_poses = 0, part_failures = 0;
  for (int k = 0; k < int(p.plan.pairs.size()); ++k) {
    const PairResult& pr = p.plan.pairs[size_t(k)];
    if (pr.points.empty()) continue;
    for (double roll : {0.0, 90.0, 180.0, 270.0}) {
      PlanOverlayChoice c{k, 0, roll};
      PlanOverlay po = checked(p, checker, c);
      ASSERT_TRUE(po.verdict && po.pose);
      const PoseVerdict& v = *po.verdict;
      EXPECT_NE(po.overlay.caption.find(v.valid ? "valid" : reasonName(v.reason)), std::string::npos)
          << po.overlay.caption;
      ASSERT_EQ(po.overlay.gripper.size(), 5u);  // palm, finger i, finger j, pad i, pad j
      std::vector<int> want;
      if (!v.valid && v.offense.feature == Feature::pad_area)
        want = {kPadBox[v.offense.part == GripperPart::finger_j ? 1 : 0]};
      else if (!v.valid && v.offense.part == GripperPart::palm)
        want = {kPalmBox};
      else if (!v.valid && v.offense.part != GripperPart::none)
        want = {kFingerBox[v.offense.part == GripperPart::finger_i ? 0 : 1]};
      EXPECT_EQ(po.overlay.fail_gripper, want) << po.overlay.caption;
      part_failures += !want.empty();
      if (!v.valid && v.offense.vertex >= 0) EXPECT_EQ(po.overlay.fail_vertices, std::vector<int>{v.offense.vertex});
      if (v.valid) EXPECT_TRUE(po.overlay.fail_vertices.empty() && po.overlay.fail_edges.empty());
      ++checked_poses;
    }
  }
  EXPECT_GT(checked_poses, 0);
  EXPECT_GT(part_failures, 0) << "no pose of the Fig. 1 object failed at a gripper part";
}

// G_o and G_i are an optional layer. The drawn body and G_i lie inside G_o (§4.1: G_o is the
// box around palm and fingers; G_i, open past G_o at the tip and sides, is drawn cut to it).
TEST(PlanOverlay, ModelsAreALayerAndLieInsideGo) {
  const Planned& p = fig1();
  const int k = pairWithPoints(p.plan);
  ASSERT_GE(k, 0);
  const GraspPose pose = *choicePose(p.model, p.plan, {k, 0, 40});
  const auto body = gripperBoxes(p.gripper, pose);
  ASSERT_EQ(body.size(), 5u);
  for (const render::GripperBox& b : body) {
    EXPECT_NE(b.part, render::GripperBox::Part::Outside);
    EXPECT_NE(b.part, render::GripperBox::Part::Inside);
  }
  const auto all = gripperBoxes(p.gripper, pose, true);
  ASSERT_EQ(all.size(), 7u);
  ASSERT_EQ(all[size_t(kOutsideBox)].part, render::GripperBox::Part::Outside);
  ASSERT_EQ(all[size_t(kInsideBox)].part, render::GripperBox::Part::Inside);
  // G_o's own axes: corner 0 and its neighbours along x (1), y (2), z (4).
  const auto& go = all[size_t(kOutsideBox)].corners;
  const Vec3 axes[3] = {go[1] - go[0], go[2] - go[0], go[4] - go[0]};
  const double tol = 1e-9 * p.model.diagonal;
  for (int b = 0; b < int(all.size()); ++b) {
    if (b == kOutsideBox) continue;
    for (const Vec3& c : all[size_t(b)].corners)
      for (const Vec3& a : axes) {
        const double t = (c - go[0]).dot(a) / a.norm();
        EXPECT_GE(t, -tol) << "box " << b;
        EXPECT_LE(t, a.norm() + tol) << "box " << b;
      }
  }
}

// Every pixel the ID pass gives to a gripper box lies within that box's projection (its 8
// corners projected with the view's camera), at several rolls and with the models layer on.
TEST(PlanOverlay, GripperPixelsStayWithinItsProjectedBody) {
  DG_REQUIRE_GL();
  const Planned& p = fig1();
  PoseChecker checker(p.model, p.gripper);
  const int k = pairWithPoints(p.plan);
  ASSERT_GE(k, 0);
  SnapshotOptions o = options();
  o.view = ViewMode::Real;
  for (bool models : {false, true})
    for (double roll : {0.0, 70.0, 160.0, 250.0}) {
      PoseOverlayOptions po_opt;
      po_opt.models = models;
      const PlanOverlay po = checked(p, checker, {k, 0, roll}, po_opt);
      const Snapshot snap = renderSnapshot(*gl().renderer, p.model, po.overlay, o);
      ASSERT_TRUE(snap.real);
      const auto hulls = projectBoxes(*snap.real, po.overlay.gripper);
      long pixels = 0, outside = 0;
      const IdImage& ids = snap.frame.ids;
      for (int y = 0; y < ids.height; ++y)
        for (int x = 0; x < ids.width; ++x) {
          const uint32_t id = ids.at(x, y);
          if (idKind(id) != IdKind::Gripper) continue;
          ++pixels;
          const uint32_t b = idIndex(id);
          ASSERT_LT(b, hulls.size());
          outside += distanceToHull(hulls[b], Vec2(x + 0.5, y + 0.5)) > kLineReachPx;
        }
      EXPECT_GT(pixels, 100) << "roll " << roll;
      EXPECT_EQ(outside, 0) << "roll " << roll << (models ? " with G_o, G_i" : "");
    }
}

// A pose that fails at one gripper part colours that part red and nothing else of the gripper:
// the pixels that change when the part is marked failing all lie within its projection, and
// they turn redder.
TEST(PlanOverlay, AFailingPoseColoursOnlyTheFailingPartRed) {
  DG_REQUIRE_GL();
  const Planned& p = fig1();
  PoseChecker checker(p.model, p.gripper);
  SnapshotOptions o = options();
  o.view = ViewMode::Real;
  o.width = 800;
  o.height = 600;
  int tried = 0;
  for (int k = 0; k < int(p.plan.pairs.size()) && tried < 2; ++k) {
    const PairResult& pr = p.plan.pairs[size_t(k)];
    for (int r = 0; r < 12 && !pr.points.empty(); ++r) {
      PlanOverlay po = checked(p, checker, {k, 0, 30.0 * r});
      if (po.overlay.fail_gripper.size() != 1) continue;
      const int part = po.overlay.fail_gripper[0];
      Overlay plain = po.overlay;
      plain.fail_gripper.clear();
      // Without the legend, whose "failing features" entry may come and go with the part.
      auto render = [&](const Overlay& ov) {
        SnapshotScenes sc = buildSnapshotScenes(p.model, ov, o);
        sc.real->legend.clear();
        sc.real->notes.clear();
        return renderSnapshot(*gl().renderer, sc, o);
      };
      const Snapshot a = render(po.overlay), b = render(plain);
      const auto hulls = projectBoxes(*a.real, po.overlay.gripper);
      long changed = 0, outside = 0;
      double redder = 0;
      for (int y = 0; y < o.height; ++y)
        for (int x = 0; x < o.width; ++x) {
          const uint8_t *ca = a.frame.color.pixel(x, y), *cb = b.frame.color.pixel(x, y);
          if (ca[0] == cb[0] && ca[1] == cb[1] && ca[2] == cb[2]) continue;
          ++changed;
          outside += distanceToHull(hulls[size_t(part)], Vec2(x + 0.5, y + 0.5)) > kLineReachPx;
          redder += (int(ca[0]) - int(ca[1])) - (int(cb[0]) - int(cb[1]));
        }
      dg::testing::keep(a.frame.color, "plan_fail_part_" + std::to_string(part));
      EXPECT_GT(changed, 20) << po.overlay.caption;
      EXPECT_EQ(outside, 0) << po.overlay.caption;
      EXPECT_GT(redder / std::max(changed, 1L), 20.0) << po.overlay.caption;
      ++tried;
      break;
    }
  }
  EXPECT_GT(tried, 0) << "no pose of the Fig. 1 object fails at one gripper part";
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
  PlanOverlay po = checked(p, checker, {k, 0, 0});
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
    PlanOverlay po = checked(p, checker, {k, 0, roll});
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
