#include "app/viewer_state.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/input_file.h"
#include "core/output_file.h"
#include "core/suitable_pairs.h"
#include "render/ids.h"

namespace dg::app {

namespace {

std::string num(double v, int prec = 3) {
  if (!std::isfinite(v)) return "?";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, std::abs(v) < 5e-13 ? 0.0 : v);
  return b;
}
std::string vec(const Vec3& p) { return "(" + num(p.x()) + ", " + num(p.y()) + ", " + num(p.z()) + ")"; }

struct ToggleEntry {
  const char* name;
  bool DisplayToggles::*member;
};
const ToggleEntry kToggles[] = {
    {"hull", &DisplayToggles::hull},           {"polar", &DisplayToggles::polar},
    {"dual-faces", &DisplayToggles::dual_faces}, {"dual-edges", &DisplayToggles::dual_edges},
    {"labels", &DisplayToggles::labels},       {"gripper", &DisplayToggles::gripper},
    {"legend", &DisplayToggles::legend},       {"compress", &DisplayToggles::compress},
    {"table", &DisplayToggles::table},         {"axes", &DisplayToggles::axes},
    {"face-colors", &DisplayToggles::face_colors},
};

}  // namespace

bool* findToggle(DisplayToggles& t, const std::string& name) {
  for (const ToggleEntry& e : kToggles)
    if (name == e.name) return &(t.*e.member);
  return nullptr;
}

const std::vector<std::string>& toggleNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const ToggleEntry& e : kToggles) v.push_back(e.name);
    return v;
  }();
  return names;
}

// ---- settings -------------------------------------------------------------------------------

std::string settingsPath() {
  namespace fs = std::filesystem;
  if (const char* d = std::getenv("DUALGRASP_CONFIG_DIR"); d && *d) return (fs::path(d) / "settings.ini").string();
  if (const char* x = std::getenv("XDG_CONFIG_HOME"); x && *x)
    return (fs::path(x) / "dualgrasp" / "settings.ini").string();
  if (const char* h = std::getenv("HOME"); h && *h)
    return (fs::path(h) / ".config" / "dualgrasp" / "settings.ini").string();
  return "";
}

std::string formatSettings(const ViewerSettings& s) {
  std::ostringstream o;
  o << "# dualgrasp view settings\n";
  o << "width=" << s.width << "\nheight=" << s.height << "\nsplit=" << s.split
    << "\npanel_width=" << s.panel_width << "\n";
  DisplayToggles t = s.display;
  for (const std::string& n : toggleNames()) o << "toggle." << n << "=" << (*findToggle(t, n) ? 1 : 0) << "\n";
  o << "gripper=" << s.gripper << "\nunit=" << s.unit << "\nrolls=" << s.rolls
    << "\npoints_per_pair=" << s.points_per_pair << "\npad_fraction=" << s.pad_fraction
    << "\nmsaa=" << (s.msaa == 0 ? std::string("auto") : std::to_string(s.msaa))
    << "\nrotation_mode=" << rotationModeName(s.rotation_mode) << "\n";
  for (const std::string& r : s.recent) o << "recent=" << r << "\n";
  return o.str();
}

ViewerSettings parseSettings(const std::string& text) {
  ViewerSettings s;
  std::istringstream in(text);
  std::string line;
  auto toInt = [](const std::string& v, int lo, int hi, int& out) {
    try {
      size_t used = 0;
      int x = std::stoi(v, &used);
      if (used == v.size() && x >= lo && x <= hi) out = x;
    } catch (const std::exception&) {
    }
  };
  auto toDouble = [](const std::string& v, double lo, double hi, auto& out) {
    try {
      size_t used = 0;
      double x = std::stod(v, &used);
      if (used == v.size() && std::isfinite(x) && x >= lo && x <= hi) out = static_cast<std::decay_t<decltype(out)>>(x);
    } catch (const std::exception&) {
    }
  };
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const size_t eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string k = line.substr(0, eq), v = line.substr(eq + 1);
    if (k == "width") toInt(v, 320, 16384, s.width);
    else if (k == "height") toInt(v, 240, 16384, s.height);
    else if (k == "split") toDouble(v, 0.1, 0.9, s.split);
    else if (k == "panel_width") toDouble(v, 200, 1200, s.panel_width);
    else if (k.rfind("toggle.", 0) == 0) {
      if (bool* b = findToggle(s.display, k.substr(7)); b && (v == "0" || v == "1")) *b = v == "1";
    } else if (k == "gripper") s.gripper = v;
    else if (k == "unit" && (v == "mm" || v == "cm" || v == "m" || v == "in")) s.unit = v;
    else if (k == "rolls") toInt(v, 1, 3600, s.rolls);
    else if (k == "points_per_pair") toInt(v, 1, 1000, s.points_per_pair);
    else if (k == "pad_fraction") toDouble(v, 0, 1, s.pad_fraction);
    else if (k == "msaa") {
      if (v == "auto") s.msaa = 0;
      else if (v == "1" || v == "2" || v == "4" || v == "8") s.msaa = std::stoi(v);
    }
    else if (k == "rotation_mode") {
      if (auto m = parseRotationMode(v)) s.rotation_mode = *m;
    }
    else if (k == "recent" && !v.empty() && int(s.recent.size()) < ViewerSettings::kMaxRecent) s.recent.push_back(v);
  }
  return s;
}

