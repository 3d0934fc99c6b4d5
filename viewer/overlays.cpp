#include "viewer/overlays.h"

#include "core/suitable_pairs.h"

#include <algorithm>

#include "viewer/linking.h"
#include "viewer/numbers.h"

namespace dg::viewer {

render::Overlay poseOverlay(const DualModel& m, const PlanResult& result, const GripperParams& gripper,
                            const StepState& step, const PoseReport& rep, const render::PoseOverlayOptions& draw) {
  if (step.pair < 0 || step.pair >= int(result.pairs.size())) return {};
  const PairResult& p = result.pairs[size_t(step.pair)];
  // Each failed criterion's offense, as the step panel checked them one by one.
  std::vector<Offense> offenses;
  std::string failed;
  for (int c = 0; c < 4; ++c) {
    const CriterionResult& cr = rep.criteria[size_t(c)];
    if (cr.passed) continue;
    failed += (failed.empty() ? "" : ", ") + std::to_string(c + 1);
    if (cr.has_offense) offenses.push_back(cr.offense);
  }
  const int point = p.points.empty() ? -1 : std::clamp(step.point, 0, int(p.points.size()) - 1);
  render::Overlay ov = render::poseOverlay(p, point, rep.have ? std::optional<GraspPose>(rep.pose) : std::nullopt,
                                           gripper, offenses, draw);
  ov.current_point = point;
  if (!rep.have) {
    ov.caption = "pair " + faceLabel(m, p.fi) + "-" + faceLabel(m, p.fj) + ": no grasp point";
    return ov;
  }
  ov.caption = "pair " + faceLabel(m, p.fi) + "-" + faceLabel(m, p.fj) + ", point " + std::to_string(step.point) +
               ", roll " + num(rep.roll_deg, 4) + " deg: " + (rep.valid ? "valid" : "fails criterion " + failed);
  return ov;
}

PairSetCounts countPairSets(const DualModel& m, const GripperParams& g) {
  const SuitablePairs fpo = suitablePairs(m, g);  // the planner's criterion 1 and FPO sets
  return {fpo.ch, fpo.d, fpo.s};
}

}  // namespace dg::viewer
