#include "render/plan_overlay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/gripper.h"

namespace dg::render {

namespace {

// A gripper-frame box as 8 model-frame corners (corner i: +x when i&1, +y when i&2, +z when i&4).
GripperBox placeBox(const dg::GripperBox& b, const Mat3& R, const Vec3& c, GripperBox::Part part) {
  GripperBox out;
  out.part = part;
  for (int i = 0; i < 8; ++i) {
    Vec3 p((i & 1) ? b.hi.x() : b.lo.x(), (i & 2) ? b.hi.y() : b.lo.y(), (i & 4) ? b.hi.z() : b.lo.z());
    out.corners[size_t(i)] = R * p + c;
  }
  return out;
}

}  // namespace

std::vector<GripperBox> gripperBoxes(const GripperParams& g, const GraspPose& pose) {
  const GripperGeometry geo = gripperGeometry(g, pose.width);
  const Mat3 R = gripperRotation(pose);
  std::vector<GripperBox> out;
  out.push_back(placeBox(geo.outside, R, pose.center, GripperBox::Part::Outside));
  // G_i is open past G_o at the tip and the sides (§4.1); drawn, it is cut to G_o's y and z
  // extent so it reads as the slot between the fingers rather than an endless slab.
  dg::GripperBox slot = geo.inside;
  for (int k = 1; k < 3; ++k) {
    slot.lo[k] = std::max(slot.lo[k], geo.outside.lo[k]);
    slot.hi[k] = std::min(slot.hi[k], geo.outside.hi[k]);
  }
  out.push_back(placeBox(slot, R, pose.center, GripperBox::Part::Inside));
  // The pads are zero-thickness rectangles on the face planes; drawn as thin plates inside
  // their fingers (away from the slot) so they show without covering the faces.
  const double t = std::max(0.08 * g.finger_thickness, 1e-6 * std::max(g.max_opening, 1e-9));
  for (int k = 0; k < 2; ++k) {
    dg::GripperBox pad = geo.pads[size_t(k)];
    if (k == 0) pad.lo.x() -= t; else pad.hi.x() += t;
    out.push_back(placeBox(pad, R, pose.center, GripperBox::Part::Pad));
  }
  return out;
}

std::string describeVerdict(const DualModel& m, const PoseVerdict& v) {
  if (v.valid) return "valid";
  std::string s = "rejected (criterion " + std::to_string(v.criterion) + "): " + reasonName(v.reason);
  const Offense& o = v.offense;
  if (o.feature != Feature::none) {
    s += " - ";
    s += featureName(o.feature);
    std::string ids;
    auto add = [&](const std::string& t) { ids += (ids.empty() ? "" : ", ") + t; };
    if (o.part != GripperPart::none) add(gripperPartName(o.part));
    if (o.vertex >= 0) add("vertex " + std::to_string(o.vertex));
    if (o.edge >= 0) add("edge " + std::to_string(o.edge));
    if (o.face >= 0 && o.face < int(m.faces.size())) add("face " + m.faces[size_t(o.face)].name);
    if (o.feature == Feature::pad_area) {
      char b[64];
      std::snprintf(b, sizeof b, "pads %.0f%% / %.0f%% on their faces", 100 * v.pad_fraction[0],
                    100 * v.pad_fraction[1]);
      add(b);
    }
    if (!ids.empty()) s += " (" + ids + ")";
  }
  return s;
}

std::optional<PlanChoiceProblem> checkPlanChoice(const PlanResult& plan, const PlanOverlayChoice& c) {
  using Field = PlanChoiceProblem::Field;
  const int np = int(plan.pairs.size());
  if (c.pair < 0 || c.pair >= np)
    return PlanChoiceProblem{Field::pair, "pair " + std::to_string(c.pair) + " does not exist: the plan has " +
                                              std::to_string(np) + " suitable pair" + (np == 1 ? "" : "s") +
                                              (np ? " (0.." + std::to_string(np - 1) + ")" : "")};
  if (!std::isfinite(c.roll_deg))
    return PlanChoiceProblem{Field::roll, "the roll angle must be a finite number of degrees"};
  const int npt = int(plan.pairs[size_t(c.pair)].points.size());
  if (c.point < 0 || (npt > 0 && c.point >= npt) || (npt == 0 && c.point != 0))
    return PlanChoiceProblem{Field::point, "point " + std::to_string(c.point) + " does not exist: pair " +
                                               std::to_string(c.pair) + " has " + std::to_string(npt) +
                                               " grasp point" + (npt == 1 ? "" : "s")};
  return std::nullopt;
}

PlanOverlay planOverlay(const DualModel& m, const PlanResult& plan, const PoseChecker& checker,
                        const PlanOverlayChoice& c) {
  if (const auto problem = checkPlanChoice(plan, c)) throw Error("pose", problem->text);
  const PairResult& pr = plan.pairs[size_t(c.pair)];
  const int npt = int(pr.points.size());
  PlanOverlay out;
  Overlay& ov = out.overlay;
  ov.pair = std::array<int, 2>{pr.fi, pr.fj};
  // The overlap polygon lies in face i's plane; its projection onto face j is the same region
  // seen from the other pad (the projection is perpendicular, §5.3).
  const auto loops = pr.overlap.loops3d();
  if (!loops.empty()) {
    ov.overlap.push_back({pr.fi, loops});
    ov.overlap.push_back({pr.fj, loops});
  }
  ov.grasp_points = pr.points;
  char head[160];
  std::snprintf(head, sizeof head, "pair %d (%s, %s; %s)", c.pair, m.faces.at(size_t(pr.fi)).name.c_str(),
                m.faces.at(size_t(pr.fj)).name.c_str(), pairSetName(pr.set));
  if (npt == 0) {
    ov.caption = std::string(head) + ": no grasp point (" + reasonName(Reason::no_overlap) + ")";
    return out;
  }
  ov.current_point = c.point;
  const GraspPose pose = graspPoseFor(m, pr.fi, pr.fj, pr.points[size_t(c.point)], c.roll_deg * M_PI / 180.0);
  out.pose = pose;
  ov.grasp_axis = std::array<Vec3, 2>{pose.center - 0.5 * pose.width * pose.axis,
                                      pose.center + 0.5 * pose.width * pose.axis};
  ov.gripper = gripperBoxes(checker.gripper(), pose);
  const PoseVerdict v = checker.checkPose(pose, pr.fi, pr.fj);
  out.verdict = v;
  const Offense& o = v.offense;
  if (!v.valid) {
    if (o.vertex >= 0) ov.fail_vertices.push_back(o.vertex);
    if (o.edge >= 0) ov.fail_edges.push_back(o.edge);
    if (o.face >= 0) ov.fail_faces.push_back(o.face);
    if (o.part != GripperPart::none) {
      // The part that meets the object (or the table), as its own red box.
      const auto parts = gripperGeometry(checker.gripper(), pose.width).parts;
      const Mat3 R = gripperRotation(pose);
      ov.fail_gripper.push_back(int(ov.gripper.size()));
      ov.gripper.push_back(placeBox(parts[size_t(int(o.part))], R, pose.center, GripperBox::Part::Outside));
    }
    if (o.feature == Feature::pad_area) {
      ov.fail_gripper.push_back(2);
      ov.fail_gripper.push_back(3);
    }
  }
  char tail[96];
  std::snprintf(tail, sizeof tail, ", point %d of %d, roll %.0f deg: ", c.point, npt, c.roll_deg);
  ov.caption = std::string(head) + tail + describeVerdict(m, v);
  return out;
}

}  // namespace dg::render
