#include "viewer/overlays.h"

#include <algorithm>

#include "viewer/linking.h"
#include "viewer/numbers.h"

namespace dg::viewer {

std::vector<render::GripperBox> gripperBoxes(const GripperParams& g, const GraspPose& pose) {
  const GripperGeometry geo = gripperGeometry(g, pose.width);
  const Mat3 R = gripperRotation(pose);
  auto box = [&](render::GripperBox::Part part, const dg::GripperBox& b) {
    render::GripperBox out;
    out.part = part;
    for (int i = 0; i < 8; ++i) {
      Vec3 local(i & 1 ? b.hi.x() : b.lo.x(), i & 2 ? b.hi.y() : b.lo.y(), i & 4 ? b.hi.z() : b.lo.z());
      out.corners[size_t(i)] = pose.center + R * local;
    }
    return out;
  };
  using P = render::GripperBox::Part;
  return {box(P::Outside, geo.outside), box(P::Inside, geo.inside), box(P::Pad, geo.pads[0]), box(P::Pad, geo.pads[1])};
}

render::Overlay poseOverlay(const DualModel& m, const PlanResult& result, const GripperParams& gripper,
                            const StepState& step, const PoseReport& rep, bool show_gripper) {
  render::Overlay ov;
  if (step.pair < 0 || step.pair >= int(result.pairs.size())) return ov;
  const PairResult& p = result.pairs[size_t(step.pair)];
  ov.pair = std::array<int, 2>{p.fi, p.fj};
  const auto loops = p.overlap.loops3d();
  if (!loops.empty())
    for (int f : {p.fi, p.fj}) ov.overlap.push_back({f, loops});
  ov.grasp_points = p.points;
  ov.current_point = p.points.empty() ? -1 : std::clamp(step.point, 0, int(p.points.size()) - 1);
  if (!rep.have) {
    ov.caption = "pair " + faceLabel(m, p.fi) + "-" + faceLabel(m, p.fj) + ": no grasp point";
    return ov;
  }
  const Vec3 half = 0.5 * rep.pose.width * rep.pose.axis;
  ov.grasp_axis = std::array<Vec3, 2>{rep.pose.center - half, rep.pose.center + half};
  if (show_gripper) ov.gripper = gripperBoxes(gripper, rep.pose);
  std::string failed;
  for (int c = 0; c < 4; ++c) {
    const CriterionResult& cr = rep.criteria[size_t(c)];
    if (cr.passed) continue;
    failed += (failed.empty() ? "" : ", ") + std::to_string(c + 1);
    if (!cr.has_offense) continue;
    const Offense& o = cr.offense;
    if (o.vertex >= 0) ov.fail_vertices.push_back(o.vertex);
    if (o.edge >= 0) ov.fail_edges.push_back(o.edge);
    if (o.face >= 0) ov.fail_faces.push_back(o.face);
    if (show_gripper) {
      if (o.feature == Feature::pad_area) ov.fail_gripper.push_back(o.face == p.fi ? 2 : 3);
      else ov.fail_gripper.push_back(0);  // G_o holds the palm and both fingers
    }
  }
  ov.caption = "pair " + faceLabel(m, p.fi) + "-" + faceLabel(m, p.fj) + ", point " + std::to_string(step.point) +
               ", roll " + num(rep.roll_deg, 4) + " deg: " + (rep.valid ? "valid" : "fails criterion " + failed);
  return ov;
}

PairSetCounts countPairSets(const DualModel& m, const GripperParams& g, int max_faces) {
  PairSetCounts c;
  const int n = int(m.faces.size());
  if (n > max_faces) {
    c.skipped = true;
    return c;
  }
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const PairVerdict v = suitablePair(m, i, j, g);
      if (!v.suitable) continue;
      const Face &a = m.faces[size_t(i)], &b = m.faces[size_t(j)];
      ++(a.on_hull && b.on_hull ? c.ch : v.opposite_sides ? c.d : c.s);
    }
  return c;
}

}  // namespace dg::viewer
