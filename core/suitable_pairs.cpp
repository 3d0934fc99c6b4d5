#include "core/suitable_pairs.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/normal_grid.h"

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

// Pairs (f, g), f < g, whose normals are within the widest angle suitablePair can accept of
// each other or of each other's opposite: every other pair of FC is not parallel.
std::vector<std::pair<int, int>> parallelCandidates(const DualModel& m) {
  // The parallel tolerance and its widening by the input's rounding (suitablePair in
  // core/validity.cpp): at most 0.01 rad.
  double widest = 0;
  const double e = m.precision.positionError();
  for (const Face& f : m.faces) widest = std::max(widest, 4 * e / std::sqrt(std::max(f.area, 1e-300)));
  std::vector<Vec3> normals(m.faces.size());
  for (size_t f = 0; f < m.faces.size(); ++f) normals[f] = m.faces[f].normal;
  const NormalGrid grid(normals, m.tolerances.parallel_angle + std::min(widest, 0.01));
  std::vector<std::pair<int, int>> out;
  for (size_t f = 0; f < m.faces.size(); ++f)
    for (int sgn : {1, -1})
      grid.near(sgn * m.faces[f].normal, [&](int c) {
        for (int k = grid.start[size_t(c)]; k < grid.end[size_t(c)]; ++k)
          if (grid.members[size_t(k)] > int(f)) out.push_back({int(f), grid.members[size_t(k)]});
      });
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace

SuitablePairs suitablePairs(const DualModel& m, const GripperParams& gripper) {
  SuitablePairs res;
  const long long nf = static_cast<long long>(m.faces.size());
  res.candidate_pairs = nf * (nf - 1) / 2;  // |FC| (7.1.1), unordered
  long long examined_parallel = 0;
  for (auto [i, j] : parallelCandidates(m)) {
    PairVerdict v = suitablePair(m, i, j, gripper);
    if (v.reason != Reason::not_parallel) ++examined_parallel;
    if (!v.suitable) {
      if (v.reason != Reason::not_parallel) ++res.rejected[v.reason];
      continue;
    }
    SuitablePair p;
    p.fi = i;
    p.fj = j;
    p.verdict = v;
    const Face &a = m.faces[i], &b = m.faces[j];
    // (7.1.10): |sgn_i/|f'_i| − sgn_j/|f'_j|| = |d_i − d_j|, the planes' signed offsets.
    p.rank_key = std::abs(a.sign / a.dual.norm() - b.sign / b.dual.norm());
    p.set = (a.on_hull && b.on_hull) ? PairSet::ch : v.opposite_sides ? PairSet::d : PairSet::s;
    res.pairs.push_back(std::move(p));
  }
  res.rejected[Reason::not_parallel] = res.candidate_pairs - examined_parallel;
  // FPO_ch, then FPO_d − FPO_ch, then FPO_s (§7.1.2), each by (7.1.10), ties by face ids.
  // Keys equal up to rounding (symmetric parts) must tie, or a rigid motion of the input could
  // reorder them: sorted keys closer than the contact tolerance (which covers the input's
  // rounding, core/precision.h) form one group, and a group is ordered by face ids. Gaps, not a
  // fixed grid, so no grid line can split two equal keys.
  std::vector<SuitablePair>& pairs = res.pairs;
  std::sort(pairs.begin(), pairs.end(), [](const SuitablePair& x, const SuitablePair& y) {
    if (x.set != y.set) return int(x.set) < int(y.set);
    if (x.rank_key != y.rank_key) return x.rank_key < y.rank_key;
    return std::make_pair(x.fi, x.fj) < std::make_pair(y.fi, y.fj);
  });
  {
    const double tie = m.tolerances.on_plane * m.diagonal;
    std::vector<int> group(pairs.size(), 0);
    for (size_t k = 1; k < pairs.size(); ++k)
      group[k] = group[k - 1] + (pairs[k].set != pairs[k - 1].set || pairs[k].rank_key - pairs[k - 1].rank_key > tie);
    std::vector<size_t> idx(pairs.size());
    for (size_t k = 0; k < idx.size(); ++k) idx[k] = k;
    std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) {
      if (group[a] != group[b]) return group[a] < group[b];
      return std::make_pair(pairs[a].fi, pairs[a].fj) < std::make_pair(pairs[b].fi, pairs[b].fj);
    });
    std::vector<SuitablePair> sorted;
    sorted.reserve(idx.size());
    for (size_t k : idx) sorted.push_back(std::move(pairs[k]));
    pairs = std::move(sorted);
  }
  for (const SuitablePair& p : pairs) ++(p.set == PairSet::ch ? res.ch : p.set == PairSet::d ? res.d : res.s);
  return res;
}

}  // namespace dg
