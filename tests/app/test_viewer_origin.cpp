// The dualization origin in the viewer window (§3.2): `origin X Y Z` across the notch wall E's
// plane flips E's sign exactly as the side of the plane predicts (computed here from the file's
// geometry), every other face keeps the side it is on, and the FPO counts the panel shows are
// those of a full rebuild with that origin; an origin on the plane is refused in the mesh unit
// and the previous origin stays; a chosen origin is not reported as a move of the centroid; a
// drag of the handle moves it, along one file axis when constrained. On a model large enough
// for the origin worker, a drag keeps the real view's scene (its IDs do not change) while the
// dual view shows exactly what a full rebuild at that origin shows; on release the real view is
// rebuilt (its axes follow the origin) and the part stays where it was on screen.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "core/feature_names.h"
#include "viewer_window.h"
#include "core/dual_model.h"
#include "core/gripper.h"
#include "core/mesh.h"
#include "core/mesh_factory.h"
#include "core/suitable_pairs.h"

namespace dg::test {
namespace {

struct OriginLine {
  Vec3 o = Vec3::Zero();
  double shift = -1;
  int plus = -1, minus = -1;
  long long ch = -1, d = -1, s = -1;
};

std::vector<OriginLine> originLines(const std::string& out) {
  std::vector<OriginLine> r;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    OriginLine l;
    double x, y, z;
    if (std::sscanf(line.c_str(), "origin x=%lf y=%lf z=%lf shift=%lf plus=%d minus=%d ch=%lld d=%lld s=%lld", &x, &y, &z,
                    &l.shift, &l.plus, &l.minus, &l.ch, &l.d, &l.s) == 9) {
      l.o = Vec3(x, y, z);
      r.push_back(l);
    }
  }
  return r;
}

std::string xyz(const Vec3& p) {
  char b[128];
  std::snprintf(b, sizeof b, "%.9g %.9g %.9g", p.x(), p.y(), p.z());
  return b;
}

TEST_F(ViewerWindow, OriginAcrossAFacePlaneFlipsItsSign) {
  const std::string path = kAssets + "fig1-offcentre-notch.obj";
  const DualModel m = loadDualModel(path);
  const int e = findFace(m, "E");
  ASSERT_GE(e, 0);
  // E's plane in the file frame, from a vertex of E and its outward normal.
  const Vec3 n = m.frame.directionToFile(m.faces[size_t(e)].normal);
  const Vec3 on = m.frame.toFile(m.vertices[size_t(m.faces[size_t(e)].loops[0][0])].position);
  const Vec3 c = m.frame.centroid_in_file;
  const Vec3 foot = c - n.dot(c - on) * n;
  const double step = 0.03 * m.diagonal;
  const Vec3 before = foot - step * n, beyond = foot + step * n;
  auto side = [&](int f, const Vec3& o) {  // §3.1.1: + when the outward normal points away from o
    const Vec3 nf = m.frame.directionToFile(m.faces[size_t(f)].normal);
    const Vec3 pf = m.frame.toFile(m.vertices[size_t(m.faces[size_t(f)].loops[0][0])].position);
    return nf.dot(pf - o) > 0 ? "+" : "-";
  };
  std::string expect_before, expect_beyond;
  for (size_t f = 0; f < m.faces.size(); ++f) {
    expect_before += "expect-sign " + m.faces[f].name + " " + side(int(f), before) + "\n";
    expect_beyond += "expect-sign " + m.faces[f].name + " " + side(int(f), beyond) + "\n";
  }
  ASSERT_STREQ(side(e, before), "+");
  ASSERT_STREQ(side(e, beyond), "-");
  const RunResult r = view("open " + path + "\nprint-origin\norigin " + xyz(before) + "\n" + expect_before + "print-origin\n" +
                           "origin " + xyz(beyond) + "\n" + expect_beyond + "print-origin\n" +
                           "! origin " + xyz(foot) + "\nprint-origin\nscreenshot " + p("refused.png") + "\n" +
                           "origin centroid\nprint-origin\ndrag-origin 40 0\nprint-origin\norigin centroid\n"
                           "drag-origin 30 25 axis\nprint-origin\nquit\n");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<OriginLine> l = originLines(r.out);
  ASSERT_EQ(l.size(), 7u) << r.out;
  const double eps = 1e-6 * m.diagonal;
  EXPECT_LT((l[0].o - c).norm(), eps);
  EXPECT_EQ(l[0].shift, 0);
  EXPECT_LT((l[1].o - before).norm(), eps);
  EXPECT_LT((l[2].o - beyond).norm(), eps);
  EXPECT_EQ(l[1].shift, 0);  // chosen: not "moved" by the clearance rule
  EXPECT_EQ(l[2].plus, l[1].plus - 1);  // E alone changed sides
  // The refusal names the face and the unit, and the previous origin stays.
  EXPECT_NE(r.err.find("face E's plane"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" mm"), std::string::npos) << r.err;
  EXPECT_LT((l[3].o - beyond).norm(), eps);
  // The FPO counts shown are a full rebuild's with that origin.
  const GripperParams g = defaultGripper(m.diagonal);
  for (const auto& [k, o] : std::vector<std::pair<int, Vec3>>{{1, before}, {2, beyond}}) {
    ModelOptions opt;
    opt.origin_in_file = o;
    const SuitablePairs fpo = suitablePairs(loadDualModel(path, opt), g);
    EXPECT_EQ(l[size_t(k)].ch, fpo.ch);
    EXPECT_EQ(l[size_t(k)].d, fpo.d);
    EXPECT_EQ(l[size_t(k)].s, fpo.s);
  }
  // Back at the centroid; the handle's drag moves it; Shift's drag along one file axis only.
  EXPECT_LT((l[4].o - c).norm(), eps);
  EXPECT_GT((l[5].o - c).norm(), 0.01 * m.diagonal);
  const Vec3 axis_move = l[6].o - c;
  int moved_axes = 0;
  for (int k = 0; k < 3; ++k) moved_axes += std::abs(axis_move[k]) > eps;
  EXPECT_EQ(moved_axes, 1) << axis_move.transpose();

  // The refusal's line is shown along the real view's bottom (its pale red box), clear of the
  // real view's legend (top left) and the dual view's (bottom left of the right half).
  const Png shot = readPng(p("refused.png"));
  ASSERT_EQ(shot.w, kW);
  long pink = 0;
  int x_max = 0, y_min = kH;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const auto* q = shot.at(x, y);
      if (std::abs(q[0] - 255) <= 3 && std::abs(q[1] - 230) <= 3 && std::abs(q[2] - 224) <= 3)
        ++pink, x_max = std::max(x_max, x), y_min = std::min(y_min, y);
    }
  EXPECT_GT(pink, 2000) << "no refusal box in the window";
  EXPECT_GT(y_min, kH / 2);
  EXPECT_LT(x_max, 400 + (kW - 400) / 2);  // left of the split (sidebar 400, split at half)
}

