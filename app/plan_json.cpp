#include "app/plan_json.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "app/gripper_io.h"
#include "core/error.h"

namespace dg::app {

namespace {

// + 0.0 turns −0 into 0 so the output reads cleanly.
Json vec(const Vec3& v) { return Json::array({v.x() + 0.0, v.y() + 0.0, v.z() + 0.0}); }

Json mat4(const Mat4& m) {
  Json rows = Json::array();
  for (int r = 0; r < 4; ++r) rows.push_back(Json::array({m(r, 0) + 0.0, m(r, 1) + 0.0, m(r, 2) + 0.0, m(r, 3) + 0.0}));
  return rows;
}

Json poseJson(const Mat4& T) {
  const auto q = quaternionXyzw(T.topLeftCorner<3, 3>());
  return Json{{"matrix", mat4(T)},
              {"position", vec(T.topRightCorner<3, 1>())},
              {"quaternion_xyzw", Json::array({q[0], q[1], q[2], q[3]})}};
}

Json intervalJson(const RollInterval& r) { return Json::array({r.start_deg + 0.0, r.end_deg + 0.0}); }

const Reason kReasons[] = {Reason::not_parallel, Reason::same_direction, Reason::facing,   Reason::too_wide,
                           Reason::too_narrow,   Reason::rest_face,      Reason::no_overlap, Reason::pad_off_face,
                           Reason::palm,         Reason::finger,         Reason::table};

long long count(const PlanCounts& c, Reason r) {
  auto it = c.rejected.find(r);
  return it == c.rejected.end() ? 0 : it->second;
}

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", v + 0.0);
  return buf;
}

// 2656 → "2 656" (the thin-space grouping of the SI, as a plain space).
std::string grouped(long long n) {
  std::string s = std::to_string(n), out;
  for (size_t k = 0; k < s.size(); ++k) {
    if (k > 0 && (s.size() - k) % 3 == 0) out += ' ';
    out += s[k];
  }
  return out;
}

// Everything a grasp's output needs in the document's frame.
struct FramedGrasp {
  Vec3 center, contact_i, contact_j, axis, approach;
  Mat4 pose;      // of the chosen reference (pads or flange)
  Mat4 pregrasp;  // the same, moved back along the approach
};

FramedGrasp framed(const PlanReportInput& in, const GraspPose& pose) {
  const Mat4 m2o = modelToOutput(in.model.frame, in.output.frame);
  const Mat3 R = m2o.topLeftCorner<3, 3>();
  const Vec3 t = m2o.topRightCorner<3, 1>();
  FramedGrasp f;
  const auto pads = padCentres(pose);
  f.center = R * pose.center + t;
  f.contact_i = R * pads[0] + t;
  f.contact_j = R * pads[1] + t;
  Mat4 T = m2o * gripperToModel(pose);
  f.axis = T.block<3, 1>(0, 0);
  f.approach = T.block<3, 1>(0, 2);
  if (in.output.pose_of == PoseOf::flange) T = flangePose(T, flangeToPad(in.gripper));
  f.pose = T;
  f.pregrasp = pregraspPose(T, in.output.pregrasp);
  return f;
}

Json qualityJson(const GraspQuality& q) {
  return Json{{"contact_area", Json::array({q.contact_area[0], q.contact_area[1]})},
              {"contact_area_min", q.contact_area_min},
              {"com_distance", q.com_distance},
              {"roll_free_deg", q.roll_free_deg},
              {"roll_margin_deg", q.roll_margin_deg},
              {"object_clearance", q.object_clearance},
              {"table_clearance", q.table_clearance},
              {"score", q.score}};
}

}  // namespace

const char* rankByName(RankBy r) { return r == RankBy::thesis ? "thesis" : "quality"; }

