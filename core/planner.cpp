#include "core/planner.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <thread>
#include <unordered_map>

#include "core/error.h"

namespace dg {

const char* pairSetName(PairSet s) {
  switch (s) {
    case PairSet::ch: return "ch";
    case PairSet::d: return "d";
    case PairSet::s: return "s";
  }
  return "?";
}

namespace {

// Candidate parallel pairs: faces hashed by normal on a grid finer than nothing the parallel
// tolerance can bridge, each face looking up its own and its opposite normal's neighbourhood.
// Every other pair of FC is not parallel by construction (its normals differ by more than a cell).
std::vector<std::pair<int, int>> parallelCandidates(const DualModel& m) {
  // Wide enough for the parallel tolerance and its widening by the input's rounding
  // (suitablePair in core/validity.cpp): at most 0.01 rad.
  double widest = 0;
  const double e = m.precision.positionError();
  for (const Face& f : m.faces) widest = std::max(widest, 4 * e / std::sqrt(std::max(f.area, 1e-300)));
  const double cell = std::max(2 * (m.tolerances.parallel_angle + std::min(widest, 0.01)), 1e-9);
  auto cellOf = [&](const Vec3& n) {
    return std::array<int64_t, 3>{int64_t(std::floor(n.x() / cell)), int64_t(std::floor(n.y() / cell)),
                                  int64_t(std::floor(n.z() / cell))};
  };
  auto hash = [](const std::array<int64_t, 3>& c) {
    return uint64_t(c[0] * 73856093) ^ uint64_t(c[1] * 19349663) ^ uint64_t(c[2] * 83492791);
  };
  std::unordered_multimap<uint64_t, int> grid;
  grid.reserve(m.faces.size() * 2);
  for (size_t f = 0; f < m.faces.size(); ++f) grid.emplace(hash(cellOf(m.faces[f].normal)), int(f));
  std::vector<std::pair<int, int>> out;
  for (size_t f = 0; f < m.faces.size(); ++f)
    for (int sgn : {1, -1}) {
      auto c = cellOf(sgn * m.faces[f].normal);
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            auto [lo, hi] = grid.equal_range(hash({c[0] + dx, c[1] + dy, c[2] + dz}));
            for (auto it = lo; it != hi; ++it)
              if (it->second > int(f)) out.push_back({int(f), it->second});
          }
    }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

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
  if (opt.rolls < 1) throw Error("--rolls must be at least 1 (got " + std::to_string(opt.rolls) + ")");
  if (opt.points_per_pair < 1)
    throw Error("--points-per-pair must be at least 1 (got " + std::to_string(opt.points_per_pair) + ")");
  validateGripper(gripper, "gripper");
  PlanResult res;
  const long long nf = static_cast<long long>(m.faces.size());
  res.counts.candidate_pairs = nf * (nf - 1) / 2;  // |FC| (7.1.1), unordered

  // ---- Criterion 1 on the parallel candidates; the rest of FC is not parallel.
  long long examined_parallel = 0;
  for (auto [i, j] : parallelCandidates(m)) {
    PairVerdict v = suitablePair(m, i, j, gripper);
    if (v.reason != Reason::not_parallel) ++examined_parallel;
    if (!v.suitable) {
      if (v.reason != Reason::not_parallel) ++res.counts.rejected[v.reason];
      continue;
    }
    PairResult p;
    p.fi = i;
    p.fj = j;
    p.verdict = v;
    const Face &a = m.faces[i], &b = m.faces[j];
    // (7.1.10): |sgn_i/|f'_i| − sgn_j/|f'_j|| = |d_i − d_j|, the planes' signed offsets.
    p.rank_key = std::abs(a.sign / a.dual.norm() - b.sign / b.dual.norm());
    p.set = (a.on_hull && b.on_hull) ? PairSet::ch : v.opposite_sides ? PairSet::d : PairSet::s;
    res.pairs.push_back(std::move(p));
  }
  res.counts.rejected[Reason::not_parallel] = res.counts.candidate_pairs - examined_parallel;
  // FPO_ch, then FPO_d − FPO_ch, then FPO_s (§7.1.2), each by (7.1.10), ties by face ids.
  // Keys equal up to rounding (symmetric parts) must tie, or a rigid motion of the input could
  // reorder them: sorted keys closer than the contact tolerance (which covers the input's
  // rounding, core/precision.h) form one group, and a group is ordered by face ids. Gaps, not a
  // fixed grid, so no grid line can split two equal keys.
  std::sort(res.pairs.begin(), res.pairs.end(), [](const PairResult& x, const PairResult& y) {
    if (x.set != y.set) return int(x.set) < int(y.set);
    if (x.rank_key != y.rank_key) return x.rank_key < y.rank_key;
    return std::make_pair(x.fi, x.fj) < std::make_pair(y.fi, y.fj);
  });
  {
    const double tie = m.tolerances.on_plane * m.diagonal;
    std::vector<int> group(res.pairs.size(), 0);
    for (size_t k = 1; k < res.pairs.size(); ++k)
      group[k] = group[k - 1] + (res.pairs[k].set != res.pairs[k - 1].set ||
                                 res.pairs[k].rank_key - res.pairs[k - 1].rank_key > tie);
    std::vector<size_t> idx(res.pairs.size());
    for (size_t k = 0; k < idx.size(); ++k) idx[k] = k;
    std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) {
      if (group[a] != group[b]) return group[a] < group[b];
      return std::make_pair(res.pairs[a].fi, res.pairs[a].fj) < std::make_pair(res.pairs[b].fi, res.pairs[b].fj);
    });
    std::vector<PairResult> sorted;
    sorted.reserve(idx.size());
    for (size_t k : idx) sorted.push_back(std::move(res.pairs[k]));
    res.pairs = std::move(sorted);
  }
  res.counts.suitable_pairs = static_cast<long long>(res.pairs.size());
  for (const PairResult& p : res.pairs)
    ++(p.set == PairSet::ch ? res.counts.suitable_ch : p.set == PairSet::d ? res.counts.suitable_d : res.counts.suitable_s);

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
            GraspPose pose = graspPoseFor(m, p.fi, p.fj, p.points[pt], deg * M_PI / 180.0);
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
