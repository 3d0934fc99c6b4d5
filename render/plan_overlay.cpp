#include "render/plan_overlay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/feature_names.h"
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

std::vector<GripperBox> gripperBoxes(const GripperParams& g, const GraspPose& pose, bool models) {
  const GripperGeometry geo = gripperGeometry(g, pose.width);
  const Mat3 R = gripperRotation(pose);
  std::vector<GripperBox> out;
  // The body: the palm and the two fingers (GripperGeometry::parts, indexed by GripperPart).
  out.push_back(placeBox(geo.parts[size_t(GripperPart::palm)], R, pose.center, GripperBox::Part::Palm));
  out.push_back(placeBox(geo.parts[size_t(GripperPart::finger_i)], R, pose.center, GripperBox::Part::Finger));
  out.push_back(placeBox(geo.parts[size_t(GripperPart::finger_j)], R, pose.center, GripperBox::Part::Finger));
  // The pads are zero-thickness rectangles on the face planes; drawn as thin plates inside
  // their fingers (away from the slot) so they show without covering the faces.
  const double t = std::max(0.08 * g.finger_thickness, 1e-6 * std::max(g.max_opening, 1e-9));
  for (int k = 0; k < 2; ++k) {
    dg::GripperBox pad = geo.pads[size_t(k)];
    if (k == 0) pad.lo.x() -= t; else pad.hi.x() += t;
    out.push_back(placeBox(pad, R, pose.center, GripperBox::Part::Pad));
  }
  if (models) {
    out.push_back(placeBox(geo.outside, R, pose.center, GripperBox::Part::Outside));
    // G_i is open past G_o at the tip and the sides (§4.1); drawn, it is cut to G_o's y and z
    // extent so it reads as the slot between the fingers rather than an endless slab.
    dg::GripperBox slot = geo.inside;
    for (int k = 1; k < 3; ++k) {
      slot.lo[k] = std::max(slot.lo[k], geo.outside.lo[k]);
      slot.hi[k] = std::min(slot.hi[k], geo.outside.hi[k]);
    }
    out.push_back(placeBox(slot, R, pose.center, GripperBox::Part::Inside));
  }
  return out;
}

Overlay poseOverlay(const PairResult& pr, int point, const std::optional<GraspPose>& pose, const GripperParams& g,
                    const std::vector<Offense>& offenses, const PoseOverlayOptions& o) {
  Overlay ov;
  ov.pair = std::array<int, 2>{pr.fi, pr.fj};
  // The overlap polygon lies in face i's plane; its projection onto face j is the same region
  // seen from the other pad (the projection is perpendicular, §5.3).
  const auto loops = pr.overlap.loops3d();
  if (!loops.empty()) {
    ov.overlap.push_back({pr.fi, loops});
    ov.overlap.push_back({pr.fj, loops});
  }
  ov.grasp_points = pr.points;
  if (!pose) return ov;
  ov.current_point = point;
  ov.grasp_axis = std::array<Vec3, 2>{pose->center - 0.5 * pose->width * pose->axis,
                                      pose->center + 0.5 * pose->width * pose->axis};
  if (o.gripper) ov.gripper = gripperBoxes(g, *pose, o.models);
  auto add = [](std::vector<int>& v, int x) {
    if (x >= 0 && std::find(v.begin(), v.end(), x) == v.end()) v.push_back(x);
  };
  for (const Offense& off : offenses) {
    add(ov.fail_vertices, off.vertex);
    add(ov.fail_edges, off.edge);
    add(ov.fail_faces, off.face);
    if (!o.gripper) continue;
    if (off.feature == Feature::pad_area) {
      // The pad that lies off its face (core names its finger and face).
      const int k = off.part == GripperPart::finger_j || (off.part == GripperPart::none && off.face == pr.fj) ? 1 : 0;
      add(ov.fail_gripper, kPadBox[k]);
    } else if (off.part == GripperPart::palm) {
      add(ov.fail_gripper, kPalmBox);
    } else if (off.part == GripperPart::finger_i || off.part == GripperPart::finger_j) {
      add(ov.fail_gripper, kFingerBox[off.part == GripperPart::finger_i ? 0 : 1]);
    }
  }
  return ov;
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
    if (o.vertex >= 0) add("vertex " + vertexLabel(m, o.vertex));
    if (o.edge >= 0 && o.edge < int(m.edges.size())) add("edge " + edgeLabel(m, o.edge));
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

std::optional<GraspPose> choicePose(const DualModel& m, const PlanResult& plan, const PlanOverlayChoice& c) {
  if (const auto problem = checkPlanChoice(plan, c)) throw Error("pose", problem->text);
  const PairResult& pr = plan.pairs[size_t(c.pair)];
  if (pr.points.empty()) return std::nullopt;
  return graspPoseFor(m, pr.fi, pr.fj, pr.points[size_t(c.point)], c.roll_deg * std::numbers::pi / 180.0);
}

PlanOverlay planOverlay(const DualModel& m, const PlanResult& plan, const GripperParams& g, const PlanOverlayChoice& c,
                        const std::optional<PoseVerdict>& verdict, const PoseOverlayOptions& options) {
  PlanOverlay out;
  out.pose = choicePose(m, plan, c);
  out.verdict = verdict;
  const PairResult& pr = plan.pairs[size_t(c.pair)];
  const int npt = int(pr.points.size());
  std::vector<Offense> offenses;
  if (verdict && !verdict->valid) offenses.push_back(verdict->offense);
  out.overlay = poseOverlay(pr, c.point, out.pose, g, offenses, options);
  Overlay& ov = out.overlay;
  char head[160];
  std::snprintf(head, sizeof head, "pair %d (%s, %s; %s)", c.pair, m.faces.at(size_t(pr.fi)).name.c_str(),
                m.faces.at(size_t(pr.fj)).name.c_str(), pairSetName(pr.set));
  if (npt == 0) {
    ov.caption = std::string(head) + ": no grasp point (" + reasonName(Reason::no_overlap) + ")";
    return out;
  }
  char tail[96];
  std::snprintf(tail, sizeof tail, ", point %d of %d, roll %.0f deg: ", c.point, npt, c.roll_deg);
  ov.caption = std::string(head) + tail + (verdict ? describeVerdict(m, *verdict) : std::string("not checked"));
  return out;
}

}  // namespace dg::render
