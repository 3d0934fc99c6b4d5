#include "core/planner.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numbers>
#include <thread>

#include "core/error.h"

namespace dg {

namespace {

struct PairWork {
  PairResult result;
  std::vector<Grasp> grasps;
  std::vector<Rejection> rejected;
  std::map<Reason, long long> reasons;
  bool overlap = false;
};

}  // namespace

PlanResult plan(const DualModel& m, const GripperParams& gripper, const PlannerOptions& opt,
                const PlanProgress& progress, const std::atomic<bool>* cancel) {
  if (opt.rolls < 1) throw Error("the number of rolls per grasp point must be at least 1 (got " + std::to_string(opt.rolls) + ")");
  if (opt.points_per_pair < 1)
    throw Error("the number of grasp points per pair must be at least 1 (got " + std::to_string(opt.points_per_pair) + ")");
  validateGripper(gripper, "gripper");
  PlanResult res;
  // ---- Criterion 1 and the FPO sets in priority order (§7.1.2, (7.1.10)).
  SuitablePairs fpo = suitablePairs(m, gripper);
  res.counts.candidate_pairs = fpo.candidate_pairs;
  res.counts.rejected = std::move(fpo.rejected);
  res.pairs.reserve(fpo.pairs.size());
  for (SuitablePair& q : fpo.pairs) {
    PairResult p;
    p.fi = q.fi;
    p.fj = q.fj;
    p.set = q.set;
    p.rank_key = q.rank_key;
    p.verdict = q.verdict;
    res.pairs.push_back(std::move(p));
  }
  res.counts.suitable_pairs = static_cast<long long>(res.pairs.size());
  res.counts.suitable_ch = fpo.ch;
  res.counts.suitable_d = fpo.d;
  res.counts.suitable_s = fpo.s;

  // ---- Criteria 2–4 per pair, in parallel; results gathered in priority order.
  const PoseChecker checker(m, gripper, opt.validity);
  const int npairs = int(res.pairs.size());
  std::vector<PairWork> work(npairs);
  std::atomic<int> next{0}, done{0};
  std::mutex progress_mutex;
  GraspPointOptions gpo;
  gpo.max_points = opt.points_per_pair;
  auto worker = [&] {
    for (;;) {
      const int k = next.fetch_add(1);
      if (k >= npairs) return;
      if (cancel && cancel->load()) return;
      PairWork& w = work[k];
      w.result = res.pairs[k];
      PairResult& p = w.result;
      p.overlap = overlapPolygon(m, p.fi, p.fj);
      if (p.overlap.pieces.empty()) {
        ++w.reasons[Reason::no_overlap];
      } else {
        w.overlap = true;
        p.points = graspPoints(m, p.overlap, gpo);
        for (int pt = 0; pt < int(p.points.size()); ++pt)
          for (int r = 0; r < opt.rolls; ++r) {
            if (cancel && cancel->load()) return;
            const double deg = rollDegrees(r, opt.rolls);
            GraspPose pose = graspPoseFor(m, p.fi, p.fj, p.points[pt], deg * std::numbers::pi / 180.0);
            PoseVerdict v = checker.checkPose(pose, p.fi, p.fj);
            ++p.poses;
            if (v.valid) {
              ++p.valid_poses;
              Grasp g;
              g.pair = k;
              g.point = pt;
              g.roll_index = r;
              g.roll_deg = deg;
              g.pose = pose;
              g.pose_model = gripperToModel(pose);
              g.pose_file = m.frame.modelToFile() * g.pose_model;
              w.grasps.push_back(g);
            } else {
              ++w.reasons[v.reason];
              if (opt.keep_rejected) w.rejected.push_back({k, pt, r, deg, v});
            }
          }
      }
      const int d = ++done;
      if (progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        progress(double(d) / npairs);
      }
    }
  };
  int threads = opt.threads > 0 ? opt.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::max(1, std::min(threads, npairs));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  res.cancelled = cancel && cancel->load() && done.load() < npairs;

  for (int k = 0; k < npairs; ++k) {
    PairWork& w = work[k];
    if (w.result.fi < 0) {  // never started (cancelled)
      w.result = res.pairs[k];
    }
    res.counts.pairs_with_overlap += w.overlap;
    res.counts.points += static_cast<long long>(w.result.points.size());
    res.counts.poses += w.result.poses;
    res.counts.valid += w.result.valid_poses;
    for (auto& [r, n] : w.reasons) res.counts.rejected[r] += n;
    for (Grasp& g : w.grasps) {
      g.rank = int(res.grasps.size());
      res.grasps.push_back(g);
    }
    for (Rejection& r : w.rejected) res.rejected.push_back(r);
    res.pairs[k] = std::move(w.result);
  }
  return res;
}

}  // namespace dg