std::vector<int> reportOrder(const PlanReportInput& in) {
  if (in.output.rank == RankBy::quality) return qualityOrder(in.analysis.quality);
  std::vector<int> order(in.result.grasps.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = int(k);
  return order;
}

Json offenseJson(const DualModel& m, const Offense& o, const Mat4& m2o) {
  Json j{{"feature", featureName(o.feature)}, {"part", gripperPartName(o.part)}};
  auto id = [&](const char* k, int v) {
    if (v >= 0) j[k] = v;
  };
  id("vertex", o.vertex);
  id("mesh_vertex", o.mesh_vertex);
  id("edge", o.edge);
  id("face", o.face);
  if (o.face >= 0 && o.face < int(m.faces.size())) j["face_name"] = m.faces[o.face].name;
  id("triangle", o.triangle);
  id("gripper_face", o.gripper_face);
  id("gripper_edge", o.gripper_edge);
  id("gripper_corner", o.gripper_corner);
  if (o.feature != Feature::none) j["point"] = vec(m2o.topLeftCorner<3, 3>() * o.point + m2o.topRightCorner<3, 1>());
  if (o.value != 0) j["value"] = o.value;
  return j;
}

std::string sizeLine(const DualModel& m, const std::string& unit) {
  const BoundingBox b = modelBoundingBox(m, OutputFrame::file);
  const Vec3 s = b.size();
  return num(s.x()) + " x " + num(s.y()) + " x " + num(s.z()) + " " + unit + ", from (" + num(b.lo.x()) + ", " +
         num(b.lo.y()) + ", " + num(b.lo.z()) + ") to (" + num(b.hi.x()) + ", " + num(b.hi.y()) + ", " +
         num(b.hi.z()) + ") in the file frame";
}

std::vector<std::string> noGraspHints(const DualModel& m, const GripperParams& g, const std::string& unit,
                                      const PlanCounts& c) {
  std::vector<std::string> out;
  if (c.valid > 0) return out;
  const Vec3 size = modelBoundingBox(m, OutputFrame::file).size();
  const double smallest = size.minCoeff(), largest = size.maxCoeff();
  // A unit question only for a real gripper (the default one scales with the part), and only
  // when the part is implausible in this unit: larger than the opening in every direction, or
  // smaller as a whole than one pad. The units that make it fit are offered, the usual mistakes
  // first: a part drawn in inches (or cm, m) read as mm, or one in mm given a larger --unit.
  const bool real = g.name != "default";
  auto unitQuestion = [&](bool too_big) -> std::string {
    if (!real) return "";
    double here = 1;
    try {
      here = millimetresPerUnit(unit);
    } catch (...) {
      return "";
    }
    std::vector<std::string> fit;
    const char* const bigger[] = {"in", "cm", "m"};   // the part is larger than read
    const char* const smaller[] = {"mm", "cm", "in"};  // the part is smaller than read
    for (const char* u : too_big ? smaller : bigger) {
      const double f = millimetresPerUnit(u) / here;  // the part's lengths scale by f in gripper units
      if (u == unit || (too_big ? f >= 1 : f <= 1)) continue;
      if (smallest * f <= g.max_opening && largest * f >= std::max(g.min_opening, g.pad_length)) fit.push_back(u);
    }
    if (fit.empty()) return "";
    auto name = [](const std::string& u) { return u == "in" ? std::string("inches") : u; };
    std::string s = ": is the mesh in " + name(fit[0]) + "? try --unit " + fit[0];
    if (fit.size() > 1) s += " (or --unit " + fit[1] + ")";
    return s;
  };
  auto share = [](long long n, long long total) { return n == total ? "all " + grouped(total) : grouped(n) + " of " + grouped(total); };
  auto dominant = [](long long n, long long total) { return total > 0 && 3 * n >= total && n > 0; };
  const std::string u = " " + unit;
  if (c.suitable_pairs == 0) {
    long long total = 0;
    for (Reason r : {Reason::same_direction, Reason::facing, Reason::too_wide, Reason::too_narrow, Reason::rest_face})
      total += count(c, r);
    if (total == 0) {
      out.push_back("no two faces are parallel (within the parallel tolerance): a parallel-jaw gripper has no pair to close on");
      return out;
    }
    const long long wide = count(c, Reason::too_wide), narrow = count(c, Reason::too_narrow);
    if (dominant(wide, total))
      out.push_back(share(wide, total) + " parallel face pairs are wider than the " + num(g.max_opening) + u + " opening" +
                    (smallest > g.max_opening ? unitQuestion(true) : ""));
    if (dominant(narrow, total))
      out.push_back(share(narrow, total) + " parallel face pairs are narrower than the " + num(g.min_opening) + u +
                    " minimum opening" + (largest < g.pad_length ? unitQuestion(false) : ""));
    const long long away = count(c, Reason::same_direction) + count(c, Reason::facing);
    if (dominant(away, total))
      out.push_back(share(away, total) + " parallel face pairs face the same way or each other (slot walls): no outside grasp across them");
    const long long rest = count(c, Reason::rest_face);
    if (dominant(rest, total))
      out.push_back(share(rest, total) + " parallel face pairs use the face the part rests on: --rest K picks another resting face");
    return out;
  }
  if (c.pairs_with_overlap == 0) {
    out.push_back("none of the " + grouped(c.suitable_pairs) +
                  " suitable pairs overlap when one face is projected onto the other (criterion 2)");
    return out;
  }
  const long long total = c.poses;
  const long long pad = count(c, Reason::pad_off_face), palm = count(c, Reason::palm), finger = count(c, Reason::finger),
                  table = count(c, Reason::table);
  if (dominant(pad, total))
    out.push_back(share(pad, total) + " poses have a pad too little on its face: the faces are small beside the " +
                  num(g.finger_width) + " x " + num(g.pad_length) + u + " pads" +
                  (largest < g.pad_length ? unitQuestion(false) : " (--pad-fraction lowers the share a pad needs)"));
  if (dominant(palm, total))
    out.push_back(share(palm, total) + " poses put the palm into the part: the " + num(g.finger_length) + u +
                  " fingers do not reach the faces past the part's other features");
  if (dominant(finger, total))
    out.push_back(share(finger, total) + " poses put a finger into the part beside the pads: features stand in the fingers' way");
  if (dominant(table, total))
    out.push_back(share(table, total) + " poses reach below the table: the grasped faces lie too close to the resting face (--rest K picks another)");
  return out;
}

Json planJson(const PlanReportInput& in, bool with_rejected) {
  const DualModel& m = in.model;
  const PlanResult& r = in.result;
  const Mat4 m2o = modelToOutput(m.frame, in.output.frame);
  const Mat3 R = m2o.topLeftCorner<3, 3>();
  const Vec3 t = m2o.topRightCorner<3, 1>();
  auto point = [&](const Vec3& p) { return vec(R * p + t); };
  Json j;
  j["schema"] = "dualgrasp.plan/2";
  // One frame and one unit for every position, direction and pose of the document.
  j["frame"] = outputFrameName(in.output.frame);
  j["unit"] = in.unit;
  j["pose_of"] = poseOfName(in.output.pose_of);
  j["convention"] =
      "pose = gripper frame in the document's frame, row-major 4x4 and position + unit quaternion (x, y, z, w): "
      "x = closing axis from contact_i to contact_j, z = approach (palm to fingertips), y = z cross x, origin = "
      "center (midway between the pad centres; with pose_of flange, moved back along -z by flange_to_pad)";
  int holes = 0;
  for (const Face& f : m.faces) holes += int(f.loops.size()) - 1;
  const BoundingBox bb = modelBoundingBox(m, in.output.frame);
  j["model"] = Json{{"source", m.source},
                    {"bodies", m.bodies},
                    {"body", m.body},
                    {"faces", m.faces.size()},
                    {"vertices", m.vertices.size()},
                    {"edges", m.edges.size()},
                    {"hole_loops", holes},
                    {"convex", m.convex},
                    {"rest_face", m.rest_face >= 0 ? Json(m.rest_face) : Json(nullptr)},
                    {"diagonal", m.diagonal},
                    {"bbox", Json{{"min", vec(bb.lo)}, {"max", vec(bb.hi)}, {"size", vec(bb.size())}}},
                    {"centroid", point(m.frame.toModel(m.frame.centroid_in_file))},
                    {"frame", frameJson(m.frame)}};
  Json g = gripperToJson(in.gripper, in.unit);
  g["name"] = in.gripper.name;
  g["source"] = in.gripper_source;
  j["gripper"] = g;
  j["options"] = Json{{"rolls", in.options.rolls},
                      {"points_per_pair", in.options.points_per_pair},
                      {"pad_fraction", in.options.validity.pad_fraction},
                      {"unit", in.unit},
                      {"frame", outputFrameName(in.output.frame)},
                      {"pose_of", poseOfName(in.output.pose_of)},
                      {"pregrasp", in.output.pregrasp},
                      {"rank", rankByName(in.output.rank)},
                      {"roll_resolution_deg", RollIntervalOptions{}.resolution_deg},
                      {"tolerances", tolerancesJson(m.tolerances)},
                      {"input_precision", precisionJson(m)}};
  Json rej;
  for (Reason x : kReasons) rej[reasonName(x)] = count(r.counts, x);
  j["counts"] = Json{{"candidate_pairs", r.counts.candidate_pairs},
                     {"suitable_pairs", r.counts.suitable_pairs},
                     {"suitable_by_set", Json{{"ch", r.counts.suitable_ch}, {"d", r.counts.suitable_d}, {"s", r.counts.suitable_s}}},
                     {"pairs_with_overlap", r.counts.pairs_with_overlap},
                     {"points", r.counts.points},
                     {"poses", r.counts.poses},
                     {"valid", r.counts.valid},
                     {"rejected", rej}};
  j["hints"] = noGraspHints(m, in.gripper, in.unit, r.counts);
  Json pairs = Json::array();
  for (size_t k = 0; k < r.pairs.size(); ++k) {
    const PairResult& p = r.pairs[k];
    Json loops = Json::array();
    for (const auto& loop : p.overlap.loops3d()) {
      Json l = Json::array();
      for (const Vec3& q : loop) l.push_back(point(q));
      loops.push_back(l);
    }
    Json pts = Json::array();
    for (size_t pt = 0; pt < p.points.size(); ++pt) {
      // The grasp point lies on face i's plane: it is contact_i of all its poses.
      const GraspPose pose = graspPoseFor(m, p.fi, p.fj, p.points[pt], 0);
      const auto pads = padCentres(pose);
      Json iv = Json::array();
      if (k < in.analysis.intervals.size() && pt < in.analysis.intervals[k].size())
        for (const RollInterval& ri : in.analysis.intervals[k][pt]) iv.push_back(intervalJson(ri));
      pts.push_back(Json{{"center", point(pose.center)},
                         {"contact_i", point(pads[0])},
                         {"contact_j", point(pads[1])},
                         {"roll_intervals_deg", iv}});
    }
    pairs.push_back(Json{{"faces", {p.fi, p.fj}},
                         {"names", {m.faces[p.fi].name, m.faces[p.fj].name}},
                         {"set", pairSetName(p.set)},
                         {"rank_key", p.rank_key},
                         {"width", p.verdict.spacing},
                         {"axis", Json(vec(R * p.verdict.axis))},
                         {"overlap_area", p.overlap.area},
                         {"overlap", loops},
                         {"grasp_points", pts},
                         {"poses", p.poses},
                         {"valid_poses", p.valid_poses}});
  }
  j["pairs"] = std::move(pairs);
  Json grasps = Json::array();
  const std::vector<int> order = reportOrder(in);
  for (size_t k = 0; k < order.size(); ++k) {
    const Grasp& gr = r.grasps[size_t(order[k])];
    const PairResult& p = r.pairs[gr.pair];
    const FramedGrasp f = framed(in, gr.pose);
    Json e{{"rank", k},
           {"thesis_rank", gr.rank},
           {"faces", {p.fi, p.fj}},
           {"names", {m.faces[p.fi].name, m.faces[p.fj].name}},
           {"set", pairSetName(p.set)},
           {"pair", gr.pair},
           {"grasp_point", gr.point},
           {"center", vec(f.center)},
           {"contact_i", vec(f.contact_i)},
           {"contact_j", vec(f.contact_j)},
           {"axis", vec(f.axis)},
           {"approach", vec(f.approach)},
           {"roll_deg", gr.roll_deg},
           {"width", gr.pose.width},
           {"pose", poseJson(f.pose)}};
    if (in.output.pregrasp > 0) e["pregrasp"] = poseJson(f.pregrasp);
    if (size_t(order[k]) < in.analysis.quality.size()) {
      e["quality"] = qualityJson(in.analysis.quality[size_t(order[k])]);
      const auto& iv = in.analysis.intervals[size_t(gr.pair)][size_t(gr.point)];
      if (const RollInterval* ri = intervalContaining(iv, gr.roll_deg)) e["roll_interval_deg"] = intervalJson(*ri);
    }
    grasps.push_back(std::move(e));
  }
  j["grasps"] = std::move(grasps);
  if (with_rejected) {
    Json rj = Json::array();
    for (const Rejection& x : r.rejected) {
      const PairResult& p = r.pairs[x.pair];
      const GraspPose pose = graspPoseFor(m, p.fi, p.fj, p.points[x.point], x.roll_deg * std::numbers::pi / 180.0);
      const FramedGrasp f = framed(in, pose);
      rj.push_back(Json{{"faces", {p.fi, p.fj}},
                        {"pair", x.pair},
                        {"grasp_point", x.point},
                        {"center", vec(f.center)},
                        {"contact_i", vec(f.contact_i)},
                        {"contact_j", vec(f.contact_j)},
                        {"roll_deg", x.roll_deg},
                        {"reason", reasonName(x.verdict.reason)},
                        {"criterion", x.verdict.criterion},
                        {"features", offenseJson(m, x.verdict.offense, m2o)}});
    }
    j["rejected"] = std::move(rj);
  }
  requireFinite(j, m.source);
  return j;
}

std::string planCsv(const PlanReportInput& in) {
  std::ostringstream o;
  o.precision(17);
  // Lengths in the `unit` column's unit, areas in its square, angles in degrees; every point,
  // direction and pose in the `frame` column's frame (README, "Pose convention").
  o << "rank,thesis_rank,face_i,face_j,face_i_name,face_j_name,set,frame,unit,pose_of,width";
  for (const char* v : {"center", "contact_i", "contact_j", "axis", "approach", "position"})
    for (const char* c : {"_x", "_y", "_z"}) o << "," << v << c;
  o << ",qx,qy,qz,qw,roll_deg,roll_start_deg,roll_end_deg";
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) o << ",pose_" << r << c;
  o << ",pregrasp_x,pregrasp_y,pregrasp_z";
  o << ",contact_area_i,contact_area_j,com_distance,roll_free_deg,roll_margin_deg,object_clearance,table_clearance,score\n";
  const DualModel& m = in.model;
  std::ostringstream rows;
  rows.precision(17);
  bool finite = true;
  auto put = [&](double v) {
    finite = finite && std::isfinite(v);
    rows << "," << v + 0.0;
  };
  const std::vector<int> order = reportOrder(in);
  for (size_t k = 0; k < order.size(); ++k) {
    const Grasp& g = in.result.grasps[size_t(order[k])];
    const PairResult& p = in.result.pairs[g.pair];
    const FramedGrasp f = framed(in, g.pose);
    rows << k << "," << g.rank << "," << p.fi << "," << p.fj << "," << m.faces[p.fi].name << "," << m.faces[p.fj].name
         << "," << pairSetName(p.set) << "," << outputFrameName(in.output.frame) << "," << in.unit << ","
         << poseOfName(in.output.pose_of);
    put(g.pose.width);
    const Vec3 position = f.pose.topRightCorner<3, 1>();
    for (const Vec3* v : {&f.center, &f.contact_i, &f.contact_j, &f.axis, &f.approach, &position})
      for (int c = 0; c < 3; ++c) put((*v)[c]);
    for (double c : quaternionXyzw(f.pose.topLeftCorner<3, 3>())) put(c);
    put(g.roll_deg);
    const RollInterval* ri = nullptr;
    if (size_t(g.pair) < in.analysis.intervals.size())
      ri = intervalContaining(in.analysis.intervals[size_t(g.pair)][size_t(g.point)], g.roll_deg);
    if (ri) {
      put(ri->start_deg);
      put(ri->end_deg);
    } else {
      rows << ",,";
    }
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) put(f.pose(r, c));
    for (int c = 0; c < 3; ++c) put(f.pregrasp(c, 3));
    if (size_t(order[k]) < in.analysis.quality.size()) {
      const GraspQuality& qq = in.analysis.quality[size_t(order[k])];
      for (double v : {qq.contact_area[0], qq.contact_area[1], qq.com_distance, qq.roll_free_deg, qq.roll_margin_deg,
                       qq.object_clearance, qq.table_clearance, qq.score})
        put(v);
    } else {
      rows << ",,,,,,,,";
    }
    rows << "\n";
  }
  // Never write an infinity or a NaN (the JSON is checked by requireFinite).
  if (!finite) throw Error(m.source, "internal error: a non-finite number reached the CSV");
  return o.str() + rows.str();
}

