// `dualgrasp snapshot FILE -o OUT.png [--size WxH] [--view both|real|dual] [--camera AZ,EL[,DIST]]
// [--highlight ...] [--hull] [--ortho] [--legend corner|margin|none] [--info-box]
// [--pair K [--point P] [--roll DEG] [--gripper G]] [--timings] ...`: renders the real and/or dual view headless (EGL) into
// a PNG. Same inputs, same machine → same bytes. The PNG is written whole or not at all.
// `dualgrasp snapshot --jobs FILE`: one snapshot per line of a JSON Lines file through one
// context (app/snapshot_batch.h); each PNG is the bytes the single command writes.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include "app/commands.h"
#include "app/jobs_file.h"
#include "app/limits.h"
#include "app/snapshot_batch.h"
#include "app/snapshot_job.h"
#include "core/dual_model.h"
#include "core/error.h"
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

void printFontNote() {
  if (!render::Font::standard().note().empty()) std::cerr << render::Font::standard().note() << "\n";
}

// --jobs FILE: every line's snapshot; a line that fails is reported as "FILE:LINE: problem"
// and the others go on; the command fails at the end when any did.
void runJobs(const std::string& path, int threads, const std::vector<std::string>& backends) {
  const JobsFile file = readJobsFile(path);
  std::map<int, std::string> failures;  // line → message
  for (const JobLineError& e : file.errors) failures[e.line] = e.message;
  std::vector<SnapshotState> states;
  std::vector<const JobLine*> lines;  // of each state
  std::map<std::string, int> outputs;  // normalised output path → its line
  for (const JobLine& job : file.jobs) {
    try {
      SnapshotState s = resolveSnapshotArgs(job.args);
      checkSnapshotOutput(job.args.output);
      const std::string norm = std::filesystem::absolute(job.args.output).lexically_normal().string();
      if (const auto [it, fresh] = outputs.emplace(norm, job.line); !fresh)
        throw Error(job.args.output, "also the output of line " + std::to_string(it->second));
      states.push_back(std::move(s));
      lines.push_back(&job);
    } catch (const Error& e) {
      failures[job.line] = oneLine(e.what());
    }
  }
  for (const auto& [line, message] : failures)
    std::cerr << "dualgrasp: " << oneLine(path) << ":" << line << ": " << message << "\n";
  const size_t early = failures.size();
  std::string backend;
  bool font_noted = false;
  size_t written = 0;
  BatchOptions bo;
  bo.threads = threads;
  bo.backends = backends;
  BatchCallbacks cb;
  cb.started = [&](const std::string& b) { backend = b; };
  cb.done = [&](size_t i, const PreparedSnapshot& p, const render::Snapshot& snap) {
    if (!font_noted) printFontNote(), font_noted = true;
    const std::string& out = lines[i]->args.output;
    render::writePng(out, snap.frame.color);  // whole or not at all, as a single snapshot
    ++written;
    if (!p.caption.empty()) std::cout << out << ": " << p.caption << "\n";
    std::cout << "wrote " << out << " (" << snap.frame.color.width << "x" << snap.frame.color.height << ", "
              << backend << ")\n";
  };
  size_t late = 0;
  cb.failed = [&](size_t i, const std::string& message) {
    ++late;
    std::cerr << "dualgrasp: " << oneLine(path) << ":" << lines[i]->line << ": " << message << "\n";
  };
  renderBatch(states, bo, cb);
  const size_t failed = early + late, total = file.jobs.size() + file.errors.size();
  if (failed) throw Error(path, std::to_string(failed) + " of " + std::to_string(total) + " jobs failed (" +
                                    std::to_string(written) + " written)");
}

}  // namespace

