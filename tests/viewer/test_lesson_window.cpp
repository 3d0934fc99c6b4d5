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

// Three steps that change the model's view, the toggles, the hover, the plan and the roll, the
// second and third with transitions.
std::string threeSteps() {
  return "step One\ncaption The object.\nopen " + kFig1 + "\ncamera 30 20\n"
         "step Two\nanimate 0.4\ncaption Its dual, face G lit.\ncamera 120 35\ntoggle hull on\nhover face G\n"
         "step Three\nanimate 0.3\ncaption A grasp.\nrun-planner\npair 0\nroll 90\n";
}

bool sameBytes(const std::string& a, const std::string& b) {
  const std::string x = readFile(a), y = readFile(b);
  return !x.empty() && x == y;
}

TEST_F(LessonWindow, GoingBackToAStepGivesTheSameFrame) {
  const RunResult r = lesson(threeSteps(),
                             "expect-lesson-step 1\nscreenshot " + p("1a.png") + "\nlesson-next\nscreenshot " + p("2a.png") +
                                 "\nlesson-next\nexpect-valid\nscreenshot " + p("3a.png") + "\nlesson-prev\nscreenshot " + p("2b.png") +
                                 "\nlesson-prev\nexpect-lesson-step 1\nscreenshot " + p("1b.png") + "\nlesson-step 3\nscreenshot " +
                                 p("3b.png") + "\nquit\n");
  ASSERT_EQ(r.status, 0) << r.err;
  // Each step shows something else ...
  EXPECT_FALSE(sameBytes(p("1a.png"), p("2a.png")));
  EXPECT_FALSE(sameBytes(p("2a.png"), p("3a.png")));
  // ... and the same thing every time it is shown.
  EXPECT_TRUE(sameBytes(p("1a.png"), p("1b.png")));
  EXPECT_TRUE(sameBytes(p("2a.png"), p("2b.png")));
  EXPECT_TRUE(sameBytes(p("3a.png"), p("3b.png")));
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
  EXPECT_NE(r.out.find("lesson step=1/3"), std::string::npos) << r.out;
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

}  // namespace
}  // namespace dg::test
