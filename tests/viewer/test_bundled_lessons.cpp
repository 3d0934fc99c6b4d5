// The bundled lessons (assets/lessons/) run end to end in the real window (under X: xvfb-run -a):
// every step runs without an error and draws both views, its caption lies inside the window at
// the default window size (measured in pixels from the caption's layout, checked against the
// screenshot's ink), and the planner lesson's counts are the planner's.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>

#include "app/viewer_window.h"
#include "viewer/lesson.h"

namespace dg::test {
namespace {

struct CaptionLayout {
  int step = 0, steps = 0, win_w = 0, win_h = 0;
  float box[4]{}, text[4]{};
};

// The `lesson step=K/N window=W,H caption_box=X,Y,W,H caption_text=X,Y,W,H` lines, in order.
std::vector<CaptionLayout> captionLines(const std::string& out) {
  std::vector<CaptionLayout> v;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    CaptionLayout c;
    if (std::sscanf(line.c_str(), "lesson step=%d/%d window=%d,%d caption_box=%f,%f,%f,%f caption_text=%f,%f,%f,%f", &c.step,
                    &c.steps, &c.win_w, &c.win_h, &c.box[0], &c.box[1], &c.box[2], &c.box[3], &c.text[0], &c.text[1],
                    &c.text[2], &c.text[3]) == 12)
      v.push_back(c);
  }
  return v;
}

}  // namespace

// Checks every step's caption: its text lies within the window and within its box, and the
// screenshot has dark type in the text's first and last lines (so what was measured was drawn).
void expectCaptionsFit(const std::vector<CaptionLayout>& layouts, const std::vector<std::string>& shots, int n, int w, int h) {
  ASSERT_EQ(int(layouts.size()), n);
  for (int k = 0; k < n; ++k) {
    const CaptionLayout& c = layouts[size_t(k)];
    SCOPED_TRACE("step " + std::to_string(k + 1));
    EXPECT_EQ(c.step, k + 1);
    EXPECT_EQ(c.win_w, w);
    EXPECT_EQ(c.win_h, h);
    ASSERT_GT(c.text[2], 20);
    ASSERT_GT(c.text[3], 5);
    EXPECT_GE(c.text[0], 0);
    EXPECT_GE(c.text[1], 0);
    EXPECT_LE(c.text[0] + c.text[2], float(w));
    EXPECT_LE(c.text[1] + c.text[3], float(h));
    EXPECT_GE(c.text[0], c.box[0]);
    EXPECT_GE(c.text[1], c.box[1]);
    EXPECT_LE(c.text[0] + c.text[2], c.box[0] + c.box[2] + 0.5f);
    EXPECT_LE(c.text[1] + c.text[3], c.box[1] + c.box[3] + 0.5f);
    const Png png = readPng(shots[size_t(k)]);
    ASSERT_EQ(png.w, w);
    ASSERT_EQ(png.h, h);
    auto inkRows = [&](float y0, float y1) {
      long dark = 0;
      for (int y = std::max(0, int(y0)); y < std::min(h, int(y1)); ++y)
        for (int x = std::max(0, int(c.text[0])); x < std::min(w, int(c.text[0] + c.text[2])); ++x) {
          const auto* q = png.at(x, y);
          dark += q[0] + q[1] + q[2] < 200;
        }
      return dark;
    };
    const float line = std::min(c.text[3], 14.0f);
    EXPECT_GT(inkRows(c.text[1], c.text[1] + line), 20) << "no type in the caption's first line";
    EXPECT_GT(inkRows(c.text[1] + c.text[3] - line, c.text[1] + c.text[3]), 10) << "no type in the caption's last line";
  }
}

