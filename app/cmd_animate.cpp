// `dualgrasp animate MESH -o OUT (--roll-sweep | --origin-path X0,Y0,Z0:X1,Y1,Z1 | --orbit DEG)
// [--frames N] [--fps F] [--roll-range FROM,TO] [snapshot options]`: renders headless (EGL)
// through one context a list of snapshot states (app/animation_frames.h) into OUT/frame-0001.png
// … and OUT/animation.webp, all written together or none. Same command → same bytes.
// `dualgrasp animate LESSON.lesson -o OUT [--size WxH] [--fps F] [--hold S]`: the viewer plays
// the lesson headless (viewer/lesson_frames.h) into the same outputs.
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/animation_frames.h"
#include "app/commands.h"
#include "app/limits.h"
#include "app/snapshot_batch.h"
#include "app/snapshot_job.h"
#include "core/error.h"
#include "core/output_file.h"
#include "render/animation.h"
#include "render/image.h"
#include "viewer/lesson_frames.h"

namespace dg::app {

namespace {

constexpr int kMaxFrames = 3600;

std::vector<double> numbersOf(const std::string& text, const std::string& option, size_t count,
                              const std::string& expected) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string tok;
  while (std::getline(in, tok, ',')) {
    size_t used = 0;
    double x = 0;
    try {
      x = std::stod(tok, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != tok.size() || !std::isfinite(x)) v.clear(), v.resize(count + 1);
    else v.push_back(x);
    if (v.size() > count) break;
  }
  if (v.size() != count) throw Error(option, "expected " + expected + ", got '" + text + "'");
  return v;
}

// OUT: a folder, made when missing (its parent must exist); nothing else may stand there.
void prepareFolder(const std::string& out) {
  namespace fs = std::filesystem;
  struct stat st {};
  if (::lstat(out.c_str(), &st) == 0) {
    if (S_ISLNK(st.st_mode)) throw Error(out, "is a symbolic link; name the folder itself");
    if (!S_ISDIR(st.st_mode)) throw Error(out, "exists and is not a folder (-o names the folder of the frames)");
    return;
  }
  std::error_code ec;
  if (!fs::create_directory(out, ec) || ec)
    throw Error(out, "cannot create the folder: " + (ec ? ec.message() : std::string("exists")));
}

std::string framePath(const std::string& out, size_t i) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame-%04zu.png", i + 1);
  return (std::filesystem::path(out) / buf).string();
}

// `frames` (PNG bytes, in order) and the animation into `out`, all together or none.
void writeAnimation(const std::string& out, std::vector<std::string> frames, const std::vector<std::uint8_t>& anim) {
  prepareFolder(out);
  std::vector<OutputFile> files;
  for (size_t i = 0; i < frames.size(); ++i) checkOutputTarget(framePath(out, i));
  const std::string webp_path = (std::filesystem::path(out) / "animation.webp").string();
  checkOutputTarget(webp_path);
  for (size_t i = 0; i < frames.size(); ++i) files.push_back({framePath(out, i), std::move(frames[i]), {}});
  files.push_back({webp_path, std::string(anim.begin(), anim.end()), {}});
  writeFilesTogether(files);
}

bool isLessonPath(const std::string& path) { return std::filesystem::path(path).extension() == ".lesson"; }

// `animate LESSON`: the viewer plays it headless at --fps; each step's transition frames, then
// --hold seconds of its own state. Options that set what a frame shows are the lesson's own.
void animateLesson(const CLI::App& cmd, const std::string& lesson, const std::string& out, const SnapshotArgs& snap,
                   double fps, double hold, const std::vector<std::string>& backends) {
  for (const CLI::Option* o : cmd.get_options()) {
    const std::string name = o->get_name();
    if (o->count() == 0 || name == "MESH" || name == "--output" || name == "--size" || name == "--fps" ||
        name == "--hold" || name == "--backend" || name == "--help")
      continue;
    throw Error(name, "does not apply to a lesson (its steps set what is shown; --size, --fps and --hold do)");
  }
  if (!(hold >= 0 && hold <= 60)) throw Error("--hold", "must lie in 0..60 seconds");
  SnapshotArgs size_only;
  size_only.size = cmd.get_option("--size")->count() > 0 ? snap.size : "1280x720";
  const SnapshotState sized = resolveSnapshotArgs(size_only);  // --size's own check
  render::AnimationOptions ao;
  ao.frame_ms = int(std::lround(1000.0 / fps));
  render::WebpAnimation webp(ao);
  viewer::LessonFrameOptions lo;
  lo.width = sized.options.width;
  lo.height = sized.options.height;
  lo.fps = fps;
  lo.hold_s = hold;
  lo.backends = backends;
  lo.resolve_gripper = [](const std::string& gripper, const std::string& unit, double diagonal, std::string* note) {
    return resolveGripper(GripperChoice{gripper, unit}, diagonal, note);
  };
  std::vector<std::string> pngs;
  int steps = 0;
  viewer::playLesson(lesson, lo, [&](const render::Image& image, int step, int repeat) {
    const std::vector<std::uint8_t> png = render::encodePng(image);
    for (int r = 0; r < repeat; ++r) {
      if (pngs.size() >= size_t(kMaxFrames))
        throw Error(lesson, "more than " + std::to_string(kMaxFrames) + " frames: lower --fps or --hold");
      pngs.emplace_back(png.begin(), png.end());
      webp.add(image);
    }
    steps = step + 1;
  });
  const size_t n = pngs.size();
  writeAnimation(out, std::move(pngs), webp.finish());
  std::cout << "wrote " << n << " frames of " << steps << " steps to " << out << " (frame-0001.png …, animation.webp, "
            << lo.width << "x" << lo.height << ", " << ao.frame_ms << " ms a frame)\n";
}

}  // namespace

