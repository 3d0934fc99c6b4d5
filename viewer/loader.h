#pragma once
// Opening a mesh for the viewer off the UI thread: the import (loadMesh) and buildDualModel run
// on a std::jthread (and, when asked, the first real and dual scenes); the UI thread polls for
// the outcome and swaps the model in itself (GPU uploads stay on the UI thread). A newer
// request supersedes the pending one and cancel()
// drops it: either one's outcome is discarded when it arrives. Each thread owns all it touches
// (its request by value and a result slot shared with the loader), so a superseded load may
// finish in the background; stop is requested between the import and the build, and the
// destructor requests it on every thread and joins them (no thread outlives the viewer).
#include <array>
#include <atomic>
#include <memory>
#include <optional>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

#include "viewer/settings.h"
#include "core/dual_model.h"
#include "core/mesh.h"
#include "render/model_scene.h"

namespace dg::viewer {

class ModelLoader {
public:
  struct Request {
    std::string path;
    LoadOptions load;
    ModelOptions model;
    // When set, the real and dual scenes for these toggles (no plan overlay) are built on the
    // thread too, so the swap on the UI thread only uploads them.
    std::optional<DisplayToggles> scenes;
  };
  struct Outcome {
    Request request;
    std::shared_ptr<const LoadedMesh> mesh;  // mesh and model both set on success
    std::shared_ptr<const DualModel> model;
    std::shared_ptr<std::array<render::Scene, 2>> scenes;  // real, dual (when requested)
    std::string error;                       // the dg::Error text on failure
    double seconds = 0;                      // import + build, wall clock
  };

  // `nice`: the loading threads run at this nice value (Linux: per thread, inherited by the
  // threads buildDualModel starts), so the UI thread keeps its core.
  explicit ModelLoader(int nice = 10) : nice_(nice) {}
  ~ModelLoader();
  ModelLoader(const ModelLoader&) = delete;
  ModelLoader& operator=(const ModelLoader&) = delete;

  void start(Request request);  // supersedes the pending load (its outcome is discarded)
  void cancel();                // discards the pending load; nothing happens when none is
  bool pending() const { return current_ != nullptr; }  // started, not yet taken or cancelled
  const std::string& pendingPath() const { return current_path_; }
  double seconds() const;       // since the pending load started (0 when none)
  // The pending load's outcome once it has finished (once; nullopt before).
  std::optional<Outcome> take();
  // Threads still working, superseded and cancelled ones included.
  int working();

private:
  struct Slot {
    std::atomic<bool> done{false};
    Outcome out;  // written by the thread before `done` is set
  };
  struct Worker {
    std::shared_ptr<Slot> slot;
    std::jthread thread;
  };
  void reap();  // joins the finished threads (each join returns at once)

  int nice_ = 10;
  std::vector<Worker> workers_;
  std::shared_ptr<Slot> current_;
  std::string current_path_;
  double started_ = 0;
};

}  // namespace dg::viewer
