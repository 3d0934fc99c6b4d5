#include "app/snapshot_batch.h"

#include <algorithm>
#include <condition_variable>
#include <future>
#include <map>
#include <mutex>
#include <new>
#include <optional>
#include <thread>

#include "core/error.h"
#include "render/context.h"

namespace dg::app {

namespace {

// Values made once per key and shared by every state that asks for it: the first to ask makes
// it, the others wait for the same result (or the same exception). An entry goes when the last
// state that needs it has taken it, so a long batch holds only the models it still needs.
template <class V>
class SharedOnce {
public:
  // `uses[key]`: how many takes the key will see.
  explicit SharedOnce(std::map<std::string, int> uses) : uses_(std::move(uses)) {}

  template <class Make>
  std::shared_ptr<const V> take(const std::string& key, Make make) {
    std::shared_future<std::shared_ptr<const V>> f;
    std::optional<std::promise<std::shared_ptr<const V>>> mine;
    {
      std::lock_guard<std::mutex> lock(mu_);
      auto it = entries_.find(key);
      if (it == entries_.end()) {
        mine.emplace();
        it = entries_.emplace(key, mine->get_future().share()).first;
      }
      f = it->second;
      if (--uses_[key] <= 0) entries_.erase(key);  // f keeps the value alive for this take
    }
    if (mine) {
      try {
        mine->set_value(make());
      } catch (...) {
        mine->set_exception(std::current_exception());
      }
    }
    return f.get();
  }

private:
  std::mutex mu_;
  std::map<std::string, int> uses_;
  std::map<std::string, std::shared_future<std::shared_ptr<const V>>> entries_;
};

std::string messageOf(std::exception_ptr e) {
  try {
    std::rethrow_exception(e);
  } catch (const Error& x) {
    return oneLine(x.what());
  } catch (const std::bad_alloc&) {
    return "out of memory";
  } catch (const std::exception& x) {
    return "internal error: " + oneLine(x.what());
  }
}

}  // namespace

void renderBatch(const std::vector<SnapshotState>& states, const BatchOptions& options,
                 const BatchCallbacks& cb) {
  const size_t n = states.size();
  if (n == 0) return;
  std::map<std::string, int> model_uses, plan_uses;
  for (const SnapshotState& s : states) {
    ++model_uses[modelKey(s)];
    if (s.pair) ++plan_uses[planKey(s)];
  }
  SharedOnce<DualModel> models(std::move(model_uses));
  SharedOnce<PlanResult> plans(std::move(plan_uses));

  const int hw = int(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = int(std::min<size_t>(options.threads > 0 ? size_t(options.threads) : size_t(std::min(hw, 4)), n));
  // Prepared scenes waiting to be rendered, at most this many ahead of the renderer.
  const size_t window = size_t(2 * threads + 2);

  struct Slot {
    std::optional<PreparedSnapshot> prepared;
    std::exception_ptr error;
    bool ready = false;
  };
  std::vector<Slot> slots(n);
  std::mutex mu;
  std::condition_variable work_cv, ready_cv;
  size_t next = 0, rendered = 0;
  bool stop = false;

  auto worker = [&] {
    for (;;) {
      size_t i;
      {
        std::unique_lock<std::mutex> lock(mu);
        work_cv.wait(lock, [&] { return stop || next >= n || next < rendered + window; });
        if (stop || next >= n) return;
        i = next++;
      }
      Slot result;
      try {
        const SnapshotState& s = states[i];
        std::shared_ptr<const DualModel> model = models.take(modelKey(s), [&] { return loadSnapshotModel(s); });
        const std::string plan_key = planKey(s);
        PlanSource plan_source = [&](const DualModel& m, const GripperParams& g) {
          return plans.take(plan_key, [&] { return planFor(m, g); });
        };
        result.prepared = prepareSnapshot(s, std::move(model), plan_source);
      } catch (...) {
        result.error = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mu);
      slots[i] = std::move(result);
      slots[i].ready = true;
      ready_cv.notify_all();
    }
  };
  std::vector<std::thread> pool;
  auto finish = [&] {
    {
      std::lock_guard<std::mutex> lock(mu);
      stop = true;
    }
    work_cv.notify_all();
    for (std::thread& t : pool) t.join();
  };
  for (int k = 0; k < threads; ++k) pool.emplace_back(worker);

  try {
    render::ContextOptions co;
    co.backends = options.backends;
    co.visible = false;
    const std::unique_ptr<render::Context> context = render::createContext(co);
    render::Renderer renderer;
    if (cb.started) cb.started(context->backend());
    for (size_t i = 0; i < n; ++i) {
      Slot slot;
      {
        std::unique_lock<std::mutex> lock(mu);
        ready_cv.wait(lock, [&] { return slots[i].ready; });
        slot = std::move(slots[i]);
        slots[i] = Slot{};
      }
      std::exception_ptr error = slot.error;
      if (!error) {
        try {
          const render::Snapshot snap = renderPrepared(renderer, *slot.prepared, states[i]);
          if (cb.done) cb.done(i, *slot.prepared, snap);
        } catch (...) {
          error = std::current_exception();
        }
      }
      slot = Slot{};  // the scenes go before the next state's
      {
        std::lock_guard<std::mutex> lock(mu);
        rendered = i + 1;
      }
      work_cv.notify_all();
      if (error && cb.failed) cb.failed(i, messageOf(error));
    }
  } catch (...) {
    finish();
    throw;
  }
  finish();
}

}  // namespace dg::app
