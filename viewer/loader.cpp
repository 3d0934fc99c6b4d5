#include "viewer/loader.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <chrono>
#include <exception>

namespace dg::viewer {

namespace {
double now() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}
}  // namespace

ModelLoader::~ModelLoader() {
  for (Worker& w : workers_) w.thread.request_stop();
  workers_.clear();  // each jthread joins
}

void ModelLoader::start(Request request) {
  cancel();
  reap();
  auto slot = std::make_shared<Slot>();
  current_ = slot;
  current_path_ = request.path;
  started_ = now();
  const int nice = nice_;
  std::jthread t([slot, request = std::move(request), nice](std::stop_token stop) {
    // Best effort: a refusal (a sandbox) leaves the thread at the default priority.
    if (nice > 0) (void)setpriority(PRIO_PROCESS, id_t(syscall(SYS_gettid)), nice);
    const double t0 = now();
    Outcome out;
    out.request = request;
    try {
      auto mesh = std::make_shared<const LoadedMesh>(loadMesh(request.path, request.load));
      if (stop.stop_requested()) {
        out.error = request.path + ": load cancelled";
      } else {
        out.model = std::make_shared<const DualModel>(buildDualModel(*mesh, request.model));
        out.mesh = std::move(mesh);
        if (request.scenes && !stop.stop_requested()) {
          auto sc = std::make_shared<std::array<render::Scene, 2>>();
          (*sc)[0] = render::buildRealScene(*out.model, {}, realSceneOptions(*request.scenes));
          (*sc)[1] = render::buildDualScene(*out.model, {}, dualSceneOptions(*request.scenes));
          out.scenes = std::move(sc);
        }
      }
    } catch (const std::exception& e) {
      out.error = e.what();
      if (out.error.empty()) out.error = request.path + ": the load failed";
    }
    out.seconds = now() - t0;
    slot->out = std::move(out);
    slot->done.store(true, std::memory_order_release);
  });
  workers_.push_back({std::move(slot), std::move(t)});
}

void ModelLoader::cancel() {
  if (!current_) return;
  for (Worker& w : workers_)
    if (w.slot == current_) w.thread.request_stop();
  current_.reset();
  current_path_.clear();
}

double ModelLoader::seconds() const { return current_ ? now() - started_ : 0; }

std::optional<ModelLoader::Outcome> ModelLoader::take() {
  reap();
  if (!current_ || !current_->done.load(std::memory_order_acquire)) return std::nullopt;
  std::optional<Outcome> out = std::move(current_->out);
  current_.reset();
  current_path_.clear();
  reap();
  return out;
}

int ModelLoader::working() {
  reap();
  return int(workers_.size());
}

void ModelLoader::reap() {
  for (size_t k = 0; k < workers_.size();) {
    if (workers_[k].slot->done.load(std::memory_order_acquire)) {
      workers_[k].thread.join();
      workers_.erase(workers_.begin() + std::ptrdiff_t(k));
    } else {
      ++k;
    }
  }
}

}  // namespace dg::viewer