render::RealSceneOptions realSceneOptions(const DisplayToggles& t) {
  render::RealSceneOptions ro;
  ro.hull = t.hull;
  ro.labels = t.labels;
  ro.table = t.table;
  ro.axes = t.axes;
  ro.face_colors = t.face_colors;
  return ro;
}

render::DualSceneOptions dualSceneOptions(const DisplayToggles& t) {
  render::DualSceneOptions dop;
  dop.dual_edges = t.dual_edges;
  dop.dual_faces = t.dual_faces;
  dop.polar = t.polar;
  dop.axes = t.axes;
  dop.labels = t.labels;
  dop.table = t.table;
  dop.compress = t.compress;
  return dop;
}

const char* rotationModeName(render::RotationMode m) {
  return m == render::RotationMode::arcball ? "arcball" : "turntable";
}

std::optional<render::RotationMode> parseRotationMode(const std::string& text) {
  if (text == "turntable") return render::RotationMode::turntable;
  if (text == "arcball") return render::RotationMode::arcball;
  return std::nullopt;
}

ViewerSettings loadSettings(const std::string& path) {
  if (path.empty()) return {};
  // A missing, odd (FIFO, device) or oversized settings file is no settings file.
  std::string text;
  try {
    text = readRegularFile(path, 1 << 20, "settings file");
  } catch (const Error&) {
    return {};
  }
  return parseSettings(text);
}

void saveSettings(const std::string& path, const ViewerSettings& s) {
  namespace fs = std::filesystem;
  if (path.empty()) return;
  std::error_code ec;
  fs::create_directories(fs::path(path).parent_path(), ec);
  writeFilesTogether({OutputFile{path, formatSettings(s), {}}});  // regular files only, whole or not at all
}

void addRecent(ViewerSettings& s, const std::string& path) {
  std::error_code ec;
  std::string abs = std::filesystem::absolute(path, ec).lexically_normal().string();
  if (ec) abs = path;
  std::erase(s.recent, abs);
  s.recent.insert(s.recent.begin(), abs);
  if (int(s.recent.size()) > ViewerSettings::kMaxRecent) s.recent.resize(ViewerSettings::kMaxRecent);
}

// ---- linking --------------------------------------------------------------------------------

Link linkOf(const DualModel& m, std::uint32_t id) {
  using render::IdKind;
  Link l;
  const int k = int(render::idIndex(id));
  switch (render::idKind(id)) {
    case IdKind::Face:
    case IdKind::DualPoint:
    case IdKind::Overlap:
      if (k < int(m.faces.size())) l.face = k;
      break;
    case IdKind::Vertex:
    case IdKind::DualFace:
      if (k < int(m.vertices.size())) l.vertex = k;
      break;
    case IdKind::Edge:
    case IdKind::DualEdge:
      if (k < int(m.edges.size())) l.edge = k;
      break;
    default: break;
  }
  return l;
}

std::string faceLabel(const DualModel& m, int f) {
  if (f >= 0 && f < int(m.faces.size())) return m.faces[size_t(f)].name;
  return "f" + std::to_string(f);
}

