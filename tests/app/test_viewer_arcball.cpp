// The arcball rotation mode in the viewer window (`rotation-mode`, `orbit DX DY`): a drag turns
// the image, its reverse brings it back, the turntable keeps the world's y axis vertical on
// screen while the arcball rolls it, and the mode persists in the settings file.
#include <cmath>
#include <numbers>

#include "viewer_window.h"

namespace dg::test {
namespace {

const std::string kModel = kAssets + "fig1-offcentre-notch.obj";

// The angle (degrees) between the screen's vertical and the y axis line drawn in the real view
// (its ID-pass pixels, principal direction); NaN when too few pixels show.
double yAxisTilt(const Ids& ids) {
  double n = 0, mx = 0, my = 0;
  std::vector<std::pair<double, double>> px;
  for (int y = 0; y < ids.h; ++y)
    for (int x = 0; x < ids.w / 2; ++x)
      if (ids.at(x, y) == render::makeId(IdKind::Axis, 1)) px.push_back({x, y}), mx += x, my += y, ++n;
  if (n < 40) return NAN;
  mx /= n, my /= n;
  double sxx = 0, syy = 0, sxy = 0;
  for (auto [x, y] : px) sxx += (x - mx) * (x - mx), syy += (y - my) * (y - my), sxy += (x - mx) * (y - my);
  const double dir = 0.5 * std::atan2(2 * sxy, sxx - syy);  // principal axis angle from +x
  return std::abs(std::abs(dir) - std::numbers::pi / 2) * 180 / std::numbers::pi;
}

long differing(const Ids& a, const Ids& b) {
  long d = 0;
  for (size_t i = 0; i < a.ids.size() && i < b.ids.size(); ++i) d += a.ids[i] != b.ids[i];
  return d;
}

TEST_F(ViewerWindow, ArcballDragTurnsTheImageAndTheModePersists) {
  const std::string drag = "orbit 120 0\norbit 0 -80\n", undo = "orbit 0 80\norbit -120 0\n";
  const RunResult r = view("open " + kModel + "\nexpect-rotation-mode turntable\nscreenshot-ids " + p("t0") + "\n" + drag +
                           "screenshot-ids " + p("t1") + "\ncamera 35 22\nrotation-mode arcball\nscreenshot-ids " + p("a0") +
                           "\n" + drag + "screenshot-ids " + p("a1") + "\n" + undo + "screenshot-ids " + p("a2") +
                           "\n! rotation-mode sideways\nquit\n");
  ASSERT_EQ(r.status, 0) << r.err;
  const Ids t0 = readIds(p("t0")), t1 = readIds(p("t1")), a0 = readIds(p("a0")), a1 = readIds(p("a1")), a2 = readIds(p("a2"));
  for (const Ids* i : {&t0, &t1, &a0, &a1, &a2}) ASSERT_EQ(i->w, kW);
  // Switching the mode keeps the view: the same picture.
  EXPECT_LT(differing(t0, a0), kW * kH / 1000);
  // The arcball drag changes the image; the reverse drag restores it.
  EXPECT_GT(differing(a0, a1), kW * kH / 50);
  EXPECT_LT(differing(a0, a2), kW * kH / 1000);
  // The same drag: the turntable keeps the y axis vertical, the arcball rolls it.
  const double tilt_t = yAxisTilt(t1), tilt_a = yAxisTilt(a1);
  ASSERT_TRUE(std::isfinite(tilt_t));
  ASSERT_TRUE(std::isfinite(tilt_a));
  EXPECT_LT(tilt_t, 1.5);
  EXPECT_GT(tilt_a, 5.0);
  // Both screenshots differ from each other (the modes turn differently).
  EXPECT_GT(differing(t1, a1), kW * kH / 100);

  // The mode persisted: the next run starts in arcball mode; switching back is saved too.
  EXPECT_NE(readFile(dir.path / "settings.ini").find("rotation_mode=arcball"), std::string::npos);
  const RunResult r2 = view("open " + kModel + "\nexpect-rotation-mode arcball\nrotation-mode turntable\nquit\n");
  ASSERT_EQ(r2.status, 0) << r2.err;
  EXPECT_NE(readFile(dir.path / "settings.ini").find("rotation_mode=turntable"), std::string::npos);
  const RunResult r3 = view("expect-rotation-mode arcball\n");
  EXPECT_NE(r3.status, 0);
  EXPECT_NE(r3.err.find("the rotation mode is turntable"), std::string::npos) << r3.err;
}

}  // namespace
}  // namespace dg::test
