// Presenter mode and the UI scale: --ui-scale and the settings file's ui_scale refuse values
// outside 1 to 3 with one line; presenter mode fills the screen with the views (no sidebar) and
// names the verdict in large type; the high-contrast palette changes the scene's colours.
#include <gtest/gtest.h>

#include "app/viewer_window.h"
#include "viewer/settings.h"

namespace dg::test {
namespace {

TEST(UiScale, ParsedOnlyFromOneToThree) {
  EXPECT_EQ(viewer::parseUiScale("1"), 1.0f);
  EXPECT_EQ(viewer::parseUiScale("2.5"), 2.5f);
  EXPECT_EQ(viewer::parseUiScale("3"), 3.0f);
  for (const char* bad : {"0.99", "3.01", "0", "-2", "nan", "inf", "2x", ""}) EXPECT_FALSE(viewer::parseUiScale(bad)) << bad;
  std::vector<std::string> refused;
  const viewer::ViewerSettings s = viewer::parseSettings("ui_scale=7\npalette=high-contrast\n", &refused);
  EXPECT_EQ(s.ui_scale, 1.0f);
  EXPECT_EQ(s.palette, render::palette::Scheme::high_contrast);
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_NE(refused[0].find("ui_scale: expected a number from 1 to 3, got '7'"), std::string::npos);
  EXPECT_EQ(viewer::parseSettings(viewer::formatSettings(viewer::parseSettings("ui_scale=2\n"))).ui_scale, 2.0f);
}

class Presenter : public ViewerWindow {};

TEST_F(Presenter, UiScaleOutOfRangeIsRefusedWithOneLine) {
  for (const char* bad : {"4", "0.5", "big"}) {
    const RunResult r = runDualgrasp(std::string("view --no-settings --ui-scale ") + bad, 60);
    EXPECT_NE(r.status, 0) << bad;
    EXPECT_NE(r.err.find(std::string("--ui-scale: expected a number from 1 to 3, got '") + bad + "'"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  // From the settings file: the line names the file; the viewer opens with scale 1 and shows it.
  const std::string ini = dir.file("ui.ini", "ui_scale=9\n");
  const std::string s = dir.file("s.txt", "expect-error ui_scale: expected a number from 1 to 3, got '9'\nquit\n");
  const RunResult r = runDualgrasp("view --size 800x600 --settings '" + ini + "' --script '" + s + "'", 60);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("ui.ini: ui_scale: expected a number from 1 to 3, got '9' (using 1)"), std::string::npos) << r.err;
}

TEST_F(Presenter, FillsTheScreenWithTheViewsAndNamesTheVerdict) {
  const std::string model = kAssets + "fig1-offcentre-notch.obj";
  const RunResult r = view("open " + model + "\nrun-planner\nscreenshot-ids " + p("normal") + "\npresenter on\nscreenshot-ids " + p("pres") +
                           "\npalette high-contrast\nscreenshot " + p("contrast.png") + "\npresenter off\nscreenshot " + p("back.png") + "\nquit\n");
  ASSERT_EQ(r.status, 0) << r.err;
  const Ids normal = readIds(p("normal")), pres = readIds(p("pres"));
  ASSERT_EQ(normal.w, kW);
  // Full screen: the X screen's size (1920 x 1080 under the documented xvfb-run).
  EXPECT_GT(pres.w, kW);
  EXPECT_GT(pres.h, kH);
  // The sidebar is gone: faces are drawn where it was (x < 400 at scale 1), none before.
  auto facesLeftOf = [](const Ids& ids, int x_max) {
    long n = 0;
    for (int y = 0; y < ids.h; ++y)
      for (int x = 0; x < std::min(x_max, ids.w); ++x) n += render::idKind(ids.at(x, y)) == IdKind::Face;
    return n;
  };
  EXPECT_EQ(facesLeftOf(normal, 390), 0);
  EXPECT_GT(facesLeftOf(pres, 390), 500);
  // The verdict box in large type at the real view's bottom left: tall dark glyphs (the 15 px
  // panel type is at most 15 rows high; 36 px type about 26).
  const Png png = readPng(p("pres.png"));
  ASSERT_EQ(png.w, pres.w);
  int tallest = 0;
  for (int x = 10; x < 400; ++x) {
    int run = 0;
    for (int y = png.h - 140; y < png.h - 8; ++y) {
      const auto* q = png.at(x, y);
      run = q[0] + q[1] + q[2] < 250 ? run + 1 : 0;
      tallest = std::max(tallest, run);
    }
  }
  EXPECT_GT(tallest, 18) << "no large type in the verdict box";
  // High contrast: the same frame in other colours; back out of presenter mode: the window size.
  const Png contrast = readPng(p("contrast.png")), back = readPng(p("back.png"));
  ASSERT_EQ(contrast.w, png.w);
  long changed = 0;
  for (size_t i = 0; i < png.rgb.size(); i += 3) changed += png.rgb[i] != contrast.rgb[i] || png.rgb[i + 2] != contrast.rgb[i + 2];
  EXPECT_GT(changed, 10000);
  EXPECT_EQ(back.w, kW);
  EXPECT_EQ(back.h, kH);
}

}  // namespace
}  // namespace dg::test
