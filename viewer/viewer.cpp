// The viewer's window, model/planner state changes, input, cameras and frame loop. The panels
// are in panels.cpp, the script commands in script_run.cpp.
#include "viewer/viewer.h"

#include "render/gl.h"  // before GLFW: the GL loader's header must come first

#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <numbers>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "core/error.h"
#include "core/output_file.h"
#include "core/polygon.h"
#include "render/ids.h"
#include "render/image.h"
#include "render/model_scene.h"
#include "render/palette.h"
#include "render/snapshot.h"

namespace dg::viewer {

namespace fs = std::filesystem;

namespace {

// The files ending in `ext` in the first assets folder (DUALGRASP_ASSETS, beside the source
// tree or installed, ./assets) whose `sub` folder has any, sorted.
std::vector<std::string> bundledFiles(const std::string& sub, const std::string& ext) {
  std::vector<fs::path> dirs;
  if (const char* e = std::getenv("DUALGRASP_ASSETS"); e && *e) dirs.emplace_back(e);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    dirs.push_back(exe.parent_path() / ".." / ".." / "assets");       // build/bin → source
    dirs.push_back(exe.parent_path() / ".." / "share" / "dualgrasp" / "assets");
  }
  dirs.emplace_back("assets");
  for (const fs::path& d : dirs) {
    if (!fs::is_directory(d / sub, ec)) continue;
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(d / sub, ec))
      if (e.is_regular_file() && e.path().extension() == ext) out.push_back(fs::weakly_canonical(e.path(), ec).string());
    std::sort(out.begin(), out.end());
    if (!out.empty()) return out;
  }
  return {};
}

}  // namespace

std::vector<std::string> bundledModels() {
  std::vector<std::string> all = bundledFiles("", ".obj");
  for (std::string& p : bundledFiles("", ".poly")) all.push_back(std::move(p));  // the 2-D polygons (core/polygon.h)
  return all;
}
std::vector<std::string> bundledLessons() { return bundledFiles("lessons", ".lesson"); }

namespace {

Viewer* self(GLFWwindow* w) { return static_cast<Viewer*>(glfwGetWindowUserPointer(w)); }

void writeIds(const std::string& path, const render::IdImage& ids) {
  // "DGID", width, height (int32 little endian), then one uint32 per pixel, top row first.
  std::string bytes = "DGID";
  const std::int32_t wh[2] = {ids.width, ids.height};
  bytes.append(reinterpret_cast<const char*>(wh), sizeof wh);
  bytes.append(reinterpret_cast<const char*>(ids.ids.data()), ids.ids.size() * 4);
  writeFilesTogether({OutputFile{path, std::move(bytes), {}}});  // regular files only, whole or not at all
}

}  // namespace

// ---- construction ---------------------------------------------------------------------------

Viewer::Viewer(const ViewerOptions& o) : options_(o) {
  settings_path_ = o.no_settings ? "" : (o.settings_file.empty() ? settingsPath() : o.settings_file);
  std::vector<std::string> refused;  // settings the file holds out of range (ui_scale)
  settings_ = loadSettings(settings_path_, &refused);
  for (const std::string& r : refused) std::fprintf(stderr, "dualgrasp view: %s\n", r.c_str());
  if (o.ui_scale > 0) settings_.ui_scale = std::clamp(o.ui_scale, kMinUiScale, kMaxUiScale);  // app/ refuses the rest
  if (!o.palette.empty())
    if (const auto pal = parsePalette(o.palette)) settings_.palette = *pal;
  if (!o.gripper.empty()) settings_.gripper = o.gripper;
  if (!o.unit.empty()) settings_.unit = o.unit;
  if (o.width > 0) settings_.width = o.width;
  if (o.height > 0) settings_.height = o.height;
  if (!o.script.empty()) script_ = readScript(o.script);
  std::optional<Lesson> lesson;  // parsed before the window opens: a bad file fails at once
  if (!o.lesson.empty()) lesson = readLesson(o.lesson);

  render::ContextOptions co;
  co.backends = {"glfw"};
  co.width = settings_.width;
  co.height = settings_.height;
  co.title = title_;
  headless_ = o.headless;
  if (headless_) {
    // No window and no input (lesson_frames.cpp): frames of a fixed size on a headless context.
    co.backends = o.headless_backends;
    co.visible = false;
    headless_w_ = o.headless_width, headless_h_ = o.headless_height;
    script_.clear();
  }
  context_ = render::createContext(co);
  window_ = static_cast<GLFWwindow*>(context_->window());
  if (headless_) window_ = nullptr;
  else if (!window_) throw Error("view", "the window backend gave no window");
  if (window_) installCallbacks();
  renderer_ = std::make_unique<render::Renderer>();
  if (const GLubyte* r = glGetString(GL_RENDERER)) gl_renderer_ = reinterpret_cast<const char*>(r);
  software_gl_ = softwareRenderer(gl_renderer_);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the layout is fixed; our own settings file persists the rest
  io.LogFilename = nullptr;
  float xs = 1, ys = 1;
  if (window_) glfwGetWindowContentScale(window_, &xs, &ys);
  // Headless, the frame's height stands for the content scale: a frame is laid out as at
  // 1920×1080 (presenter mode's design size), scaled to its height.
  if (headless_) xs = ys = float(headless_h_) / 1080.0f;
  ui_scale_ = std::clamp(std::max(xs, ys), headless_ ? 0.25f : 1.0f, 4.0f) * settings_.ui_scale;
  const char* font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  if (fs::exists(font)) {
    io.Fonts->AddFontFromFileTTF(font, 15.0f * ui_scale_);
    font_large_ = io.Fonts->AddFontFromFileTTF(font, 36.0f * ui_scale_);  // presenter mode
  } else {
    io.FontGlobalScale = ui_scale_;
  }
  setScheme(settings_.palette);
  if ((window_ && !ImGui_ImplGlfw_InitForOpenGL(window_, true)) || !ImGui_ImplOpenGL3_Init("#version 330 core"))
    throw Error("view", "the ImGui GLFW/OpenGL3 backends failed to start");
  imgui_ready_ = true;

  resolveGripperChoice();
  planner_options_.rolls = settings_.rolls;
  planner_options_.points_per_pair = settings_.points_per_pair;
  planner_options_.validity.pad_fraction = settings_.pad_fraction;
  rotation_ = render::withMode(render::Rotation{}, settings_.rotation_mode);
  if (!o.file.empty()) {
    openFile(o.file);
    // A script starts once the FILE given beside it is in (as when it loaded synchronously); a
    // failure to load it only shows, as without a script.
    wait_load_ = !script_.empty();
    load_may_fail_ = true;
    load_line_ = 0;
  }
  if (lesson) openLesson(std::move(*lesson));
  if (!refused.empty()) error_ = refused.front();
  if (o.presenter) setPresenter(true);
}

void Viewer::installCallbacks() {
  glfwSetWindowUserPointer(window_, this);
  glfwSwapInterval(script_.empty() ? 1 : 0);
  // Installed before ImGui's, which chains to them. Every event counts: the loop sleeps in
  // glfwWaitEventsTimeout and draws only after one (or while something animates).
  glfwSetScrollCallback(window_, [](GLFWwindow* w, double, double dy) {
    self(w)->onEvent();
    self(w)->onScroll(dy);
  });
  glfwSetDropCallback(window_, [](GLFWwindow* w, int n, const char** paths) {
    self(w)->onEvent();
    if (n > 0) self(w)->onDrop(paths[0]);
  });
  glfwSetCursorPosCallback(window_, [](GLFWwindow* w, double, double) { self(w)->onEvent(); });
  glfwSetMouseButtonCallback(window_, [](GLFWwindow* w, int, int, int) { self(w)->onEvent(); });
  glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int mods) {
    self(w)->onEvent();
    self(w)->onKey(key, action, mods);
  });
  glfwSetCharCallback(window_, [](GLFWwindow* w, unsigned) { self(w)->onEvent(); });
  glfwSetWindowFocusCallback(window_, [](GLFWwindow* w, int) { self(w)->onEvent(); });
  glfwSetCursorEnterCallback(window_, [](GLFWwindow* w, int) { self(w)->onEvent(); });
  glfwSetWindowSizeCallback(window_, [](GLFWwindow* w, int, int) { self(w)->onEvent(); });
  glfwSetFramebufferSizeCallback(window_, [](GLFWwindow* w, int, int) { self(w)->onEvent(); });
  glfwSetWindowRefreshCallback(window_, [](GLFWwindow* w) { self(w)->onEvent(); });
}

