#pragma once
// Headless snapshots of a model: the real view, the dual view, or both side by side with the
// same rotation about the origin and each its own zoom. Screenshot options are one struct.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "render/model_scene.h"
#include "render/renderer.h"

namespace dg::render {

enum class ViewMode { Both, Real, Dual };

struct SnapshotOptions {
  int width = 1600, height = 800;  // pixels of the whole image
  int samples = 4;                 // MSAA
  ViewMode view = ViewMode::Both;
  Rotation rotation;               // shared by both views
  std::optional<double> distance;  // real-view camera distance (model units); unset: fit
  double real_zoom = 1, dual_zoom = 1;
  bool orthographic = false;       // parallel projection in both views (render/camera.h)
  RealSceneOptions real;
  DualSceneOptions dual;
  // Background, text scale, legend placement (size and samples above win). With the legend in a
  // corner and every corner over geometry, the view is drawn smaller and moved away from the
  // legend until the legend covers nothing (at most three times; views of at least 320 pixels).
  FrameOptions frame;
  // The ID image in Snapshot::frame (picking, tests). False: the ID pass runs only where a
  // label's visibility needs it, which spares a second draw of every triangle.
  bool ids = true;
};

constexpr int kMinSnapshotSide = 16;
constexpr int kMaxSnapshotSide = 8192;

// Throws dg::Error for a size outside kMinSnapshotSide..kMaxSnapshotSide, bad samples or zoom,
// before any GL work is done.
void validateSnapshotOptions(const SnapshotOptions& options);

struct Snapshot {
  Frame frame;                       // colour image, ID image, one ViewTransform per view
  std::optional<ViewTransform> real, dual;
};

// The scenes of a snapshot (those its view mode shows), built on the CPU: no GL, so any thread.
struct SnapshotScenes {
  std::optional<Scene> real, dual;
};
SnapshotScenes buildSnapshotScenes(const DualModel& model, const Overlay& overlay,
                                   const SnapshotOptions& options);

// Uploads and renders built scenes with `renderer` (its context current). `before_resolve`
// draws extra content (ImGui panels) over the finished views.
Snapshot renderSnapshot(Renderer& renderer, const SnapshotScenes& scenes,
                        const SnapshotOptions& options,
                        const std::function<void()>& before_resolve = {});

// Both steps: builds the scenes and renders them.
Snapshot renderSnapshot(Renderer& renderer, const DualModel& model, const Overlay& overlay,
                        const SnapshotOptions& options,
                        const std::function<void()>& before_resolve = {});

// The 2-D mode for a polygon's model (core/polygon.h, render/plane_scene.h): both views drawn as
// the plane, seen along its normal (the model's +z: turntable azimuth 0, elevation 0) in
// parallel projection. Every other option is kept.
void usePlaneView(SnapshotOptions& options);

// "both", "real", "dual" as a ViewMode; nullopt for any other text.
std::optional<ViewMode> parseViewMode(const std::string& text);

}  // namespace dg::render