std::string describeLink(const DualModel& m, const Link& l) {
  if (l.face >= 0) {
    const Face& f = m.faces[size_t(l.face)];
    return "face " + f.name + " (id " + std::to_string(l.face) + "): dual " + vec(f.dual) + ", sign " +
           (f.sign > 0 ? "+" : "-") + ", distance " + num(planeDistance(f.dual)) + (f.on_hull ? ", on hull" : "") +
           "\narea " + num(f.area) + (l.face == m.rest_face ? ", resting face" : "");
  }
  if (l.vertex >= 0) {
    const Vertex& v = m.vertices[size_t(l.vertex)];
    std::string fs;
    for (int f : v.faces) fs += (fs.empty() ? "" : " ") + faceLabel(m, f);
    return "vertex " + std::to_string(l.vertex) + " at " + vec(v.position) + "\ndual face through " + fs;
  }
  if (l.edge >= 0) {
    const Edge& e = m.edges[size_t(l.edge)];
    return "edge " + std::to_string(l.edge) + " (vertices " + std::to_string(e.vertices[0]) + "-" +
           std::to_string(e.vertices[1]) + ", " + (e.convex ? "convex" : "concave") + ")\ndual edge " +
           faceLabel(m, e.faces[0]) + "'-" + faceLabel(m, e.faces[1]) + "'";
  }
  return "";
}

void highlight(render::Overlay& ov, const Link& l) {
  if (l.face >= 0) ov.highlight_faces.push_back(l.face);
  if (l.vertex >= 0) ov.highlight_vertices.push_back(l.vertex);
  if (l.edge >= 0) ov.highlight_edges.push_back(l.edge);
}

// ---- highlight without rebuilding --------------------------------------------------------------

namespace {
// The highlight colour of render/model_scene.cpp (kHighlight there).
const render::Color kHighlightColor{0.00f, 0.72f, 0.85f, 1};
bool has(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }
}  // namespace

render::Color highlightFaceColor() { return {0.55f, 0.90f, 0.96f, 1}; }

