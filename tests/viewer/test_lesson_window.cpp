// Lessons in the real window (`dualgrasp view --lesson`, under X: xvfb-run -a): a step shown
// again, going back or forward, gives the byte-identical frame its first showing gave; the keys
// (Page Down / Page Up, → / ←, Shift+→ for pairs) and the step counter; a malformed lesson is
// refused with its file and line before the window opens.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "app/viewer_window.h"

namespace dg::test {
namespace {

class LessonWindow : public ViewerWindow {
protected:
  RunResult lesson(const std::string& lesson_text, const std::string& script, const std::string& size = "1400x800",
                   const std::string& extra = "") {
    const std::string l = dir.file("l" + std::to_string(n) + ".lesson", lesson_text);
    const std::string s = dir.file("s" + std::to_string(n++) + ".txt", script);
    return runDualgrasp("view --size " + size + " --lesson '" + l + "' --script '" + s + "' --settings '" +
                            (dir.path / "settings.ini").string() + "' " + extra,
                        240);
  }
};

const std::string kFig1 = kAssets + "fig1-offcentre-notch.obj";

// Four steps that change the model's view, the toggles, the hover, the plan, the roll and the
// dualization origin, the last three with transitions.
std::string threeSteps() {
  return "step One\ncaption The object.\nopen " + kFig1 + "\ncamera 30 20\n"
         "step Two\nanimate 0.4\ncaption Its dual, face G lit.\ncamera 120 35\ntoggle hull on\nhover face G\n"
         "step Three\nanimate 0.3\ncaption A grasp.\nrun-planner\npair 0\nroll 90\n"
         "step Four\nanimate 0.5\ncaption The origin moves into the notch.\norigin 15 0 -1.6667\nhover face G\n";
}

bool sameBytes(const std::string& a, const std::string& b) {
  const std::string x = readFile(a), y = readFile(b);
  return !x.empty() && x == y;
}

TEST_F(LessonWindow, GoingBackToAStepGivesTheSameFrame) {
  const RunResult r = lesson(threeSteps(),
                             "expect-lesson-step 1\nscreenshot " + p("1a.png") + "\nlesson-next\nscreenshot " + p("2a.png") +
                                 "\nlesson-next\nexpect-valid\nscreenshot " + p("3a.png") + "\nlesson-next\nscreenshot " + p("4a.png") +
                                 "\nlesson-prev\nscreenshot " + p("3b.png") + "\nlesson-prev\nscreenshot " + p("2b.png") +
                                 "\nlesson-prev\nexpect-lesson-step 1\nscreenshot " + p("1b.png") + "\nlesson-step 4\nscreenshot " +
                                 p("4b.png") + "\nquit\n");
  ASSERT_EQ(r.status, 0) << r.err;
  // Each step shows something else ...
  EXPECT_FALSE(sameBytes(p("1a.png"), p("2a.png")));
  EXPECT_FALSE(sameBytes(p("2a.png"), p("3a.png")));
  EXPECT_FALSE(sameBytes(p("3a.png"), p("4a.png")));
  // ... and the same thing every time it is shown.
  EXPECT_TRUE(sameBytes(p("1a.png"), p("1b.png")));
  EXPECT_TRUE(sameBytes(p("2a.png"), p("2b.png")));
  EXPECT_TRUE(sameBytes(p("3a.png"), p("3b.png")));
  EXPECT_TRUE(sameBytes(p("4a.png"), p("4b.png")));  // after an animated origin move
}

TEST_F(LessonWindow, ClickerKeysStepTheLessonShiftArrowsThePairs) {
  const RunResult r = lesson(threeSteps(),
                             "tap pagedown\nexpect-lesson-step 2\ntap right\nexpect-lesson-step 3\nprint-step\n"
                             "tap shift+right\nexpect-lesson-step 3\nprint-step\ntap pageup\nexpect-lesson-step 2\n"
                             "tap left\nexpect-lesson-step 1\ntap left\nexpect-lesson-step 1\nprint-lesson\nquit\n");
  ASSERT_EQ(r.status, 0) << r.err;
  // Shift+→ moved the pair (→ alone moved the step).
  std::smatch m;
  std::string out = r.out;
  std::vector<std::string> pairs;
  static const std::regex re(R"(step pair=(\d+))");
  while (std::regex_search(out, m, re)) pairs.push_back(m[1]), out = m.suffix();
  ASSERT_EQ(pairs.size(), 2u) << r.out;
  EXPECT_EQ(pairs[0], "0");
  EXPECT_NE(pairs[1], "0");
  // Page Up at the first step stays there; the counter says so.
  EXPECT_NE(r.out.find("lesson step=1/4"), std::string::npos) << r.out;
}

TEST_F(LessonWindow, MalformedLessonIsRefusedWithFileAndLine) {
  const std::string l = dir.file("bad.lesson", "step A\ncaption fine\ncamera 10\n");
  const RunResult r = runDualgrasp("view --lesson '" + l + "' --no-settings", 60);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("bad.lesson: line 3: 'camera' takes 2 argument(s), got 1"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  // A lesson line that fails only in the window (a face the model does not have) shows the
  // file and line, and a script driving it fails.
  const RunResult w = lesson("step A\ncaption x\nopen " + kFig1 + "\nhover face Q\n", "quit\n");
  EXPECT_NE(w.status, 0);
  EXPECT_NE(w.err.find(".lesson: line 4:"), std::string::npos) << w.err;
}

// `origin X Y Z` (the mesh file's frame) moves the dualization origin through
// Viewer::setDualizationOrigin: crossing G's plane x = 5 sends G's dual point to the other side of
// the dual origin (d changes sign, §3.1.1, §3.2); an origin on a face plane is refused and the
// model stays; `origin centroid` gives back the first frame.
TEST_F(LessonWindow, OriginCommandMovesTheDualizationOrigin) {
  const RunResult r = view("open " + kFig1 + "\ncamera 0 0\nscreenshot-ids " + p("a") + "\norigin 15 0 -1.6667\nexpect-no-error\nscreenshot-ids " +
                           p("b") + "\n! origin 5 0 0\nscreenshot-ids " + p("c") +
                           "\norigin centroid\nexpect-no-error\nscreenshot-ids " + p("d") + "\nquit\n");
  ASSERT_EQ(r.status, 0) << r.err;
  const Ids a = readIds(p("a")), b = readIds(p("b")), d = readIds(p("d"));
  ASSERT_EQ(a.w, kW);
  // G (face id 6): the mean x of its dual point's pixels, left or right of the dual view's centre
  // (the camera looks at the dual origin; +x to the right at azimuth 0).
  auto meanX = [](const Ids& ids, int face) {
    double sx = 0;
    long n = 0;
    for (int y = 0; y < ids.h; ++y)
      for (int x = 0; x < ids.w; ++x)
        if (render::idKind(ids.at(x, y)) == IdKind::DualPoint && int(render::idIndex(ids.at(x, y))) == face) sx += x, ++n;
    return n ? sx / double(n) : -1.0;
  };
  double dual_l = kW, dual_r = 0;  // the dual view's extent: where dual ids are drawn
  for (int y = 0; y < a.h; ++y)
    for (int x = 0; x < a.w; ++x)
      if (render::idKind(a.at(x, y)) == IdKind::DualPoint) dual_l = std::min(dual_l, double(x)), dual_r = std::max(dual_r, double(x));
  const double centre = 0.5 * (900 + 2 + kW);  // the dual view: from the split (sidebar 400, split 0.5) to the right edge
  const double ga = meanX(a, 6), gb = meanX(b, 6);
  ASSERT_GT(ga, 0) << "G's dual point not drawn";
  ASSERT_GT(gb, 0) << "G's dual point not drawn after the move";
  EXPECT_GT(ga, centre + 5);
  EXPECT_LT(gb, centre - 5);
  EXPECT_EQ(readFile(p("b")), readFile(p("c")));  // refused: the model stayed
  EXPECT_EQ(readFile(p("a")), readFile(p("d")));  // back at the centroid
  EXPECT_LT(dual_l, centre);
  EXPECT_GT(dual_r, centre);
}

}  // namespace
}  // namespace dg::test
