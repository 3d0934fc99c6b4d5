#pragma once
// A lesson played by the viewer itself without a window (`dualgrasp animate LESSON`,
// docs/SNAPSHOTS.md "Lessons"): the same Viewer, its lesson runner and its transitions, drawn on
// a headless EGL context into frames of a fixed size, its clock advanced by one frame's time per
// frame. One interpreter of lesson lines (Viewer::runCommand) and one interpolation rule
// (Viewer::transitionFrame) serve the window and the animation, so a frame shows what the window
// shows: presenter mode — the views, the lesson bar with the caption, the verdict and the lit
// feature in large type.
#include <functional>
#include <string>
#include <vector>

#include "core/gripper.h"
#include "render/image.h"

namespace dg::viewer {

struct LessonFrameOptions {
  int width = 1280, height = 720;  // each frame's pixels (the viewer's display size)
  double fps = 10;                 // frames per second of the transitions and the holds
  double hold_s = 2;               // how long each step's own state shows after its transition
  std::vector<std::string> backends = {"egl"};  // render/context.h
  // As ViewerOptions::resolve_gripper (the gripper a lesson's planner uses; unset: the default
  // scaled to the object).
  std::function<GripperParams(const std::string& gripper, const std::string& unit, double diagonal, std::string* note)>
      resolve_gripper;
};

// The frames of step `step` (0-based) in order: `repeat` equal frames of `image` (a hold is one
// image shown repeat times; a transition frame has repeat 1).
using LessonFrameSink = std::function<void(const render::Image& image, int step, int repeat)>;

// The frames of a step: its transition's (Viewer::transitionFrame draws frame k at k/fps
// seconds into it while that is short of its `animate` seconds: ceil(animate·fps) of them, the
// first at its start, none for a cut), then holdFrames equal frames of its own state.
int holdFrames(double hold_s, double fps);  // max(1, round(hold_s·fps))

// Reads the lesson (dg::Error "FILE: line N: ..." for a bad one, before any frame), plays every
// step in order and hands each frame to `sink`. A step's line that fails while it runs (a face
// the model lacks, a refused origin, a file that does not load) throws dg::Error("FILE",
// "line N: ...") at once, so no animation of a half-shown lesson comes out. Throws dg::Error
// when no headless context can be made.
void playLesson(const std::string& lesson_path, const LessonFrameOptions& options, const LessonFrameSink& sink);

}  // namespace dg::viewer
