// X-ray linking in the viewer window: hovering the notch wall E of the Fig. 1 object, hidden
// from the default view, outlines it through the geometry in front — pixels with E's id appear
// in the real view's ID pass where there were none, drawn in the highlight colour — and grasp
// points are depth-tested (those on the far face of pair C-I are hidden) unless see-through.
#include <gtest/gtest.h>

#include "core/feature_names.h"
#include "viewer_window.h"
#include "core/dual_model.h"
#include "render/palette.h"

namespace dg::test {
namespace {

TEST_F(ViewerWindow, HiddenFaceIsOutlinedThroughTheGeometry) {
  const std::string path = kAssets + "fig1-offcentre-notch.obj";
  const DualModel m = loadDualModel(path);
  const int e = findFace(m, "E");
  ASSERT_GE(e, 0);
  const RunResult r = view("open " + path + "\nwait-frames 3\nscreenshot-ids " + p("a") + "\nhover face E\nwait-frames 3\n"
                           "screenshot-ids " + p("b") + "\nquit\n");
  ASSERT_EQ(r.status, 0) << r.err;
  const Ids a = readIds(p("a")), b = readIds(p("b"));
  const Png pb = readPng(p("b.png"));
  ASSERT_EQ(a.w, kW);
  ASSERT_EQ(b.w, kW);
  const std::uint32_t id = render::makeId(IdKind::Face, std::uint32_t(e));
  const int split = 400 + (kW - 400) / 2;  // the real view: right of the sidebar, left of the split
  long before = 0, after = 0, lit = 0;
  const auto hl = render::palette::kHighlight;
  for (int y = 0; y < kH; ++y)
    for (int x = 400; x < split; ++x) {
      before += a.at(x, y) == id;
      if (b.at(x, y) != id) continue;
      ++after;
      const auto* q = pb.at(x, y);
      lit += std::abs(q[0] - int(255 * hl[0])) < 40 && std::abs(q[1] - int(255 * hl[1])) < 40 && std::abs(q[2] - int(255 * hl[2])) < 40;
    }
  EXPECT_LT(before, 20) << "face E is not hidden in the default view: the test needs it hidden";
  EXPECT_GT(after, 150) << "no outline of the hovered hidden face";
  EXPECT_GT(lit, after / 2) << "the outline is not drawn in the highlight colour";
}

TEST_F(ViewerWindow, GraspPointsAreDepthTestedUnlessSeeThrough) {
  const std::string path = kAssets + "fig1-offcentre-notch.obj";
  const RunResult r = view("open " + path + "\nrun-planner\npair 1\nroll 90\nwait-frames 3\nscreenshot-ids " + p("a") +
                           "\ntoggle see-through on\nwait-frames 3\nscreenshot-ids " + p("b") + "\nquit\n");
  ASSERT_EQ(r.status, 0) << r.err;
  const Ids a = readIds(p("a")), b = readIds(p("b"));
  ASSERT_EQ(a.w, kW);
  long depth = 0, through = 0;
  for (size_t i = 0; i < a.ids.size(); ++i) {
    depth += render::idKind(a.ids[i]) == IdKind::GraspPoint;
    through += render::idKind(b.ids[i]) == IdKind::GraspPoint;
  }
  EXPECT_GT(depth, 20) << "the grasp points on the near face should show";
  EXPECT_GT(through, depth + 20) << "see-through should show the points the faces in front hide";
}

}  // namespace
}  // namespace dg::test