std::vector<int> highlightedFaces(const render::Overlay& base, const std::vector<Link>& links) {
  std::vector<int> out;
  for (const Link& l : links)
    if (l.face >= 0 && !has(base.fail_faces, l.face)) out.push_back(l.face);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

HighlightScenes highlightScenes(const DualModel& m, const render::Overlay& base, const std::vector<Link>& links,
                                const render::DualSceneOptions& o) {
  using render::IdKind;
  using render::makeId;
  HighlightScenes h;
  std::vector<int> faces, vertices, edges;
  for (const Link& l : links) {
    if (l.face >= 0 && l.face < int(m.faces.size()) && !has(faces, l.face)) faces.push_back(l.face);
    if (l.vertex >= 0 && l.vertex < int(m.vertices.size()) && !has(vertices, l.vertex)) vertices.push_back(l.vertex);
    if (l.edge >= 0 && l.edge < int(m.edges.size()) && !has(edges, l.edge)) edges.push_back(l.edge);
  }
  h.any = !faces.empty() || !vertices.empty() || !edges.empty();
  const double r0 = render::dualCompressRadius(m, o);
  auto show = [&](const Vec3& p) { return render::compressDual(p, r0); };
  const int nf = int(m.faces.size());
  // The sizes buildRealScene / buildDualScene use for these features.
  const float pr = nf > 2000 ? 2.0f : nf > 300 ? 3.0f : 4.6f;
  for (int f : faces) {
    const float rad = pr + (has(base.fail_faces, f) ? 2.5f : 0.0f);
    render::addPoint(h.dual.points, show(m.faces[size_t(f)].dual), kHighlightColor, rad + 3.0f,
                     makeId(IdKind::DualPoint, std::uint32_t(f)));
  }
  for (int e : edges) {
    const Edge& edge = m.edges[size_t(e)];
    if (has(base.fail_edges, e)) continue;  // drawn as a failure, which wins
    render::addLine(h.real.lines, m.vertices.at(size_t(edge.vertices[0])).position, m.vertices.at(size_t(edge.vertices[1])).position,
                    kHighlightColor, 4.0f, makeId(IdKind::Edge, std::uint32_t(e)));
    if (o.dual_edges)
      render::addLine(h.dual.lines, show(m.faces.at(size_t(edge.faces[0])).dual), show(m.faces.at(size_t(edge.faces[1])).dual),
                      kHighlightColor, 3.5f, makeId(IdKind::DualEdge, std::uint32_t(e)));
  }
  for (int v : vertices) {
    render::addPoint(h.real.points, m.vertices[size_t(v)].position, kHighlightColor, 5.5f, makeId(IdKind::Vertex, std::uint32_t(v)));
    std::vector<Vec3> poly;
    for (int f : m.vertices[size_t(v)].faces) poly.push_back(show(m.faces.at(size_t(f)).dual));
    render::Color fill = kHighlightColor;
    fill[3] = 0.30f;
    render::addPolygonFan(h.dual.translucent, poly, fill, makeId(IdKind::DualFace, std::uint32_t(v)));
    for (size_t i = 0; i < poly.size(); ++i)
      render::addLine(h.dual.lines, poly[i], poly[(i + 1) % poly.size()], kHighlightColor, 3.0f,
                      makeId(IdKind::DualFace, std::uint32_t(v)));
  }
  return h;
}

std::vector<FaceRun> faceRuns(const render::Scene& real) {
  std::vector<FaceRun> runs;
  const auto& v = real.opaque;
  for (size_t i = 0; i < v.size();) {
    const std::uint32_t id = v[i].id;
    size_t j = i + 1;
    while (j < v.size() && v[j].id == id) ++j;
    if (render::idKind(id) == render::IdKind::Face) runs.push_back({int(render::idIndex(id)), int(i), int(j - i)});
    i = j;
  }
  std::stable_sort(runs.begin(), runs.end(), [](const FaceRun& a, const FaceRun& b) { return a.face < b.face; });
  return runs;
}

std::pair<size_t, size_t> runsOf(const std::vector<FaceRun>& runs, int f) {
  auto lo = std::lower_bound(runs.begin(), runs.end(), f, [](const FaceRun& r, int x) { return r.face < x; });
  auto hi = std::upper_bound(lo, runs.end(), f, [](int x, const FaceRun& r) { return x < r.face; });
  return {size_t(lo - runs.begin()), size_t(hi - runs.begin())};
}

bool softwareRenderer(const std::string& r) {
  for (const char* s : {"llvmpipe", "softpipe", "Software Rasterizer", "SWR"})
    if (r.find(s) != std::string::npos) return true;
  return false;
}

int msaaFor(int setting, const std::string& gl_renderer) {
  if (setting > 0) return setting;
  return softwareRenderer(gl_renderer) ? 1 : 4;
}

// ---- stepping -------------------------------------------------------------------------------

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

StepState stepPair(const PlanResult& r, StepState s, int delta) {
  if (r.pairs.empty()) return {-1, 0, 0};
  s.pair = s.pair < 0 ? 0 : wrap(s.pair + delta, int(r.pairs.size()));
  s.point = 0;
  s.roll = 0;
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

std::optional<StepState> nextValidPose(const PlanResult& r, const PlannerOptions& o, StepState s) {
  if (r.grasps.empty()) return std::nullopt;
  // Grasps are in priority order = (pair, point, roll) order; the first one after s, wrapping.
  auto key = [](int pair, int point, int roll) { return std::array<int, 3>{pair, point, roll}; };
  const auto cur = key(s.pair, s.point, s.roll);
  for (const Grasp& g : r.grasps)
    if (key(g.pair, g.point, g.roll_index) > cur) return StepState{g.pair, g.point, g.roll_index};
  const Grasp& g = r.grasps.front();
  return StepState{g.pair, g.point, g.roll_index};
}

// ---- the current pose -----------------------------------------------------------------------

namespace {

std::string offenseWords(const DualModel& m, const Offense& o) {
  std::string part = o.part != GripperPart::none ? std::string(gripperPartName(o.part)) : "";
  switch (o.feature) {
    case Feature::object_vertex_inside:
      return "object vertex " + std::to_string(o.vertex >= 0 ? o.vertex : o.mesh_vertex) + " lies inside the " + part;
    case Feature::object_edge_crosses:
      return "object edge " + (o.edge >= 0 ? std::to_string(o.edge) : std::string("?")) + " crosses a face of the " + part;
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
                  ? "parallel (" + num(p.verdict.angle * 180 / M_PI, 2) + " deg), facing away, spacing " + num(p.verdict.spacing) +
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
  rep.pose = graspPoseFor(m, p.fi, p.fj, p.points[size_t(step.point)], rep.roll_deg * M_PI / 180.0);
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
    GraspPose pose = graspPoseFor(m, p.fi, p.fj, p.points[size_t(step.point)], rollDegrees(r, rolls) * M_PI / 180.0);
    out.push_back(checker.checkPose(pose, p.fi, p.fj));
  }
  return out;
}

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
  if (int(m.faces.size()) > max_faces) {
    c.skipped = true;
    return c;
  }
  const SuitablePairs fpo = suitablePairs(m, g);  // the planner's criterion 1 and FPO sets
  c.ch = fpo.ch;
  c.d = fpo.d;
  c.s = fpo.s;
  return c;
}

}  // namespace dg::app
