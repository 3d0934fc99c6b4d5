#pragma once
// One snapshot, whoever asks for it: the `snapshot` command, a line of a jobs file
// (`snapshot --jobs`) and each frame of `animate` all go through the same three steps here —
// load the model, prepare the scenes (plan, pose overlay, highlights; CPU only, any thread),
// render them with a renderer whose context is current — so the same request gives the same
// PNG bytes on every path.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/gripper_io.h"
#include "core/dual_model.h"
#include "core/planner.h"
#include "render/renderer.h"
#include "render/snapshot.h"

namespace dg::app {

// A snapshot's options as text and numbers, as the command line and a jobs-file line give them
// (README, "Snapshot batches", names each field). resolveSnapshotArgs checks them.
struct SnapshotArgs {
  std::string mesh, output;
  std::string size = "1600x800", view = "both", camera, legend = "corner", origin;
  std::vector<std::string> highlight;
  std::optional<int> rest, body;
  int samples = 4, point = 0;
  std::optional<std::string> pair;
  double roll = 0;
  GripperChoice gripper;
  double zoom = 1, dual_zoom = 1;
  bool hull = false, info_box = false, face_colors = false, no_compress = false, no_labels = false,
       no_table = false, ortho = false;
};

// Everything that decides one image, checked: the state a frame source (an animation, later a
// lesson) produces and the renderer draws. No output path.
struct SnapshotState {
  std::string mesh;
  ModelOptions model;              // rest face, body, dualization origin (file frame)
  render::SnapshotOptions options;  // size, view, camera, zoom, toggles
  std::optional<std::string> pair;  // the plan's pair K or faces "A,F"; unset: no pose
  int point = 0;
  double roll_deg = 0;
  GripperChoice gripper;
  std::vector<std::string> highlight;
  bool info_box = false;
  // Fit each view to this radius about the origin (model units) instead of its scene's own:
  // the frames of one animation share one camera (and one legend placement rule), so the
  // object keeps its size while the gripper's reach changes. Unset: the scene's radius.
  std::optional<double> fit_real, fit_dual;
};

// Adds every snapshot option except FILE and -o to `cmd`, bound to `args` (snapshot, animate).
void addSnapshotOptions(CLI::App& cmd, SnapshotArgs& args);

// Checks `args` (size, view, camera, legend, ranges; not the mesh or the output) and resolves
// them into a state. Throws dg::Error naming the option ("--size", "--camera", …) and the problem.
SnapshotState resolveSnapshotArgs(const SnapshotArgs& args);

// Throws dg::Error(out, problem) unless `out` can be written as a PNG (its folder exists and
// is writable; not a directory, device, FIFO or symlink; core/output_file.h).
void checkSnapshotOutput(const std::string& out);

// The model a state draws: the same file, body, rest face and origin give the same model.
std::string modelKey(const SnapshotState& state);
// The plan a state's pose comes from: its model and gripper.
std::string planKey(const SnapshotState& state);

// Loads the mesh and builds its dual model. `import_ms`, `model_ms` (when given) receive the
// two steps' milliseconds.
std::shared_ptr<const DualModel> loadSnapshotModel(const SnapshotState& state, double* import_ms = nullptr,
                                                   double* model_ms = nullptr);

// The plan of `model` with `gripper` (the default planner options: those `plan` uses).
using PlanSource = std::function<std::shared_ptr<const PlanResult>(const DualModel&, const GripperParams&)>;
std::shared_ptr<const PlanResult> planFor(const DualModel& model, const GripperParams& gripper);

// --pair's text as an index into plan.pairs: K (the rank, 0-based) or two faces "A,F" (names or
// ids) of a suitable pair. Throws dg::Error("--pair", problem) for anything else.
int pairIndex(const std::string& text, const DualModel& model, const PlanResult& plan);

// A state's scenes, built on the CPU (any thread): with a pair, the plan (from `plans`), the
// pose's verdict and its overlay, whose caption is kept; then the highlights.
struct PreparedSnapshot {
  std::shared_ptr<const DualModel> model;
  render::SnapshotScenes scenes;
  std::string caption;  // the pose's verdict in words (with a pair), else empty
  std::string note;     // the default gripper's note line, else empty
};
struct PrepareTimes {
  double plan = 0, scenes = 0;  // milliseconds
};
PreparedSnapshot prepareSnapshot(const SnapshotState& state, std::shared_ptr<const DualModel> model,
                                 const PlanSource& plans = planFor, PrepareTimes* times = nullptr);

// Renders prepared scenes with `renderer` (its context current); with info_box, ImGui's box of
// the model's counts over them.
render::Snapshot renderPrepared(render::Renderer& renderer, const PreparedSnapshot& prepared,
                                const SnapshotState& state);

}  // namespace dg::app
