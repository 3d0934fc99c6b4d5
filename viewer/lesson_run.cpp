// Lessons in the window (viewer/lesson.h, docs/LESSONS.md): running a step's commands, the state
// kept after each step so that going back restores it exactly, and the transitions.
#include "render/gl.h"  // before GLFW: the GL loader's header must come first

#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "viewer/viewer.h"
#include "core/error.h"
#include "core/feature_names.h"

namespace dg::viewer {

namespace fs = std::filesystem;

Viewer::LessonState Viewer::captureLessonState() const {
  LessonState s;
  s.path = path_;
  s.title = title_;
  s.mesh = mesh_;
  s.model_options = model_options_;
  s.model = model_;
  if (planMatchesModel()) {
    s.plan = plan_;
    s.plan_model = plan_model_;
    s.plan_gripper = plan_gripper_;
    s.plan_options = plan_options_;
  }
  s.plan_seconds = plan_seconds_;
  s.plan_error = plan_error_;
  s.step = step_;
  s.filter = pair_filter_;
  s.display = settings_.display;
  s.rotation = rotation_;
  for (size_t v = 0; v < 2; ++v) s.zoom[v] = views_[v].zoom, s.target[v] = views_[v].target;
  s.hover = forced_hover_;
  s.selected = selected_;
  s.message = message_;
  s.error = error_;
  return s;
}

void Viewer::restoreLessonState(const LessonState& s) {
  path_ = s.path;
  mesh_ = s.mesh;
  model_options_ = s.model_options;
  setModel(s.model);  // drops the plan, the hover and the step; set again below
  if (title_ != s.title) {
    title_ = s.title;
    if (window_) glfwSetWindowTitle(window_, title_.c_str());
  }
  if (s.plan && s.plan_model == model_) {
    plan_ = s.plan;
    plan_model_ = s.plan_model;
    plan_gripper_ = s.plan_gripper;
    plan_options_ = s.plan_options;
    checker_ = std::make_unique<PoseChecker>(*plan_model_, plan_gripper_, plan_options_.validity);
    plan_stale_ = false;
  }
  plan_seconds_ = s.plan_seconds;
  plan_error_ = s.plan_error;
  pair_filter_ = s.filter;
  std::snprintf(filter_face_text_, sizeof filter_face_text_, "%s",
                s.filter.face >= 0 && model_ && s.filter.face < int(model_->faces.size()) ? faceLabel(*model_, s.filter.face).c_str() : "");
  step_ = s.step;
  settings_.display = s.display;
  settings_.rotation_mode = s.rotation.mode;
  rotation_ = s.rotation;
  for (size_t v = 0; v < 2; ++v) views_[v].zoom = s.zoom[v], views_[v].target = s.target[v];
  forced_hover_ = s.hover;
  selected_ = s.selected;
  message_ = s.message;
  error_ = s.error;
  sweep_key_ = {-2, -2};
  scenes_dirty_ = pose_dirty_ = true;
  radius_valid_ = false;
}

void Viewer::openLesson(Lesson lesson) {
  if (!lesson_) {
    lesson_saved_display_ = settings_.display;
    lesson_saved_mode_ = settings_.rotation_mode;
  }
  transition_.reset();
  lesson_run_.reset();
  // Every lesson starts from the same display: the default toggles and view, nothing hovered,
  // selected or filtered (the frame-time readout stays as the user has it). The model open now
  // stays until the first step opens its own.
  lesson_base_ = captureLessonState();
  lesson_base_.display = DisplayToggles{};
  lesson_base_.display.frame_time = lesson_saved_display_.frame_time;
  lesson_base_.rotation = render::Rotation{};
  lesson_base_.zoom = {1, 1};
  lesson_base_.target = {Vec3::Zero(), Vec3::Zero()};
  lesson_base_.hover.reset();
  lesson_base_.selected = {};
  lesson_base_.filter = {};
  lesson_base_.error.clear();
  lesson_ = std::move(lesson);
  lesson_states_.clear();
  lesson_step_ = -1;
  lesson_target_ = 0;
  message_ = "lesson " + fs::path(lesson_->path).filename().string();
}

void Viewer::closeLesson() {
  if (!lesson_) return;
  lesson_.reset();
  lesson_run_.reset();
  transition_.reset();
  lesson_states_.clear();
  lesson_step_ = lesson_target_ = -1;
  lesson_bar_h_ = 0;
  // The lesson's toggles were for the lesson: the user's own come back (and are what persists).
  settings_.display = lesson_saved_display_;
  setRotationMode(lesson_saved_mode_);
  scenes_dirty_ = true;
  radius_valid_ = false;
}

void Viewer::lessonGo(int step) {
  if (!lesson_) return;
  lesson_target_ = std::clamp(step, 0, int(lesson_->steps.size()) - 1);
}

bool Viewer::lessonBusy() const {
  return lesson_ && (lesson_run_ || transition_ || lesson_target_ != lesson_step_);
}

void Viewer::lessonError(int line, const std::string& problem) {
  // runCommand's messages start with "line N: " already.
  const std::string at = "line " + std::to_string(line) + ": ";
  error_ = lesson_->path + ": " + (problem.rfind(at, 0) == 0 ? problem : at + problem);
  // A script driving the lesson fails on it (the lesson tests: every step runs without error),
  // and so does a lesson played headless (lesson_frames.cpp: no animation of a broken step).
  if ((!script_.empty() || headless_) && script_failure_.empty()) script_failure_ = error_;
}

void Viewer::lessonPump() {
  if (!lesson_) return;
  if (transition_) {
    // A new step asked for mid-transition ends it where it was going first.
    if (lesson_target_ != transition_->step) {
      restoreLessonState(lesson_states_[size_t(transition_->step)]);
      transition_.reset();
    } else {
      transitionFrame();
      return;
    }
  }
  if (!lesson_run_) {
    if (lesson_target_ == lesson_step_) return;
    const int k = lesson_target_;
    if (k < int(lesson_states_.size())) {
      // A step shown before: its state as it was then.
      const LessonState from = captureLessonState();
      restoreLessonState(lesson_states_[size_t(k)]);
      lesson_step_ = k;
      startTransition(from, k);
      return;
    }
    // The next step not run yet, from the state the step before it left.
    LessonRun r;
    r.step = int(lesson_states_.size());
    r.animate = r.step == k;
    r.from = captureLessonState();
    restoreLessonState(r.step == 0 ? lesson_base_ : lesson_states_.back());
    lesson_run_ = std::move(r);
  }
  LessonRun& r = *lesson_run_;
  const LessonStep& st = lesson_->steps[size_t(r.step)];
  if (r.waiting_line > 0) {
    if (loader_.pending() || job_.running()) return;  // frames go on being drawn meanwhile
    pollPlanner();
    const ScriptCommand& c = st.commands[r.next - 1];
    if (c.verb == "open" && !last_load_.error.empty()) lessonError(c.line, last_load_.error);
    if (c.verb == "run-planner" && !plan_error_.empty()) lessonError(c.line, "planner: " + plan_error_);
    r.waiting_line = 0;
  }
  while (r.next < st.commands.size()) {
    const ScriptCommand& c = st.commands[r.next++];
    // runCommand's waits are the script's: the lesson waits for its own open / run-planner.
    const bool wl = wait_load_, wp = wait_planner_;
    try {
      runCommand(c);
    } catch (const std::exception& e) {
      lessonError(c.line, e.what());
    }
    wait_load_ = wl, wait_planner_ = wp;
    if ((c.verb == "open" && loader_.pending()) || (c.verb == "run-planner" && job_.running())) {
      r.waiting_line = c.line;
      return;
    }
  }
  if (pose_dirty_) updatePose();
  lesson_states_.push_back(captureLessonState());
  lesson_step_ = r.step;
  const bool animate = r.animate;
  const LessonState from = std::move(r.from);
  lesson_run_.reset();
  if (animate) startTransition(from, lesson_step_);
}

void Viewer::startTransition(const LessonState& from, int step) {
  const double seconds = lesson_->steps[size_t(step)].animate_s;
  if (seconds <= 0) return;
  const LessonState& to = lesson_states_[size_t(step)];
  Transition t;
  t.step = step;
  t.start = clockSeconds();
  t.seconds = seconds;
  t.rotation = render::withMode(from.rotation, to.rotation.mode);
  t.zoom = from.zoom;
  t.target = from.target;
  // The origin moves on the same mesh (the model is dualized again each frame on the way).
  if (from.mesh && from.mesh == to.mesh && from.model && to.model &&
      from.model->frame.origin_in_file != to.model->frame.origin_in_file)
    t.from_origin = from.model->frame.origin_in_file;
  // The roll moves through the sweep when only it changed (same plan, pair and point).
  if (from.plan && to.plan && from.plan_model == to.plan_model && from.step.pair == to.step.pair &&
      from.step.point == to.step.point && from.step.roll != to.step.roll)
    t.from_roll = from.step.roll;
  transition_ = t;
  transitionFrame();
}

void Viewer::transitionFrame() {
  const Transition& t = *transition_;
  const LessonState& to = lesson_states_[size_t(t.step)];
  const double u = std::clamp((clockSeconds() - t.start) / t.seconds, 0.0, 1.0);
  if (u >= 1) {
    restoreLessonState(to);  // exactly the step's state, whatever the frames in between showed
    transition_.reset();
    return;
  }
  const double e = u * u * (3 - 2 * u);  // smoothstep: starts and ends at rest
  auto lerp = [e](double a, double b) { return a + e * (b - a); };
  render::Rotation r = to.rotation;
  if (r.mode == render::RotationMode::turntable) {
    r.azimuth_deg = t.rotation.azimuth_deg + e * std::remainder(to.rotation.azimuth_deg - t.rotation.azimuth_deg, 360.0);
    r.elevation_deg = lerp(t.rotation.elevation_deg, to.rotation.elevation_deg);
  } else {
    r.orientation = t.rotation.orientation.slerp(e, to.rotation.orientation).normalized();
  }
  if (t.from_origin) {
    // An origin on the way that is refused (a face plane too close) is skipped: the frame keeps
    // the last model, and no error is shown for it (neither the banner nor the refusal line: a
    // frame drawn at a fixed rate, lesson_frames.cpp, lands on a plane the path crosses).
    const std::string shown_error = error_, shown_refusal = origin_message_;
    setDualizationOrigin(*t.from_origin + e * (to.model->frame.origin_in_file - *t.from_origin), nullptr);
    error_ = shown_error;
    origin_message_ = shown_refusal;
    // Each frame's views are fitted to its own model (a drag keeps one fit): the step's own
    // fit, restored at the end, is then where the frames were going, with no jump to it.
    radius_valid_ = false;
  }
  rotation_ = r;
  for (size_t v = 0; v < 2; ++v) {
    views_[v].zoom = std::exp(lerp(std::log(t.zoom[v]), std::log(to.zoom[v])));
    views_[v].target = t.target[v] + e * (to.target[v] - t.target[v]);
  }
  if (t.from_roll >= 0 && planMatchesModel()) {
    const int n = std::max(1, plan_options_.rolls);
    const double d = std::remainder(double(to.step.roll - t.from_roll), double(n));  // the shorter way round
    const int k = int(std::lround(t.from_roll + e * d));
    setStep({to.step.pair, to.step.point, ((k % n) + n) % n});
  }
}

}  // namespace dg::viewer