void addSnapshotCommand(CLI::App& root) {
  struct Args {
    SnapshotArgs snap;
    std::string jobs;
    std::vector<std::string> backends{"egl"};
    int threads = 0;
    bool empty_scene = false, timings = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = root.add_subcommand("snapshot", "Render the real and dual views to a PNG (headless, EGL)");
  cmd->add_option("FILE", a->snap.mesh, "Mesh file (OBJ, STL, PLY, OFF, glTF/glb)");
  cmd->add_option("-o,--output", a->snap.output, "PNG to write (written whole or not at all)");
  addSnapshotOptions(*cmd, a->snap);
  cmd->add_option("--backend", a->backends, "Context backends to try in order (egl, glfw)")->delimiter(',');
  cmd->add_option("--jobs", a->jobs,
                  "JSON Lines file, one snapshot a line ({\"mesh\": M, \"output\": O, …} with the options' names, "
                  "README \"Snapshot batches\"): all through one GL context, models prepared in parallel; a failed "
                  "line is reported as FILE:LINE and the rest go on");
  cmd->add_option("--threads", a->threads, "With --jobs: threads preparing models and scenes (0: up to 4)")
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
    requireRange("--threads", a->threads, 0, OptionLimits{}.max_threads);
    if (!a->jobs.empty()) {
      if (!a->snap.mesh.empty() || !a->snap.output.empty() || a->timings || a->empty_scene)
        throw Error("--jobs", "takes every snapshot from the file: give no FILE, -o, --timings or --empty-scene");
      runJobs(a->jobs, a->threads, a->backends);
      return;
    }
    if (a->snap.output.empty()) throw Error("snapshot", "-o,--output is required (or --jobs FILE)");
    SnapshotTimings times;
    SnapshotState state = resolveSnapshotArgs(a->snap);
    render::SnapshotOptions& o = state.options;
    o.frame.profile = a->timings;  // separates the readback from the drawing before it
    checkSnapshotOutput(a->snap.output);
    if (a->empty_scene) {
      auto context = render::createContext({a->backends});
      render::Renderer renderer;
      render::Scene empty;
      render::GpuScene gpu(empty);
      render::ViewDraw d{&empty, &gpu, render::fitCamera(o.rotation, 1, double(o.width) / o.height),
                         {0, 0, o.width, o.height}};
      render::FrameOptions fo = o.frame;
      fo.width = o.width, fo.height = o.height, fo.samples = o.samples;
      render::writePng(a->snap.output, renderer.render({d}, fo).color);
      return;
    }
    if (state.mesh.empty()) throw Error("snapshot", "FILE is required (or --empty-scene, or --jobs FILE)");
    // The model (and the plan) load on a second thread while this one starts the GL context and,
    // while the model is still loading, renders a small model with the same options, so that
    // llvmpipe compiles its shader variants and the framebuffers exist before the real scene
    // arrives: the import overlaps the start-up instead of following it. An error of either
    // thread is reported as before, nothing written.
    std::future<PreparedSnapshot> job = std::async(std::launch::async, [&]() {
      std::shared_ptr<const DualModel> model = loadSnapshotModel(state, &times.import, &times.model);
      PrepareTimes pt;
      PreparedSnapshot p = prepareSnapshot(state, std::move(model), planFor, &pt);
      times.plan = pt.plan;
      times.scenes = pt.scenes;
      return p;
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
      job.wait();  // the loader reads `state`; it must finish before it goes
      throw;
    }
    render::Renderer& renderer = *renderer_slot;
    Clock::time_point t = Clock::now();
    PreparedSnapshot prepared = job.get();
    times.wait = SnapshotTimings::ms(t, Clock::now());
    if (!prepared.note.empty()) std::cerr << prepared.note << "\n";
    if (state.pair) std::cout << prepared.caption << "\n";

    printFontNote();
    t = Clock::now();
    render::Snapshot snap = renderPrepared(renderer, prepared, state);
    times.readback = readbackMs(snap.frame);
    times.frame = SnapshotTimings::ms(t, Clock::now()) - times.readback;
    t = Clock::now();
    render::writePng(a->snap.output, snap.frame.color);
    times.png = SnapshotTimings::ms(t, Clock::now());
    times.total = SnapshotTimings::ms(start, Clock::now());
    if (a->timings) std::cerr << times.line() << "\n";
    std::cout << "wrote " << a->snap.output << " (" << o.width << "x" << o.height << ", " << context->backend()
              << ")\n";
  });
}

}  // namespace dg::app
