#include "app/plan_json.h"

#include <cstdio>
#include <sstream>

#include "app/gripper_io.h"

namespace dg::app {

namespace {

Json vec(const Vec3& v) { return Json::array({v.x() + 0.0, v.y() + 0.0, v.z() + 0.0}); }

Json mat4(const Mat4& m) {
  Json rows = Json::array();
  for (int r = 0; r < 4; ++r) rows.push_back(Json::array({m(r, 0) + 0.0, m(r, 1) + 0.0, m(r, 2) + 0.0, m(r, 3) + 0.0}));
  return rows;
}

const Reason kReasons[] = {Reason::not_parallel, Reason::same_direction, Reason::facing,   Reason::too_wide,
                           Reason::too_narrow,   Reason::rest_face,      Reason::no_overlap, Reason::pad_off_face,
                           Reason::palm,         Reason::finger,         Reason::table};

long long count(const PlanCounts& c, Reason r) {
  auto it = c.rejected.find(r);
  return it == c.rejected.end() ? 0 : it->second;
}

}  // namespace

Json offenseJson(const DualModel& m, const Offense& o) {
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
  if (o.feature != Feature::none) j["point"] = vec(o.point);
  if (o.value != 0) j["value"] = o.value;
  return j;
}

Json planJson(const PlanReportInput& in, bool with_rejected) {
  const DualModel& m = in.model;
  const PlanResult& r = in.result;
  Json j;
  j["schema"] = "dualgrasp.plan/1";
  int holes = 0;
  for (const Face& f : m.faces) holes += int(f.loops.size()) - 1;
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
                    {"frame", frameJson(m.frame)}};
  Json g = gripperToJson(in.gripper, in.unit);
  g["name"] = in.gripper.name;
  g["source"] = in.gripper_source;
  j["gripper"] = g;
  j["options"] = Json{{"rolls", in.options.rolls},
                      {"points_per_pair", in.options.points_per_pair},
                      {"pad_fraction", in.options.validity.pad_fraction},
                      {"unit", in.unit},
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
  Json pairs = Json::array();
  for (const PairResult& p : r.pairs) {
    Json loops = Json::array();
    for (const auto& loop : p.overlap.loops3d()) {
      Json l = Json::array();
      for (const Vec3& q : loop) l.push_back(vec(q));
      loops.push_back(l);
    }
    Json pts = Json::array();
    for (const Vec3& q : p.points) pts.push_back(vec(q));
    pairs.push_back(Json{{"faces", {p.fi, p.fj}},
                         {"names", {m.faces[p.fi].name, m.faces[p.fj].name}},
                         {"set", pairSetName(p.set)},
                         {"rank_key", p.rank_key},
                         {"width", p.verdict.spacing},
                         {"overlap_area", p.overlap.area},
                         {"overlap", loops},
                         {"points", pts},
                         {"poses", p.poses},
                         {"valid_poses", p.valid_poses}});
  }
  j["pairs"] = std::move(pairs);
  Json grasps = Json::array();
  for (const Grasp& gr : r.grasps) {
    const PairResult& p = r.pairs[gr.pair];
    const Mat3 R = gripperRotation(gr.pose);
    grasps.push_back(Json{{"rank", gr.rank},
                          {"faces", {p.fi, p.fj}},
                          {"set", pairSetName(p.set)},
                          {"point", vec(gr.pose.center)},
                          {"axis", vec(R.col(0))},
                          {"approach", vec(R.col(2))},
                          {"roll_deg", gr.roll_deg},
                          {"width", gr.pose.width},
                          {"pose", mat4(gr.pose_model)},
                          {"pose_file", mat4(gr.pose_file)}});
  }
  j["grasps"] = std::move(grasps);
  if (with_rejected) {
    Json rj = Json::array();
    for (const Rejection& x : r.rejected) {
      const PairResult& p = r.pairs[x.pair];
      rj.push_back(Json{{"faces", {p.fi, p.fj}},
                        {"point", vec(p.points[x.point])},
                        {"roll_deg", x.roll_deg},
                        {"reason", reasonName(x.verdict.reason)},
                        {"criterion", x.verdict.criterion},
                        {"features", offenseJson(m, x.verdict.offense)}});
    }
    j["rejected"] = std::move(rj);
  }
  requireFinite(j, m.source);
  return j;
}

std::string planCsv(const PlanReportInput& in) {
  std::ostringstream o;
  o.precision(17);
  o << "rank,face_i,face_j,set,width,point_x,point_y,point_z,axis_x,axis_y,axis_z,approach_x,approach_y,approach_z,roll_deg";
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) o << ",pose_file_" << r << c;
  o << "\n";
  // Point, axis and approach in the file frame, like the pose.
  for (const Grasp& g : in.result.grasps) {
    const PairResult& p = in.result.pairs[g.pair];
    const Mat3 R = in.model.frame.rotation.transpose() * gripperRotation(g.pose);
    const Vec3 c = in.model.frame.toFile(g.pose.center);
    o << g.rank << "," << p.fi << "," << p.fj << "," << pairSetName(p.set) << "," << g.pose.width << "," << c.x() + 0.0
      << "," << c.y() + 0.0 << "," << c.z() + 0.0;
    for (int col : {0, 2})
      for (int k = 0; k < 3; ++k) o << "," << R(k, col) + 0.0;
    o << "," << g.roll_deg;
    for (int r = 0; r < 4; ++r)
      for (int cc = 0; cc < 4; ++cc) o << "," << g.pose_file(r, cc) + 0.0;
    o << "\n";
  }
  return o.str();
}

std::string planSummary(const PlanReportInput& in, int best) {
  const PlanCounts& c = in.result.counts;
  const DualModel& m = in.model;
  std::ostringstream o;
  o << m.source << ": " << m.faces.size() << " faces, " << (m.convex ? "convex" : "not convex") << "\n";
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
  } else {
    o << "  best grasps (faces, set, width, roll, centre in the file frame):\n";
    char buf[256];
    for (int k = 0; k < best && k < int(g.size()); ++k) {
      const PairResult& p = in.result.pairs[g[k].pair];
      Vec3 cf = m.frame.toFile(g[k].pose.center);
      std::snprintf(buf, sizeof buf, "   %3d  %s-%s  %-2s  width %-9.4g roll %5.1f  (%.4g, %.4g, %.4g)\n", k,
                    m.faces[p.fi].name.c_str(), m.faces[p.fj].name.c_str(), pairSetName(p.set), g[k].pose.width,
                    g[k].roll_deg, cf.x() + 0.0, cf.y() + 0.0, cf.z() + 0.0);
      o << buf;
    }
  }
  return o.str();
}

}  // namespace dg::app
