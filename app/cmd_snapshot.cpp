// `dualgrasp snapshot FILE -o OUT.png [--size WxH] [--view both|real|dual] [--camera AZ,EL[,DIST]]
// [--highlight ...] [--hull] [--ortho] [--legend corner|none] [--info-box]
// [--pair K [--point P] [--roll DEG] [--gripper G]] [--timings] ...`: renders the real and/or dual view headless (EGL) into
// a PNG. Same inputs, same machine → same bytes. The PNG is written whole or not at all.
#include <imgui.h>
#include <backends/imgui_impl_opengl3.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>
#include <iostream>
#include <memory>
#include <optional>
#include <regex>
#include <sstream>

#include "app/commands.h"
#include "app/gripper_io.h"
#include "app/limits.h"
#include "core/output_file.h"
#include "core/planner.h"
#include "render/plan_overlay.h"
#include "core/dual_model.h"
#include "core/error.h"
#include "core/feature_names.h"
#include "core/mesh.h"
#include "render/context.h"
#include "render/font.h"
#include "render/snapshot.h"

namespace dg::app {

namespace {

// Milliseconds of each phase of one snapshot (--timings). The loader thread's phases run beside
// the main thread's, so each thread's phases add up to at most `total` on their own.
struct SnapshotTimings {
  using Clock = std::chrono::steady_clock;
  static double ms(Clock::time_point from, Clock::time_point to) {
    return std::chrono::duration<double, std::milli>(to - from).count();
  }
  // Main thread, in order.
  double context = 0, shaders = 0, warmup = 0, wait = 0, frame = 0, readback = 0, png = 0;
  // Loader thread, in order.
  double import = 0, model = 0, plan = 0, scenes = 0;
  double total = 0;  // the command's callback, parse to PNG written

  std::string line() const {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "timings ms: context %.1f shaders %.1f warm-up %.1f wait %.1f frame %.1f readback %.1f "
                  "png %.1f | loader: import %.1f model %.1f plan %.1f scenes %.1f | total %.1f",
                  context, shaders, warmup, wait, frame, readback, png, import, model, plan, scenes, total);
    return buf;
  }
};

// The time of the frame's read-back passes (FrameOptions::profile marks them after a glFinish,
// so they hold the copy alone, not the drawing before it).
double readbackMs(const render::Frame& f) {
  double ms = 0;
  for (const auto& t : f.timings)
    if (t.pass.find("readback") != std::string::npos) ms += t.wall_ms;
  return ms;
}

// A unit cube's model: the scene of the warm-up frame (every pass and primitive kind a model's
// snapshot draws: faces, edges, points, labels, table).
DualModel warmupModel() {
  TriangleMesh cube;
  for (int i = 0; i < 8; ++i) cube.positions.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    cube.triangles.push_back({q[0], q[1], q[2]});
    cube.triangles.push_back({q[0], q[2], q[3]});
  }
  return buildDualModel(prepareMesh(cube, "warm-up cube"));
}

std::pair<int, int> parseSize(const std::string& s) {
  std::smatch m;
  static const std::regex re(R"(^\s*(\d{1,9})\s*[xX]\s*(\d{1,9})\s*$)");
  if (!std::regex_match(s, m, re)) throw Error("--size", "expected WxH (e.g. 1600x800), got '" + s + "'");
  return {std::stoi(m[1]), std::stoi(m[2])};
}

void parseCamera(const std::string& s, render::SnapshotOptions& o) {
  std::vector<double> v;
  std::stringstream in(s);
  std::string tok;
  while (std::getline(in, tok, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stod(tok, &used));
      if (used != tok.size()) throw std::invalid_argument(tok);
    } catch (const std::exception&) {
      throw Error("--camera", "expected AZ,EL[,DIST] in degrees (and model units), got '" + s + "'");
    }
  }
  if (v.size() < 2 || v.size() > 3)
    throw Error("--camera", "expected AZ,EL[,DIST], got '" + s + "'");
  o.rotation.azimuth_deg = v[0];
  o.rotation.elevation_deg = v[1];
  if (v.size() == 3) o.distance = v[2];
}

