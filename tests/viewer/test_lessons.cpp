// The lesson format (viewer/lesson.h, docs/LESSONS.md) without a window: steps, captions,
// animate, relative paths, and the one-line errors naming the file and the line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "viewer/lesson.h"
#include "core/error.h"

namespace dg::viewer {
namespace {

namespace fs = std::filesystem;

const std::string kAssets = std::string(DUALGRASP_SOURCE_DIR) + "/assets";

std::string errorOf(const std::string& text) {
  try {
    parseLesson(text, "my.lesson", kAssets);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Lesson, StepsCaptionsAndCommands) {
  const Lesson l = parseLesson(
      "# a comment\n"
      "step The object\n"
      "caption First line\n"
      "caption continues here.\n"
      "caption\n"
      "caption Second paragraph.\n"
      "open fig1-offcentre-notch.obj\n"
      "camera 30 20\n"
      "step The dual\n"
      "animate 1.5\n"
      "caption Only one.\n"
      "hover face G\n"
      "toggle labels off\n",
      "my.lesson", kAssets);
  ASSERT_EQ(l.steps.size(), 2u);
  EXPECT_EQ(l.title, "The object");
  EXPECT_EQ(l.steps[0].line, 2);
  EXPECT_EQ(l.steps[0].caption, "First line continues here.\nSecond paragraph.");
  ASSERT_EQ(l.steps[0].commands.size(), 2u);
  EXPECT_EQ(l.steps[0].commands[0].verb, "open");
  EXPECT_EQ(l.steps[0].commands[0].line, 7);
  // Relative to the lesson's folder, so a lesson works from any working directory.
  EXPECT_EQ(fs::path(l.steps[0].commands[0].args[0]), (fs::path(kAssets) / "fig1-offcentre-notch.obj").lexically_normal());
  EXPECT_EQ(l.steps[0].animate_s, 0);
  EXPECT_EQ(l.steps[1].title, "The dual");
  EXPECT_EQ(l.steps[1].animate_s, 1.5);
  ASSERT_EQ(l.steps[1].commands.size(), 2u);
  EXPECT_EQ(l.steps[1].commands[0].verb, "hover");
  EXPECT_EQ(l.steps[1].commands[1].line, 13);
}

TEST(Lesson, CommandsBeforeTheFirstStepAreStepOne) {
  const Lesson l = parseLesson("caption Intro.\nfit\nstep Two\ncaption Two.\n", "x.lesson", kAssets);
  ASSERT_EQ(l.steps.size(), 2u);
  EXPECT_EQ(l.steps[0].caption, "Intro.");
  EXPECT_EQ(l.steps[0].commands.size(), 1u);
  EXPECT_EQ(l.steps[1].title, "Two");
  EXPECT_EQ(l.title, "x");  // no title on the first step: the file's name
}

TEST(Lesson, BadLinesNameTheFileAndLine) {
  EXPECT_EQ(errorOf("step A\ncaption a\nfrobnicate 3\n").rfind("my.lesson: line 3: unknown command 'frobnicate'", 0), 0u)
      << errorOf("step A\ncaption a\nfrobnicate 3\n");
  EXPECT_EQ(errorOf("step A\ncaption a\nscreenshot x.png\n").rfind("my.lesson: line 3: 'screenshot' is a script command", 0), 0u);
  EXPECT_EQ(errorOf("step A\ncaption a\nquit\n").rfind("my.lesson: line 3:", 0), 0u);
  EXPECT_EQ(errorOf("step A\ncaption a\n! open x.obj\n").rfind("my.lesson: line 3:", 0), 0u);
  EXPECT_EQ(errorOf("step A\ncaption a\nanimate fast\n").rfind("my.lesson: line 3: 'animate' takes", 0), 0u);
  EXPECT_EQ(errorOf("step A\ncaption a\nanimate 11\n").rfind("my.lesson: line 3: 'animate' takes", 0), 0u);
  EXPECT_EQ(errorOf("step A\ncaption a\nanimate -1\n").rfind("my.lesson: line 3:", 0), 0u);
  EXPECT_EQ(errorOf("step A\ncaption a\ncamera 10\n").rfind("my.lesson: line 3: 'camera' takes 2", 0), 0u);
  EXPECT_EQ(errorOf("step A\ncaption a\ncamera ten 3\n").rfind("my.lesson: line 3: 'camera': expected a number", 0), 0u);
  EXPECT_EQ(errorOf("step A\ncaption a\nopen no-such.obj\n").rfind("my.lesson: line 3: open: no such file 'no-such.obj'", 0), 0u);
  EXPECT_EQ(errorOf("step A\ncaption a\nstep B\nfit\n").rfind("my.lesson: line 3: the step 'B' has no caption", 0), 0u);
  EXPECT_EQ(errorOf("").rfind("my.lesson: line 1: the step has no caption", 0), 0u);
  // One line: what the command line prints.
  EXPECT_EQ(errorOf("step A\ncaption a\nfrobnicate 3\n").find('\n'), std::string::npos);
}

TEST(Lesson, ReadLessonRefusesAMissingFile) {
  try {
    readLesson("/nonexistent/dir/x.lesson");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/x.lesson"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dg::viewer