namespace {

class BundledLessons : public ViewerWindow {};

std::vector<std::string> lessonFiles() {
  std::vector<std::string> v;
  for (const auto& e : fs::directory_iterator(kAssets + "lessons"))
    if (e.path().extension() == ".lesson") v.push_back(e.path().string());
  std::sort(v.begin(), v.end());
  return v;
}

TEST_F(BundledLessons, EveryStepRunsDrawsAndItsCaptionFitsAtTheDefaultSize) {
  const std::vector<std::string> files = lessonFiles();
  ASSERT_EQ(files.size(), 6u);
  const int W = 1600, H = 940;  // ViewerSettings' default window
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    const viewer::Lesson lesson = viewer::readLesson(f);
    const int n = int(lesson.steps.size());
    ASSERT_GE(n, 3);
    std::string script;
    std::vector<std::string> shots;
    for (int k = 1; k <= n; ++k) {
      shots.push_back(p(fs::path(f).stem().string() + "-" + std::to_string(k) + ".png"));
      script += "lesson-step " + std::to_string(k) + "\nexpect-lesson-step " + std::to_string(k) + "\nexpect-no-error\nprint-lesson\nscreenshot-ids " +
                shots.back().substr(0, shots.back().size() - 4) + "\n";
    }
    script += "quit\n";
    const std::string s = dir.file("run.txt", script);
    const RunResult r = runDualgrasp("view --size " + std::to_string(W) + "x" + std::to_string(H) + " --lesson '" + f + "' --script '" + s +
                                         "' --settings '" + p("settings.ini") + "'",
                                     300);
    ASSERT_EQ(r.status, 0) << r.err;
    expectCaptionsFit(captionLines(r.out), shots, n, W, H);
    // Every step drew the object in the real view and dual points in the dual view.
    for (int k = 0; k < n; ++k) {
      const Ids ids = readIds(shots[size_t(k)].substr(0, shots[size_t(k)].size() - 4));
      ASSERT_EQ(ids.w, W) << "step " << k + 1;
      long faces = 0, duals = 0;
      for (std::uint32_t id : ids.ids) faces += render::idKind(id) == IdKind::Face, duals += render::idKind(id) == IdKind::DualPoint;
      EXPECT_GT(faces, 2000) << "step " << k + 1;
      EXPECT_GT(duals, 30) << "step " << k + 1;
    }
  }
}

TEST_F(BundledLessons, InPresenterModeAt1920x1080EveryCaptionFits) {
  // Presenter mode is full screen: the screen of the documented test command (xvfb-run -a -s
  // "-screen 0 1920x1080x24") gives the lecture room's 1920 x 1080.
  for (const std::string& f : lessonFiles()) {
    SCOPED_TRACE(f);
    const int n = int(viewer::readLesson(f).steps.size());
    std::string script;
    std::vector<std::string> shots;
    for (int k = 1; k <= n; ++k) {
      shots.push_back(p("presenter-" + fs::path(f).stem().string() + "-" + std::to_string(k) + ".png"));
      script += "lesson-step " + std::to_string(k) + "\nexpect-no-error\nprint-lesson\nscreenshot " + shots.back() + "\n";
    }
    script += "quit\n";
    const std::string s = dir.file("run.txt", script);
    const RunResult r = runDualgrasp("view --presenter --lesson '" + f + "' --script '" + s + "' --settings '" + p("settings.ini") + "'", 300);
    ASSERT_EQ(r.status, 0) << r.err;
    const std::vector<CaptionLayout> layouts = captionLines(r.out);
    ASSERT_FALSE(layouts.empty());
    if (layouts[0].win_w != 1920 || layouts[0].win_h != 1080)
      GTEST_SKIP() << "the X screen is " << layouts[0].win_w << "x" << layouts[0].win_h << ", not 1920x1080: run under xvfb-run -a -s \"-screen 0 1920x1080x24\"";
    expectCaptionsFit(layouts, shots, n, 1920, 1080);
  }
}

TEST(PlannerLesson, QuotesThePlannersCounts) {
  const RunResult plan = runDualgrasp("plan '" + kAssets + "fig1-offcentre-notch.obj' --json -", 120);
  ASSERT_EQ(plan.status, 0) << plan.err;
  const nlohmann::json c = nlohmann::json::parse(plan.out)["counts"];
  const viewer::Lesson l = viewer::readLesson(kAssets + "lessons/06-the-planner.lesson");
  std::string text;
  for (const viewer::LessonStep& s : l.steps) text += s.caption + "\n";
  auto has = [&](const std::string& t) { EXPECT_NE(text.find(t), std::string::npos) << "the lesson does not say '" << t << "'"; };
  has(std::to_string(c["candidate_pairs"].get<long>()) + " pairs");
  has(std::to_string(c["suitable_pairs"].get<long>()) + " of the " + std::to_string(c["candidate_pairs"].get<long>()));
  has(std::to_string(c["rejected"]["not_parallel"].get<long>()) + " not parallel");
  has(std::to_string(c["rejected"]["same_direction"].get<long>()) + " facing the same way");
  has(std::to_string(c["points"].get<long>()) + " points");
  has(std::to_string(c["poses"].get<long>()) + " poses");
  has(std::to_string(c["valid"].get<long>()) + " of the");
  has("palm (" + std::to_string(c["rejected"]["palm"].get<long>()));
  has("finger (" + std::to_string(c["rejected"]["finger"].get<long>()));
  has("table (" + std::to_string(c["rejected"]["table"].get<long>()));
}

}  // namespace
}  // namespace dg::test
