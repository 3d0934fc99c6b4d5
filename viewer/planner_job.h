#pragma once
// The planner run in a background thread for the viewer: start, progress, cancel, and the
// result (or the error) collected on the UI thread. The job owns what it reads (a shared model
// and copies of the gripper and options), so the UI may open another model meanwhile.
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "core/planner.h"

namespace dg::viewer {

class PlannerJob {
public:
  // `nice`: the planner's threads run at this nice value (Linux: per thread, inherited by the
  // threads the planner starts), so the UI thread and the GL driver's threads stay responsive.
  explicit PlannerJob(int nice = 10) : nice_(nice) {}
  ~PlannerJob();  // cancels and joins: closing the window while planning exits cleanly
  PlannerJob(const PlannerJob&) = delete;
  PlannerJob& operator=(const PlannerJob&) = delete;

  // Starts a run (cancelling and joining any previous one first).
  void start(std::shared_ptr<const DualModel> model, const GripperParams& gripper, const PlannerOptions& options);
  void cancel();           // asks the running job to stop; the partial result still arrives
  bool running() const { return running_.load(); }
  double progress() const { return progress_.load(); }  // [0, 1]
  double seconds() const;  // since start (final duration once done)

  struct Outcome {
    std::shared_ptr<const DualModel> model;
    GripperParams gripper;
    PlannerOptions options;
    std::optional<PlanResult> result;  // empty when the planner threw
    std::string error;                 // the dg::Error text when it threw
    double seconds = 0;
  };
  // The finished run's outcome, once (nullopt while running or when already taken).
  std::optional<Outcome> take();

private:
  void join();
  int nice_ = 10;
  std::thread thread_;
  std::atomic<bool> running_{false}, cancel_{false};
  std::atomic<double> progress_{0};
  std::mutex mutex_;
  std::optional<Outcome> done_;
  double started_ = 0;
  std::atomic<double> finished_{-1};
};

}  // namespace dg::viewer
