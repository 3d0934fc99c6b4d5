#pragma once
// Criterion 1 over all face pairs and the FPO sets (§7.1.1–7.1.2): FC, the candidate pairs;
// FPO, the suitable ones (suitablePair, (7.1.2)–(7.1.4) with the §6.1 sign rule); and the
// split of FPO into FPO_ch (both faces on the hull), FPO_d − FPO_ch (dual points on opposite
// sides of the origin) and FPO_s, each sorted by (7.1.10). The planner starts from these pairs
// and the viewer counts them. Model frame, file units.
#include <map>
#include <vector>

#include "core/dual_model.h"
#include "core/gripper.h"
#include "core/validity.h"

namespace dg {

enum class PairSet { ch, d, s };  // FPO_ch, FPO_d − FPO_ch, FPO_s (§7.1.2)
const char* pairSetName(PairSet s);

struct SuitablePair {
  int fi = -1, fj = -1;     // fi < fj; the grasp axis runs from face fi to face fj (−n_i)
  PairSet set = PairSet::d;
  double rank_key = 0;      // (7.1.10): |sgn_i/|f'_i| − sgn_j/|f'_j||
  PairVerdict verdict;      // criterion 1 (suitable, spacing, s, axis)
};

struct SuitablePairs {
  std::vector<SuitablePair> pairs;  // FPO in priority order: FPO_ch, FPO_d − FPO_ch, FPO_s,
                                    // each by (7.1.10), keys within the contact tolerance tied
                                    // and ordered by face ids
  long long candidate_pairs = 0;    // |FC| (7.1.1): unordered pairs of distinct faces
  long long ch = 0, d = 0, s = 0;   // |FPO_ch|, |FPO_d − FPO_ch|, |FPO_s|
  std::map<Reason, long long> rejected;  // criterion 1's reasons over FC, not_parallel included
};

// Criterion 1 on every pair of FC. Only the pairs whose normals lie within the parallel
// tolerance (widened by the input's rounding, as suitablePair widens it) are tested, found on
// a normal grid (core/normal_grid.h); every other pair counts as not_parallel. The result is
// that of testing all n(n−1)/2 pairs, in O(n) for parts without many parallel faces.
SuitablePairs suitablePairs(const DualModel& model, const GripperParams& gripper);

}  // namespace dg