void addAnimateCommand(CLI::App& root) {
  struct Args {
    SnapshotArgs snap;
    std::string out, origin_path, roll_range;
    std::optional<double> orbit;
    bool roll_sweep = false;
    int frames = 36, threads = 0;
    double fps = 10;
    std::vector<std::string> backends{"egl"};
    double hold = 2;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = root.add_subcommand(
      "animate", "Render an animation headless (EGL): a PNG sequence and one animated WebP");
  cmd->add_option("MESH", a->snap.mesh, "Mesh file (OBJ, STL, PLY, OFF, glTF/glb), or a lesson (.lesson, docs/LESSONS.md)")
      ->required();
  cmd->add_option("-o,--output", a->out,
                  "Folder (made when missing) for frame-0001.png … and animation.webp, all written together")
      ->required();
  cmd->add_flag("--roll-sweep", a->roll_sweep,
                "The gripper of --pair/--point rolls about the grasp axis: through --roll-range, else over the "
                "arc of the point's valid rolls, else a full turn");
  cmd->add_option("--roll-range", a->roll_range, "With --roll-sweep: FROM,TO degrees, both ends shown");
  cmd->add_option("--origin-path", a->origin_path,
                  "X0,Y0,Z0:X1,Y1,Z1: the dualization origin moves along the segment (file frame, both ends "
                  "shown); every frame is its own model");
  cmd->add_option("--orbit", a->orbit, "DEG: the camera turns by DEG of azimuth (360: a seamless loop)");
  cmd->add_option("--frames", a->frames, "Number of frames (1..3600)")->capture_default_str();
  cmd->add_option("--fps", a->fps, "Frames per second of the animated file (0.1..100); a lesson's transitions are drawn at it")
      ->capture_default_str();
  cmd->add_option("--hold", a->hold, "A lesson: seconds each step's own state shows after its transition (0..60; at least one frame)")
      ->capture_default_str();
  cmd->add_option("--threads", a->threads, "Threads preparing the frames' scenes (0: up to 4)")->capture_default_str();
  cmd->add_option("--backend", a->backends, "Context backends to try in order (egl, glfw)")->delimiter(',');
  addSnapshotOptions(*cmd, a->snap);
  cmd->footer(
      "Example: dualgrasp animate assets/fig1-offcentre-notch.obj --pair 0 --roll-sweep --frames 36 -o roll/\n"
      "         dualgrasp animate assets/lessons/02-moving-the-origin.lesson --fps 10 --hold 2 -o origin/");
  cmd->callback([a, cmd] {
    if (!(a->fps >= 0.1 && a->fps <= 100)) throw Error("--fps", "must lie in 0.1..100");
    if (isLessonPath(a->snap.mesh)) return animateLesson(*cmd, a->snap.mesh, a->out, a->snap, a->fps, a->hold, a->backends);
    if (cmd->get_option("--hold")->count() > 0) throw Error("--hold", "applies to a lesson");
    const int sources = int(a->roll_sweep) + int(!a->origin_path.empty()) + int(a->orbit.has_value());
    if (sources != 1) throw Error("animate", "give one of --roll-sweep, --origin-path, --orbit");
    requireRange("--frames", a->frames, 1, kMaxFrames);
    requireRange("--threads", a->threads, 0, OptionLimits{}.max_threads);
    if (!a->roll_range.empty() && !a->roll_sweep) throw Error("--roll-range", "needs --roll-sweep");
    render::AnimationOptions ao;
    ao.frame_ms = int(std::lround(1000.0 / a->fps));
    render::WebpAnimation webp(ao);  // checks the options before any work
    const SnapshotState base = resolveSnapshotArgs(a->snap);
    const int n = a->frames;

    FrameStates frames;
    if (a->roll_sweep) {
      if (!base.pair) throw Error("--roll-sweep", "needs --pair (and --point) to say whose gripper rolls");
      double from = 0, to = 360.0 * (n - 1) / n;  // a full turn that loops
      // The model and plan every frame uses (built here once more: one model and plan's time).
      const auto model = loadSnapshotModel(base);
      const GripperParams gripper = resolveGripper(base.gripper, model->diagonal);
      const auto plan = planFor(*model, gripper);
      if (!a->roll_range.empty()) {
        const auto v = numbersOf(a->roll_range, "--roll-range", 2, "FROM,TO in degrees");
        from = v[0], to = v[1];
      } else if (const auto arc = validRollArc(*plan, pairIndex(*base.pair, *model, *plan), base.point)) {
        from = arc->first, to = arc->second;
      }
      frames = rollSweepFrames(base, from, to, n);
      // One camera for the whole sweep: each view fitted to its largest frame (the gripper
      // reaches further at some rolls than at others), so the object keeps its size on screen.
      // Costs each frame's scenes once more (CPU).
      double real = 0, dual = 0;
      for (const SnapshotState& f : frames) {
        const PreparedSnapshot p = prepareSnapshot(f, model, [&](const DualModel&, const GripperParams&) { return plan; });
        if (p.scenes.real) real = std::max(real, p.scenes.real->radius);
        if (p.scenes.dual) dual = std::max(dual, p.scenes.dual->radius);
      }
      for (SnapshotState& f : frames) {
        if (real > 0) f.fit_real = real;
        if (dual > 0) f.fit_dual = dual;
      }
    } else if (!a->origin_path.empty()) {
      const auto colon = a->origin_path.find(':');
      const std::string expected = "X0,Y0,Z0:X1,Y1,Z1 (file frame)";
      if (colon == std::string::npos) throw Error("--origin-path", "expected " + expected + ", got '" + a->origin_path + "'");
      const auto p0 = numbersOf(a->origin_path.substr(0, colon), "--origin-path", 3, expected);
      const auto p1 = numbersOf(a->origin_path.substr(colon + 1), "--origin-path", 3, expected);
      if (!a->snap.origin.empty()) throw Error("--origin-path", "moves the origin itself: give no --origin");
      frames = originPathFrames(base, Vec3(p0[0], p0[1], p0[2]), Vec3(p1[0], p1[1], p1[2]), n);
    } else {
      if (!std::isfinite(*a->orbit)) throw Error("--orbit", "must be a finite number of degrees");
      frames = orbitFrames(base, *a->orbit, n);
    }

    prepareFolder(a->out);
    for (size_t i = 0; i < frames.size(); ++i) checkOutputTarget(framePath(a->out, i));
    checkOutputTarget((std::filesystem::path(a->out) / "animation.webp").string());
    std::vector<std::string> pngs;
    BatchOptions bo;
    bo.threads = a->threads;
    bo.backends = a->backends;
    BatchCallbacks cb;
    cb.done = [&](size_t, const PreparedSnapshot&, const render::Snapshot& snap) {
      const std::vector<std::uint8_t> png = render::encodePng(snap.frame.color);
      pngs.emplace_back(png.begin(), png.end());
      webp.add(snap.frame.color);
    };
    cb.failed = [&](size_t i, const std::string& message) {
      throw Error("frame " + std::to_string(i + 1) + " of " + std::to_string(frames.size()), message);
    };
    renderBatch(frames, bo, cb);
    writeAnimation(a->out, std::move(pngs), webp.finish());
    std::cout << "wrote " << frames.size() << " frames to " << a->out << " (frame-0001.png …, animation.webp, "
              << base.options.width << "x" << base.options.height << ", " << ao.frame_ms << " ms a frame)\n";
  });
}

}  // namespace dg::app
