#include "viewer/origin_job.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>

#include "core/dualization_origin.h"

namespace dg::viewer {

OriginOutcome computeOrigin(const OriginRequest& r, std::shared_ptr<DualModel> reuse,
                            const std::function<bool()>& skip_counts, std::shared_ptr<render::Scene> scene_storage) {
  using clock = std::chrono::steady_clock;
  auto ms = [](clock::time_point a, clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
  const auto t0 = clock::now();
  OriginOutcome out;
  out.request = r;
  try {
    // A copy of a 100 k-face model costs more than everything else here (each face's loops are
    // their own allocations): a model no one else holds any more is moved on in place instead.
    std::shared_ptr<DualModel> m = reuse ? std::move(reuse) : std::make_shared<DualModel>(*r.base);
    moveDualizationOrigin(*m, r.origin_in_file, r.unit);
    const auto t1 = clock::now();
    out.move_ms = ms(t0, t1);
    if (r.scenes) {
      out.dual_scene = scene_storage ? std::move(scene_storage) : std::make_shared<render::Scene>();
      render::buildDualScene(*out.dual_scene, *m, {}, dualSceneOptions(*r.scenes));
    }
    const auto t2 = clock::now();
    out.scene_ms = ms(t1, t2);
    if (r.counts && (!skip_counts || !skip_counts())) out.counts = countPairSets(*m, r.gripper);
    out.counts_ms = ms(t2, clock::now());
    out.model = std::move(m);
  } catch (const std::exception& e) {
    out.error = e.what();
  }
  out.ms = ms(t0, clock::now());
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
  prepare_.reset();
  counts_waiting_.reset();
  counts_done_.reset();
}

void OriginJob::prepare(std::shared_ptr<const DualModel> base) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    prepare_ = std::move(base);
  }
  wake_.notify_all();
}

void OriginJob::submitCounts(CountsRequest request) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    counts_waiting_ = std::move(request);
  }
  wake_.notify_all();
}

std::optional<CountsOutcome> OriginJob::takeCounts() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::optional<CountsOutcome> out = std::move(counts_done_);
  counts_done_.reset();
  return out;
}

bool OriginJob::originBusy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return working_ || waiting_.has_value() || done_.has_value();
}

std::optional<OriginOutcome> OriginJob::takeWithin(std::chrono::milliseconds limit) {
  std::unique_lock<std::mutex> lock(mutex_);
  landed_.wait_for(lock, limit, [&] { return done_.has_value() || !(computing_origin_ || waiting_.has_value()); });
  std::optional<OriginOutcome> out = std::move(done_);
  done_.reset();
  return out;
}

std::optional<OriginOutcome> OriginJob::take() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::optional<OriginOutcome> out = std::move(done_);
  done_.reset();
  return out;
}

bool OriginJob::busy() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return working_ || waiting_.has_value() || done_.has_value() || counting_ || counts_waiting_.has_value() ||
         counts_done_.has_value();
}

void OriginJob::loop(std::stop_token stop) {
  // Best effort: a refusal (a sandbox) leaves the thread at the default priority.
  if (nice_ > 0) (void)setpriority(PRIO_PROCESS, id_t(syscall(SYS_gettid)), nice_);
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop.stop_requested()) {
    if (!wake_.wait(lock, stop, [&] { return waiting_.has_value() || counts_waiting_.has_value() || prepare_; })) break;
    if (!waiting_ && !counts_waiting_) {
      // Copies ahead of a drag, one at a time, while no request waits.
      const std::shared_ptr<const DualModel> base = std::move(prepare_);
      prepare_.reset();
      working_ = true;
      std::erase_if(pool_, [&](const Pooled& p) { return p.base != base; });
      for (;;) {
        int free = 0;
        for (const Pooled& p : pool_) free += p.model.use_count() == 1;
        if (free >= 2 || pool_.size() >= 3 || waiting_ || stop.stop_requested()) break;
        lock.unlock();
        std::shared_ptr<DualModel> copy;
        try {
          copy = std::make_shared<DualModel>(*base);
        } catch (const std::exception&) {
        }  // out of memory: the drag's steps copy as they need (and say so if they cannot)
        lock.lock();
        if (!copy) break;
        pool_.push_back({base, std::move(copy)});
      }
      if (waiting_ && !prepare_) prepare_ = base;  // the rest once the request is done
      working_ = false;
      continue;
    }
    if (!waiting_) {
      // Counts on their own only when no origin waits: the drag's next step goes first.
      CountsRequest c = std::move(*counts_waiting_);
      counts_waiting_.reset();
      counting_ = true;
      lock.unlock();
      const auto t0 = std::chrono::steady_clock::now();
      std::optional<CountsOutcome> out;
      try {
        out = CountsOutcome{c, countPairSets(*c.model, c.gripper), 0};
        out->ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        out->request.model.reset();  // the model goes back to whoever holds it (the pool may reuse it)
      } catch (const std::exception&) {
        out.reset();  // the panel keeps the last counts; pairCounts(true) says why
      }
      c.model.reset();
      lock.lock();
      counting_ = false;
      if (out) counts_done_ = std::move(out);
      continue;
    }
    OriginRequest r = std::move(*waiting_);
    waiting_.reset();
    working_ = computing_origin_ = true;
    lock.unlock();
    // The models this worker made for the same base that nobody holds now (the UI swapped past
    // them) are moved on in place; the pool keeps at most three (shown, in transit, in work).
    std::shared_ptr<DualModel> reuse;
    std::erase_if(pool_, [&](const Pooled& p) { return p.base != r.base; });
    for (const Pooled& p : pool_)
      if (p.model.use_count() == 1) reuse = p.model;
    if (!reuse && pool_.size() >= 3) pool_.erase(pool_.begin());
    // The same for the dual scenes (any base: the scene is written whole).
    std::shared_ptr<render::Scene> scene;
    if (r.scenes) {
      for (const auto& p : scene_pool_)
        if (p.use_count() == 1) scene = p;
      if (!scene) {
        if (scene_pool_.size() >= 3) scene_pool_.erase(scene_pool_.begin());
        scene_pool_.push_back(scene = std::make_shared<render::Scene>());
      }
    }
    // The last holder's release (the window's) is ordered before what follows.
    std::atomic_thread_fence(std::memory_order_acquire);
    // The FPO counts (suitablePairs, about half the work on a large model) only for the
    // latest origin: while a newer request waits, this outcome goes without them.
    OriginOutcome out = computeOrigin(r, reuse, [&] {
      std::lock_guard<std::mutex> l(mutex_);
      return waiting_.has_value();
    }, std::move(scene));
    if (out.model && !reuse) pool_.push_back({r.base, std::const_pointer_cast<DualModel>(out.model)});
    lock.lock();
    working_ = computing_origin_ = false;
    // A request cancelled meanwhile still lands; the caller tells outcomes apart by serial.
    done_ = std::move(out);
    landed_.notify_all();
  }
}

}  // namespace dg::viewer
