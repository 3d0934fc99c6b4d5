// `dualgrasp view --script`: the real window under X (xvfb-run -a in CI). Screenshots and ID
// images taken through the script show the panels and both views, the hovered face's dual point
// highlighted, the gripper moved by the roll, and a bad file's error with the previous model kept.
#include <gtest/gtest.h>
#include <stb_image.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <array>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "viewer_window.h"

namespace dg::test {
namespace {

const std::string kModel = kAssets + "fig1-offcentre-notch.obj";

TEST_F(ViewerWindow, PlannerStepsHoverAndRollInTheWindow) {
  const RunResult r = view("open " + kModel + "\nexpect-no-error\nrun-planner\nnext-pair\nprev-pair\npoint 0\nroll 0\n"
                           "screenshot-ids " + p("a") + "\nroll 90\nscreenshot-ids " + p("c") + "\nquit\n");
  ASSERT_EQ(r.status, 0) << r.err;
  const Png a = readPng(p("a.png")), c = readPng(p("c.png"));
  const Ids ia = readIds(p("a")), ic = readIds(p("c"));
  ASSERT_EQ(a.w, kW);  // Xvfb has no HiDPI scaling: framebuffer = window
  ASSERT_EQ(a.h, kH);
  ASSERT_EQ(ia.w, kW);
  ASSERT_EQ(ic.w, kW);

  // Both views are drawn: faces on the left of the view area, dual points on the right; the
  // sidebar (panels) has no ids but is drawn (many colours, not the view background).
  double face_x = 0, dual_x = 0;
  long faces = 0, duals = 0, sidebar_ids = 0;
  std::map<std::uint32_t, long> dual_points;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const std::uint32_t id = ia.at(x, y);
      if (x < 250 && id) ++sidebar_ids;
      if (render::idKind(id) == IdKind::Face) face_x += x, ++faces;
      if (render::idKind(id) == IdKind::DualPoint) dual_x += x, ++duals, ++dual_points[render::idIndex(id)];
    }
  ASSERT_GT(faces, 1000);
  ASSERT_GT(duals, 50);
  EXPECT_LT(face_x / faces, dual_x / duals);
  EXPECT_EQ(sidebar_ids, 0);
  std::set<std::uint32_t> sidebar_colours;
  for (int y = 60; y < kH - 60; y += 3)
    for (int x = 5; x < 250; x += 3) {
      const auto* q = a.at(x, y);
      sidebar_colours.insert(std::uint32_t(q[0]) << 16 | q[1] << 8 | q[2]);
    }
  EXPECT_GT(sidebar_colours.size(), 20u) << "the panels do not seem to be drawn";

  // The roll moved the gripper: its pixels in the ID pass differ between roll 0 and roll 90.
  long grip_a = 0, grip_c = 0, moved = 0;
  for (size_t i = 0; i < ia.ids.size(); ++i) {
    const bool ga = render::idKind(ia.ids[i]) == IdKind::Gripper, gc = render::idKind(ic.ids[i]) == IdKind::Gripper;
    grip_a += ga, grip_c += gc, moved += ga != gc;
  }
  EXPECT_GT(grip_a, 200);
  EXPECT_GT(grip_c, 200);
  EXPECT_GT(moved, 200);
  long colour_changed = 0;
  for (size_t i = 0; i < ia.ids.size(); ++i)
    if (render::idKind(ia.ids[i]) == IdKind::Gripper && render::idKind(ic.ids[i]) != IdKind::Gripper)
      colour_changed += std::abs(int(a.rgb[i * 3]) - int(c.rgb[i * 3])) + std::abs(int(a.rgb[i * 3 + 2]) - int(c.rgb[i * 3 + 2])) > 20;
  EXPECT_GT(colour_changed, 100) << "the roll did not change the gripper's pixels";

