#include "app/snapshot_job.h"

#include <imgui.h>
#include <backends/imgui_impl_opengl3.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <sstream>

#include "app/limits.h"
#include "core/error.h"
#include "core/feature_names.h"
#include "core/mesh.h"
#include "core/polygon.h"
#include "core/output_file.h"
#include "render/plan_overlay.h"

namespace dg::app {

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point from) {
  return std::chrono::duration<double, std::milli>(Clock::now() - from).count();
}

std::pair<int, int> parseSize(const std::string& s) {
  std::smatch m;
  static const std::regex re(R"(^\s*(\d{1,9})\s*[xX]\s*(\d{1,9})\s*$)");
  if (!std::regex_match(s, m, re)) throw Error("--size", "expected WxH (e.g. 1600x800), got '" + s + "'");
  return {std::stoi(m[1]), std::stoi(m[2])};
}

// Comma-separated finite numbers; nullopt when a token is not one.
std::optional<std::vector<double>> parseNumbers(const std::string& s) {
  std::vector<double> v;
  std::stringstream in(s);
  std::string tok;
  while (std::getline(in, tok, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stod(tok, &used));
      if (used != tok.size() || !std::isfinite(v.back())) return std::nullopt;
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }
  return v;
}

void parseCamera(const std::string& s, render::SnapshotOptions& o) {
  const auto v = parseNumbers(s);
  if (!v) throw Error("--camera", "expected AZ,EL[,DIST] in degrees (and model units), got '" + s + "'");
  if (v->size() < 2 || v->size() > 3) throw Error("--camera", "expected AZ,EL[,DIST], got '" + s + "'");
  o.rotation.azimuth_deg = (*v)[0];
  o.rotation.elevation_deg = (*v)[1];
  if (v->size() == 3) o.distance = (*v)[2];
}

// Highlights: face names (A, AB), vertex names (v(3), where the file names its vertices), or
// f<K>, v<K>, e<K> for face, vertex, edge ids (core/feature_names.h).
void parseHighlights(const std::vector<std::string>& items, const DualModel& m, render::Overlay& ov) {
  for (const std::string& raw : items) {
    std::stringstream in(raw);
    std::string t;
    while (std::getline(in, t, ',')) {
      if (t.empty()) continue;
      std::smatch mm;
      static const std::regex id_re(R"(^([fve])(\d{1,9})$)");
      if (std::regex_match(t, mm, id_re)) {
        const int k = std::stoi(mm[2]);
        const char kind = mm[1].str()[0];
        const int n = kind == 'f' ? int(m.faces.size()) : kind == 'v' ? int(m.vertices.size()) : int(m.edges.size());
        if (k >= n)
          throw Error("--highlight", "'" + t + "': the model has " + std::to_string(n) +
                                         (kind == 'f' ? " faces" : kind == 'v' ? " vertices" : " edges"));
        (kind == 'f' ? ov.highlight_faces : kind == 'v' ? ov.highlight_vertices : ov.highlight_edges).push_back(k);
        continue;
      }
      if (const int f = findFace(m, t); f >= 0) {
        ov.highlight_faces.push_back(f);
      } else if (const int v = findVertex(m, t); v >= 0) {
        ov.highlight_vertices.push_back(v);
      } else {
        throw Error("--highlight", "'" + t + "' is neither a face name (A … " +
                                       (m.faces.empty() ? std::string("?") : m.faces.back().name) +
                                       "), a vertex name, nor f<K>, v<K>, e<K>");
      }
    }
  }
}

}  // namespace

int pairIndex(const std::string& text, const DualModel& m, const PlanResult& plan) {
  const auto comma = text.find(',');
  if (comma == std::string::npos) {
    if (text.empty() || text.size() > 9 || !std::all_of(text.begin(), text.end(), ::isdigit))
      throw Error("--pair", "expected K (the rank of a suitable pair, 0-based) or two faces A,F, got '" + text + "'");
    return std::stoi(text);
  }
  const std::string a = text.substr(0, comma), b = text.substr(comma + 1);
  const int fa = findFace(m, a), fb = findFace(m, b);
  if (fa < 0 || fb < 0) throw Error("--pair", "'" + (fa < 0 ? a : b) + "' is not a face of the model");
  for (size_t k = 0; k < plan.pairs.size(); ++k) {
    const PairResult& p = plan.pairs[k];
    if ((p.fi == fa && p.fj == fb) || (p.fi == fb && p.fj == fa)) return int(k);
  }
  throw Error("--pair", m.faces[size_t(fa)].name + ", " + m.faces[size_t(fb)].name + " is not a suitable pair (§7.1.1)");
}

