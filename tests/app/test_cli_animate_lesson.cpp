// `dualgrasp animate LESSON`: the viewer plays the lesson headless. The frame count follows the
// steps' `animate` durations, --fps and --hold; the WebP decodes (libwebp) to the PNGs at their
// times; the same command gives the same bytes; a step's last frame is, pixel for pixel, the
// window's screenshot of that step in presenter mode (under X: xvfb-run at 1920x1080); a
// malformed lesson or a line that fails while it runs writes nothing and names file and line;
// every bundled lesson plays.
#include <gtest/gtest.h>
#include <stb_image.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "app/animation_output.h"
#include "app/cli_runner.h"
#include "app/viewer_window.h"
#include "viewer/lesson.h"

namespace dg::test {
namespace {

namespace fs = std::filesystem;

const std::string kFig1 = kAssets + "fig1-offcentre-notch.obj";

// Three steps: a cut, a camera turn of 1 s, an origin move of 0.5 s (into the notch, crossing
// no face plane on the way from the centroid (-5, 0, -1.67) to (-5, 5, -1.67)).
std::string threeSteps() {
  return "step One\ncaption The object of Fig. 1.\nopen " + kFig1 + "\ncamera 30 20\nhover face G\n"
         "step Two\nanimate 1\ncaption Turned round, face A lit.\ncamera 120 35\nhover face A\n"
         "step Three\nanimate 0.5\ncaption The origin moves.\norigin -5 5 -1.6667\n";
}

Png pngOf(const std::string& bytes) {
  Png p;
  int n = 0;
  unsigned char* d = stbi_load_from_memory(reinterpret_cast<const stbi_uc*>(bytes.data()), int(bytes.size()), &p.w, &p.h, &n, 3);
  if (!d) return p;
  p.rgb.assign(d, d + size_t(p.w) * p.h * 3);
  stbi_image_free(d);
  return p;
}

// Dark pixels (type on the bar's light grey) in the rows [y0, y1), columns [0, x1) of an image.
long darkPixels(const Png& p, int y0, int y1, int x1) {
  long n = 0;
  for (int y = std::max(0, y0); y < std::min(p.h, y1); ++y)
    for (int x = 0; x < std::min(p.w, x1); ++x) {
      const auto* q = p.at(x, y);
      n += q[0] + q[1] + q[2] < 300;
    }
  return n;
}

TEST(AnimateLesson, FramesFollowTheStepsDurationsAndFps) {
  TempDir dir;
  const std::string lesson = dir.file("three.lesson", threeSteps());
  const fs::path out = dir.path / "out";
  const RunResult r = runDualgrasp("animate " + lesson + " --size 480x270 --fps 4 --hold 0.5 -o " + out.string(), 240);
  ASSERT_EQ(r.status, 0) << r.err;
  // Step 1: a cut, 0.5 s held = 2 frames; step 2: 1 s at 4 fps = 4 transition frames + 2;
  // step 3: 0.5 s = 2 + 2. Twelve in all.
  const std::vector<fs::path> pngs = framePngs(out);
  ASSERT_EQ(pngs.size(), 12u);
  std::vector<std::string> bytes;
  for (const fs::path& p : pngs) bytes.push_back(readFile(p));
  for (size_t k = 0; k < bytes.size(); ++k) {
    const Png p = pngOf(bytes[k]);
    EXPECT_EQ(p.w, 480) << k;
    EXPECT_EQ(p.h, 270) << k;
  }
  // The holds repeat their frame; the transitions move (each frame its own camera or origin).
  EXPECT_EQ(bytes[0], bytes[1]);
  for (size_t k = 2; k < 6; ++k) EXPECT_NE(bytes[k], bytes[k + 1]) << "frame " << k + 1;
  EXPECT_EQ(bytes[6], bytes[7]);
  EXPECT_NE(bytes[8], bytes[9]);
  EXPECT_NE(bytes[9], bytes[10]);
  EXPECT_EQ(bytes[10], bytes[11]);
  // Each step's caption is on its frames: type in the lesson bar's last line (the caption's; the
  // frame is laid out as at 1920x1080, a quarter the size), left of the buttons.
  for (size_t k : {0, 6, 10}) EXPECT_GT(darkPixels(pngOf(bytes[k]), 258, 270, 240), 40) << "frame " << k + 1;

  // The WebP: 12 frames of 250 ms (a held frame may be stored once with the hold's duration),
  // each decoded frame the PNG shown at that time.
  const Decoded d = decodeWebp(readFile(out / "animation.webp"));
  EXPECT_EQ(d.width, 480);
  EXPECT_EQ(d.height, 270);
  ASSERT_FALSE(d.end_ms.empty());
  EXPECT_EQ(d.end_ms.back(), 12 * 250);
  int start = 0;
  for (size_t j = 0; j < d.rgba.size(); ++j) {
    for (int t = start; t < d.end_ms[j]; t += 250) {
      const Png p = pngOf(bytes[size_t(t / 250)]);
      ASSERT_EQ(p.rgb.size(), size_t(480) * 270 * 3);
      size_t differ = 0;
      for (size_t i = 0; i < size_t(480) * 270; ++i)
        for (int c = 0; c < 3; ++c) differ += p.rgb[i * 3 + c] != d.rgba[j][i * 4 + c];
      EXPECT_EQ(differ, 0u) << "the WebP at " << t << " ms is not frame " << t / 250 + 1;
    }
    start = d.end_ms[j];
  }
}

TEST(AnimateLesson, SameCommandSameBytes) {
  TempDir dir;
  const std::string lesson = dir.file("three.lesson", threeSteps());
  const std::string args = "animate " + lesson + " --size 320x180 --fps 3 --hold 0";
  ASSERT_EQ(runDualgrasp(args + " -o " + (dir.path / "a").string(), 240).status, 0);
  ASSERT_EQ(runDualgrasp(args + " -o " + (dir.path / "b").string(), 240).status, 0);
  const std::vector<fs::path> a = framePngs(dir.path / "a"), b = framePngs(dir.path / "b");
  ASSERT_EQ(a.size(), 1u + (3 + 1) + (2 + 1));
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) EXPECT_TRUE(readFile(a[k]) == readFile(b[k])) << a[k].filename() << " differs";
  EXPECT_TRUE(readFile(dir.path / "a" / "animation.webp") == readFile(dir.path / "b" / "animation.webp"));
}

TEST(AnimateLesson, MalformedOrFailingLessonWritesNothingAndNamesFileAndLine) {
  TempDir dir;
  const fs::path out = dir.path / "out";
  // Refused while reading: nothing rendered, no folder made.
  const std::string bad = dir.file("bad.lesson", "step One\ncaption x\ncamera 30\n");
  RunResult r = runDualgrasp("animate " + bad + " -o " + out.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("bad.lesson: line 3: 'camera' takes 2 argument(s), got 1"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // A face the model lacks fails only while step 2 runs: its line is named, nothing is written.
  const std::string late =
      dir.file("late.lesson", "step One\ncaption x\nopen " + kFig1 + "\nstep Two\ncaption y\nhover face Q\n");
  r = runDualgrasp("animate " + late + " --size 160x90 --fps 1 --hold 0 -o " + out.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("late.lesson: line 6:"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // What a step sets is the lesson's: the snapshot options that would change it are refused.
  const std::string good = dir.file("good.lesson", "caption x\nopen " + kFig1 + "\n");
  r = runDualgrasp("animate " + good + " --camera 10,20 -o " + out.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--camera: does not apply to a lesson"), std::string::npos) << r.err;
  r = runDualgrasp("animate " + good + " --hold 61 -o " + out.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--hold: must lie in 0..60"), std::string::npos) << r.err;
  r = runDualgrasp("animate " + kFig1 + " --orbit 90 --hold 1 -o " + out.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--hold: applies to a lesson"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(AnimateLesson, EveryBundledLessonPlays) {
  TempDir dir;
  std::vector<std::string> lessons;
  for (const auto& e : fs::directory_iterator(kAssets + "lessons"))
    if (e.path().extension() == ".lesson") lessons.push_back(e.path().string());
  std::sort(lessons.begin(), lessons.end());
  ASSERT_GE(lessons.size(), 6u);
  for (const std::string& path : lessons) {
    SCOPED_TRACE(path);
    const viewer::Lesson l = viewer::readLesson(path);
    // At 1 frame a second and no hold: ceil(animate) transition frames and one of each step.
    size_t expected = 0;
    for (const viewer::LessonStep& s : l.steps) expected += size_t(std::ceil(s.animate_s)) + 1;
    const fs::path out = dir.path / fs::path(path).stem();
    const RunResult r = runDualgrasp("animate '" + path + "' --size 320x180 --fps 1 --hold 0 -o '" + out.string() + "'", 600);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(framePngs(out).size(), expected);
    const Png last = readPng(framePngs(out).back().string());
    EXPECT_EQ(last.w, 320);
    EXPECT_EQ(last.h, 180);
  }
}

// The window in presenter mode at the X screen's size and the headless frames at that size.
class AnimateLessonWindow : public ViewerWindow {};

TEST_F(AnimateLessonWindow, AStepsLastFrameIsTheWindowsScreenshotOfIt) {
  const std::string lesson = dir.file("w.lesson", threeSteps() + "step Four\nanimate 0.5\ncaption A grasp.\nrun-planner\npair 0\nroll 90\n");
  const std::string script = dir.file("w.txt", "presenter on\nscreenshot " + p("w1.png") + "\nlesson-next\nscreenshot " + p("w2.png") +
                                                   "\nlesson-next\nscreenshot " + p("w3.png") + "\nlesson-next\nscreenshot " +
                                                   p("w4.png") + "\nquit\n");
  RunResult r = runDualgrasp("view --lesson '" + lesson + "' --script '" + script + "' --settings '" + p("settings.ini") + "'", 240);
  ASSERT_EQ(r.status, 0) << r.err;
  const Png w1 = readPng(p("w1.png"));
  if (w1.w != 1920 || w1.h != 1080) GTEST_SKIP() << "the X screen is " << w1.w << "x" << w1.h << ", not 1920x1080";
  r = runDualgrasp("animate '" + lesson + "' --size 1920x1080 --fps 2 --hold 0 -o " + p("a"), 300);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<fs::path> frames = framePngs(p("a"));
  // Step 1: 1 frame; step 2: 2 + 1; step 3: 1 + 1; step 4: 1 + 1.
  ASSERT_EQ(frames.size(), 8u);
  const size_t last[] = {0, 3, 5, 7};
  for (int k = 0; k < 4; ++k) {
    const std::string shot = p("w" + std::to_string(k + 1) + ".png");
    EXPECT_TRUE(readFile(frames[last[k]]) == readFile(shot)) << "step " << k + 1 << ": " << frames[last[k]].filename()
                                                             << " is not the window's screenshot";
  }
  // A transition frame is neither end.
  EXPECT_FALSE(readFile(frames[2]) == readFile(frames[3]));
  EXPECT_FALSE(readFile(frames[2]) == readFile(p("w1.png")));
}

}  // namespace
}  // namespace dg::test
