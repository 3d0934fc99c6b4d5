#pragma once
// Many snapshots through one GL context: the context and the shaders start once, a small pool
// of threads loads the models and prepares the scenes (one model for all states of the same
// mesh, body, rest face and origin; one plan for those with the same gripper too), and the
// calling thread renders them in order. Each image is what `snapshot` alone renders for the
// same state, byte for byte (app/snapshot_job.h: both use the same steps).
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "app/snapshot_job.h"

namespace dg::app {

struct BatchOptions {
  int threads = 0;  // preparing threads; 0: min(hardware threads, 4)
  std::vector<std::string> backends = {"egl"};  // render/context.h
};

struct BatchCallbacks {
  // State i rendered (called on the calling thread, in order). An exception it throws fails
  // state i as `failed` reports it, unless it is to stop the batch (throw from `failed`).
  std::function<void(size_t i, const PreparedSnapshot& prepared, const render::Snapshot& snapshot)> done;
  // State i failed: its model, plan, scenes or rendering threw `message` (one line, the
  // error's own words). The batch goes on with i + 1; an exception thrown here stops it (the
  // threads are joined first) and leaves renderBatch.
  std::function<void(size_t i, const std::string& message)> failed;
  // Once, after the context exists: its backend ("egl-surfaceless", …).
  std::function<void(const std::string& backend)> started;
};

// Renders every state in order. Throws dg::Error when no context can be created (nothing is
// rendered then) and whatever `failed` throws.
void renderBatch(const std::vector<SnapshotState>& states, const BatchOptions& options,
                 const BatchCallbacks& callbacks);

}  // namespace dg::app
