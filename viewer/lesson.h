#pragma once
// Lessons (docs/LESSONS.md): a guided tour through the viewer — the script language's state
// commands grouped into steps, each with a title, a caption and a transition time. A lesson is
// parsed whole before the window opens, so a bad file fails with "FILE: line N: ..." at once.
//   step [TITLE]      starts the next step (commands before the first `step` belong to step 1)
//   caption TEXT      caption lines of a step join with a space; an empty `caption` starts a
//                     new paragraph
//   animate SECONDS   the step's transition: camera, roll and origin move there over SECONDS
//                     (0 to 10; default 0, an instant cut)
// and the script commands that set state (lessonCommands()). Relative paths of `open` are
// resolved against the lesson file's folder.
#include <cstdint>
#include <string>
#include <vector>

#include "viewer/script.h"

namespace dg::viewer {

struct LessonStep {
  int line = 0;             // 1-based line of its `step` (0: the implicit first step)
  std::string title;
  std::string caption;      // paragraphs separated by "\n"
  double animate_s = 0;     // the transition's duration, seconds
  std::vector<ScriptCommand> commands;  // in file order
};

struct Lesson {
  std::string path;         // as given
  std::string title;        // the first step's title, else the file name
  std::vector<LessonStep> steps;  // at least one
};

inline constexpr double kMaxAnimateSeconds = 10;

// The script verbs a lesson may use: those that set what is shown (open, toggle, camera, fit,
// orbit, rotation-mode, hover, pair, point, roll, next-pair, prev-pair, next-point, next-roll,
// filter, run-planner, origin, zoom). Checks, screenshots, waits and quit are the script's, not a
// lesson's.
const std::vector<std::string>& lessonCommands();

// Parses a lesson; `base_dir` resolves relative `open` paths (they must name an existing file).
// Throws dg::Error(source, "line N: ...") for an unknown or disallowed command, a wrong number
// of arguments, a bad number, a missing file, a `!` line, or a lesson without a caption.
Lesson parseLesson(const std::string& text, const std::string& source, const std::string& base_dir);

// Reads and parses a lesson file (a regular file of at most kMaxScriptBytes).
Lesson readLesson(const std::string& path);

// The bundled lessons (assets/lessons/*.lesson beside the bundled models), sorted by name.
std::vector<std::string> bundledLessons();

}  // namespace dg::viewer