// Highlights: face names (A, AB), vertex names (v(3), where the file names its vertices), or
// f<K>, v<K>, e<K> for face, vertex, edge ids (core/feature_names.h).
void parseHighlights(const std::vector<std::string>& items, const DualModel& m,
                     render::Overlay& ov) {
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

// --pair: K, the plan's pair in priority order, or two faces "A,F" (names or ids) of a
// suitable pair.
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

// Fails early (before loading and rendering) when OUT cannot be written.
void checkWritable(const std::string& out) {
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

}  // namespace

void addSnapshotCommand(CLI::App& root) {
  struct Args {
    std::string file, out, size = "1600x800", view = "both", camera, legend = "corner";
    std::vector<std::string> highlight, backends{"egl"};
    std::optional<int> rest, body;
    int samples = 4, point = 0;
    std::optional<std::string> pair;
    double roll = 0;
    GripperChoice gripper;
    double zoom = 1, dual_zoom = 1;
    bool empty_scene = false, timings = false;
    bool hull = false, info_box = false, face_colors = false, no_compress = false, no_labels = false,
         no_table = false, ortho = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = root.add_subcommand("snapshot", "Render the real and dual views to a PNG (headless, EGL)");
  cmd->add_option("FILE", a->file, "Mesh file (OBJ, STL, PLY, OFF, glTF/glb)");
  cmd->add_option("-o,--output", a->out, "PNG to write (written whole or not at all)")->required();
  cmd->add_option("--size", a->size, "Image size WxH in pixels (16..8192 each)")->capture_default_str();
  cmd->add_option("--view", a->view, "both | real | dual")->capture_default_str();
  cmd->add_option("--camera", a->camera, "AZ,EL[,DIST]: degrees about the origin (both views), real-view distance");
  cmd->add_option("--highlight", a->highlight, "Face names (A,B) or f<K>, v<K>, e<K>, comma separated");
  cmd->add_option("--zoom", a->zoom, "Real-view zoom (> 1 closer)")->capture_default_str();
  cmd->add_option("--dual-zoom", a->dual_zoom, "Dual-view zoom (> 1 closer)")->capture_default_str();
  cmd->add_option("--samples", a->samples, "MSAA samples")->capture_default_str();
  cmd->add_option("--rest", a->rest, "Face id the object rests on");
  cmd->add_option("--body", a->body, "Which closed body of the file to use");
  cmd->add_option("--backend", a->backends, "Context backends to try in order (egl, glfw)")->delimiter(',');
  cmd->add_option("--pair", a->pair, "Show suitable pair K of the plan (priority order), or the pair of faces A,F (names or ids): overlap polygon, grasp points, gripper, verdict");
  cmd->add_option("--point", a->point, "With --pair: grasp point P of the pair")->capture_default_str();
  cmd->add_option("--roll", a->roll, "With --pair: roll angle about the grasp axis, degrees")->capture_default_str();
  addGripperOptions(*cmd, a->gripper);
  cmd->add_flag("--hull", a->hull, "Draw the convex hull (translucent)");
  cmd->add_flag("--face-colors", a->face_colors, "A distinct colour per face");
  cmd->add_flag("--no-compress", a->no_compress, "True-scale dual view (no radial compression)");
  cmd->add_flag("--no-labels", a->no_labels, "No face and dual point labels");
  cmd->add_flag("--no-table", a->no_table, "No table plane");
  cmd->add_flag("--info-box,--ui", a->info_box,
                "Draw a small box with the model's counts and these settings (not the viewer's panels; --ui is the old name)");
  cmd->add_flag("--ortho", a->ortho, "Orthographic (parallel) projection in both views");
  cmd->add_option("--legend", a->legend, "corner: each view's legend in the corner where it covers no geometry; none: no legend")
      ->capture_default_str();
  cmd->add_flag("--timings", a->timings,
                "Print one line on stderr with each phase's milliseconds (context, shaders, warm-up frame, "
                "wait for the model, frame, readback, PNG; the loader thread's import, model, plan, scenes). "
                "The frame then finishes after each pass, which makes it slightly slower");
  cmd->add_flag("--empty-scene", a->empty_scene,
                "Render nothing (no FILE): the benchmark's floor for the same image size");
  cmd->footer("Example: dualgrasp snapshot assets/fig1-offcentre-notch.obj -o fig1.png --size 1600x800 --highlight B,C");
  cmd->callback([a] {
    using Clock = SnapshotTimings::Clock;
    const Clock::time_point start = Clock::now();
    SnapshotTimings times;
    render::SnapshotOptions o;
    std::tie(o.width, o.height) = parseSize(a->size);
    const auto view = render::parseViewMode(a->view);
    if (!view) throw Error("--view", "unknown view '" + a->view + "' (use both, real or dual)");
    o.view = *view;
    if (!a->camera.empty()) parseCamera(a->camera, o);
    o.samples = a->samples;
    o.real_zoom = a->zoom;
    o.dual_zoom = a->dual_zoom;
    o.real.hull = a->hull;
    o.real.face_colors = a->face_colors;
    o.real.labels = o.dual.labels = !a->no_labels;
    o.real.table = o.dual.table = !a->no_table;
    o.dual.compress = !a->no_compress;
    o.orthographic = a->ortho;
    if (a->legend == "corner") o.frame.legend = render::LegendMode::Corner;
    else if (a->legend == "none") o.frame.legend = render::LegendMode::None;
    else throw Error("--legend", "unknown placement '" + a->legend + "' (use corner or none)");
    o.ids = false;  // the PNG needs only the labels' visibility
    o.frame.profile = a->timings;  // separates the readback from the drawing before it
    render::validateSnapshotOptions(o);
    checkWritable(a->out);
    if (a->empty_scene) {
      auto context = render::createContext({a->backends});
      render::Renderer renderer;
      render::Scene empty;
      render::GpuScene gpu(empty);
      render::ViewDraw d{&empty, &gpu, render::fitCamera(o.rotation, 1, double(o.width) / o.height),
                         {0, 0, o.width, o.height}};
      render::FrameOptions fo = o.frame;
      fo.width = o.width, fo.height = o.height, fo.samples = o.samples;
      render::writePng(a->out, renderer.render({d}, fo).color);
      return;
    }
    if (a->file.empty()) throw Error("snapshot", "FILE is required (or --empty-scene)");
    if (!a->pair && (a->point != 0 || a->roll != 0)) throw Error("snapshot", "--point and --roll need --pair");
    ModelOptions mo;
    mo.rest_face = idOption("--rest", a->rest);
    mo.body = idOption("--body", a->body);
    requireRange("--point", a->point, 0, OptionLimits{}.max_face_id);
    if (!std::isfinite(a->roll)) throw Error("--roll", "must be a finite number of degrees");
    // The model (and the plan) load on a second thread while this one starts the GL context and,
    // while the model is still loading, renders a small model with the same options, so that
    // llvmpipe compiles its shader variants and the framebuffers exist before the real scene
    // arrives: the import overlaps the start-up instead of following it. An error of either
    // thread is reported as before, nothing written.
    struct Loaded {
      DualModel model;
      render::Overlay overlay;
      std::string note;
      render::SnapshotScenes scenes;
    };
    std::future<Loaded> job = std::async(std::launch::async, [&]() {
      // loadDualModel's two steps, apart so that --timings can tell them apart.
      Clock::time_point t = Clock::now();
      LoadOptions lo;
      lo.weld = mo.tolerances.weld;
      lo.degenerate_area = mo.tolerances.degenerate_area;
      lo.body = mo.body;
      const LoadedMesh mesh = loadMesh(a->file, lo);
      times.import = SnapshotTimings::ms(t, Clock::now());
      t = Clock::now();
      Loaded l{buildDualModel(mesh, mo), {}, {}, {}};
      times.model = SnapshotTimings::ms(t, Clock::now());
      t = Clock::now();
      if (a->pair) {
        const GripperParams gripper = resolveGripper(a->gripper, l.model.diagonal, &l.note);
        const PlanResult plan = dg::plan(l.model, gripper);
        const PoseChecker checker(l.model, gripper);
        render::PlanOverlayChoice choice;
        choice.pair = pairIndex(*a->pair, l.model, plan);
        choice.point = a->point;
        choice.roll_deg = a->roll;
        if (const auto problem = render::checkPlanChoice(plan, choice)) {
          using Field = render::PlanChoiceProblem::Field;
          const Field f = problem->field;
          throw Error(f == Field::pair ? "--pair" : f == Field::point ? "--point" : "--roll", problem->text);
        }
        // The verdict is core's; the overlay draws it.
        const std::optional<GraspPose> pose = render::choicePose(l.model, plan, choice);
        std::optional<PoseVerdict> verdict;
        if (pose) {
          const PairResult& pr = plan.pairs[size_t(choice.pair)];
          verdict = checker.checkPose(*pose, pr.fi, pr.fj);
        }
        l.overlay = render::planOverlay(l.model, plan, gripper, choice, verdict).overlay;
      }
      times.plan = SnapshotTimings::ms(t, Clock::now());
      t = Clock::now();
      // Highlights first: they are part of the scenes.
      parseHighlights(a->highlight, l.model, l.overlay);
      l.scenes = render::buildSnapshotScenes(l.model, l.overlay, o);
      times.scenes = SnapshotTimings::ms(t, Clock::now());
      return l;
    });

    render::ContextOptions co;
    co.backends = a->backends;
    co.visible = false;
    std::unique_ptr<render::Context> context;
    std::optional<render::Renderer> renderer_slot;
    try {
      Clock::time_point t = Clock::now();
      context = render::createContext(co);
      times.context = SnapshotTimings::ms(t, Clock::now());
      t = Clock::now();
      renderer_slot.emplace();
      times.shaders = SnapshotTimings::ms(t, Clock::now());
      t = Clock::now();
      // The warm-up only pays while the import runs beside it: a model already loaded (small
      // files load before the context exists) has its frame compile the same variants itself.
      if (job.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
        render::renderSnapshot(*renderer_slot, warmupModel(), {}, o);
      times.warmup = SnapshotTimings::ms(t, Clock::now());
    } catch (...) {
      job.wait();  // the loader reads `a` and `mo`; it must finish before they go
      throw;
    }
    render::Renderer& renderer = *renderer_slot;
    Clock::time_point t = Clock::now();
    Loaded loaded = job.get();
    times.wait = SnapshotTimings::ms(t, Clock::now());
    const DualModel& m = loaded.model;
    render::Overlay& ov = loaded.overlay;
    if (!loaded.note.empty()) std::cerr << loaded.note << "\n";
    if (a->pair) std::cout << ov.caption << "\n";

    if (!render::Font::standard().note().empty()) std::cerr << render::Font::standard().note() << "\n";
    t = Clock::now();
    std::unique_ptr<InfoBox> ui;
    if (a->info_box) ui = std::make_unique<InfoBox>(o.width, o.height);
    std::function<void()> hook;
    if (ui) hook = [&] { ui->draw(m, o, a->file); };
    render::Snapshot snap = render::renderSnapshot(renderer, loaded.scenes, o, hook);
    times.readback = readbackMs(snap.frame);
    times.frame = SnapshotTimings::ms(t, Clock::now()) - times.readback;
    t = Clock::now();
    render::writePng(a->out, snap.frame.color);
    times.png = SnapshotTimings::ms(t, Clock::now());
    times.total = SnapshotTimings::ms(start, Clock::now());
    if (a->timings) std::cerr << times.line() << "\n";
    std::cout << "wrote " << a->out << " (" << o.width << "x" << o.height << ", " << context->backend()
              << ")\n";
  });
}

}  // namespace dg::app
