// The dualization origin in the viewer (§3.2): setting it from the panel, a script or the handle
// in the real view, re-dualizing the model without rebuilding it (core/dualization_origin.h),
// on a worker for large models (viewer/origin_job.h), and the handle's drawing and drag.
#include "viewer/viewer.h"

#include "render/gl.h"  // before GLFW: the GL loader's header must come first

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include "core/dualization_origin.h"

namespace dg::viewer {

namespace {

// The line of a refusal without the file's name in front (the panel names the file already).
std::string withoutSource(const std::string& message, const std::string& source) {
  const std::string prefix = source + ": ";
  return message.rfind(prefix, 0) == 0 ? message.substr(prefix.size()) : message;
}

std::vector<double> gripperKey(const GripperParams& g) {
  std::vector<double> k;
  for (const GripperLength& l : gripperLengths()) k.push_back(g.*l.member);
  return k;
}

}  // namespace

std::optional<Vec3> Viewer::inPlane(std::optional<Vec3> origin_in_file) const {
  // The 2-D mode keeps the origin in the polygon's plane, the file's z = 0 (core/polygon.h).
  if (origin_in_file && settings_.display.plane) origin_in_file->z() = 0;
  return origin_in_file;
}

bool Viewer::setDualizationOrigin(std::optional<Vec3> origin_in_file, std::string* why) {
  origin_in_file = inPlane(origin_in_file);
  if (!model_ || !origin_base_) {
    if (why) *why = "no model is open";
    return false;
  }
  origin_job_.cancel();  // a drag's pending update would land after this one
  origin_serial_ += 1;
  OriginRequest r{origin_base_, origin_in_file, settings_.unit, gripper_, std::nullopt, origin_serial_};
  OriginOutcome out = computeOrigin(r);
  const bool ok = out.model != nullptr;
  if (!ok && why) *why = withoutSource(out.error, origin_base_->source);
  applyOrigin(std::move(out));
  return ok;
}

void Viewer::requestOrigin(std::optional<Vec3> origin_in_file) {
  origin_in_file = inPlane(origin_in_file);
  if (!model_ || !origin_base_) return;
  origin_serial_ += 1;
  OriginRequest r{origin_base_, origin_in_file, settings_.unit, gripper_, std::nullopt, origin_serial_};
  if (model_->faces.size() < kOriginSyncFaces) {
    applyOrigin(computeOrigin(r));
    return;
  }
  // Large models: the worker builds the dual scene too; the frame only swaps and uploads. The
  // FPO counts (about as much work again) wait until the drag rests (pairCounts).
  r.scenes = settings_.display;
  r.counts = false;
  origin_job_.submit(std::move(r));
}

void Viewer::pollOrigin() {
  if (std::optional<CountsOutcome> c = origin_job_.takeCounts()) {
    // Counts for a model since replaced (by a later step, a load) are dropped.
    if (c->request.generation == model_gen_ && gripperKey(c->request.gripper) == gripperKey(gripper_)) {
      pair_counts_ = c->counts;
      pair_counts_gen_ = model_gen_;
      pair_counts_gripper_ = gripperKey(c->request.gripper);
    }
  }
  // While the handle is dragged, the frame waits for the step in work, at most as long as the
  // last step took and never over 100 ms: each frame then shows the dual of the handle's last
  // position instead of every other frame (the worker's step and a frame take about as long).
  const auto wait = std::chrono::milliseconds(origin_drag_ ? std::clamp(std::lround(origin_last_ms_), 0L, 100L) : 0L);
  if (std::optional<OriginOutcome> out = wait.count() > 0 ? origin_job_.takeWithin(wait) : origin_job_.take()) {
    // Outcomes for an older model (a load or a rebuild came in between) are dropped.
    if (out->request.base == origin_base_ && out->request.serial > origin_applied_serial_) applyOrigin(std::move(*out));
  }
  // The drag is over: the real view's axes and table follow the origin (one full rebuild).
  if (real_kept_ && !origin_drag_ && !origin_job_.busy() && !scenes_dirty_) scenes_dirty_ = true, dual_only_ = false;
}

void Viewer::applyOrigin(OriginOutcome out) {
  origin_applied_serial_ = out.request.serial;
  origin_last_ms_ = out.ms;
  ++origin_updates_;
  if (bench_) bench_->origin_ms += out.ms, bench_->origin_scene_ms += out.scene_ms, bench_->origin_counts_ms += out.counts_ms;
  if (!out.model) {
    // The previous origin stays; the line says why, in the file's unit.
    origin_message_ = withoutSource(out.error, origin_base_ ? origin_base_->source : "");
    return;
  }
  origin_message_.clear();
  // The model frame moves with the origin (its axes stay): the real view's camera moves with
  // it, so the part stays where it is on screen and only the origin marker moves.
  const Vec3 shift = model_->frame.toModel(out.model->frame.origin_in_file);
  model_options_.origin_in_file = out.request.origin_in_file;
  model_ = std::move(out.model);
  ++model_gen_;
  if (out.counts) {
    pair_counts_ = out.counts;
    pair_counts_gen_ = model_gen_;
    pair_counts_gripper_ = gripperKey(out.request.gripper);
  }  // else the last counts stay shown, marked as updating, until the latest origin's land
  // The plan was made with the old signs (FPO_d, (7.1.10)): it is dropped, as for a new model;
  // faces, vertices and edges keep their ids, so hover and selection stay.
  const bool had_plan = plan_.has_value();  // the real scene may show its overlay
  dropPlanAndTables();
  scenes_dirty_ = pose_dirty_ = true;
  if (out.dual_scene && out.request.scenes == settings_.display && origin_drag_ && !had_plan && views_[0].gpu) {
    // A drag on a large model: the real view stays as it is, in its own frame (real_offset_).
    real_kept_ = true;
    real_offset_ += shift;
    dual_only_ = true;
    prebuilt_dual_ = std::move(out.dual_scene);
    prebuilt_dual_model_ = model_;
    prebuilt_dual_toggles_ = *out.request.scenes;
  } else {
    views_[0].target -= shift;
    if (out.dual_scene && out.request.scenes == settings_.display) {
      prebuilt_dual_ = std::move(out.dual_scene);
      prebuilt_dual_model_ = model_;
      prebuilt_dual_toggles_ = *out.request.scenes;
    }
  }
}

bool Viewer::pairCountsFresh() const {
  return model_ && pair_counts_ && pair_counts_gen_ == model_gen_ && pair_counts_gripper_ == gripperKey(gripper_);
}

const PairSetCounts* Viewer::pairCounts(bool now) {
  if (!model_) return nullptr;
  if (pairCountsFresh()) return &*pair_counts_;
  const std::vector<double> g = gripperKey(gripper_);
  // A drag on a large model: the last counts stay (the panel marks them as updating) instead
  // of stalling the frame or the drag's next step; the worker counts the shown model once no
  // origin step waits for it.
  if (!now && pair_counts_ && pair_counts_gripper_ == g && model_->faces.size() >= kOriginSyncFaces) {
    if (!origin_job_.originBusy() && counts_asked_gen_ != model_gen_) {
      origin_job_.submitCounts({model_, gripper_, model_gen_});
      counts_asked_gen_ = model_gen_;
    }
    return &*pair_counts_;
  }
  // Only when the model, its origin or the gripper changed: suitablePairs is O(faces) but not free.
  pair_counts_ = countPairSets(*model_, gripper_);
  pair_counts_gen_ = model_gen_;
  pair_counts_gripper_ = g;
  return &*pair_counts_;
}

// ---- the handle in the real view

std::optional<std::array<double, 2>> Viewer::originOnScreen() const {
  if (!model_) return std::nullopt;
  const auto& r = views_[0].rect;
  const render::Camera c = camera(0);
  // The model frame's origin, in the real scene's frame (real_offset_, 0 unless kept over a drag).
  const Eigen::Vector4f o(float(real_offset_.x()), float(real_offset_.y()), float(real_offset_.z()), 1.0f);
  const Eigen::Vector4f clip = c.projection(double(r[2]) / std::max(r[3], 1.0f)) * c.view() * o;
  if (clip.w() <= 0) return std::nullopt;  // behind the eye
  const double x = r[0] + 0.5 * (clip.x() / clip.w() + 1) * r[2], y = r[1] + 0.5 * (1 - clip.y() / clip.w()) * r[3];
  if (x < r[0] || x > r[0] + r[2] || y < r[1] || y > r[1] + r[3]) return std::nullopt;
  return std::array<double, 2>{x, y};
}

bool Viewer::nearOriginHandle(double x, double y) const {
  const auto p = originOnScreen();
  return p && std::hypot(x - (*p)[0], y - (*p)[1]) <= kHandleRadius * ui_scale_ + 3;
}

void Viewer::prepareOriginDrag() {
  if (origin_prepared_ || !origin_base_ || origin_base_->faces.size() < kOriginSyncFaces) return;
  origin_job_.prepare(origin_base_);
  origin_prepared_ = true;
}

void Viewer::startOriginDrag(double x, double y) {
  origin_prepared_ = false;  // asked again: a typed origin in between drops what was asked
  prepareOriginDrag();
  const render::Camera c = camera(0);
  const auto& r = views_[0].rect;
  const Eigen::Matrix4f V = c.view();
  OriginDrag d;
  d.press = {x, y};
  d.start_file = model_->frame.origin_in_file;
  d.right = model_->frame.directionToFile(V.block<1, 3>(0, 0).transpose().cast<double>());
  d.up = model_->frame.directionToFile(V.block<1, 3>(1, 0).transpose().cast<double>());
  // Length of a pixel at the origin's depth (the origin is the model frame's 0).
  const Eigen::Vector4f o(float(real_offset_.x()), float(real_offset_.y()), float(real_offset_.z()), 1.0f);
  const double depth = c.orthographic ? c.distance : std::max(1e-9, double(-(V * o).z()));
  d.per_px = 2 * depth * std::tan(0.5 * c.fov_y_deg * std::numbers::pi / 180.0) / std::max(r[3], 1.0f);
  origin_drag_ = d;
}

Vec3 Viewer::originDragTarget(double x, double y, bool axis) const {
  const OriginDrag& d = *origin_drag_;
  Vec3 move = d.per_px * ((x - d.press[0]) * d.right - (y - d.press[1]) * d.up);
  if (axis) {
    // Shift: only the file axis the move follows most.
    int k = 0;
    move.cwiseAbs().maxCoeff(&k);
    const double along = move[k];
    move.setZero();
    move[k] = along;
  }
  return d.start_file + move;
}

void Viewer::dragOrigin(double x, double y, bool axis) {
  if (!origin_drag_ || !model_) return;
  const Vec3 target = originDragTarget(x, y, axis);
  if (target == origin_drag_->last) return;
  origin_drag_->last = target;
  requestOrigin(target);
}

void Viewer::drawOriginHandle() {
  if (!model_) return;
  const auto p = originOnScreen();
  if (!p) return;
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const ImVec2 c{float((*p)[0]), float((*p)[1])};
  const float rad = kHandleRadius * ui_scale_;
  const bool active = origin_drag_.has_value();
  double mx = -1e9, my = -1e9;  // headless: no cursor
  if (window_) glfwGetCursorPos(window_, &mx, &my);
  const bool hot = active || (!ImGui::GetIO().WantCaptureMouse && nearOriginHandle(mx, my));
  const ImU32 ring = active ? IM_COL32(230, 120, 0, 255) : hot ? IM_COL32(240, 150, 30, 255) : IM_COL32(40, 40, 40, 220);
  dl->AddCircle(c, rad, IM_COL32(255, 255, 255, 200), 24, 4.0f * ui_scale_);
  dl->AddCircle(c, rad, ring, 24, 2.0f * ui_scale_);
  dl->AddLine(ImVec2(c.x - rad - 4, c.y), ImVec2(c.x - rad + 3, c.y), ring, 2.0f);
  dl->AddLine(ImVec2(c.x + rad - 3, c.y), ImVec2(c.x + rad + 4, c.y), ring, 2.0f);
  dl->AddLine(ImVec2(c.x, c.y - rad - 4), ImVec2(c.x, c.y - rad + 3), ring, 2.0f);
  dl->AddLine(ImVec2(c.x, c.y + rad - 3), ImVec2(c.x, c.y + rad + 4), ring, 2.0f);
  if (hot) prepareOriginDrag();  // the copies a drag needs, made while the cursor is on the handle
  if (hot && !active) ImGui::SetTooltip("dualization origin: drag to move it (Shift: along one axis)");
}

}  // namespace dg::viewer