std::string planSummary(const PlanReportInput& in, int best) {
  const PlanCounts& c = in.result.counts;
  const DualModel& m = in.model;
  std::ostringstream o;
  o << m.source << ": " << m.faces.size() << " faces, " << (m.convex ? "convex" : "not convex") << "\n";
  o << "  size: " << sizeLine(m, in.unit) << "\n";
  o << "  gripper: " << describeGripper(in.gripper) << " [" << in.gripper_source << "]\n";
  o << "  candidate pairs (FC)     " << c.candidate_pairs << "\n";
  o << "  suitable pairs (FPO)     " << c.suitable_pairs << "  (ch " << c.suitable_ch << ", d " << c.suitable_d << ", s "
    << c.suitable_s << ")\n";
  o << "  pairs with overlap       " << c.pairs_with_overlap << "\n";
  o << "  grasp points             " << c.points << "\n";
  o << "  poses (points x " << in.options.rolls << " rolls) " << c.poses << "\n";
  o << "  valid grasps             " << c.valid << "\n";
  o << "  rejected:";
  for (Reason x : kReasons) {
    long long n = count(c, x);
    if (n) o << " " << reasonName(x) << " " << n;
  }
  o << "\n";
  const auto& g = in.result.grasps;
  if (g.empty()) {
    o << "  no valid grasp\n";
    for (const std::string& h : noGraspHints(m, in.gripper, in.unit, c)) o << "  why: " << h << "\n";
  } else {
    const std::vector<int> order = reportOrder(in);
    o << "  best grasps by " << (in.output.rank == RankBy::thesis ? "the thesis order (7.1.10)" : "quality score")
      << " (faces, set, width, roll, centre in the " << outputFrameName(in.output.frame) << " frame, " << in.unit
      << "):\n";
    char buf[320];
    for (int k = 0; k < best && k < int(order.size()); ++k) {
      const Grasp& gr = g[size_t(order[size_t(k)])];
      const PairResult& p = in.result.pairs[gr.pair];
      const FramedGrasp f = framed(in, gr.pose);
      const double score = size_t(order[size_t(k)]) < in.analysis.quality.size() ? in.analysis.quality[size_t(order[size_t(k)])].score : 0;
      std::snprintf(buf, sizeof buf, "   %3d  %s-%s  %-2s  width %-9.4g roll %5.1f  (%.4g, %.4g, %.4g)  score %.3f\n", k,
                    m.faces[p.fi].name.c_str(), m.faces[p.fj].name.c_str(), pairSetName(p.set), gr.pose.width,
                    gr.roll_deg, f.center.x() + 0.0, f.center.y() + 0.0, f.center.z() + 0.0, score);
      o << buf;
    }
  }
  return o.str();
}

}  // namespace dg::app