  // Hover the face whose dual point shows most: in the ID pass of the hovered frame its dual
  // point's pixels turn the highlight colour (cyan), which they were not before.
  int face = -1;
  long best = 0;
  for (const auto& [k, cnt] : dual_points)
    if (cnt > best) best = cnt, face = int(k);
  ASSERT_GE(face, 0);
  const RunResult h = view("open " + kModel + "\nhover face " + std::to_string(face) + "\nscreenshot-ids " + p("h") +
                           "\nhover none\nscreenshot-ids " + p("n") + "\n");
  ASSERT_EQ(h.status, 0) << h.err;
  const Png ph = readPng(p("h.png")), pn = readPng(p("n.png"));
  const Ids ih = readIds(p("h"));
  ASSERT_EQ(ph.w, kW);
  ASSERT_EQ(ih.w, kW);
  double cyan_h = 0, cyan_n = 0;
  long count = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = kW / 2; x < kW; ++x)
      if (ih.at(x, y) == render::makeId(IdKind::DualPoint, std::uint32_t(face))) {
        auto cy = [](const std::uint8_t* q) { return 0.5 * (q[1] + q[2]) - q[0]; };
        cyan_h += cy(ph.at(x, y)), cyan_n += cy(pn.at(x, y)), ++count;
      }
  ASSERT_GT(count, 20);
  cyan_h /= count, cyan_n /= count;
  EXPECT_GT(cyan_h, 80) << "the hovered face's dual point is not highlighted";
  EXPECT_GT(cyan_h - cyan_n, 40);
  // The face itself in the real view: recoloured while hovered, its own colour again after
  // `hover none` (the highlight is patched into the uploaded scene and restored, not rebuilt).
  double face_h = 0, face_n = 0;
  long face_px = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW / 2; ++x)
      if (ih.at(x, y) == render::makeId(IdKind::Face, std::uint32_t(face))) {
        auto cy = [](const std::uint8_t* q) { return 0.5 * (q[1] + q[2]) - q[0]; };
        face_h += cy(ph.at(x, y)), face_n += cy(pn.at(x, y)), ++face_px;
      }
  if (face_px > 50) {  // the face may face away from the default camera
    face_h /= face_px, face_n /= face_px;
    EXPECT_GT(face_h - face_n, 15) << "the hovered face is not recoloured in the real view";
  }
  // Settings were written to the redirected file only.
  EXPECT_TRUE(fs::exists(dir.path / "settings.ini"));
  EXPECT_NE(readFile(dir.path / "settings.ini").find("recent=" + fs::weakly_canonical(kModel).string()), std::string::npos);
}

// bench-frames reports frame times; the views are rendered again only when they change.
// The viewer draws the gripper as its body (palm, fingers, pads: boxes 0-4 of
// render::gripperBoxes) by default; the toggle gripper-models adds G_o and G_i (boxes 5, 6).
// The pairs `step pair=K fi= fj=` lines name, in the order printed.
std::vector<std::array<int, 3>> printedSteps(const std::string& out) {
  std::vector<std::array<int, 3>> v;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    std::array<int, 3> s{};
    if (std::sscanf(line.c_str(), "step pair=%d fi=%d fj=%d", &s[0], &s[1], &s[2]) == 3) v.push_back(s);
  }
  return v;
}

TEST_F(ViewerWindow, PairFilterStepsThroughExactlyThePairsItAdmits) {
  // The comb of Fig. 12 has pairs of all three FPO sets, some with valid poses and some without.
  const std::string comb = kAssets + "fig12-comb.obj";
  const RunResult plan = runDualgrasp("plan " + comb + " --json -");
  ASSERT_EQ(plan.status, 0) << plan.err;
  const nlohmann::json pairs = nlohmann::json::parse(plan.out).at("pairs");
  const int n = int(pairs.size());
  ASSERT_GE(n, 4);
  struct Case {
    std::string filter;
    std::function<bool(const nlohmann::json&)> admits;
  };
  const std::string face = pairs[0].at("names")[1].get<std::string>();  // by name, as a user types it
  const std::vector<Case> cases = {
      {"valid", [](const nlohmann::json& p) { return p.at("valid_poses").get<int>() > 0; }},
      {"set s", [](const nlohmann::json& p) { return p.at("set") == "s"; }},
      {"set d", [](const nlohmann::json& p) { return p.at("set") == "d"; }},
      {"face " + face, [&](const nlohmann::json& p) { return p.at("names")[0] == face || p.at("names")[1] == face; }},
  };
  for (const Case& c : cases) {
    std::vector<int> want;
    for (int k = 0; k < n; ++k)
      if (c.admits(pairs[size_t(k)])) want.push_back(k);
    ASSERT_FALSE(want.empty()) << c.filter;
    ASSERT_LT(want.size(), size_t(n)) << c.filter << ": the case would not tell a filter from none";
    // One step past a full cycle forwards, then back: the filter holds in both directions.
    std::string script = "open " + comb + "\nrun-planner\nfilter none\nfilter " + c.filter + "\nprint-step\n";
    for (int k = 0; k <= n; ++k) script += "next-pair\nprint-step\n";
    for (int k = 0; k <= n; ++k) script += "prev-pair\nprint-step\n";
    const RunResult r = view(script + "quit\n");
    ASSERT_EQ(r.status, 0) << c.filter << ": " << r.err;
    const auto steps = printedSteps(r.out);
    ASSERT_EQ(steps.size(), size_t(2 * n + 3)) << r.out;
    std::set<int> seen;
    for (const auto& s : steps) {
      seen.insert(s[0]);
      // The printed faces are the plan's pair (same indices as `plan --json`).
      EXPECT_EQ(s[1], pairs[size_t(s[0])].at("faces")[0].get<int>()) << c.filter;
      EXPECT_EQ(s[2], pairs[size_t(s[0])].at("faces")[1].get<int>()) << c.filter;
    }
    EXPECT_EQ(seen, std::set<int>(want.begin(), want.end())) << c.filter;
    // Forwards each step goes to the next admitted pair in plan order, wrapping; backwards the reverse.
    const auto at = [&](int pair) { return int(std::find(want.begin(), want.end(), pair) - want.begin()); };
    const int m = int(want.size());
    for (int k = 1; k <= n + 1; ++k) EXPECT_EQ(at(steps[size_t(k)][0]), (at(steps[size_t(k - 1)][0]) + 1) % m) << c.filter;
    for (int k = n + 2; k < 2 * n + 3; ++k)
      EXPECT_EQ(at(steps[size_t(k)][0]), (at(steps[size_t(k - 1)][0]) + m - 1) % m) << c.filter;
  }
  // A bad set or face is refused with a message (the "!" lines expect the failure).
  const RunResult bad = view("open " + comb + "\nrun-planner\n! filter set x\n! filter face nosuchface\n! filter valid extra\nquit\n");
  EXPECT_EQ(bad.status, 0) << bad.err;
}

