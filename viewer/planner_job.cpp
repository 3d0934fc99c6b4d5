#include "viewer/planner_job.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <chrono>
#include <exception>

#include "core/error.h"

namespace dg::viewer {

namespace {
double now() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}
}  // namespace

PlannerJob::~PlannerJob() {
  cancel();
  join();
}

void PlannerJob::join() {
  if (thread_.joinable()) thread_.join();
}

void PlannerJob::cancel() { cancel_.store(true); }

double PlannerJob::seconds() const {
  const double f = finished_.load();
  return (f >= 0 ? f : now()) - started_;
}

void PlannerJob::start(std::shared_ptr<const DualModel> model, const GripperParams& gripper,
                       const PlannerOptions& options) {
  cancel();
  join();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_.reset();
  }
  cancel_.store(false);
  progress_.store(0);
  started_ = now();
  finished_.store(-1);
  running_.store(true);
  thread_ = std::thread([this, model = std::move(model), gripper, options] {
    // Lower this thread's priority; the planner's worker threads inherit it. Best effort: a
    // refusal (a sandbox) leaves it at the default.
    if (nice_ > 0) (void)setpriority(PRIO_PROCESS, id_t(syscall(SYS_gettid)), nice_);
    Outcome out{model, gripper, options, std::nullopt, "", 0};
    try {
      out.result = plan(*model, gripper, options, [this](double f) { progress_.store(f); }, &cancel_);
    } catch (const std::exception& e) {
      out.error = e.what();
    }
    finished_.store(now());
    out.seconds = finished_.load() - started_;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = std::move(out);
    }
    running_.store(false);
  });
}

std::optional<PlannerJob::Outcome> PlannerJob::take() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::optional<Outcome> out = std::move(done_);
  done_.reset();
  if (out && thread_.joinable()) thread_.join();
  return out;
}

}  // namespace dg::viewer