// The rippled sphere (tests/core/mesh_factory.h) of 100 × 50 cells: about 9 800 faces, above
// the viewer's 5 000-face limit for re-dualizing on the UI thread.
void writeRippledSphere(const std::string& path, int nu, int nv) {
  writeBinaryStl(test::rippledSphere(nu, nv), path, "rippled sphere");
}

TEST_F(ViewerWindow, OriginDragOnALargeModelKeepsTheRealViewAndRebuildsTheDual) {
  const std::string path = p("sphere.stl");
  writeRippledSphere(path, 100, 50);
  const RunResult r = view("open " + path + "\nexpect-no-error\ndrag-origin 12 6 hold\nwait-origin\nscreenshot-ids " + p("a") +
                           "\ndrag-origin 30 14 hold\nwait-origin\nscreenshot-ids " + p("b") +
                           "\ndrag-origin 30 14\nwait-origin\nscreenshot-ids " + p("c") + "\nprint-origin\nquit\n");
  ASSERT_EQ(r.status, 0) << r.err;
  const Ids a = readIds(p("a")), b = readIds(p("b")), c = readIds(p("c"));
  const Png pb = readPng(p("b.png")), pc = readPng(p("c.png"));
  ASSERT_EQ(a.w, kW);
  ASSERT_EQ(b.w, kW);
  ASSERT_EQ(c.w, kW);
  ASSERT_EQ(pb.w, kW);
  ASSERT_EQ(pc.w, kW);
  const int split = 400 + (kW - 400) / 2;  // sidebar 400, views split at half
  using render::IdKind;
  long real_changed = 0, dual_moved = 0, dual_ids = 0, dual_rgb = 0, faces_both = 0, faces_same = 0, axes_b = 0, axes_moved = 0;
  for (int y = 0; y < kH; ++y) {
    for (int x = 400; x < split - 2; ++x) {
      real_changed += a.at(x, y) != b.at(x, y);  // kept while the handle moves
      const bool fb = render::idKind(b.at(x, y)) == IdKind::Face, fc = render::idKind(c.at(x, y)) == IdKind::Face;
      faces_both += fb && fc;
      faces_same += fb && fc && b.at(x, y) == c.at(x, y);
      const bool ab = render::idKind(b.at(x, y)) == IdKind::Axis;
      axes_b += ab;
      axes_moved += ab && b.at(x, y) != c.at(x, y);
    }
    for (int x = split + 2; x < kW; ++x) {
      dual_moved += a.at(x, y) != b.at(x, y);
      dual_ids += b.at(x, y) != c.at(x, y);
      // Colour: all but the bottom strip, where the message names the last screenshot written.
      if (y < kH - 48)
        for (int k = 0; k < 3; ++k) dual_rgb += pb.at(x, y)[k] != pc.at(x, y)[k];
    }
  }
  EXPECT_EQ(real_changed, 0);
  EXPECT_GT(dual_moved, 100) << "the dual points did not move: the test shows nothing";
  // The drag's dual view (the worker's scene) is the full rebuild's at the same origin.
  EXPECT_EQ(dual_ids, 0);
  EXPECT_EQ(dual_rgb, 0);
  // Rebuilt on release in the new model frame: the part stays where it was on screen (a pixel
  // at most at face borders, from the frame's rounding), the axes moved with the origin.
  EXPECT_GT(faces_both, 20000);
  EXPECT_GT(double(faces_same), 0.995 * double(faces_both));
  EXPECT_GT(axes_b, 50);
  EXPECT_GT(axes_moved, 10);
  // The FPO counts shown are a full rebuild's at the dragged-to origin.
  const std::vector<OriginLine> l = originLines(r.out);
  ASSERT_EQ(l.size(), 1u) << r.out;
  ModelOptions opt;
  opt.origin_in_file = l[0].o;
  const DualModel m = loadDualModel(path, opt);
  const SuitablePairs fpo = suitablePairs(m, defaultGripper(m.diagonal));
  EXPECT_EQ(l[0].ch, fpo.ch);
  EXPECT_EQ(l[0].d, fpo.d);
  EXPECT_EQ(l[0].s, fpo.s);
}

// A file opened while a drag keeps the real view starts as any open does: nothing of the old
// model's kept frame moves the new one's camera.
TEST_F(ViewerWindow, FileOpenedDuringAnOriginDragStartsAsAFreshOpen) {
  const std::string path = p("sphere.stl"), fig1 = kAssets + "fig1-offcentre-notch.obj";
  writeRippledSphere(path, 100, 50);
  const RunResult during = view("open " + path + "\ndrag-origin 30 14 hold\nwait-origin\nopen " + fig1 +
                                "\nwait-frames 3\nscreenshot-ids " + p("during") + "\nquit\n");
  ASSERT_EQ(during.status, 0) << during.err;
  const RunResult fresh = view("open " + fig1 + "\nwait-frames 3\nscreenshot-ids " + p("fresh") + "\nquit\n");
  ASSERT_EQ(fresh.status, 0) << fresh.err;
  const Ids a = readIds(p("during")), b = readIds(p("fresh"));
  ASSERT_EQ(a.w, kW);
  EXPECT_TRUE(a.ids == b.ids);
}

}  // namespace
}  // namespace dg::test
