// A lesson played headless (viewer/lesson_frames.h): the viewer's own lesson runner and
// transitions, drawn without a window a frame at a time on a clock that counts frames.
#include "viewer/lesson_frames.h"

#include "render/gl.h"  // before GLFW: the GL loader's header must come first

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "core/error.h"
#include "viewer/viewer.h"

namespace dg::viewer {

int holdFrames(double hold_s, double fps) { return std::max(1, int(std::lround(hold_s * fps))); }

double Viewer::clockSeconds() const {
  // Headless, the clock is the frame count: frame k of a step is drawn at k/fps seconds into it,
  // whatever the machine's speed, so the same lesson gives the same frames.
  return headless_ ? double(clock_frames_) / clock_fps_ : glfwGetTime();
}

const render::Image& Viewer::headlessFrame() {
  fb_w_ = headless_w_, fb_h_ = headless_h_;
  fb_scale_ = 1;
  samples_ = msaaFor(settings_.msaa, gl_renderer_);
  ImGuiIO& io = ImGui::GetIO();
  // The panels' sizes (the lesson bar's height, the auto-sized overlays) settle over a couple of
  // frames, as before a screenshot in the window: two passes laid out, the third drawn.
  for (int pass = 0; pass < 3; ++pass) {
    io.DisplaySize = ImVec2(float(headless_w_), float(headless_h_));
    io.DisplayFramebufferScale = ImVec2(1, 1);
    io.DeltaTime = float(1.0 / clock_fps_);
    ImGui_ImplOpenGL3_NewFrame();
    composeFrame(headless_w_, headless_h_, pass == 2);
  }
  return frame_.color;
}

void Viewer::playLessonFrames(double fps, double hold_s, const LessonFrameSink& sink) {
  if (!headless_ || !lesson_) throw Error("animate", "no lesson open in a headless viewer");
  clock_fps_ = fps;
  auto pump = [&] {
    pollPlanner();
    pollLoad();
    lessonPump();
    pollOrigin();
    if (!script_failure_.empty()) throw Error(oneLine(script_failure_));  // "FILE: line N: ..."
  };
  const int n = int(lesson_->steps.size());
  const int hold = holdFrames(hold_s, fps);
  for (int k = 0; k < n; ++k) {
    clock_frames_ = 0;  // the step's time starts at 0: its transition starts there
    lessonGo(k);
    // The step's commands, its file loads and planner run included; no frame is drawn meanwhile.
    while (lesson_run_ || (lesson_step_ != k && !transition_)) {
      pump();
      if (lesson_run_ && lesson_run_->waiting_line > 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    while (transition_) {
      sink(headlessFrame(), k, 1);
      ++clock_frames_;
      pump();  // the next frame's interpolation, or the step's own state at the end
    }
    sink(headlessFrame(), k, hold);
  }
}

void playLesson(const std::string& lesson_path, const LessonFrameOptions& options, const LessonFrameSink& sink) {
  if (!(options.fps > 0) || !std::isfinite(options.fps)) throw Error("animate", "the frame rate must be a positive number");
  ViewerOptions vo;
  vo.lesson = lesson_path;  // read and checked before the context starts
  vo.presenter = true;      // the views, the caption and the verdict, no panels (docs/LESSONS.md)
  vo.no_settings = true;    // the same frames whatever this machine's settings file says
  vo.headless = true;
  vo.headless_width = options.width;
  vo.headless_height = options.height;
  vo.headless_backends = options.backends;
  vo.resolve_gripper = options.resolve_gripper;
  Viewer v(vo);
  v.playLessonFrames(options.fps, options.hold_s, sink);
}

}  // namespace dg::viewer