Viewer::~Viewer() {
  job_.cancel();
  if (imgui_ready_) {
    ImGui_ImplOpenGL3_Shutdown();
    if (window_) ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
  for (int v = 0; v < 2; ++v) views_[v].gpu.reset(), views_[v].lit_gpu.reset();
  pick_renderer_.reset();
  renderer_.reset();
}

// ---- model, gripper, planner ----------------------------------------------------------------

void Viewer::openFile(const std::string& path, int body) {
  ModelLoader::Request r;
  r.path = path;
  r.load.weld = model_options_.tolerances.weld;
  r.load.degenerate_area = model_options_.tolerances.degenerate_area;
  r.load.body = body;
  r.model.tolerances = model_options_.tolerances;
  r.model.body = body;
  r.scenes = settings_.display;
  r.scenes->plane = isPolygonFile(path);  // a polygon opens in the 2-D mode
  loader_.start(std::move(r));
  load_frames_at_start_ = frames_;
  message_ = "loading " + fs::path(path).filename().string() + " ...";
}

void Viewer::pollLoad() {
  std::optional<ModelLoader::Outcome> out = loader_.take();
  if (!out) return;
  last_load_ = {true, out->request.path, out->error, out->seconds, frames_ - load_frames_at_start_};
  const std::string name = fs::path(out->request.path).filename().string();
  if (!out->model) {
    // The previous model stays loaded and drawn.
    error_ = out->error;
    message_ = "could not open " + name;
    return;
  }
  // The swap, on the UI thread: setModel drops the old model's plan (a planner still running on
  // it is cancelled and its outcome ignored) and marks the scenes for upload.
  path_ = out->request.path;
  mesh_ = std::move(out->mesh);
  model_options_ = out->request.model;
  // The field is for the next file: the loaded one is named (file name only) under it, and a
  // folder of this machine never shows in a shared screenshot.
  open_buffer_.clear();
  prebuilt_ = std::move(out->scenes);
  prebuilt_model_ = out->model;
  prebuilt_toggles_ = out->request.scenes.value_or(DisplayToggles{});
  const std::string precision = precisionWarning(*out->model);
  settings_.display.plane = isPolygonFile(path_);  // a polygon in 2-D, anything else in 3-D
  setModel(std::move(out->model));
  addRecent(settings_, path_);
  error_.clear();
  char b[64];
  std::snprintf(b, sizeof b, " in %.1f s", out->seconds);
  message_ = "opened " + name + b;
  // The file name first, so a taskbar or a screenshot of several windows tells them apart.
  title_ = name + " - DualGrasp viewer";
  if (window_) glfwSetWindowTitle(window_, title_.c_str());
  if (!precision.empty()) message_ += "; note: " + precision;
}

void Viewer::cancelLoad() {
  if (!loader_.pending()) return;
  const std::string path = loader_.pendingPath();
  loader_.cancel();
  last_load_ = {true, path, path + ": load cancelled", 0, frames_ - load_frames_at_start_};
  message_ = "cancelled loading " + fs::path(path).filename().string();
}

bool Viewer::rebuildModel(const ModelOptions& mo, std::string* why) {
  if (!mesh_) return false;
  try {
    auto m = std::make_shared<const DualModel>(buildDualModel(*mesh_, mo));
    model_options_ = mo;
    const bool keep_camera = true;
    const std::array<double, 2> zoom{views_[0].zoom, views_[1].zoom};
    setModel(std::move(m));
    if (keep_camera) views_[0].zoom = zoom[0], views_[1].zoom = zoom[1];
    error_.clear();
    return true;
  } catch (const std::exception& e) {
    error_ = e.what();
    if (why) *why = error_;
    return false;
  }
}

void Viewer::dropPlanAndTables() {
  if (job_.running()) job_.cancel();  // its outcome is for the old model and is dropped
  plan_.reset();
  checker_.reset();
  plan_model_.reset();
  step_ = {-1, 0, 0};
  report_ = {};
  sweep_.clear();
  sweep_key_ = {-2, -2};
  playing_ = false;
  face_order_ = vertex_order_ = {};  // keyed by the model's address, which a later one may reuse
  signs_model_ = nullptr;
}

void Viewer::setModel(std::shared_ptr<const DualModel> m) {
  model_ = std::move(m);
  ++model_gen_;
  origin_base_ = model_;  // origin moves start from the model as built
  origin_prepared_ = false;
  origin_job_.cancel();
  origin_drag_.reset();
  origin_message_.clear();
  pair_counts_.reset();
  dropPlanAndTables();
  plan_error_.clear();
  view_hover_ = table_hover_ = selected_ = {};
  forced_hover_.reset();
  for (View& v : views_) v.target = Vec3::Zero(), v.zoom = 1;
  real_kept_ = dual_only_ = false;  // a real scene kept over a drag was the old model's
  real_offset_ = Vec3::Zero();
  radius_valid_ = false;
  scenes_dirty_ = pose_dirty_ = true;
  resolveGripperChoice();
}

void Viewer::resolveGripperChoice() {
  try {
    gripper_note_.clear();
    const double diagonal = model_ ? model_->diagonal : 1.0;
    gripper_ = options_.resolve_gripper
                   ? options_.resolve_gripper(settings_.gripper, settings_.unit, diagonal, &gripper_note_)
                   : defaultGripper(diagonal);
  } catch (const std::exception& e) {
    error_ = e.what();
    gripper_ = defaultGripper(model_ ? model_->diagonal : 1.0);
  }
  plan_stale_ = plan_.has_value();
}

void Viewer::startPlanner() {
  if (!model_) throw Error("run-planner", "no model is open");
  planner_options_.rolls = std::max(1, settings_.rolls);
  planner_options_.points_per_pair = std::max(1, settings_.points_per_pair);
  planner_options_.validity.pad_fraction = settings_.pad_fraction;
  plan_error_.clear();
  job_.start(model_, gripper_, planner_options_);
  message_ = "planning " + fs::path(path_).filename().string() + " ...";
}

void Viewer::pollPlanner() {
  std::optional<PlannerJob::Outcome> out = job_.take();
  if (!out) return;
  if (out->model != model_) return;  // a run for a model since replaced
  plan_seconds_ = out->seconds;
  if (!out->result) {
    plan_error_ = out->error;
    error_ = "planner: " + out->error;
    return;
  }
  plan_ = std::move(out->result);
  plan_model_ = out->model;
  plan_gripper_ = out->gripper;
  plan_options_ = out->options;
  checker_ = std::make_unique<PoseChecker>(*plan_model_, plan_gripper_, plan_options_.validity);
  plan_stale_ = false;
  StepState s{0, 0, 0};
  if (!plan_->grasps.empty()) s = {plan_->grasps[0].pair, plan_->grasps[0].point, plan_->grasps[0].roll_index};
  sweep_key_ = {-2, -2};
  if (pair_filter_.face >= int(plan_model_->faces.size())) pair_filter_.face = -1;  // another model's face
  if (pair_filter_.any())
    if (auto v = nextValidPose(*plan_, plan_options_, {-1, 0, 0}, pair_filter_)) s = *v;
  setStep(admittedStep(*plan_, s, pair_filter_));
  char b[160];
  std::snprintf(b, sizeof b, "planner %s in %.2f s: %lld suitable pairs, %lld valid grasps", plan_->cancelled ? "cancelled" : "done",
                plan_seconds_, plan_->counts.suitable_pairs, plan_->counts.valid);
  message_ = b;
}

bool Viewer::planMatchesModel() const { return plan_ && plan_model_ && plan_model_ == model_ && checker_; }

void Viewer::setStep(const StepState& s) {
  if (!planMatchesModel()) return;
  step_ = clampStep(*plan_, plan_options_, s);
  pose_dirty_ = true;
}

void Viewer::setPairFilter(const PairFilter& f) {
  pair_filter_ = f;
  std::snprintf(filter_face_text_, sizeof filter_face_text_, "%s",
                f.face >= 0 && model_ && f.face < int(model_->faces.size()) ? faceLabel(*model_, f.face).c_str() : "");
  if (planMatchesModel()) setStep(admittedStep(*plan_, step_, pair_filter_));
}

void Viewer::updatePose() {
  pose_dirty_ = false;
  scenes_dirty_ = true;
  if (!planMatchesModel() || step_.pair < 0) {
    report_ = {};
    sweep_.clear();
    sweep_intervals_.clear();
    return;
  }
  report_ = evaluatePose(*model_, *plan_, *checker_, plan_options_, step_);
  if (sweep_key_ != std::array<int, 2>{step_.pair, step_.point}) {
    sweep_ = rollSweep(*model_, *plan_, *checker_, plan_options_, step_);
    sweep_key_ = {step_.pair, step_.point};
    // The roll ring's outer arcs: the sweep's valid runs with their ends bisected to 0.01°.
    std::vector<bool> ok;
    for (const PoseVerdict& v : sweep_) ok.push_back(v.valid);
    const PairResult& p = plan_->pairs[size_t(step_.pair)];
    sweep_intervals_.clear();
    if (step_.point >= 0 && step_.point < int(p.points.size()))
      sweep_intervals_ = rollIntervals(*checker_, *model_, p.fi, p.fj, p.points[size_t(step_.point)], ok);
  }
}

void Viewer::rebuildDualScene() {
  scenes_dirty_ = dual_only_ = false;
  const DisplayToggles& t = settings_.display;
  // The worker's scene is swapped in: the shown one's storage goes back to it (origin_job.h).
  if (prebuilt_dual_ && prebuilt_dual_model_ == model_ && prebuilt_dual_toggles_ == t) std::swap(views_[1].scene, *prebuilt_dual_);
  else render::buildDualScene(views_[1].scene, *model_, {}, dualSceneOptions(t));
  prebuilt_dual_.reset();
  prebuilt_dual_model_.reset();
  if (!t.legend) views_[1].scene.legend.clear(), views_[1].scene.notes.clear();
  render::palette::applyScheme(views_[1].scene, settings_.palette);
  // A drag's next origin has the same counts: its buffers are written over in place.
  if (!views_[1].gpu || !views_[1].gpu->replace(views_[1].scene)) views_[1].gpu = std::make_unique<render::GpuScene>(views_[1].scene);
  views_[1].legend_size = views_[1].scene.legend.size();
  ++scene_gen_;
  labels_need_ids_ = false;
  for (const View& v : views_)
    for (const render::Label& l : v.scene.labels) labels_need_ids_ |= l.anchor != 0;
  // The dual highlight follows the dual points; the real one (faces, edges) stays where it is.
  views_[1].lit_scene = render::Scene{};
  views_[1].lit_gpu.reset();
  if (!lit_links_.empty() && !(lit_links_.front() == Link{-2, -2, -2})) {
    render::DualSceneOptions dop;  // as applyHighlight builds it
    dop.dual_edges = t.dual_edges;
    dop.compress = t.compress;
    render::HighlightScenes h = highlightScenes(*model_, base_overlay_, lit_links_, dop);
    views_[1].lit_scene = std::move(h.dual);
    render::palette::applyScheme(views_[1].lit_scene, settings_.palette);
    views_[1].lit_gpu = std::make_unique<render::GpuScene>(views_[1].lit_scene);
    if (h.any && t.legend)
      views_[1].scene.legend.push_back({render::palette::inScheme(render::palette::kHighlight, settings_.palette), "highlighted",
                                        render::LegendEntry::Shape::Dot});
  }
  dual_dirty_ = true;
}

void Viewer::rebuildScenes() {
  if (dual_only_ && real_kept_ && model_ && views_[0].gpu && !planMatchesModel()) return rebuildDualScene();
  scenes_dirty_ = dual_only_ = false;
  // The 2-D mode shows a polygon's model only (a restored state may pair it with another).
  if (settings_.display.plane && (!model_ || !isPolygonFile(model_->source))) settings_.display.plane = false;
  // A real scene kept over an origin drag is replaced: the camera goes back to the model frame.
  views_[0].target -= real_offset_;
  real_offset_ = Vec3::Zero();
  real_kept_ = false;
  if (!model_) {
    views_[0].scene = views_[1].scene = render::Scene{};
  } else {
    // The highlight is left out: applyHighlight draws it on top, so a hover never rebuilds this.
    render::Overlay ov;
    if (planMatchesModel()) ov = poseOverlay(*model_, *plan_, plan_gripper_, step_, report_,
                                             {settings_.display.gripper, settings_.display.gripper_models});
    base_overlay_ = ov;
    const DisplayToggles& t = settings_.display;
    const render::DualSceneOptions dop = dualSceneOptions(t);
    if (prebuilt_ && prebuilt_model_ == model_ && prebuilt_toggles_ == t && !planMatchesModel()) {
      // Built by the loader's thread for this model and these toggles, without a plan overlay.
      views_[0].scene = std::move((*prebuilt_)[0]);
      views_[1].scene = std::move((*prebuilt_)[1]);
    } else {
      views_[0].scene = render::buildRealScene(*model_, ov, realSceneOptions(t));
      if (prebuilt_dual_ && prebuilt_dual_model_ == model_ && prebuilt_dual_toggles_ == t && !planMatchesModel())
        views_[1].scene = std::move(*prebuilt_dual_);  // the origin worker's, for this model
      else
        views_[1].scene = render::buildDualScene(*model_, ov, dop);
    }
    // The dual test behind each failed criterion (§5.5.1 palm/finger plane, §5.5.2 table): the
    // position vector of the plane's dual point, whose crossing of an object vertex's dual
    // plane (Q·P' − 1 > 0) is the failure.
    if (planMatchesModel() && report_.have) {
      const double r0 = t.compress ? render::dualCompressRadius(*model_, dop) : 0;
      const render::Color red{0.85f, 0.1f, 0.1f, 1};
      auto vector = [&](const Vec3& dual, const std::string& text) {
        if (!std::isfinite(dual.norm()) || dual.norm() == 0) return;
        const Vec3 p = render::compressDual(dual, r0);
        render::addLine(views_[1].scene.xray_lines, Vec3::Zero(), p, red, 3.0f, render::makeId(render::IdKind::Axis, 4));
        render::addPoint(views_[1].scene.xray_points, p, red, 6.0f, render::makeId(render::IdKind::Axis, 4));
        render::Label l;
        l.position = p;
        l.text = text;
        l.color = red;
        l.offset_x = 8;
        views_[1].scene.labels.push_back(l);
      };
      const CriterionResult& c3 = report_.criteria[2];
      if (!c3.passed && c3.has_offense && c3.offense.part != GripperPart::none) {
        const GripperGeometry geo = gripperGeometry(plan_gripper_, report_.pose.width);
        const Mat3 R = gripperRotation(report_.pose);
        const int part = int(c3.offense.part);
        const auto planes = boxPlanes(geo.parts[size_t(part)], R, report_.pose.center, model_->diagonal);
        // Palm: its fingertip-side face (+z); finger i: its slot-side face (+x); finger j: −x.
        const int face = part == 0 ? 5 : part == 1 ? 1 : 0;
        if (planes[size_t(face)].dual_valid)
          vector(planes[size_t(face)].dual, std::string(gripperPartName(c3.offense.part)) + " plane");
      }
      const CriterionResult& c4 = report_.criteria[3];
      if (!c4.passed && c4.has_offense) vector(model_->table_dual, "table T'");
    }
    if (!t.legend)
      for (View& v : views_) v.scene.legend.clear(), v.scene.notes.clear();
    for (View& v : views_) render::palette::applyScheme(v.scene, settings_.palette);
  }
  prebuilt_.reset();
  prebuilt_model_.reset();
  prebuilt_dual_.reset();
  prebuilt_dual_model_.reset();
  if (!radius_valid_) {
    for (View& v : views_) v.radius = v.scene.radius;
    radius_valid_ = true;
  }
  for (int v = 0; v < 2; ++v) {
    views_[size_t(v)].gpu = std::make_unique<render::GpuScene>(views_[v].scene);
    views_[v].legend_size = views_[v].scene.legend.size();
  }
  face_runs_ = faceRuns(views_[0].scene);
  ++scene_gen_;
  labels_need_ids_ = false;
  for (const View& v : views_)
    for (const render::Label& l : v.scene.labels) labels_need_ids_ |= l.anchor != 0;
  applyLegendStrips();  // the new legend's strip, before this frame renders
  // The new buffers hold the base colours: the highlight is applied again from scratch.
  lit_faces_.clear();
  lit_links_ = {Link{-2, -2, -2}};
  view_dirty_ = true;
  dual_dirty_ = false;
}

void Viewer::recolourFaces(const std::vector<int>& faces, bool lit) {
  if (!views_[0].gpu || faces.empty()) return;
  const render::Color c = render::palette::inScheme(render::palette::kHighlightFace, settings_.palette);
  std::vector<render::TriangleVertex> buf;
  for (int f : faces) {
    const auto [b, e] = runsOf(face_runs_, f);
    for (size_t k = b; k < e; ++k) {
      const FaceRun& r = face_runs_[k];
      buf.assign(views_[0].scene.opaque.begin() + r.first, views_[0].scene.opaque.begin() + r.first + r.count);
      if (lit)
        for (auto& v : buf) std::copy(c.begin(), c.end(), v.color);
      views_[0].gpu->updateOpaque(size_t(r.first), buf);
    }
  }
}

void Viewer::applyHighlight(const std::vector<Link>& links) {
  if (links == lit_links_) return;
  lit_links_ = links;
  view_dirty_ = true;
  recolourFaces(lit_faces_, false);
  lit_faces_.clear();
  for (int v = 0; v < 2; ++v) {
    views_[v].lit_scene = render::Scene{};
    views_[v].lit_gpu.reset();
    views_[v].scene.legend.resize(std::min(views_[v].scene.legend.size(), views_[v].legend_size));
  }
  if (!model_ || links.empty()) return;
  const DisplayToggles& t = settings_.display;
  render::DualSceneOptions dop;
  dop.dual_edges = t.dual_edges;
  dop.compress = t.compress;
  dop.plane = t.plane;
  render::HighlightScenes h = highlightScenes(*model_, base_overlay_, links, dop);
  lit_faces_ = highlightedFaces(base_overlay_, links);
  recolourFaces(lit_faces_, true);
  views_[0].lit_scene = std::move(h.real);
  views_[1].lit_scene = std::move(h.dual);
  if (real_offset_ != Vec3::Zero()) render::translateScene(views_[0].lit_scene, real_offset_);  // the kept real scene's frame
  for (int v = 0; v < 2; ++v) {
    render::palette::applyScheme(views_[v].lit_scene, settings_.palette);
    views_[v].lit_gpu = std::make_unique<render::GpuScene>(views_[v].lit_scene);
    if (h.any && t.legend)
      views_[v].scene.legend.push_back({render::palette::inScheme(render::palette::kHighlight, settings_.palette), "highlighted",
                                  v == 0 ? render::LegendEntry::Shape::Swatch : render::LegendEntry::Shape::Dot});
  }
}

// ---- presenter mode and palette -------------------------------------------------------------

void Viewer::setPresenter(bool on) {
  if (on == presenter_) return;
  presenter_ = on;
  // Full screen on the primary monitor at its own video mode; back to the window as it was.
  GLFWmonitor* monitor = window_ ? glfwGetPrimaryMonitor() : nullptr;
  const GLFWvidmode* mode = monitor ? glfwGetVideoMode(monitor) : nullptr;
  if (!window_) {
    // Headless: the frame's size stays (lesson_frames.cpp).
  } else if (on) {
    glfwGetWindowPos(window_, &windowed_[0], &windowed_[1]);
    glfwGetWindowSize(window_, &windowed_[2], &windowed_[3]);
    if (mode) glfwSetWindowMonitor(window_, monitor, 0, 0, mode->width, mode->height, mode->refreshRate);
  } else if (windowed_[2] > 0) {
    glfwSetWindowMonitor(window_, nullptr, windowed_[0], windowed_[1], windowed_[2], windowed_[3], 0);
  }
  message_ = on ? "presenter mode (F5 or Esc leaves it)" : "";
  view_dirty_ = true;
  wake_frames_ = 3;
}

void Viewer::setScheme(render::palette::Scheme scheme) {
  settings_.palette = scheme;
  scenes_dirty_ = true;
  // The panels follow: black type on white for the high-contrast palette.
  ImGuiStyle st;
  ImGui::StyleColorsLight(&st);
  st.WindowRounding = 0;
  st.FrameRounding = 2;
  st.ScaleAllSizes(ui_scale_);
  if (scheme == render::palette::Scheme::high_contrast) {
    st.Colors[ImGuiCol_Text] = ImVec4(0, 0, 0, 1);
    st.Colors[ImGuiCol_WindowBg] = st.Colors[ImGuiCol_PopupBg] = st.Colors[ImGuiCol_ChildBg] = ImVec4(1, 1, 1, 1);
    st.Colors[ImGuiCol_Border] = ImVec4(0, 0, 0, 1);
    st.WindowBorderSize = st.FrameBorderSize = 1.5f * ui_scale_;
  }
  ImGui::GetStyle() = st;
}

// ---- cameras --------------------------------------------------------------------------------

render::Camera Viewer::camera(int v) const {
  const auto& r = views_[size_t(v)].rect;
  const double aspect = double(std::max(r[2], 1.0f)) / std::max(r[3], 1.0f);
  const double radius = views_[size_t(v)].radius > 0 ? views_[size_t(v)].radius : 1;
  // The 2-D mode looks along the plane's normal in parallel projection, rotation locked
  // (render::usePlaneView: the same view as `snapshot` of a polygon).
  render::SnapshotOptions plane;
  if (settings_.display.plane) render::usePlaneView(plane);
  render::Camera c = render::fitCamera(settings_.display.plane ? plane.rotation : rotation_, radius, aspect,
                                       views_[size_t(v)].zoom, 30, settings_.display.plane);
  c.target = views_[size_t(v)].target;
  const double t = c.target.norm();
  c.near_plane = std::max(c.distance - 3 * radius - t, c.distance * 1e-3);
  c.far_plane = c.distance + 3 * radius + t;
  return c;
}

void Viewer::fit() {
  for (View& v : views_) v.zoom = 1, v.target = Vec3::Zero();
}

void Viewer::setView(double azimuth_deg, double elevation_deg) {
  render::Rotation r;
  r.azimuth_deg = azimuth_deg;
  r.elevation_deg = std::clamp(elevation_deg, -89.0, 89.0);
  rotation_ = render::withMode(r, settings_.rotation_mode);
}

bool Viewer::setPlaneMode(bool plane, std::string* why) {
  if (plane && (!model_ || !isPolygonFile(model_->source))) {
    if (why) *why = "the 2-D mode needs a polygon file (.poly, docs/VIEWER.md)";
    return false;
  }
  if (settings_.display.plane == plane) return true;
  settings_.display.plane = plane;
  // The origin goes back into the plane (a 3-D drag may have left it).
  if (plane && model_options_.origin_in_file && model_options_.origin_in_file->z() != 0)
    setDualizationOrigin(model_options_.origin_in_file, nullptr);
  for (View& v : views_) v.zoom = 1, v.target = Vec3::Zero();
  radius_valid_ = false;
  scenes_dirty_ = view_dirty_ = true;
  message_ = plane ? "2-D mode: the polygon and its dual in the plane" : "3-D mode: the polygon's prism";
  return true;
}

void Viewer::setRotationMode(render::RotationMode mode) {
  settings_.rotation_mode = mode;
  rotation_ = render::withMode(rotation_, mode);
  message_ = std::string("rotation: ") + rotationModeName(mode);
}

void Viewer::orbitDrag(int v, double x0, double y0, double x1, double y1) {
  if (v < 0 || v > 1) return;
  const auto& r = views_[size_t(v)].rect;
  rotation_ = render::orbit(rotation_, x0 - r[0], y0 - r[1], x1 - r[0], y1 - r[1], r[2], r[3]);
}

// ---- layout and input -----------------------------------------------------------------------

void Viewer::layout(int ww, int wh) {
  // Presenter mode: no sidebar, no menu bar, the views fill the screen above the lesson bar.
  panel_w_ = presenter_ ? 0.0f : std::clamp(settings_.panel_width * ui_scale_, 200.0f, std::max(200.0f, 0.45f * float(ww)));
  const float x0 = panel_w_, w = std::max(float(ww) - x0, 2.0f);
  // Under the views: the verdict card while there is a current pose (not in presenter mode, which
  // shows the verdict in large type over the real view), then the lesson bar; their heights are
  // the ones their rows took last frame.
  const float dock = (verdictShown() && !presenter_ ? card_h_ : 0.0f) + (lesson_ ? lesson_bar_h_ : 0.0f);
  const float top = presenter_ ? 0.0f : menu_h_, h = std::max(float(wh) - top - dock, 2.0f);
  split_x_ = x0 + std::clamp(settings_.split, 0.1f, 0.9f) * w;
  views_[0].area = {x0, top, std::max(split_x_ - x0 - 2, 1.0f), h};
  views_[1].area = {split_x_ + 2, top, std::max(x0 + w - split_x_ - 2, 1.0f), h};
  applyLegendStrips();
}

void Viewer::applyLegendStrips() {
  const render::FrameOptions fo = frameOptions();
  for (View& v : views_) {
    v.rect = v.area;
    v.strip = 0;
    if (fo.legend != render::LegendMode::Margin) continue;
    // Only what the panel holds: title, legend (as built, plus the highlight's entry), notes.
    render::Scene panel;
    panel.title = v.scene.title;
    panel.legend.assign(v.scene.legend.begin(), v.scene.legend.begin() + std::ptrdiff_t(std::min(v.legend_size, v.scene.legend.size())));
    panel.legend.push_back({render::palette::kHighlight, "highlighted", render::LegendEntry::Shape::Swatch});
    panel.notes = v.scene.notes;
    const render::Viewport area{0, 0, std::max(1, int(std::lround(v.area[2] * fb_scale_))),
                                std::max(1, int(std::lround(v.area[3] * fb_scale_)))};
    const render::Viewport g = render::geometryViewport(panel, area, fo);
    v.strip = float(area.width - g.width) / float(fb_scale_);
    v.rect[2] = std::max(1.0f, v.area[2] - v.strip);
  }
}

render::FrameOptions Viewer::frameOptions() const {
  render::FrameOptions fo;
  fo.width = fb_w_;
  fo.height = fb_h_;
  fo.samples = samples_;
  fo.text_scale = 1.6f * ui_scale_ * (presenter_ ? 1.35f : 1.0f);  // labels and legends
  fo.width_scale = ui_scale_;  // lines and dual points grow with the UI, not with the window
  fo.background = render::palette::inScheme(render::palette::kBackground, settings_.palette);
  fo.legend = settings_.display.legend_margin ? render::LegendMode::Margin : render::LegendMode::Corner;
  return fo;
}

int Viewer::viewAt(double x, double y) const {
  for (int v = 0; v < 2; ++v) {
    const auto& r = views_[size_t(v)].rect;
    if (x >= r[0] && x < r[0] + r[2] && y >= r[1] && y < r[1] + r[3]) return v;
  }
  return -1;
}

void Viewer::onScroll(double dy) {
  if (ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureMouse) return;
  double x, y;
  glfwGetCursorPos(window_, &x, &y);
  const int v = viewAt(x, y);
  if (v < 0 || dy == 0) return;
  // Zoom toward the point under the cursor on the target's plane: it stays under the cursor.
  const render::Camera c = camera(v);
  const auto& r = views_[size_t(v)].rect;
  const double k = std::pow(1.15, dy);
  const double tan_half = std::tan(0.5 * c.fov_y_deg * std::numbers::pi / 180.0);
  const double px = (2 * (x - r[0]) / r[2] - 1) * tan_half * (r[2] / r[3]);
  const double py = (1 - 2 * (y - r[1]) / r[3]) * tan_half;
  const Eigen::Matrix4f V = c.view();
  const Vec3 right = V.block<1, 3>(0, 0).transpose().cast<double>(), up = V.block<1, 3>(1, 0).transpose().cast<double>();
  const double new_zoom = std::clamp(views_[size_t(v)].zoom * k, 0.05, 500.0);
  const double kk = new_zoom / views_[size_t(v)].zoom;
  views_[size_t(v)].target += c.distance * (1 - 1 / kk) * (px * right + py * up);
  views_[size_t(v)].zoom = new_zoom;
}

void Viewer::onDrop(const std::string& path) { openFile(path); }

void Viewer::handleMouse() {
  ImGuiIO& io = ImGui::GetIO();
  double x, y;
  glfwGetCursorPos(window_, &x, &y);
  if (bench_cursor_) x = (*bench_cursor_)[0], y = (*bench_cursor_)[1];
  const double dx = x - last_x_, dy = y - last_y_;
  last_x_ = x, last_y_ = y;
  const bool left = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
  const bool right = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
  const bool middle = glfwGetMouseButton(window_, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS;
  const bool shift = glfwGetKey(window_, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS || glfwGetKey(window_, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
  const bool any = left || right || middle;
  const bool near_split = std::abs(x - split_x_) < 5 * ui_scale_ && y > menu_h_ && x > panel_w_;

  if (!any) {
    // A release without movement is a click: select what is under the cursor.
    if (drag_view_ >= 0 && drag_button_ == 0 && std::hypot(x - press_x_, y - press_y_) < 4) selected_ = view_hover_;
    // The mouse's drag of the origin's handle ends with its button (a script's or the bench's
    // drag holds no button and ends on its own).
    if (drag_view_ >= 0 && drag_button_ == 2) origin_drag_.reset();
    drag_view_ = drag_button_ = -1;
    dragging_split_ = false;
  } else if (drag_view_ < 0 && !dragging_split_ && !io.WantCaptureMouse) {
    press_x_ = x, press_y_ = y;
    if (near_split && left) {
      dragging_split_ = true;
    } else if (left && model_ && viewAt(x, y) == 0 && nearOriginHandle(x, y)) {
      drag_view_ = 0;
      drag_button_ = 2;  // the dualization origin's handle (Shift: along one axis)
      startOriginDrag(x, y);
    } else {
      drag_view_ = viewAt(x, y);
      // In the 2-D mode the rotation is locked: a left drag pans.
      drag_button_ = left && !shift && !settings_.display.plane ? 0 : 1;
    }
  }
  if (dragging_split_) {
    int ww, wh;
    glfwGetWindowSize(window_, &ww, &wh);
    settings_.split = std::clamp(float((x - panel_w_) / std::max(1.0f, float(ww) - panel_w_)), 0.1f, 0.9f);
  } else if (drag_view_ >= 0 && drag_button_ == 2) {
    dragOrigin(x, y, shift);  // also when only Shift changed
  } else if (drag_view_ >= 0 && (dx != 0 || dy != 0)) {
    if (drag_button_ == 0) {  // orbit (turntable or arcball), shared by both views
      orbitDrag(drag_view_, x - dx, y - dy, x, y);
    } else {  // pan this view
      const render::Camera c = camera(drag_view_);
      const auto& r = views_[size_t(drag_view_)].rect;
      const double per_px = 2 * c.distance * std::tan(0.5 * c.fov_y_deg * std::numbers::pi / 180.0) / r[3];
      const Eigen::Matrix4f V = c.view();
      const Vec3 rt = V.block<1, 3>(0, 0).transpose().cast<double>(), up = V.block<1, 3>(1, 0).transpose().cast<double>();
      views_[size_t(drag_view_)].target += per_px * (-dx * rt + dy * up);
    }
  }
  if (near_split || dragging_split_) ImGui::SetMouseCursor(ImGuiMouseCursor_ResizeEW);
  if (bench_ && (bench_->mode == "orbit" || bench_->mode == "origin")) return;  // stand for a drag: no picking meanwhile

  // Hover: the id under the cursor, looked up again only when the cursor, the camera or the
  // scenes changed. While a button is down (orbit, pan) the hover is kept, not picked.
  if (!model_ || io.WantCaptureMouse || viewAt(x, y) < 0 || dragging_split_) {
    view_hover_ = {};
    pick_key_.clear();
  } else if (!any) {
    std::vector<double> key = viewKey();
    key.insert(key.end(), {double(scene_gen_), std::floor(x * fb_scale_), std::floor(y * fb_scale_)});
    pick_pending_ = false;
    if (key != pick_key_) {
      // Where a redraw is slow (large models on a software rasterizer) a hover change costs a
      // redraw per cursor step: pick once the cursor rests instead of on every step.
      const double now = glfwGetTime();
      if (dx != 0 || dy != 0) cursor_moved_at_ = now;
      const bool rested = now - cursor_moved_at_ >= kPickRest || bench_cursor_;
      if (last_render_ms_ < kSlowRenderMs || rested) {
        view_hover_ = linkOf(*model_, pickId(x, y));
        pick_key_ = std::move(key);
      } else {
        pick_pending_ = true;  // the loop wakes to pick when the cursor has rested
      }
    }
  }
}

render::Viewport Viewer::viewport(int v) const {
  const auto& r = views_[size_t(v)].rect;
  render::Viewport vp{int(std::lround(r[0] * fb_scale_)), int(std::lround(r[1] * fb_scale_)),
                      int(std::lround(r[2] * fb_scale_)), int(std::lround(r[3] * fb_scale_))};
  vp.width = std::max(1, std::min(vp.width, fb_w_ - vp.x));
  vp.height = std::max(1, std::min(vp.height, fb_h_ - vp.y));
  return vp;
}

std::uint32_t Viewer::pickId(double x, double y) {
  const int v = viewAt(x, y);
  if (v < 0 || !views_[size_t(v)].gpu) return 0;
  const int px = int(x * fb_scale_), py = int(y * fb_scale_);
  // The last frame's ID pass when it shows the views as they are now (small models, whose
  // labels need it anyway).
  std::vector<double> now = viewKey();
  now.push_back(double(scene_gen_));
  // Ids from the colour pass show no translucent surface: a 0 there asks the ID pass.
  if (now == ids_key_) {
    const std::uint32_t id = frame_.ids.at(px, py);
    if (id != 0 || !ids_solid_only_) return id;
  }
  // Otherwise an ID pass of one pixel: the view under the cursor drawn into a 1×1 target with
  // its viewport shifted so that pixel lands at (0, 0) — same camera and projection, so the id
  // is the one the full ID pass would show there, at a fraction of the fill cost.
  if (!pick_renderer_) pick_renderer_ = std::make_unique<render::Renderer>();
  render::Viewport vp = viewport(v);
  vp.x -= px;
  vp.y -= py;
  const render::Camera cam = camera(v);
  std::vector<render::ViewDraw> draws = {{&views_[v].scene, views_[size_t(v)].gpu.get(), cam, vp}};
  if (views_[size_t(v)].lit_gpu) draws.push_back({&views_[v].lit_scene, views_[size_t(v)].lit_gpu.get(), cam, vp});
  render::FrameOptions fo;
  fo.width = fo.height = 1;
  fo.samples = 1;
  fo.width_scale = frameOptions().width_scale;  // the lines' and points' widths as drawn
  fo.id_pass = true;
  fo.read_color = false;
  ++picks_;
  const auto t0 = std::chrono::steady_clock::now();
  const render::Frame f = pick_renderer_->render(draws, fo);
  pick_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return f.ids.ids.empty() ? 0 : f.ids.ids[0];
}

void Viewer::onKey(int key, int action, int mods) {
  if (action == GLFW_PRESS || action == GLFW_REPEAT) key_presses_.push_back({key, action == GLFW_REPEAT, mods});
}

bool Viewer::tapKey(const std::string& name) {
  struct Tap {
    const char* name;
    int key, mods;
  };
  static const Tap keys[] = {{"right", GLFW_KEY_RIGHT, 0},      {"left", GLFW_KEY_LEFT, 0},
                             {"up", GLFW_KEY_UP, 0},            {"down", GLFW_KEY_DOWN, 0},
                             {"n", GLFW_KEY_N, 0},              {"[", GLFW_KEY_LEFT_BRACKET, 0},
                             {"]", GLFW_KEY_RIGHT_BRACKET, 0},  {"pagedown", GLFW_KEY_PAGE_DOWN, 0},
                             {"pageup", GLFW_KEY_PAGE_UP, 0},   {"shift+right", GLFW_KEY_RIGHT, GLFW_MOD_SHIFT},
                             {"shift+left", GLFW_KEY_LEFT, GLFW_MOD_SHIFT}};
  for (const Tap& t : keys)
    if (name == t.name) {
      // What GLFW does when a press and its release arrive in one poll: both through the
      // installed callback (ImGui's, which chains to ours) before the next frame.
      ImGui_ImplGlfw_KeyCallback(window_, t.key, glfwGetKeyScancode(t.key), GLFW_PRESS, t.mods);
      ImGui_ImplGlfw_KeyCallback(window_, t.key, glfwGetKeyScancode(t.key), GLFW_RELEASE, t.mods);
      return true;
    }
  return false;
}

void Viewer::handleKeys() {
  // Events, not key state: ImGui 1.86's IsKeyPressed reads io.KeysDown, which the GLFW backend
  // sets on press and clears on release, so a tap shorter than a frame (both events in one
  // poll) never showed as pressed. The queue keeps every press and auto-repeat in order.
  std::vector<KeyPress> presses;
  presses.swap(key_presses_);
  if (ImGui::GetIO().WantTextInput) return;  // typing into a field
  for (const KeyPress& p : presses) onKeyPress(p.key, p.repeat, p.mods);
}

void Viewer::onKeyPress(int key, bool repeat, int mods) {
  const bool have = planMatchesModel();
  // A lesson takes Page Down / Page Up (a presentation clicker) and → / ←; Shift+→ / Shift+←
  // step the pairs then, as → / ← do without a lesson (docs/LESSONS.md).
  if (lesson_) {
    const bool shift = mods & GLFW_MOD_SHIFT;
    if (key == GLFW_KEY_PAGE_DOWN || (key == GLFW_KEY_RIGHT && !shift)) return lessonGo(lesson_target_ + 1);
    if (key == GLFW_KEY_PAGE_UP || (key == GLFW_KEY_LEFT && !shift)) return lessonGo(lesson_target_ - 1);
  }
  // The step keys repeat while held; the others act once per press.
  switch (key) {
    case GLFW_KEY_RIGHT: if (have) setStep(stepPair(*plan_, step_, 1, pair_filter_)); return;
    case GLFW_KEY_LEFT: if (have) setStep(stepPair(*plan_, step_, -1, pair_filter_)); return;
    case GLFW_KEY_DOWN: if (have) setStep(stepPoint(*plan_, step_, 1)); return;
    case GLFW_KEY_UP: if (have) setStep(stepPoint(*plan_, step_, -1)); return;
    case GLFW_KEY_RIGHT_BRACKET: if (have) setStep(stepRoll(plan_options_, step_, 1)); return;
    case GLFW_KEY_LEFT_BRACKET: if (have) setStep(stepRoll(plan_options_, step_, -1)); return;
    case GLFW_KEY_N:
      if (have)
        if (auto s = nextValidPose(*plan_, plan_options_, step_, pair_filter_)) setStep(*s);
      return;
    default: break;
  }
  if (repeat) return;
  switch (key) {
    case GLFW_KEY_SPACE: playing_ = have && !playing_; break;
    case GLFW_KEY_F: fit(); break;
    case GLFW_KEY_S: {
      char name[64];
      const std::time_t t = std::time(nullptr);
      std::strftime(name, sizeof name, "dualgrasp-%Y%m%d-%H%M%S.png", std::localtime(&t));
      screenshot_path_ = name;
      screenshot_wait_ = 0;
      break;
    }
    case GLFW_KEY_O: focus_open_ = true; break;
    case GLFW_KEY_H: show_help_ = !show_help_; break;
    case GLFW_KEY_R:
      if (model_ && !job_.running()) startPlanner();
      break;
    case GLFW_KEY_B:
      setRotationMode(settings_.rotation_mode == render::RotationMode::arcball ? render::RotationMode::turntable
                                                                               : render::RotationMode::arcball);
      break;
    case GLFW_KEY_ESCAPE:
      if (show_help_) show_help_ = false;
      else if (loader_.pending()) cancelLoad();
      else if (job_.running()) job_.cancel();
      else if (!error_.empty()) error_.clear();
      else if (presenter_) setPresenter(false);
      else selected_ = {};
      break;
    case GLFW_KEY_F5: setPresenter(!presenter_); break;
    // Canonical views: 1 front (−z… looking along −z), 2 right side, 3 top, 4 back, 0 the default.
    // In arcball mode they set the same views (no roll).
    case GLFW_KEY_1: setView(0, 0); break;
    case GLFW_KEY_2: setView(90, 0); break;
    case GLFW_KEY_3: setView(0, 89); break;
    case GLFW_KEY_4: setView(180, 0); break;
    case GLFW_KEY_0: setView(render::Rotation{}.azimuth_deg, render::Rotation{}.elevation_deg); break;
    default: break;
  }
}

// ---- the frame ------------------------------------------------------------------------------

void Viewer::takeScreenshot(const std::string& path) {
  screenshot_path_ = path;
  screenshot_wait_ = 2;  // auto-sized panels settle over a couple of frames
}

std::vector<double> Viewer::viewKey() const {
  // Everything the views' pixels depend on besides their scenes.
  std::vector<double> k = {double(fb_w_), double(fb_h_), fb_scale_, double(samples_), ui_scale_};
  const Eigen::Matrix3d rot = rotation_.worldToEye();
  k.insert(k.end(), rot.data(), rot.data() + 9);
  for (int v = 0; v < 2; ++v) {
    k.insert(k.end(), {views_[size_t(v)].zoom, views_[size_t(v)].radius, views_[size_t(v)].target.x(), views_[size_t(v)].target.y(), views_[size_t(v)].target.z()});
    for (float x : views_[size_t(v)].rect) k.push_back(x);
  }
  return k;
}

void Viewer::renderFrame() {
  // Headless, every frame is read back with its panels (frame_.color: lesson_frames.cpp).
  const bool capture = headless_ || (!screenshot_path_.empty() && screenshot_wait_ == 0);
  if (screenshot_wait_ > 0) --screenshot_wait_;
  const auto frame_t0 = std::chrono::steady_clock::now();
  std::vector<double> key = viewKey();
  if (key != last_key_) view_dirty_ = true;
  // The views are rendered (ID pass included: picking and label visibility read it) only when
  // they changed; a frame that changes only the panels presents the last one under new panels.
  // When only the dual view changed (an origin drag), the real view keeps its pixels.
  const bool keep_real = !view_dirty_ && dual_dirty_ && !capture && !ui_in_resolved_;
  if (view_dirty_ || dual_dirty_ || capture || ui_in_resolved_) {
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<render::ViewDraw> draws;
    for (int v = 0; v < 2; ++v) {
      const render::Viewport vp = viewport(v);
      const render::Camera cam = camera(v);
      // The strip ends where the view's area does (framebuffer pixels, rounded as viewport()).
      const auto& a = views_[size_t(v)].area;
      const int strip = views_[size_t(v)].strip > 0
                            ? std::max(0, std::min(int(std::lround((a[0] + a[2]) * fb_scale_)), fb_w_) - (vp.x + vp.width))
                            : 0;
      const bool keep = keep_real && v == 0;
      draws.push_back({&views_[v].scene, views_[size_t(v)].gpu.get(), cam, vp, strip, keep});
      // The highlight after its view, same viewport and camera: equal depths pass (GL_LEQUAL).
      if (views_[size_t(v)].lit_gpu) draws.push_back({&views_[v].lit_scene, views_[size_t(v)].lit_gpu.get(), cam, vp, strip, keep});
    }
    render::FrameOptions fo = frameOptions();
    // The ID image where something reads it: anchored labels, screenshot-ids, and hover
    // picking (pickId reads it while the views stay as drawn). Labels, panels and most picks
    // need only the solid ids, which a single-sampled colour pass writes beside its colours
    // without drawing the views again: then the image costs only its read-back, and is made
    // every frame. Otherwise (MSAA) only for anchored labels, and picks render their own
    // pixel. screenshot-ids writes the full ID pass.
    fo.ids_from_color = !(capture && !ids_path_.empty());
    fo.id_pass = labels_need_ids_ || samples_ == 1 || (capture && !ids_path_.empty());
    fo.read_color = capture;
    fo.profile = bench_ && bench_->profile && bench_->done >= bench_->warmup;
    // Panels go into the frame only for a screenshot (they are part of it); otherwise they are
    // drawn on the window after the present, so the next panel-only frame can reuse the views.
    std::function<void()> ui;
    if (capture) ui = [] { ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData()); };
    render::Frame f = renderer_->render(draws, fo, ui);
    for (const auto& t : f.timings) bench_->addPass(t.pass, t.wall_ms);
    // The ID image keeps view 0 and view 1 as drawn; transforms of the highlight draws dropped.
    frame_.ids = std::move(f.ids);
    ids_solid_only_ = f.ids_solid_only;
    frame_.color = std::move(f.color);
    frame_.views.clear();
    frame_.panels.clear();
    for (size_t i = 0; i < draws.size(); ++i)
      if (draws[i].scene == &views_[0].scene || draws[i].scene == &views_[1].scene) {
        frame_.views.push_back(f.views[i]);
        if (i < f.panels.size()) frame_.panels.push_back(f.panels[i]);
      }
    view_dirty_ = dual_dirty_ = false;
    ui_in_resolved_ = capture;
    ids_key_.clear();
    if (fo.id_pass) {
      ids_key_ = key;
      ids_key_.push_back(double(scene_gen_));
    }
    last_key_ = std::move(key);
    ++renders_;
    // The views' own cost, for pick debouncing: a software rasterizer renders at the swap
    // otherwise (a GPU is not stalled for it; its submit time stays far below the limit).
    if (software_gl_) glFinish();
    last_render_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  if (headless_) return;  // no window to present to
  const bool profile = bench_ && bench_->profile && bench_->done >= bench_->warmup;
  auto lap = frame_t0;
  auto pass = [&](const char* what) {
    if (!profile) return;
    glFinish();
    const auto now = std::chrono::steady_clock::now();
    bench_->addPass(what, std::chrono::duration<double, std::milli>(now - lap).count());
    lap = now;
  };
  pass("views (all passes)");
  renderer_->present(fb_w_, fb_h_);
  pass("present (blit to the window)");
  if (!ui_in_resolved_) {
    glViewport(0, 0, fb_w_, fb_h_);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  }
  pass("panels drawn (ImGui)");
  if (bench_) glFinish();  // timed to the finished frame, not to the queued commands
  glfwSwapBuffers(window_);
  pass("swap");
  if (capture) {
    try {
      render::writePng(screenshot_path_, frame_.color);
      if (!ids_path_.empty()) writeIds(ids_path_, frame_.ids);
      message_ = "wrote " + screenshot_path_;
    } catch (const std::exception& e) {
      error_ = e.what();
      if (!script_.empty()) script_failure_ = e.what();
    }
    screenshot_path_.clear();
    ids_path_.clear();
    frame_.color = {};
  }
}

// ---- bench-frames ---------------------------------------------------------------------------

void Viewer::benchStep() {
  // One change of the bench's kind before the frame is drawn.
  Bench& b = *bench_;
  const int k = b.done;
  if (b.mode == "orbit") {
    // A drag of a few pixels across the real view's middle (turntable: 1.5 degrees azimuth).
    const auto& r = views_[0].rect;
    const double cx = r[0] + 0.5 * r[2], cy = r[1] + 0.5 * r[3];
    orbitDrag(0, cx, cy, cx - 3.75, cy);
  } else if (b.mode == "pick") {
    // The cursor sweeps the real view's middle row, left to right, over the timed frames.
    const auto& r = views_[0].rect;
    const double t = double(k) / double(std::max(1, b.frames + b.warmup - 1));
    bench_cursor_ = std::array<double, 2>{r[0] + r[2] * (0.1 + 0.8 * t), r[1] + 0.5 * r[3]};
  } else if (b.mode == "origin" && model_) {
    // The origin's handle dragged round a circle of 24 pixels, one step a frame: a drag of the
    // dualization origin in the screen plane (re-dualized on the worker for large models).
    if (!origin_drag_) {
      const auto at = originOnScreen();
      const auto& r = views_[0].rect;
      if (at) startOriginDrag((*at)[0], (*at)[1]);
      else startOriginDrag(r[0] + 0.5 * r[2], r[1] + 0.5 * r[3]);
    }
    const double a = 2 * std::numbers::pi * k / 40.0;
    dragOrigin(origin_drag_->press[0] + 24 * std::cos(a), origin_drag_->press[1] + 24 * std::sin(a), false);
  } else if (b.mode == "hover" && model_) {
    // A different face each frame: restores the last one and lights the next.
    const int n = std::max(1, std::min(int(model_->faces.size()), 64));
    forced_hover_ = Link{(k * 7) % n, -1, -1};
  }
}

void Viewer::Bench::addPass(const std::string& pass, double ms) {
  for (auto& [name, total] : pass_ms)
    if (name == pass) return void(total += ms);
  pass_ms.push_back({pass, ms});
}

void Viewer::benchFinish() {
  Bench& b = *bench_;
  std::vector<double> ms = b.ms;
  std::sort(ms.begin(), ms.end());
  auto pct = [&](double p) {
    if (ms.empty()) return 0.0;
    const size_t i = size_t(std::clamp(std::ceil(p * double(ms.size())) - 1, 0.0, double(ms.size() - 1)));
    return ms[i];
  };
  const double median = ms.empty() ? 0 : ms.size() % 2 ? ms[ms.size() / 2] : 0.5 * (ms[ms.size() / 2 - 1] + ms[ms.size() / 2]);
  const char* planner = b.planner_at_start ? (b.planner_stopped ? "finished-during" : "running") : "idle";
  const long long origin_updates = origin_updates_ - b.origin_updates_at_start;
  std::printf("bench %s frames=%zu median_ms=%.2f p95_ms=%.2f max_ms=%.2f view_renders=%lld picks=%lld pick_ms=%.2f samples=%d "
              "size=%dx%d planner=%s faces=%zu triangles=%zu origin_updates=%lld origin_ms=%.2f origin_scene_ms=%.2f origin_counts_ms=%.2f\n",
              b.mode.c_str(), ms.size(), median, pct(0.95), ms.empty() ? 0.0 : ms.back(), renders_ - b.renders_at_start,
              picks_ - b.picks_at_start,
              picks_ > b.picks_at_start ? (pick_ms_ - b.pick_ms_at_start) / double(picks_ - b.picks_at_start) : 0.0,
              samples_, fb_w_, fb_h_, planner, model_ ? model_->faces.size() : size_t(0),
              model_ ? model_->mesh.triangles.size() : size_t(0), origin_updates,
              origin_updates > 0 ? b.origin_ms / double(origin_updates) : 0.0,
              origin_updates > 0 ? b.origin_scene_ms / double(origin_updates) : 0.0,
              origin_updates > 0 ? b.origin_counts_ms / double(origin_updates) : 0.0);
  if (b.profile) {
    std::printf("bench-profile %s", b.mode.c_str());
    for (const auto& [pass, total] : b.pass_ms) std::printf(" [%s]=%.2f", pass.c_str(), total / double(std::max<size_t>(1, ms.size())));
    std::printf("\n");
  }
  std::fflush(stdout);
  if (b.mode == "hover") forced_hover_.reset();
  if (b.mode == "origin") origin_drag_.reset();
  bench_cursor_.reset();
  bench_.reset();
}

void Viewer::composeFrame(int ww, int wh, bool draw) {
  const auto t0 = std::chrono::steady_clock::now();
  ImGui::NewFrame();
  if (menu_h_ == 0) menu_h_ = ImGui::GetFrameHeight();
  layout(ww, wh);
  if (window_) {
    handleKeys();
    handleMouse();
  }
  table_hover_ = {};
  drawUi();
  ImGui::Render();
  if (bench_ && bench_->profile && bench_->done >= bench_->warmup)
    bench_->addPass("input and panels built (ImGui)",
                    std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());

  if (pose_dirty_) updatePose();
  const Link want = forced_hover_ ? *forced_hover_ : !table_hover_.empty() ? table_hover_ : view_hover_;
  shown_ = want;
  if (scenes_dirty_) rebuildScenes();
  std::vector<Link> lit;
  for (const Link& l : {shown_, selected_})
    if (!l.empty() && std::find(lit.begin(), lit.end(), l) == lit.end()) lit.push_back(l);
  applyHighlight(lit);
  if (draw) renderFrame();
}

int Viewer::run() {
  if (headless_) throw Error("view", "a headless viewer plays lessons (playLessonFrames), it has no window to run");
  using clock = std::chrono::steady_clock;
  auto last = clock::now();
  while (!quit_ && !glfwWindowShouldClose(window_)) {
    // Draw only when something happened or animates; otherwise sleep until an event. While the
    // planner runs the progress bar is redrawn ~30 times a second, events wake it at once.
    const bool animating = !script_.empty() || bench_ || playing_ || !screenshot_path_.empty() || scenes_dirty_ ||
                           pose_dirty_ || view_dirty_ || dual_dirty_ || drag_view_ >= 0 || dragging_split_ || wake_frames_ > 0 ||
                           lessonBusy();
    // While the planner runs or a file loads the panels are redrawn ~30 times a second.
    const bool busy = job_.running() || loader_.pending() || origin_job_.busy();
    if (animating) glfwPollEvents();
    else glfwWaitEventsTimeout(pick_pending_ ? kPickRest / 2 : busy ? 1.0 / 30 : 0.5);
    if (events_ != events_seen_) {
      events_seen_ = events_;
      wake_frames_ = 3;  // ImGui settles hover, clicks and auto-sized windows over a few frames
    }
    pollPlanner();
    pollLoad();
    lessonPump();
    pollOrigin();
    if (!script_.empty() && !bench_) scriptStep();
    if (quit_) break;
    const auto now = clock::now();
    const double dt = std::chrono::duration<double>(now - last).count();
    last = now;
    const bool text_blink = imgui_ready_ && ImGui::GetIO().WantTextInput;  // the caret blinks
    if (!(animating || busy || wake_frames_ > 0 || text_blink || bench_ || pick_pending_)) continue;
    if (wake_frames_ > 0) --wake_frames_;
    if (playing_ && planMatchesModel()) {  // the roll sweep, 12 steps a second
      play_clock_ += dt;
      if (play_clock_ >= 1.0 / 12) {
        play_clock_ = 0;
        setStep(stepRoll(plan_options_, step_, 1));
      }
    }
    int ww, wh;
    glfwGetWindowSize(window_, &ww, &wh);
    glfwGetFramebufferSize(window_, &fb_w_, &fb_h_);
    if (ww <= 0 || wh <= 0 || fb_w_ <= 0 || fb_h_ <= 0) continue;  // minimised
    fb_scale_ = double(fb_w_) / ww;
    if (!presenter_) settings_.width = ww, settings_.height = wh;  // full screen is not the window's size
    samples_ = msaaFor(settings_.msaa, gl_renderer_);

    const auto t0 = clock::now();
    if (bench_) benchStep();
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    composeFrame(ww, wh, true);
    ++frames_;
    const double work_ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
    frame_ms_ = frame_ms_ == 0 ? work_ms : 0.9 * frame_ms_ + 0.1 * work_ms;
    if (bench_) {
      Bench& b = *bench_;
      if (b.done >= b.warmup) b.ms.push_back(work_ms);
      if (b.planner_at_start && !job_.running()) b.planner_stopped = true;
      if (++b.done >= b.frames + b.warmup) benchFinish();
    }
  }
  job_.cancel();
  // A load still in flight is discarded; its thread is joined when the viewer is destroyed
  // (after its current stage), with the window already gone from the screen.
  loader_.cancel();
  glfwHideWindow(window_);
  closeLesson();  // what persists is the user's display, not the lesson's
  if (!settings_path_.empty()) {
    try {
      saveSettings(settings_path_, settings_);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "dualgrasp view: %s\n", e.what());
    }
  }
  return exit_code_;
}

int runViewer(const ViewerOptions& options) {
  Viewer v(options);
  return v.run();
}

}  // namespace dg::viewer