TEST_F(ViewerWindow, CapturesLeaveOutTheFrameTimeAndTheTitleNamesTheFile) {
  // The frame-time readout is on (the toggle), yet the screenshot's menu bar right of the menus
  // (where it is drawn) is one flat colour; the title follows the file and survives a bad open.
  const std::string comb = kAssets + "fig12-comb.obj";
  const RunResult r = view("open " + comb + "\ntoggle frame-time on\nwait-frames 5\nscreenshot " + p("m.png") +
                           "\nexpect-title fig12-comb.obj\n! open " + p("missing.obj") +
                           "\nexpect-title fig12-comb.obj\nopen " + kModel +
                           "\nexpect-title fig1-offcentre-notch.obj\n! expect-title fig12-comb\nquit\n");
  ASSERT_EQ(r.status, 0) << r.err;
  const Png m = readPng(p("m.png"));
  ASSERT_EQ(m.w, kW);
  std::set<std::uint32_t> bar;
  for (int y = 2; y < 16; ++y)
    for (int x = kW / 2; x < kW - 2; ++x) {
      const auto* q = m.at(x, y);
      bar.insert(std::uint32_t(q[0]) << 16 | q[1] << 8 | q[2]);
    }
  EXPECT_EQ(bar.size(), 1u) << "text in the menu bar's right half of the screenshot";
  // The left of the bar does hold text (File, View, Help): the check above can fail.
  std::set<std::uint32_t> menus;
  for (int y = 2; y < 16; ++y)
    for (int x = 2; x < 120; ++x) {
      const auto* q = m.at(x, y);
      menus.insert(std::uint32_t(q[0]) << 16 | q[1] << 8 | q[2]);
    }
  EXPECT_GT(menus.size(), 2u);
}

TEST_F(ViewerWindow, AKeyTapShorterThanAFrameIsNotLost) {
  // `tap` delivers a press and its release before the next frame (a 30 ms tap while a frame takes
  // longer): each tap moves the step once, as the arrow keys and [ ] promise.
  const std::string comb = kAssets + "fig12-comb.obj";
  const RunResult r = view("open " + comb + "\nrun-planner\npair 0\ntap right\nprint-step\ntap right\nprint-step\n"
                           "tap down\nprint-step\ntap ]\nprint-step\ntap left\nprint-step\n! tap q\nquit\n");
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::array<int, 3>> got;  // pair, point, roll
  std::istringstream in(r.out);
  std::string line;
  while (std::getline(in, line)) {
    std::array<int, 3> s{};
    int fi = 0, fj = 0;
    if (std::sscanf(line.c_str(), "step pair=%d fi=%d fj=%d point=%d roll=%d", &s[0], &fi, &fj, &s[1], &s[2]) == 5) got.push_back(s);
  }
  const std::vector<std::array<int, 3>> want = {{1, 0, 0}, {2, 0, 0}, {2, 1, 0}, {2, 1, 1}, {1, 0, 0}};
  EXPECT_EQ(got, want) << r.out;
}

