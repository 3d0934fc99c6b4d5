#pragma once
// Moving the dualization origin off the UI thread (§3.2, core/dualization_origin.h): one worker
// thread re-dualizes a copy of the model for the requested origin, counts the suitable pairs by
// FPO set unless told not to and, when asked, builds the dual scene, so that the UI thread only
// swaps the model in and uploads. While it works, newer requests replace the waiting one: the
// latest request wins and the ones in between are never computed (a drag sends one per frame).
// The same thread counts a model's FPO sets on their own and copies a model ahead of a drag.
#include <array>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

#include "core/dual_model.h"
#include "core/gripper.h"
#include "render/model_scene.h"
#include "viewer/overlays.h"
#include "viewer/settings.h"

namespace dg::viewer {

// What the origin panel shows and the swap needs, for one origin.
struct OriginRequest {
  std::shared_ptr<const DualModel> base;  // the model as built; every move starts from it
  std::optional<Vec3> origin_in_file;     // nullopt: the volume centroid (moved off a plane)
  std::string unit;                       // for the refusal's line
  GripperParams gripper;                  // for the FPO counts
  // Build the dual scene for these toggles. Only the dual one: the real view's geometry does not
  // depend on the origin (it translates with the model frame), so the viewer keeps it.
  std::optional<DisplayToggles> scenes;
  long long serial = 0;                   // the caller's count, to tell outcomes apart
  // False: no FPO counts (a drag: they follow when it rests, OriginJob::submitCounts).
  bool counts = true;
};
// The FPO counts of one model, asked for on their own (the model shown once a drag rests).
struct CountsRequest {
  std::shared_ptr<const DualModel> model;
  GripperParams gripper;
  long long generation = 0;  // the caller's name for the model, to tell outcomes apart
};
struct CountsOutcome {
  CountsRequest request;
  PairSetCounts counts;
  double ms = 0;
};
struct OriginOutcome {
  OriginRequest request;
  std::shared_ptr<const DualModel> model;  // null when the origin was refused
  // The FPO counts; absent when skip_counts said a newer request waits (a drag: the counts of
  // the latest origin come with the last outcome).
  std::optional<PairSetCounts> counts;
  std::shared_ptr<render::Scene> dual_scene;  // when requested
  std::string error;                          // the refusal (dg::Error text)
  double ms = 0;                              // the work, wall clock
  double move_ms = 0, scene_ms = 0, counts_ms = 0;  // its steps
};

// The work itself, on whichever thread calls it: a copy of the base (or `reuse`, a model made
// from the same base that no one else holds, moved on in place: rounding then adds up by about
// one ulp of the offsets per move), moveDualizationOrigin, the dual scene when requested
// (written into `scene_storage` when given, a scene no one else holds: render::buildDualScene
// into its storage), and suitablePairs unless `skip_counts` returns true when asked (after
// the scene).
OriginOutcome computeOrigin(const OriginRequest& request, std::shared_ptr<DualModel> reuse = nullptr,
                            const std::function<bool()>& skip_counts = {},
                            std::shared_ptr<render::Scene> scene_storage = nullptr);

class OriginJob {
public:
  // `nice`: the worker runs at this nice value (Linux: per thread); 0 by default, since a drag
  // waits for it (the UI thread only polls, so it does not compete for long).
  explicit OriginJob(int nice = 0);
  ~OriginJob();  // stops and joins the worker
  OriginJob(const OriginJob&) = delete;
  OriginJob& operator=(const OriginJob&) = delete;

  void submit(OriginRequest request);  // replaces a request not yet started
  void cancel();                       // drops the waiting requests and any finished outcomes
  // The newest finished outcome not taken yet (an older one is dropped when a newer lands).
  std::optional<OriginOutcome> take();
  // The same, first waiting up to `limit` while an origin request waits or is being computed
  // (not for copies or counts): a drag's frame shows the step it sent last frame when that
  // lands in time. Returns at once when nothing is in flight.
  std::optional<OriginOutcome> takeWithin(std::chrono::milliseconds limit);
  // Copies `base` ahead of a drag while nothing else waits, until two copies no one holds are
  // ready (a copy of a 100 k-face model takes longer than a dual scene: a drag that had to
  // wait for them would start half a second late, and once more at its second and third step).
  void prepare(std::shared_ptr<const DualModel> base);
  // Counts on their own, after any origin request (which goes first); replaces one not started.
  void submitCounts(CountsRequest request);
  std::optional<CountsOutcome> takeCounts();
  // A request of either kind waits, is being computed or its outcome is not taken yet, or
  // copies are being made.
  bool busy() const;
  bool originBusy() const;             // the same for origin requests only (copies included)

private:
  void loop(std::stop_token stop);
  mutable std::mutex mutex_;
  std::condition_variable_any wake_;
  std::condition_variable_any landed_;  // an origin outcome is done (takeWithin)
  bool computing_origin_ = false;       // an origin request is in work (not copies, not counts)
  std::optional<OriginRequest> waiting_;
  std::optional<OriginOutcome> done_;
  std::optional<CountsRequest> counts_waiting_;
  std::optional<CountsOutcome> counts_done_;
  std::shared_ptr<const DualModel> prepare_;
  bool working_ = false, counting_ = false;
  struct Pooled {
    std::shared_ptr<const DualModel> base;
    std::shared_ptr<DualModel> model;
  };
  std::vector<Pooled> pool_;  // the worker's own models (only the worker thread touches it)
  // Its dual scenes: one the window has let go of (it swaps the storage of the scene it showed
  // into the one it takes) is written again in place, without allocating.
  std::vector<std::shared_ptr<render::Scene>> scene_pool_;
  int nice_;
  std::jthread thread_;  // last: it starts after the members it reads exist
};

}  // namespace dg::viewer
