#include "viewer/lesson.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/error.h"
#include "core/input_file.h"

namespace dg::viewer {

namespace fs = std::filesystem;

namespace {

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

// The first word of a trimmed line and the rest, trimmed.
std::pair<std::string, std::string> split(const std::string& s) {
  const size_t sp = s.find_first_of(" \t");
  return {s.substr(0, sp), sp == std::string::npos ? "" : trim(s.substr(sp))};
}

}  // namespace

const std::vector<std::string>& lessonCommands() {
  static const std::vector<std::string> v = {"open",      "toggle",    "camera",     "fit",       "orbit",  "rotation-mode",
                                             "hover",     "pair",      "point",      "roll",      "next-pair",
                                             "prev-pair", "next-point", "next-roll", "filter",    "run-planner",
                                             "origin",    "zoom",      "mode"};
  return v;
}

Lesson parseLesson(const std::string& text, const std::string& source, const std::string& base_dir) {
  Lesson lesson;
  lesson.path = source;
  lesson.steps.emplace_back();
  auto fail = [&](int line, const std::string& problem) { throw Error(source, "line " + std::to_string(line) + ": " + problem); };
  // The lesson's own lines are taken out here; the rest is parsed as a script with the same
  // line numbers (blank lines in their place), so its messages name the lesson's lines.
  std::string script_text;
  std::vector<int> step_of_line;  // 1-based line → step index
  std::istringstream in(text);
  std::string raw;
  int line = 0;
  bool paragraph_break = false;
  bool implicit_used = false;  // something came before the first `step`
  while (std::getline(in, raw)) {
    ++line;
    const std::string s = trim(raw);
    const auto [verb, rest] = split(s);
    LessonStep* step = &lesson.steps.back();
    bool own = true;
    if (verb == "step") {
      // The first `step` names the implicit first step when nothing came before it.
      if (lesson.steps.size() > 1 || step->line != 0 || implicit_used) lesson.steps.emplace_back();
      lesson.steps.back().line = line;
      lesson.steps.back().title = rest;
      paragraph_break = false;
    } else if (verb == "caption") {
      if (rest.empty()) {
        paragraph_break = !step->caption.empty();
      } else {
        if (!step->caption.empty()) step->caption += paragraph_break ? "\n" : " ";
        step->caption += rest;
        paragraph_break = false;
      }
    } else if (verb == "animate") {
      double v = NAN;
      try {
        size_t used = 0;
        v = std::stod(rest, &used);
        if (used != rest.size()) v = NAN;
      } catch (const std::exception&) {
      }
      if (!std::isfinite(v) || v < 0 || v > kMaxAnimateSeconds)
        fail(line, "'animate' takes a duration in seconds from 0 to " + std::to_string(int(kMaxAnimateSeconds)) + ", got '" + rest + "'");
      step->animate_s = v;
    } else {
      own = false;
      if (!s.empty() && s[0] != '#') implicit_used = true;
    }
    if (own && verb != "step") implicit_used = true;
    step_of_line.push_back(int(lesson.steps.size()) - 1);
    script_text += (own ? "" : raw) + "\n";
  }
  const std::vector<ScriptCommand> commands = parseScript(script_text, source);
  const std::vector<std::string>& allowed = lessonCommands();
  for (ScriptCommand c : commands) {
    if (c.expect_fail) fail(c.line, "'!' (expect a failure) belongs in scripts, not in lessons");
    if (std::find(allowed.begin(), allowed.end(), c.verb) == allowed.end()) {
      std::string names;
      for (const std::string& n : allowed) names += (names.empty() ? "" : ", ") + n;
      fail(c.line, "'" + c.verb + "' is a script command a lesson cannot use (lesson commands: step, caption, animate, " + names + ")");
    }
    // What can be checked without a model is checked now, before the window opens.
    try {
      if (c.verb == "camera" || c.verb == "orbit") scriptNumber(c, 0), scriptNumber(c, 1);
      if (c.verb == "roll") scriptNumber(c, 0);
      if (c.verb == "zoom") scriptNumber(c, 1);
      if (c.verb == "pair" || c.verb == "point") scriptInt(c, 0);
      if (c.verb == "origin" && c.args.size() == 3) scriptNumber(c, 0), scriptNumber(c, 1), scriptNumber(c, 2);
    } catch (const Error& e) {
      // scriptNumber says "line N: ..."; the lesson's message names the file first.
      throw Error(source, e.what());
    }
    if (c.verb == "mode" && c.args[0] != "2d" && c.args[0] != "3d") fail(c.line, "'mode' takes 2d or 3d");
    if (c.verb == "origin" && !(c.args.size() == 3 || (c.args.size() == 1 && c.args[0] == "centroid")))
      fail(c.line, "'origin' takes X Y Z (file units, the mesh file's frame) or 'centroid'");
    if (c.verb == "open") {
      fs::path p(c.args[0]);
      if (p.is_relative() && !base_dir.empty()) p = fs::path(base_dir) / p;
      std::error_code ec;
      if (!fs::is_regular_file(p, ec)) fail(c.line, "open: no such file '" + c.args[0] + "'");
      c.args[0] = p.lexically_normal().string();
    }
    lesson.steps[size_t(step_of_line[size_t(c.line - 1)])].commands.push_back(std::move(c));
  }
  for (const LessonStep& st : lesson.steps)
    if (st.caption.empty())
      fail(st.line > 0 ? st.line : 1, "the step" + (st.title.empty() ? std::string() : " '" + st.title + "'") + " has no caption");
  lesson.title = !lesson.steps[0].title.empty() ? lesson.steps[0].title : fs::path(source).stem().string();
  return lesson;
}

Lesson readLesson(const std::string& path) {
  return parseLesson(readRegularFile(path, kMaxScriptBytes, "lesson"), path, fs::path(path).parent_path().string());
}

}  // namespace dg::viewer