TEST_F(ViewerWindow, GripperModelsAreAnOptionalLayer) {
  const RunResult r = view("open " + kModel + "\nrun-planner\npair 1\npoint 0\nroll 90\nscreenshot-ids " + p("body") +
                           "\ntoggle gripper-models on\nscreenshot-ids " + p("models") + "\nquit\n");
  ASSERT_EQ(r.status, 0) << r.err;
  auto boxes = [](const Ids& ids) {
    std::map<std::uint32_t, long> n;
    for (std::uint32_t id : ids.ids)
      if (render::idKind(id) == IdKind::Gripper) ++n[render::idIndex(id)];
    return n;
  };
  const auto body = boxes(readIds(p("body"))), models = boxes(readIds(p("models")));
  ASSERT_FALSE(body.empty());
  EXPECT_LT(body.rbegin()->first, 5u) << "G_o or G_i drawn with the toggle off";
  EXPECT_GT(models.count(5) + models.count(6), 0u) << "G_o and G_i not drawn with the toggle on";
}

TEST_F(ViewerWindow, RedrawsOnlyWhatChanged) {
  const RunResult r = view("open " + kModel + "\nwait-frames 3\nbench-frames 6 ui\nbench-frames 6 orbit\nbench-frames 6 hover\n"
                           "msaa 4\nbench-frames 4 orbit\nquit\n");
  ASSERT_EQ(r.status, 0) << r.err;
  std::map<std::string, std::map<std::string, std::string>> runs;
  std::istringstream in(r.out);
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) {
    if (line.rfind("bench ", 0) != 0) continue;
    std::istringstream w(line.substr(6));
    std::string mode, kv;
    w >> mode;
    if (runs.count(mode)) mode += "2";
    while (w >> kv)
      if (const size_t eq = kv.find('='); eq != std::string::npos) runs[mode][kv.substr(0, eq)] = kv.substr(eq + 1);
    ++lines;
  }
  ASSERT_EQ(lines, 4) << r.out;
  // Panels only: the last views are presented again, never rendered.
  EXPECT_EQ(runs["ui"]["view_renders"], "0");
  // The camera turns or the hover changes every frame (3 warm-up frames + 6 timed).
  EXPECT_EQ(runs["orbit"]["view_renders"], "9");
  EXPECT_EQ(runs["hover"]["view_renders"], "9");
  EXPECT_EQ(runs["orbit"]["frames"], "6");
  EXPECT_GT(std::stod(runs["orbit"]["median_ms"]), 0);
  EXPECT_LE(std::stod(runs["orbit"]["median_ms"]), std::stod(runs["orbit"]["p95_ms"]));
  EXPECT_EQ(runs["orbit"]["faces"], "10");
  // Xvfb's GL is Mesa's software rasterizer: auto picks 1 sample; `msaa 4` overrides it.
  EXPECT_EQ(runs["orbit"]["samples"], "1");
  EXPECT_EQ(runs["orbit2"]["samples"], "4");
  EXPECT_EQ(runs["orbit"]["planner"], "idle");
}

TEST_F(ViewerWindow, BadFileShowsTheErrorAndKeepsTheModel) {
  const std::string bad = dir.file("broken.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n");
  const RunResult r = view("open " + kModel + "\nexpect-faces 10\n! open " + bad + "\nexpect-error broken.obj\nexpect-faces 10\n"
                           "screenshot-ids " + p("e") + "\n");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("failed as expected"), std::string::npos) << r.err;
  const Png e = readPng(p("e.png"));
  const Ids ie = readIds(p("e"));
  ASSERT_EQ(e.w, kW);
  ASSERT_EQ(ie.w, kW);
  long faces = 0, banner = 0;
  for (size_t i = 0; i < ie.ids.size(); ++i) faces += render::idKind(ie.ids[i]) == IdKind::Face;
  // The error banner: its pale red background and dark red text, over the real view.
  for (int y = 0; y < kH / 3; ++y)
    for (int x = 250; x < kW; ++x) {
      const auto* q = e.at(x, y);
      banner += q[0] > 180 && q[0] - q[2] > 60 && q[0] - q[1] > 40;
    }
  EXPECT_GT(faces, 1000) << "the previous model is no longer drawn";
  EXPECT_GT(banner, 200) << "no error banner";

  // Without "!" the failed open fails the script: non-zero exit naming the line.
  const RunResult f = view("open " + kModel + "\nopen " + bad + "\nquit\n");
  EXPECT_NE(f.status, 0);
  EXPECT_NE(f.err.find("script line 2"), std::string::npos) << f.err;
  // An expectation that does not hold fails too.
  const RunResult g = view("open " + kModel + "\nexpect-faces 3\n");
  EXPECT_NE(g.status, 0);
  EXPECT_NE(g.err.find("expected a model with 3 faces"), std::string::npos) << g.err;
  // A script that does not parse fails before the window opens.
  const RunResult s = view("open " + kModel + "\nfly away\n");
  EXPECT_NE(s.status, 0);
  EXPECT_NE(s.err.find("unknown command 'fly'"), std::string::npos) << s.err;
}

}  // namespace
}  // namespace dg::test
