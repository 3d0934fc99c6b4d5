// The viewer's script commands (viewer/script.h), run one per frame in the real window.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "render/gl.h"  // before GLFW: the GL loader's header must come first

#include <GLFW/glfw3.h>

#include "viewer/viewer.h"
#include "core/error.h"
#include "core/feature_names.h"

namespace dg::viewer {

namespace fs = std::filesystem;

void Viewer::scriptStep() {
  auto finish = [&](const ScriptCommand* c, int line, bool expect_fail, const std::string& failure) {
    const bool failed = !failure.empty();
    if (failed == expect_fail) {
      if (failed) std::fprintf(stderr, "script line %d: failed as expected: %s\n", line, failure.c_str());
      return;
    }
    if (failed) std::fprintf(stderr, "script line %d: %s\n", line, failure.c_str());
    else std::fprintf(stderr, "script line %d: '%s' succeeded but was expected to fail\n", line, c ? c->text.c_str() : "");
    exit_code_ = 1;
    quit_ = true;
  };
  if (!script_failure_.empty()) {
    finish(nullptr, script_pos_ > 0 ? script_[script_pos_ - 1].line : 0, false, script_failure_);
    script_failure_.clear();
    if (quit_) return;
  }
  if (wait_load_) {
    pollLoad();
    if (loader_.pending()) return;  // frames go on being drawn meanwhile
    wait_load_ = false;
    const std::string failure = !last_load_.have ? "no file was opened" : last_load_.error;
    if (load_report_ && last_load_.have)
      std::printf("load %s status=%s seconds=%.3f frames=%lld faces=%zu\n", fs::path(last_load_.path).filename().c_str(),
                  last_load_.error.empty() ? "ok" : "error", last_load_.seconds, last_load_.frames,
                  model_ ? model_->faces.size() : size_t(0));
    std::fflush(stdout);
    load_report_ = false;
    if (load_may_fail_) load_may_fail_ = false;
    else finish(nullptr, load_line_, load_expect_fail_, failure);
    if (quit_) return;
  }
  if (wait_planner_) {
    if (job_.running()) return;
    pollPlanner();
    wait_planner_ = false;
    finish(nullptr, planner_line_, planner_expect_fail_, plan_error_.empty() ? "" : "planner: " + plan_error_);
    if (quit_) return;
  }
  if (wait_origin_) {
    if (origin_job_.busy() || scenes_dirty_ || view_dirty_ || dual_dirty_) return;  // shown: swapped, rebuilt, rendered
    wait_origin_ = false;
  }
  if (wait_frames_ > 0) {
    --wait_frames_;
    return;
  }
  if (!screenshot_path_.empty()) return;  // the pending screenshot is taken first
  if (lessonBusy()) return;                // a lesson step runs or its transition plays
  if (script_pos_ >= script_.size()) {
    quit_ = true;
    return;
  }
  const ScriptCommand& c = script_[script_pos_++];
  std::string failure;
  try {
    runCommand(c);
  } catch (const std::exception& e) {
    failure = e.what();
    if (failure.empty()) failure = "failed";
  }
  if (wait_load_) {
    load_line_ = c.line;
    load_expect_fail_ = c.expect_fail;
    if (failure.empty()) return;
    wait_load_ = false;
  }
  if (wait_planner_) {
    planner_line_ = c.line;
    planner_expect_fail_ = c.expect_fail;
    if (failure.empty()) return;
    wait_planner_ = false;
  }
  finish(&c, c.line, c.expect_fail, failure);
}

void Viewer::runCommand(const ScriptCommand& c) {
  const std::string where = "line " + std::to_string(c.line);
  auto needPlan = [&] {
    if (!planMatchesModel()) throw Error(where, "'" + c.verb + "' needs a planner result (run-planner first)");
  };
  const std::string& v = c.verb;
  if (v == "open") {
    openFile(c.args[0]);
    wait_load_ = true;  // the line passes or fails when the load is done
  } else if (v == "open-async") {
    openFile(c.args[0]);  // the script goes on while it loads
  } else if (v == "wait-load") {
    wait_load_ = true;
    load_report_ = true;
  } else if (v == "cancel-load") {
    if (!loader_.pending()) throw Error(where, "no load is in flight");
    cancelLoad();
  } else if (v == "expect-loading") {
    if (!loader_.pending()) throw Error(where, "no load is in flight (it may have finished already)");
  } else if (v == "pair") {
    needPlan();
    const int k = scriptInt(c, 0);
    if (k < 0 || k >= int(plan_->pairs.size()))
      throw Error(where, "pair " + std::to_string(k) + " out of range (" + std::to_string(plan_->pairs.size()) + " pairs)");
    setStep({k, 0, 0});
  } else if (v == "next-pair" || v == "prev-pair") {
    needPlan();
    if (plan_->pairs.empty()) throw Error(where, "the plan has no pairs");
    setStep(stepPair(*plan_, step_, v == "next-pair" ? 1 : -1, pair_filter_));
  } else if (v == "point") {
    needPlan();
    const int k = scriptInt(c, 0);
    const int n = step_.pair >= 0 ? int(plan_->pairs[size_t(step_.pair)].points.size()) : 0;
    if (k < 0 || k >= n) throw Error(where, "point " + std::to_string(k) + " out of range (" + std::to_string(n) + " points)");
    setStep({step_.pair, k, step_.roll});
  } else if (v == "next-point") {
    needPlan();
    setStep(stepPoint(*plan_, step_, 1));
  } else if (v == "roll") {
    needPlan();
    const double deg = scriptNumber(c, 0);
    const int n = std::max(1, plan_options_.rolls);
    // The nearest roll index of the plan's sweep (roll k is 360·k/n degrees).
    const int k = int(std::lround(std::remainder(deg, 360.0) / (360.0 / n)));
    setStep({step_.pair, step_.point, ((k % n) + n) % n});
  } else if (v == "next-roll") {
    needPlan();
    setStep(stepRoll(plan_options_, step_, 1));
  } else if (v == "hover") {
    if (c.args[0] == "none") {
      forced_hover_.reset();
      return;
    }
    if (c.args.size() != 2) throw Error(where, "hover face|vertex|edge K, or hover none");
    if (!model_) throw Error(where, "no model is open");
    const std::string& kind = c.args[0];
    const int k = scriptFeature(c, kind, 1, *model_);
    Link l;
    const int n = kind == "face" ? int(model_->faces.size()) : kind == "vertex" ? int(model_->vertices.size())
                                                                                 : kind == "edge" ? int(model_->edges.size()) : -1;
    if (n < 0) throw Error(where, "hover: expected face, vertex, edge or none, got '" + kind + "'");
    if (k < 0 || k >= n) throw Error(where, kind + " " + std::to_string(k) + " out of range (" + std::to_string(n) + ")");
    (kind == "face" ? l.face : kind == "vertex" ? l.vertex : l.edge) = k;
    forced_hover_ = l;
  } else if (v == "toggle") {
    bool* b = findToggle(settings_.display, c.args[0]);
    if (!b) {
      std::string names;
      for (const auto& n : toggleNames()) names += " " + n;
      throw Error(where, "unknown display toggle '" + c.args[0] + "' (known:" + names + ")");
    }
    if (c.args.size() == 2 && c.args[1] != "on" && c.args[1] != "off") throw Error(where, "toggle NAME [on|off]");
    *b = c.args.size() == 2 ? c.args[1] == "on" : !*b;
    scenes_dirty_ = true;
    radius_valid_ = false;
  } else if (v == "run-planner") {
    startPlanner();
    wait_planner_ = true;
  } else if (v == "start-planner") {
    startPlanner();  // the script goes on while it runs (bench-frames during planning)
  } else if (v == "wait-planner") {
    wait_planner_ = true;
  } else if (v == "bench-frames") {
    const int n = scriptInt(c, 0);
    if (n < 1 || n > 100000) throw Error(where, "bench-frames N MODE with 1 <= N <= 100000");
    const std::string& mode = c.args[1];
    if (mode != "orbit" && mode != "hover" && mode != "pick" && mode != "ui" && mode != "origin")
      throw Error(where, "bench-frames: MODE is orbit, hover, pick, ui or origin, got '" + mode + "'");
    if ((mode == "hover" || mode == "pick" || mode == "origin") && !model_) throw Error(where, "bench-frames " + mode + " needs a model");
    if (c.args.size() > 2 && c.args[2] != "profile") throw Error(where, "bench-frames N MODE [profile], got '" + c.args[2] + "'");
    Bench b;
    b.mode = mode;
    b.profile = c.args.size() > 2;
    b.frames = n;
    b.line = c.line;
    b.renders_at_start = renders_;
    b.picks_at_start = picks_;
    b.pick_ms_at_start = pick_ms_;
    b.planner_at_start = job_.running();
    b.origin_updates_at_start = origin_updates_;
    bench_ = std::move(b);
  } else if (v == "msaa") {
    const std::string& a = c.args[0];
    if (a != "auto" && a != "1" && a != "2" && a != "4" && a != "8") throw Error(where, "msaa auto|1|2|4|8, got '" + a + "'");
    settings_.msaa = a == "auto" ? 0 : std::stoi(a);
  } else if (v == "cancel-planner") {
    job_.cancel();
  } else if (v == "wait-frames") {
    const int n = scriptInt(c, 0);
    if (n < 0 || n > 100000) throw Error(where, "wait-frames N with 0 <= N <= 100000");
    wait_frames_ = n;
  } else if (v == "screenshot") {
    takeScreenshot(c.args[0]);
  } else if (v == "screenshot-ids") {
    takeScreenshot(c.args[0] + ".png");
    ids_path_ = c.args[0];
  } else if (v == "camera") {
    setView(scriptNumber(c, 0), scriptNumber(c, 1));
  } else if (v == "orbit") {
    // A left drag of DX, DY pixels starting at the real view's centre.
    const auto& r = views_[0].rect;
    const double cx = r[0] + 0.5 * r[2], cy = r[1] + 0.5 * r[3];
    orbitDrag(0, cx, cy, cx + scriptNumber(c, 0), cy + scriptNumber(c, 1));
  } else if (v == "rotation-mode" || v == "expect-rotation-mode") {
    const std::optional<render::RotationMode> m = parseRotationMode(c.args[0]);
    if (!m) throw Error(where, "'" + v + "': expected turntable or arcball, got '" + c.args[0] + "'");
    if (v == "rotation-mode") setRotationMode(*m);
    else if (*m != settings_.rotation_mode)
      throw Error(where, std::string("the rotation mode is ") + rotationModeName(settings_.rotation_mode));
  } else if (v == "filter") {
    PairFilter f = pair_filter_;
    const std::string& what = c.args[0];
    const bool one = c.args.size() == 1;
    if (what == "none" && one) f = {};
    else if (what == "valid" && one) f.valid_only = true;
    else if (what == "set" && !one) {
      const std::string& n = c.args[1];
      if (n == "ch") f.set = PairSet::ch;
      else if (n == "d") f.set = PairSet::d;
      else if (n == "s") f.set = PairSet::s;
      else throw Error(where, "filter set: expected ch, d or s, got '" + n + "'");
    } else if (what == "face" && !one) {
      if (!model_) throw Error(where, "no model is open");
      f.face = scriptFeature(c, "face", 1, *model_);
      if (f.face < 0 || f.face >= int(model_->faces.size()))
        throw Error(where, "face " + std::to_string(f.face) + " out of range (" + std::to_string(model_->faces.size()) + ")");
    } else {
      throw Error(where, "filter valid | filter set ch|d|s | filter face F | filter none");
    }
    setPairFilter(f);
  } else if (v == "tap") {
    if (!tapKey(c.args[0])) throw Error(where, "tap: expected right, left, up, down, n, [, ], pagedown, pageup, shift+right or shift+left, got '" + c.args[0] + "'");
  } else if (v == "origin") {
    std::optional<Vec3> o;
    if (c.args.size() == 3) o = Vec3(scriptNumber(c, 0), scriptNumber(c, 1), scriptNumber(c, 2));
    else if (c.args.size() != 1 || c.args[0] != "centroid") throw Error(where, "origin X Y Z (file units) or origin centroid");
    std::string why;
    if (!setDualizationOrigin(o, &why)) throw Error(where, "origin refused: " + why);
  } else if (v == "zoom") {
    const int view = c.args[0] == "real" ? 0 : c.args[0] == "dual" ? 1 : -1;
    const double f = scriptNumber(c, 1);
    if (view < 0 || !(f >= 0.05 && f <= 500)) throw Error(where, "zoom real|dual FACTOR with 0.05 <= FACTOR <= 500");
    views_[size_t(view)].zoom = f;
  } else if (v == "presenter") {
    if (c.args[0] != "on" && c.args[0] != "off") throw Error(where, "presenter on|off");
    setPresenter(c.args[0] == "on");
    wait_frames_ = 3;  // the window becomes full screen over the next frames
  } else if (v == "palette") {
    const auto pal = parsePalette(c.args[0]);
    if (!pal) throw Error(where, "palette standard|high-contrast, got '" + c.args[0] + "'");
    setScheme(*pal);
  } else if (v == "lesson") {
    openLesson(readLesson(c.args[0]));
  } else if (v == "lesson-next" || v == "lesson-prev" || v == "lesson-step") {
    if (!lesson_) throw Error(where, "no lesson is open");
    const int n = int(lesson_->steps.size());
    const int k = v == "lesson-step" ? scriptInt(c, 0) - 1 : lesson_step_ + (v == "lesson-next" ? 1 : -1);
    if (k < 0 || k >= n) throw Error(where, "lesson step " + std::to_string(k + 1) + " out of range (1 to " + std::to_string(n) + ")");
    lessonGo(k);
  } else if (v == "expect-lesson-step") {
    if (!lesson_) throw Error(where, "no lesson is open");
    if (lesson_step_ + 1 != scriptInt(c, 0)) throw Error(where, "the lesson is at step " + std::to_string(lesson_step_ + 1));
  } else if (v == "close-lesson") {
    if (!lesson_) throw Error(where, "no lesson is open");
    closeLesson();
  } else if (v == "print-lesson") {
    if (!lesson_) throw Error(where, "no lesson is open");
    int ww = 0, wh = 0;
    glfwGetWindowSize(window_, &ww, &wh);
    const auto& b = caption_box_;
    const auto& t = caption_text_;
    std::printf("lesson step=%d/%zu window=%d,%d caption_box=%.1f,%.1f,%.1f,%.1f caption_text=%.1f,%.1f,%.1f,%.1f\n", lesson_step_ + 1,
                lesson_->steps.size(), ww, wh, b[0], b[1], b[2], b[3], t[0], t[1], t[2], t[3]);
    std::fflush(stdout);
  } else if (v == "print-step") {
    needPlan();
    const int fi = step_.pair >= 0 ? plan_->pairs[size_t(step_.pair)].fi : -1;
    const int fj = step_.pair >= 0 ? plan_->pairs[size_t(step_.pair)].fj : -1;
    if (pose_dirty_) updatePose();
    // The pose's first failing reason (core/validity.h names), from the roll sweep of its point.
    const bool swept = step_.roll >= 0 && step_.roll < int(sweep_.size());
    const std::string verdict = report_.valid ? "valid" : swept ? reasonName(sweep_[size_t(step_.roll)].reason) : "none";
    std::printf("step pair=%d fi=%d fj=%d point=%d roll=%d verdict=%s\n", step_.pair, fi, fj, step_.point, step_.roll, verdict.c_str());
    std::fflush(stdout);
  } else if (v == "fit") {
    fit();
  } else if (v == "expect-error") {
    if (error_.find(c.args[0]) == std::string::npos)
      throw Error(where, "expected the shown error to contain '" + c.args[0] + "', shown: '" + error_ + "'");
  } else if (v == "expect-title") {
    if (title_.find(c.args[0]) == std::string::npos)
      throw Error(where, "expected the window title to contain '" + c.args[0] + "', it is '" + title_ + "'");
  } else if (v == "expect-no-error") {
    if (!error_.empty()) throw Error(where, "an error is shown: " + error_);
  } else if (v == "expect-faces") {
    const int n = scriptInt(c, 0);
    const int have = model_ ? int(model_->faces.size()) : -1;
    if (have != n) throw Error(where, "expected a model with " + std::to_string(n) + " faces, have " + std::to_string(have));
  } else if (v == "expect-valid") {
    needPlan();
    if (pose_dirty_) updatePose();
    if (!report_.valid) throw Error(where, "the current pose is not valid");
  } else if (v == "drag-origin") {
    // A left drag of the origin's handle, in one step, as the mouse would make it.
    if (!model_) throw Error(where, "no model is open");
    bool axis = false, hold = false;
    for (size_t k = 2; k < c.args.size(); ++k) {
      if (c.args[k] == "axis") axis = true;
      else if (c.args[k] == "hold") hold = true;
      else throw Error(where, "drag-origin DX DY [axis] [hold]");
    }
    if (!origin_drag_) {
      const auto at = originOnScreen();
      if (!at) throw Error(where, "the origin is not in the real view");
      startOriginDrag((*at)[0], (*at)[1]);
    }
    const auto press = origin_drag_->press;
    dragOrigin(press[0] + scriptNumber(c, 0), press[1] + scriptNumber(c, 1), axis);
    if (!hold) origin_drag_.reset();
    if (!origin_message_.empty()) throw Error(where, "origin refused: " + origin_message_);
  } else if (v == "mode") {
    if (c.args[0] != "2d" && c.args[0] != "3d") throw Error(where, "mode 2d|3d, got '" + c.args[0] + "'");
    std::string why;
    if (!setPlaneMode(c.args[0] == "2d", &why)) throw Error(where, why);
  } else if (v == "hover-at") {
    // The cursor put at window coordinates: the next frames pick under it as under the mouse.
    if (c.args[0] == "none") {
      bench_cursor_.reset();
      return;
    }
    if (c.args.size() != 2) throw Error(where, "hover-at X Y, or hover-at none");
    bench_cursor_ = std::array<double, 2>{scriptNumber(c, 0), scriptNumber(c, 1)};
    wake_frames_ = std::max(wake_frames_, 3);
  } else if (v == "print-hover") {
    const Link& l = shown_;
    const char* kind = l.face >= 0 ? "face" : l.vertex >= 0 ? "vertex" : l.edge >= 0 ? "edge" : "none";
    const int id = l.face >= 0 ? l.face : l.vertex >= 0 ? l.vertex : l.edge;
    std::string name;
    if (model_ && l.face >= 0) name = model_->faces[size_t(l.face)].name;
    else if (model_ && l.vertex >= 0) name = vertexLabel(*model_, l.vertex);
    else if (model_ && l.edge >= 0) name = edgeLabel(*model_, l.edge);
    std::printf("hover kind=%s id=%d name=%s\n", kind, id, name.c_str());
    std::fflush(stdout);
  } else if (v == "wait-origin") {
    wait_origin_ = true;
  } else if (v == "expect-sign") {
    if (!model_) throw Error(where, "no model is open");
    const int f = scriptFeature(c, "face", 0, *model_);
    if (f < 0 || f >= int(model_->faces.size())) throw Error(where, "face " + c.args[0] + " out of range");
    if (c.args[1] != "+" && c.args[1] != "-") throw Error(where, "expect-sign FACE +|-");
    const int want = c.args[1] == "+" ? 1 : -1, have = model_->faces[size_t(f)].sign;
    if (have != want)
      throw Error(where, "face " + model_->faces[size_t(f)].name + " has sign " + (have > 0 ? "+" : "-") + ", expected " + c.args[1]);
  } else if (v == "print-origin") {
    if (!model_) throw Error(where, "no model is open");
    const Vec3 o = model_->frame.origin_in_file;
    int plus = 0;
    for (const Face& f : model_->faces) plus += f.sign > 0;
    const PairSetCounts* n = pairCounts(true);
    std::printf("origin x=%.9g y=%.9g z=%.9g shift=%.9g plus=%d minus=%d ch=%lld d=%lld s=%lld\n", o.x(), o.y(), o.z(),
                model_->frame.origin_shift, plus, int(model_->faces.size()) - plus, n->ch, n->d, n->s);
    std::fflush(stdout);
  } else if (v == "print-layout") {
    std::printf("layout window %d %d\n", settings_.width, settings_.height);  // the window's size as of this frame
    if (verdictShown())
      std::printf("layout card %.1f %.1f %.1f %.1f\n", card_rect_[0], card_rect_[1], card_rect_[2], card_rect_[3]);
    for (size_t k = 0; k < frame_.panels.size(); ++k) {
      const render::ViewPanel& p = frame_.panels[k];
      if (!p.shown) continue;
      const double s = fb_scale_;  // the panel's box is in the frame's pixels
      std::printf("layout legend %zu %.1f %.1f %.1f %.1f\n", k, p.box.x0 / s, p.box.y0 / s, p.box.x1 / s, p.box.y1 / s);
    }
    std::fflush(stdout);
  } else if (v == "quit") {
    quit_ = true;
  } else {
    throw Error(where, "unknown command '" + v + "'");
  }
}

}  // namespace dg::viewer
