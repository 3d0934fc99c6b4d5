#include "viewer/origin_job.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <exception>

#include "core/dualization_origin.h"

namespace dg::viewer {

OriginOutcome computeOrigin(const OriginRequest& r, std::shared_ptr<DualModel> reuse) {
  const auto t0 = std::chrono::steady_clock::now();
  OriginOutcome out;
  out.request = r;
  try {
    // A copy of a 100 k-face model costs more than everything else here (each face's loops are
    // their own allocations): a model no one else holds any more is moved on in place instead.
    std::shared_ptr<DualModel> m = reuse ? std::move(reuse) : std::make_shared<DualModel>(*r.base);
    moveDualizationOrigin(*m, r.origin_in_file, r.unit);
    if (r.scenes) {
      auto sc = std::make_shared<std::array<render::Scene, 2>>();
      (*sc)[0] = render::buildRealScene(*m, {}, realSceneOptions(*r.scenes));
      (*sc)[1] = render::buildDualScene(*m, {}, dualSceneOptions(*r.scenes));
      out.scenes = std::move(sc);
    }
    out.counts = countPairSets(*m, r.gripper);
    out.model = std::move(m);
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  out.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

OriginJob::OriginJob(int nice) : nice_(nice), thread_([this](std::stop_token s) { loop(s); }) {}

OriginJob::~OriginJob() {
  thread_.request_stop();
  wake_.notify_all();
}  // the jthread joins

void OriginJob::submit(OriginRequest request) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    waiting_ = std::move(request);
  }
  wake_.notify_all();
}

void OriginJob::cancel() {
  std::lock_guard<std::mutex> lock(mutex_);
  waiting_.reset();
  done_.reset();
}

std::optional<OriginOutcome> OriginJob::take() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::optional<OriginOutcome> out = std::move(done_);
  done_.reset();
  return out;
}

bool OriginJob::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return working_ || waiting_.has_value();
}

void OriginJob::loop(std::stop_token stop) {
  // Best effort: a refusal (a sandbox) leaves the thread at the default priority.
  if (nice_ > 0) (void)setpriority(PRIO_PROCESS, id_t(syscall(SYS_gettid)), nice_);
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop.stop_requested()) {
    if (!wake_.wait(lock, stop, [&] { return waiting_.has_value(); })) break;
    OriginRequest r = std::move(*waiting_);
    waiting_.reset();
    working_ = true;
    lock.unlock();
    // The models this worker made for the same base that nobody holds now (the UI swapped past
    // them) are moved on in place; the pool keeps at most three (shown, in transit, in work).
    std::shared_ptr<DualModel> reuse;
    std::erase_if(pool_, [&](const Pooled& p) { return p.base != r.base; });
    for (const Pooled& p : pool_)
      if (p.model.use_count() == 1) reuse = p.model;
    if (!reuse && pool_.size() >= 3) pool_.erase(pool_.begin());
    OriginOutcome out = computeOrigin(r, reuse);
    if (out.model && !reuse) pool_.push_back({r.base, std::const_pointer_cast<DualModel>(out.model)});
    lock.lock();
    working_ = false;
    // A request cancelled meanwhile still lands; the caller tells outcomes apart by serial.
    done_ = std::move(out);
  }
}

}  // namespace dg::viewer
