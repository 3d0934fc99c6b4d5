#include "viewer/stepping.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "viewer/linking.h"
#include "viewer/numbers.h"
#include "core/feature_names.h"

namespace dg::viewer {

namespace {
int wrap(int v, int n) { return n <= 0 ? 0 : ((v % n) + n) % n; }
int pointCount(const PlanResult& r, int pair) {
  return pair >= 0 && pair < int(r.pairs.size()) ? int(r.pairs[size_t(pair)].points.size()) : 0;
}
}  // namespace

StepState clampStep(const PlanResult& r, const PlannerOptions& o, StepState s) {
  if (r.pairs.empty()) return {-1, 0, 0};
  s.pair = std::clamp(s.pair, 0, int(r.pairs.size()) - 1);
  const int np = pointCount(r, s.pair);
  s.point = np > 0 ? std::clamp(s.point, 0, np - 1) : 0;
  s.roll = wrap(s.roll, std::max(1, o.rolls));
  return s;
}

bool admits(const PairFilter& f, const PairResult& p) {
  if (f.valid_only && p.valid_poses <= 0) return false;
  if (f.set && p.set != *f.set) return false;
  if (f.face >= 0 && p.fi != f.face && p.fj != f.face) return false;
  return true;
}

std::string describe(const PairFilter& f, const DualModel& m) {
  std::string s;
  auto add = [&](const std::string& w) { s += (s.empty() ? "" : ", ") + w; };
  if (f.valid_only) add("valid");
  if (f.set) add(std::string("FPO_") + pairSetName(*f.set));
  if (f.face >= 0) add("face " + faceLabel(m, f.face));
  return s;
}

std::vector<int> admittedPairs(const PlanResult& r, const PairFilter& f) {
  std::vector<int> out;
  for (size_t k = 0; k < r.pairs.size(); ++k)
    if (admits(f, r.pairs[k])) out.push_back(int(k));
  return out;
}

StepState stepPair(const PlanResult& r, StepState s, int delta, const PairFilter& f) {
  const int n = int(r.pairs.size());
  if (n == 0) return {-1, 0, 0};
  // |delta| moves, each to the nearest admitted pair in delta's direction, wrapping.
  const int dir = delta < 0 ? -1 : 1;
  int at = s.pair < 0 ? (dir > 0 ? -1 : 0) : s.pair;
  for (int moved = 0; moved < std::max(1, std::abs(delta)); ++moved) {
    int k = 1;
    while (k <= n && !admits(f, r.pairs[size_t(wrap(at + dir * k, n))])) ++k;
    if (k > n) return s;  // nothing passes: stay
    at = wrap(at + dir * k, n);
  }
  return {at, 0, 0};
}

StepState admittedStep(const PlanResult& r, StepState s, const PairFilter& f) {
  const int n = int(r.pairs.size());
  if (n == 0) return {-1, 0, 0};
  const int from = std::clamp(s.pair, 0, n - 1);
  for (int k = 0; k < n; ++k) {
    const int i = wrap(from + k, n);
    if (admits(f, r.pairs[size_t(i)])) return i == s.pair ? s : StepState{i, 0, 0};
  }
  return s;
}

StepState stepPoint(const PlanResult& r, StepState s, int delta) {
  const int np = pointCount(r, s.pair);
  if (np > 0) s.point = wrap(s.point + delta, np);
  return s;
}

StepState stepRoll(const PlannerOptions& o, StepState s, int delta) {
  s.roll = wrap(s.roll + delta, std::max(1, o.rolls));
  return s;
}

std::optional<StepState> nextValidPose(const PlanResult& r, const PlannerOptions& o, StepState s,
                                       const PairFilter& f) {
  // Grasps are in priority order = (pair, point, roll) order; the first one after s, wrapping.
  auto key = [](int pair, int point, int roll) { return std::array<int, 3>{pair, point, roll}; };
  auto passes = [&](const Grasp& g) {
    return g.pair >= 0 && g.pair < int(r.pairs.size()) && admits(f, r.pairs[size_t(g.pair)]);
  };
  const auto cur = key(s.pair, s.point, s.roll);
  const Grasp* first = nullptr;
  for (const Grasp& g : r.grasps) {
    if (!passes(g)) continue;
    if (!first) first = &g;
    if (key(g.pair, g.point, g.roll_index) > cur) return StepState{g.pair, g.point, g.roll_index};
  }
  if (!first) return std::nullopt;
  return StepState{first->pair, first->point, first->roll_index};
}

// ---- the current pose -----------------------------------------------------------------------

namespace {

std::string offenseWords(const DualModel& m, const Offense& o) {
  std::string part = o.part != GripperPart::none ? std::string(gripperPartName(o.part)) : "";
  switch (o.feature) {
    case Feature::object_vertex_inside:
      return (o.vertex >= 0 ? "object vertex " + vertexLabel(m, o.vertex) : "object point (mesh vertex " + std::to_string(o.mesh_vertex) + ")") +
             " lies inside the " + part;
    case Feature::object_edge_crosses:
      return "object edge " + (o.edge >= 0 ? edgeLabel(m, o.edge) : std::string("?")) + " crosses a face of the " + part;
    case Feature::gripper_edge_pierces:
      return "an edge of the " + part + " pierces face " + faceLabel(m, o.face);
    case Feature::gripper_inside_object: return "the " + part + " lies inside the object";
    case Feature::pad_area: return "pad covers only " + num(100 * o.value, 3) + "% of its face";
    case Feature::gripper_below_table:
      return "a corner of the " + part + " is " + num(o.value) + " below the table";
    case Feature::none: break;
  }
  return part.empty() ? "" : part;
}

}  // namespace

PoseReport evaluatePose(const DualModel& m, const PlanResult& result, const PoseChecker& checker,
                        const PlannerOptions& options, const StepState& step) {
  PoseReport rep;
  if (step.pair < 0 || step.pair >= int(result.pairs.size())) return rep;
  const PairResult& p = result.pairs[size_t(step.pair)];
  rep.fi = p.fi;
  rep.fj = p.fj;
  auto& c = rep.criteria;
  c[0].passed = p.verdict.suitable;
  c[0].text = p.verdict.suitable
                  ? "parallel (" + num(p.verdict.angle * 180 / std::numbers::pi, 2) + " deg), facing away, spacing " + num(p.verdict.spacing) +
                        " (FPO_" + pairSetName(p.set) + ")"
                  : std::string("not suitable: ") + reasonName(p.verdict.reason);
  c[1].passed = !p.overlap.pieces.empty() && p.overlap.area > 0;
  c[1].text = c[1].passed ? "overlap polygon area " + num(p.overlap.area) + " in " +
                                std::to_string(p.overlap.pieces.size()) + " piece(s)"
                          : "the faces' projections do not overlap";
  if (p.points.empty() || step.point < 0 || step.point >= int(p.points.size())) {
    c[2].text = c[3].text = "no grasp point";
    return rep;
  }
  rep.have = true;
  const int rolls = std::max(1, options.rolls);
  rep.roll_deg = rollDegrees(wrap(step.roll, rolls), rolls);
  rep.pose = graspPoseFor(m, p.fi, p.fj, p.points[size_t(step.point)], rep.roll_deg * std::numbers::pi / 180.0);
  // Criterion 3: pads on their faces (3a) and no other contact (3b), each checked.
  const auto frac = checker.padFractions(rep.pose, p.fi, p.fj);
  const double need = options.validity.pad_fraction;
  const bool pads = frac[0] >= need && frac[1] >= need && frac[0] > 0 && frac[1] > 0;
  Offense hit;
  const bool meets = checker.interferes(rep.pose, &hit);
  if (!pads) {
    c[2].text = "pad off its face: pad i covers " + num(100 * frac[0], 3) + "%, pad j " + num(100 * frac[1], 3) +
                "% (need " + num(100 * need, 3) + "%)";
    c[2].offense.feature = Feature::pad_area;
    c[2].offense.face = frac[0] < need ? p.fi : p.fj;
    c[2].offense.value = std::min(frac[0], frac[1]);
    c[2].has_offense = true;
  } else if (meets) {
    c[2].text = std::string(hit.part == GripperPart::palm ? "palm" : "finger") + " meets the object: " + offenseWords(m, hit);
    c[2].offense = hit;
    c[2].has_offense = true;
  } else {
    c[2].passed = true;
    c[2].text = "pads on " + faceLabel(m, p.fi) + " and " + faceLabel(m, p.fj) + " (" + num(100 * frac[0], 3) + "%, " +
                num(100 * frac[1], 3) + "%), no other contact";
  }
  if (!options.validity.check_table) {
    c[3].passed = true;
    c[3].text = "not checked";
  } else {
    Offense t;
    if (checker.belowTable(rep.pose, &t)) {
      c[3].text = "gripper below the table: " + offenseWords(m, t);
      c[3].offense = t;
      c[3].has_offense = true;
    } else {
      c[3].passed = true;
      c[3].text = "clear of the table";
    }
  }
  rep.valid = c[0].passed && c[1].passed && c[2].passed && c[3].passed;
  return rep;
}

std::vector<PoseVerdict> rollSweep(const DualModel& m, const PlanResult& result, const PoseChecker& checker,
                                   const PlannerOptions& options, const StepState& step) {
  std::vector<PoseVerdict> out;
  if (step.pair < 0 || step.pair >= int(result.pairs.size())) return out;
  const PairResult& p = result.pairs[size_t(step.pair)];
  if (step.point < 0 || step.point >= int(p.points.size())) return out;
  const int rolls = std::max(1, options.rolls);
  out.reserve(size_t(rolls));
  for (int r = 0; r < rolls; ++r) {
    GraspPose pose = graspPoseFor(m, p.fi, p.fj, p.points[size_t(step.point)], rollDegrees(r, rolls) * std::numbers::pi / 180.0);
    out.push_back(checker.checkPose(pose, p.fi, p.fj));
  }
  return out;
}

}  // namespace dg::viewer