namespace {

// A small ImGui box with the model's counts and the snapshot's settings (--info-box), drawn by
// ImGui's OpenGL3 backend into the snapshot. It is not the viewer's panels.
class InfoBox {
public:
  InfoBox(int w, int h) {
    IMGUI_CHECKVERSION();
    ctx_ = ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    io.LogFilename = nullptr;
    io.DisplaySize = ImVec2(float(w), float(h));
    io.DeltaTime = 1.0f / 60.0f;
    io.FontGlobalScale = h >= 700 ? 1.5f : 1.0f;
    ImGui::StyleColorsLight();
    if (!ImGui_ImplOpenGL3_Init("#version 330 core")) throw Error("--ui", "ImGui OpenGL3 backend failed to start");
  }
  ~InfoBox() {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui::DestroyContext(ctx_);
  }
  InfoBox(const InfoBox&) = delete;
  InfoBox& operator=(const InfoBox&) = delete;
  // Builds the panels; auto-sized windows settle after a few frames, so only the last is drawn.
  void draw(const DualModel& m, const render::SnapshotOptions& o, const std::string& file) {
    for (int frame = 0; frame < 3; ++frame) {
      ImGui_ImplOpenGL3_NewFrame();
      ImGui::NewFrame();
      const ImVec2 size = ImGui::GetIO().DisplaySize;
      ImGui::SetNextWindowPos(ImVec2(size.x - 10, size.y - 10), ImGuiCond_Always, ImVec2(1, 1));
      ImGui::Begin("Model", nullptr, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings);
      ImGui::Text("%s", std::filesystem::path(file).filename().c_str());
      ImGui::Text("faces %zu  vertices %zu  edges %zu", m.faces.size(), m.vertices.size(), m.edges.size());
      ImGui::Text("%s, volume %.4g", m.convex ? "convex" : "concave", m.volume);
      ImGui::Text("rest face %s", m.rest_face >= 0 ? m.faces[size_t(m.rest_face)].name.c_str() : "(constructed)");
      if (m.frame.origin_shift > 0) ImGui::Text("origin moved %.3g from the centroid", m.frame.origin_shift);
      ImGui::Separator();
      bool hull = o.real.hull, compress = o.dual.compress, labels = o.real.labels;
      ImGui::Checkbox("convex hull", &hull);
      ImGui::Checkbox("radial compression (dual)", &compress);
      ImGui::Checkbox("labels", &labels);
      float az = float(o.rotation.azimuth_deg), el = float(o.rotation.elevation_deg);
      ImGui::SliderFloat("azimuth", &az, -180, 180, "%.0f deg");
      ImGui::SliderFloat("elevation", &el, -90, 90, "%.0f deg");
      ImGui::End();
      ImGui::Render();
    }
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  }

private:
  ImGuiContext* ctx_ = nullptr;
};

// Keys are text: numbers printed with every digit, so equal keys mean equal options.
std::string exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

void addSnapshotOptions(CLI::App& cmd, SnapshotArgs& a) {
  cmd.add_option("--size", a.size, "Image size WxH in pixels (16..8192 each)")->capture_default_str();
  cmd.add_option("--view", a.view, "both | real | dual")->capture_default_str();
  cmd.add_option("--camera", a.camera, "AZ,EL[,DIST]: degrees about the origin (both views), real-view distance");
  cmd.add_option("--highlight", a.highlight, "Face names (A,B) or f<K>, v<K>, e<K>, comma separated");
  cmd.add_option("--zoom", a.zoom, "Real-view zoom (> 1 closer)")->capture_default_str();
  cmd.add_option("--dual-zoom", a.dual_zoom, "Dual-view zoom (> 1 closer)")->capture_default_str();
  cmd.add_option("--samples", a.samples, "MSAA samples")->capture_default_str();
  cmd.add_option("--rest", a.rest, "Face id the object rests on");
  cmd.add_option("--body", a.body, "Which closed body of the file to use");
  cmd.add_option("--origin", a.origin,
                 "X,Y,Z: dualize from this point (file frame) instead of the volume centroid (§3.2); it must keep "
                 "every face plane clear");
  cmd.add_option("--pair", a.pair, "Show suitable pair K of the plan (priority order), or the pair of faces A,F (names or ids): overlap polygon, grasp points, gripper, verdict");
  cmd.add_option("--point", a.point, "With --pair: grasp point P of the pair")->capture_default_str();
  cmd.add_option("--roll", a.roll, "With --pair: roll angle about the grasp axis, degrees")->capture_default_str();
  addGripperOptions(cmd, a.gripper);
  cmd.add_flag("--hull", a.hull, "Draw the convex hull (translucent)");
  cmd.add_flag("--face-colors", a.face_colors, "A distinct colour per face");
  cmd.add_flag("--no-compress", a.no_compress, "True-scale dual view (no radial compression)");
  cmd.add_flag("--no-labels", a.no_labels, "No face and dual point labels");
  cmd.add_flag("--no-table", a.no_table, "No table plane");
  cmd.add_flag("--info-box,--ui", a.info_box,
               "Draw a small box with the model's counts and these settings (not the viewer's panels; --ui is the old name)");
  cmd.add_flag("--ortho", a.ortho, "Orthographic (parallel) projection in both views");
  cmd.add_option("--legend", a.legend, "corner: each view's legend in the corner where it covers no geometry (the view moved clear of it); margin: in a strip beside the view's geometry, never over it; none: no legend")
      ->capture_default_str();
}

SnapshotState resolveSnapshotArgs(const SnapshotArgs& a) {
  SnapshotState s;
  s.mesh = a.mesh;
  render::SnapshotOptions& o = s.options;
  std::tie(o.width, o.height) = parseSize(a.size);
  const auto view = render::parseViewMode(a.view);
  if (!view) throw Error("--view", "unknown view '" + a.view + "' (use both, real or dual)");
  o.view = *view;
  if (!a.camera.empty()) parseCamera(a.camera, o);
  o.samples = a.samples;
  o.real_zoom = a.zoom;
  o.dual_zoom = a.dual_zoom;
  o.real.hull = a.hull;
  o.real.face_colors = a.face_colors;
  o.real.labels = o.dual.labels = !a.no_labels;
  o.real.table = o.dual.table = !a.no_table;
  o.dual.compress = !a.no_compress;
  o.orthographic = a.ortho;
  if (isPolygonFile(a.mesh)) render::usePlaneView(o);  // the 2-D mode: the plane seen from above
  if (a.legend == "corner") o.frame.legend = render::LegendMode::Corner;
  else if (a.legend == "none") o.frame.legend = render::LegendMode::None;
  else if (a.legend == "margin") o.frame.legend = render::LegendMode::Margin;
  else throw Error("--legend", "unknown placement '" + a.legend + "' (use corner, margin or none)");
  o.ids = false;  // the PNG needs only the labels' visibility
  render::validateSnapshotOptions(o);
  if (!a.pair && (a.point != 0 || a.roll != 0)) throw Error("snapshot", "--point and --roll need --pair");
  s.model.rest_face = idOption("--rest", a.rest);
  s.model.body = idOption("--body", a.body);
  if (!a.origin.empty()) {
    const auto v = parseNumbers(a.origin);
    if (!v || v->size() != 3) throw Error("--origin", "expected X,Y,Z (file frame), got '" + a.origin + "'");
    s.model.origin_in_file = Vec3((*v)[0], (*v)[1], (*v)[2]);
  }
  requireRange("--point", a.point, 0, OptionLimits{}.max_face_id);
  if (!std::isfinite(a.roll)) throw Error("--roll", "must be a finite number of degrees");
  s.pair = a.pair;
  s.point = a.point;
  s.roll_deg = a.roll;
  s.gripper = a.gripper;
  s.highlight = a.highlight;
  s.info_box = a.info_box;
  return s;
}

void checkSnapshotOutput(const std::string& out) {
  namespace fs = std::filesystem;
  fs::path p(out);
  if (p.filename().empty()) throw Error(out, "output path names a directory, not a PNG file");
  fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::error_code ec;
  if (fs::is_directory(p, ec)) throw Error(out, "is a directory");
  if (!fs::is_directory(dir, ec)) throw Error(out, "directory " + dir.string() + " does not exist");
  if (::access(dir.c_str(), W_OK) != 0) throw Error(out, "directory " + dir.string() + " is not writable");
  checkOutputTarget(out);  // no device, FIFO or symlink (core/output_file.h)
}

std::string modelKey(const SnapshotState& s) {
  std::string k = s.mesh + '\n' + std::to_string(s.model.rest_face) + ' ' + std::to_string(s.model.body);
  if (s.model.origin_in_file)
    for (int i = 0; i < 3; ++i) k += ' ' + exact((*s.model.origin_in_file)[i]);
  return k;
}

std::string planKey(const SnapshotState& s) {
  return modelKey(s) + '\n' + s.gripper.gripper + '\n' + s.gripper.unit;
}

std::shared_ptr<const DualModel> loadSnapshotModel(const SnapshotState& s, double* import_ms, double* model_ms) {
  // loadDualModel's two steps, apart so that --timings can tell them apart.
  Clock::time_point t = Clock::now();
  LoadOptions lo;
  lo.weld = s.model.tolerances.weld;
  lo.degenerate_area = s.model.tolerances.degenerate_area;
  lo.body = s.model.body;
  const LoadedMesh mesh = loadMesh(s.mesh, lo);
  if (import_ms) *import_ms = msSince(t);
  t = Clock::now();
  auto model = std::make_shared<const DualModel>(buildDualModel(mesh, s.model));
  if (model_ms) *model_ms = msSince(t);
  return model;
}

std::shared_ptr<const PlanResult> planFor(const DualModel& model, const GripperParams& gripper) {
  return std::make_shared<const PlanResult>(dg::plan(model, gripper));
}

PreparedSnapshot prepareSnapshot(const SnapshotState& s, std::shared_ptr<const DualModel> model,
                                 const PlanSource& plans, PrepareTimes* times) {
  PreparedSnapshot p;
  p.model = std::move(model);
  const DualModel& m = *p.model;
  render::Overlay overlay;
  Clock::time_point t = Clock::now();
  if (s.pair) {
    const GripperParams gripper = resolveGripper(s.gripper, m.diagonal, &p.note);
    const std::shared_ptr<const PlanResult> plan = plans(m, gripper);
    const PoseChecker checker(m, gripper);
    render::PlanOverlayChoice choice;
    choice.pair = pairIndex(*s.pair, m, *plan);
    choice.point = s.point;
    choice.roll_deg = s.roll_deg;
    if (const auto problem = render::checkPlanChoice(*plan, choice)) {
      using Field = render::PlanChoiceProblem::Field;
      const Field f = problem->field;
      throw Error(f == Field::pair ? "--pair" : f == Field::point ? "--point" : "--roll", problem->text);
    }
    // The verdict is core's; the overlay draws it.
    const std::optional<GraspPose> pose = render::choicePose(m, *plan, choice);
    std::optional<PoseVerdict> verdict;
    if (pose) {
      const PairResult& pr = plan->pairs[size_t(choice.pair)];
      verdict = checker.checkPose(*pose, pr.fi, pr.fj);
    }
    overlay = render::planOverlay(m, *plan, gripper, choice, verdict).overlay;
    p.caption = overlay.caption;
  }
  if (times) times->plan = msSince(t);
  t = Clock::now();
  // Highlights first: they are part of the scenes.
  parseHighlights(s.highlight, m, overlay);
  p.scenes = render::buildSnapshotScenes(m, overlay, s.options);
  if (s.fit_real && p.scenes.real) p.scenes.real->radius = *s.fit_real;
  if (s.fit_dual && p.scenes.dual) p.scenes.dual->radius = *s.fit_dual;
  if (times) times->scenes = msSince(t);
  return p;
}

render::Snapshot renderPrepared(render::Renderer& renderer, const PreparedSnapshot& p, const SnapshotState& s) {
  std::unique_ptr<InfoBox> ui;
  if (s.info_box) ui = std::make_unique<InfoBox>(s.options.width, s.options.height);
  std::function<void()> hook;
  if (ui) hook = [&] { ui->draw(*p.model, s.options, s.mesh); };
  return render::renderSnapshot(renderer, p.scenes, s.options, hook);
}

}  // namespace dg::app
