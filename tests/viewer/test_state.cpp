// The viewer's window-free logic: settings round trip, id ↔ table linking, stepping, the four
// criteria of the current pose against the planner's own verdicts, and the script parser.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iterator>

#include "viewer/loader.h"
#include "viewer/planner_job.h"
#include "viewer/script.h"
#include "viewer/linking.h"
#include "viewer/overlays.h"
#include "viewer/settings.h"
#include "viewer/stepping.h"
#include "viewer/numbers.h"
#include "core/error.h"
#include "render/ids.h"
#include "render/palette.h"

namespace dg::viewer {
namespace {

const std::string kAssets = std::string(DUALGRASP_SOURCE_DIR) + "/assets/";

TEST(ViewerSettings, RoundTripAndBadValuesSkipped) {
  ViewerSettings s;
  s.width = 1234;
  s.split = 0.3f;
  s.display.hull = true;
  s.display.labels = false;
  s.gripper = "robotiq-2f85";
  s.rolls = 12;
  addRecent(s, "/tmp/a.obj");
  addRecent(s, "/tmp/b.obj");
  addRecent(s, "/tmp/a.obj");
  ASSERT_EQ(s.recent.size(), 2u);
  EXPECT_EQ(s.recent[0], "/tmp/a.obj");
  const ViewerSettings r = parseSettings(formatSettings(s));
  EXPECT_EQ(r.width, 1234);
  EXPECT_FLOAT_EQ(r.split, 0.3f);
  EXPECT_TRUE(r.display.hull);
  EXPECT_FALSE(r.display.labels);
  EXPECT_EQ(r.gripper, "robotiq-2f85");
  EXPECT_EQ(r.rolls, 12);
  EXPECT_EQ(r.recent, s.recent);
  const ViewerSettings bad = parseSettings("width=abc\nsplit=7\nrolls=-3\nunit=furlong\ntoggle.nope=1\nnonsense\n");
  EXPECT_EQ(bad.width, ViewerSettings{}.width);
  EXPECT_FLOAT_EQ(bad.split, ViewerSettings{}.split);
  EXPECT_EQ(bad.rolls, 36);
  EXPECT_EQ(bad.unit, "mm");
  // Multisampling: "auto" (0) and the four counts round-trip; anything else is skipped.
  EXPECT_EQ(r.msaa, 0);
  for (int n : {1, 2, 4, 8}) {
    ViewerSettings m;
    m.msaa = n;
    EXPECT_EQ(parseSettings(formatSettings(m)).msaa, n);
  }
  EXPECT_NE(formatSettings(ViewerSettings{}).find("msaa=auto"), std::string::npos);
  EXPECT_EQ(parseSettings("msaa=3\n").msaa, 0);
  EXPECT_EQ(parseSettings("msaa=4x\n").msaa, 0);
  // The rotation mode: turntable by default, arcball round-trips, anything else is skipped.
  EXPECT_EQ(r.rotation_mode, render::RotationMode::turntable);
  ViewerSettings a;
  a.rotation_mode = render::RotationMode::arcball;
  EXPECT_NE(formatSettings(a).find("rotation_mode=arcball"), std::string::npos);
  EXPECT_EQ(parseSettings(formatSettings(a)).rotation_mode, render::RotationMode::arcball);
  EXPECT_EQ(parseSettings("rotation_mode=spin\n").rotation_mode, render::RotationMode::turntable);
}

TEST(ViewerMsaa, SoftwareRasterizersGetOneSample) {
  EXPECT_EQ(msaaFor(0, "llvmpipe (LLVM 15.0.6, 256 bits)"), 1);
  EXPECT_EQ(msaaFor(0, "softpipe"), 1);
  EXPECT_EQ(msaaFor(0, "NVIDIA H100 80GB HBM3/PCIe/SSE2"), 4);
  EXPECT_EQ(msaaFor(0, "AMD Radeon RX 6800 (radeonsi, navi21, LLVM 15.0.6)"), 4);
  EXPECT_EQ(msaaFor(4, "llvmpipe (LLVM 15.0.6, 256 bits)"), 4);  // the toggle wins
  EXPECT_EQ(msaaFor(1, "NVIDIA"), 1);
}

TEST(ViewerSettings, PathHonoursTheOverride) {
  ::setenv("DUALGRASP_CONFIG_DIR", "/tmp/dg-config-test", 1);
  EXPECT_EQ(settingsPath(), "/tmp/dg-config-test/settings.ini");
  ::unsetenv("DUALGRASP_CONFIG_DIR");
  ::setenv("XDG_CONFIG_HOME", "/tmp/xdg", 1);
  EXPECT_EQ(settingsPath(), "/tmp/xdg/dualgrasp/settings.ini");
  ::unsetenv("XDG_CONFIG_HOME");
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("dg_settings_" + std::to_string(::getpid()));
  const std::string file = (dir / "sub" / "settings.ini").string();
  ViewerSettings s;
  s.height = 777;
  saveSettings(file, s);
  EXPECT_EQ(loadSettings(file).height, 777);
  EXPECT_EQ(loadSettings((dir / "missing.ini").string()).height, ViewerSettings{}.height);
  fs::remove_all(dir);
}

TEST(ViewerToggles, EveryNameFindsItsFlag) {
  DisplayToggles t;
  for (const std::string& n : toggleNames()) {
    bool* b = findToggle(t, n);
    ASSERT_NE(b, nullptr) << n;
    const bool before = *b;
    *b = !before;
    EXPECT_EQ(*findToggle(t, n), !before);
  }
  EXPECT_EQ(findToggle(t, "no-such"), nullptr);
}

TEST(ViewerLinking, IdsMapToTheirTableEntries) {
  const DualModel m = loadDualModel(kAssets + "fig1-offcentre-notch.obj");
  using render::IdKind;
  using render::makeId;
  EXPECT_EQ(linkOf(m, makeId(IdKind::Face, 4)), (Link{4, -1, -1}));
  EXPECT_EQ(linkOf(m, makeId(IdKind::DualPoint, 4)), (Link{4, -1, -1}));
  EXPECT_EQ(linkOf(m, makeId(IdKind::Vertex, 3)), (Link{-1, 3, -1}));
  EXPECT_EQ(linkOf(m, makeId(IdKind::DualFace, 3)), (Link{-1, 3, -1}));
  EXPECT_EQ(linkOf(m, makeId(IdKind::Edge, 5)), (Link{-1, -1, 5}));
  EXPECT_EQ(linkOf(m, makeId(IdKind::DualEdge, 5)), (Link{-1, -1, 5}));
  EXPECT_TRUE(linkOf(m, 0).empty());
  EXPECT_TRUE(linkOf(m, makeId(IdKind::Face, 100000)).empty());
  EXPECT_TRUE(linkOf(m, makeId(IdKind::Table, 0)).empty());
  // The tooltip is the face table entry: name, dual point, sign, distance 1/|P'|.
  const Face& e = m.faces[4];
  const std::string t = describeLink(m, Link{4, -1, -1});
  EXPECT_NE(t.find("face " + e.name), std::string::npos) << t;
  EXPECT_NE(t.find(std::string("sign ") + (e.sign > 0 ? "+" : "-")), std::string::npos) << t;
  char dist[32];
  std::snprintf(dist, sizeof dist, "distance %.3g", 1.0 / e.dual.norm());
  EXPECT_NE(t.find(dist), std::string::npos) << t;
  render::Overlay ov;
  highlight(ov, Link{-1, 2, -1});
  EXPECT_EQ(ov.highlight_vertices, std::vector<int>{2});
  EXPECT_TRUE(ov.highlight_faces.empty());
}

class ViewerPlan : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    model_ = new DualModel(loadDualModel(kAssets + "fig1-offcentre-notch.obj"));
    gripper_ = defaultGripper(model_->diagonal);
    options_.rolls = 12;
    options_.points_per_pair = 4;
    result_ = new PlanResult(plan(*model_, gripper_, options_));
    checker_ = new PoseChecker(*model_, gripper_, options_.validity);
  }
  static void TearDownTestSuite() {
    delete checker_;
    delete result_;
    delete model_;
  }
  static DualModel* model_;
  static GripperParams gripper_;
  static PlannerOptions options_;
  static PlanResult* result_;
  static PoseChecker* checker_;
};
DualModel* ViewerPlan::model_ = nullptr;
GripperParams ViewerPlan::gripper_;
PlannerOptions ViewerPlan::options_;
PlanResult* ViewerPlan::result_ = nullptr;
PoseChecker* ViewerPlan::checker_ = nullptr;

TEST_F(ViewerPlan, StepsWrapAndStayInRange) {
  const PlanResult& r = *result_;
  ASSERT_GT(r.pairs.size(), 1u);
  StepState s{0, 0, 0};
  s = stepPair(r, s, -1);
  EXPECT_EQ(s.pair, int(r.pairs.size()) - 1);
  s = stepPair(r, s, 1);
  EXPECT_EQ(s.pair, 0);
  s = stepRoll(options_, s, -1);
  EXPECT_EQ(s.roll, options_.rolls - 1);
  s = stepRoll(options_, s, 1);
  EXPECT_EQ(s.roll, 0);
  const int np = int(r.pairs[0].points.size());
  if (np > 0) {
    EXPECT_EQ(stepPoint(r, s, np).point, 0);
  }
  EXPECT_EQ(clampStep(r, options_, {1000, 1000, 1000}).pair, int(r.pairs.size()) - 1);
  EXPECT_EQ(stepPair(PlanResult{}, s, 1).pair, -1);
}

TEST_F(ViewerPlan, PoseReportAgreesWithThePlanner) {
  // Every pose the planner visited: the viewer's four criteria say valid exactly when the
  // planner counted it valid; the roll sweep gives the same verdicts.
  const PlanResult& r = *result_;
  int checked = 0, valid = 0;
  for (int p = 0; p < int(r.pairs.size()); ++p)
    for (int pt = 0; pt < int(r.pairs[size_t(p)].points.size()); ++pt) {
      const StepState st{p, pt, 0};
      const auto sweep = rollSweep(*model_, r, *checker_, options_, st);
      ASSERT_EQ(int(sweep.size()), options_.rolls);
      for (int k = 0; k < options_.rolls; ++k) {
        const PoseReport rep = evaluatePose(*model_, r, *checker_, options_, {p, pt, k});
        ASSERT_TRUE(rep.have);
        EXPECT_EQ(rep.valid, sweep[size_t(k)].valid) << p << " " << pt << " " << k;
        if (!rep.valid) {
          const int crit = sweep[size_t(k)].criterion;
          ASSERT_GE(crit, 1);
          EXPECT_FALSE(rep.criteria[size_t(crit - 1)].passed) << "criterion " << crit;
        }
        valid += rep.valid;
        ++checked;
      }
    }
  EXPECT_EQ(valid, r.counts.valid);
  EXPECT_EQ(checked, r.counts.poses);
  // nextValidPose lands on valid poses and walks through all of them.
  if (!r.grasps.empty()) {
    StepState s{0, 0, -1};
    for (size_t i = 0; i < r.grasps.size(); ++i) {
      auto n = nextValidPose(r, options_, s);
      ASSERT_TRUE(n);
      EXPECT_EQ(n->pair, r.grasps[i].pair);
      EXPECT_EQ(n->roll, r.grasps[i].roll_index);
      s = *n;
    }
  }
}

TEST_F(ViewerPlan, OverlayShowsThePoseAndItsFailures) {
  const PlanResult& r = *result_;
  bool saw_fail = false;
  for (int p = 0; p < int(r.pairs.size()) && !saw_fail; ++p)
    for (int k = 0; k < options_.rolls; ++k) {
      const StepState st{p, 0, k};
      const PoseReport rep = evaluatePose(*model_, r, *checker_, options_, st);
      if (!rep.have) break;
      const render::Overlay ov = poseOverlay(*model_, r, gripper_, st, rep, {true, false});
      ASSERT_TRUE(ov.pair);
      EXPECT_EQ((*ov.pair)[0], r.pairs[size_t(p)].fi);
      ASSERT_EQ(ov.gripper.size(), 5u);  // palm, fingers, pads (G_o and G_i off)
      ASSERT_TRUE(ov.grasp_axis);
      // The pads' contact points are one width apart along the axis.
      EXPECT_NEAR(((*ov.grasp_axis)[1] - (*ov.grasp_axis)[0]).norm(), rep.pose.width, 1e-9);
      if (!rep.valid && rep.criteria[2].has_offense && !rep.criteria[2].passed) {
        EXPECT_FALSE(ov.fail_gripper.empty());
        EXPECT_NE(ov.caption.find("fails criterion"), std::string::npos);
        saw_fail = true;
        break;
      }
    }
  EXPECT_TRUE(saw_fail) << "no pose of the Fig. 1 object failed criterion 3 with an offense";
}

TEST_F(ViewerPlan, PairSetCountsMatchThePlanner) {
  const PairSetCounts c = countPairSets(*model_, gripper_);
  EXPECT_EQ(c.ch, result_->counts.suitable_ch);
  EXPECT_EQ(c.d, result_->counts.suitable_d);
  EXPECT_EQ(c.s, result_->counts.suitable_s);
}

TEST(ViewerPlannerJob, RunsInTheBackgroundAndCancels) {
  auto m = std::make_shared<const DualModel>(loadDualModel(kAssets + "fig1-offcentre-notch.obj"));
  PlannerJob job;
  PlannerOptions o;
  o.rolls = 8;
  job.start(m, defaultGripper(m->diagonal), o);
  std::optional<PlannerJob::Outcome> out;
  for (int i = 0; i < 2000 && !out; ++i) {
    out = job.take();
    if (!out) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(out);
  ASSERT_TRUE(out->result);
  EXPECT_FALSE(out->result->cancelled);
  EXPECT_FALSE(job.running());
  EXPECT_DOUBLE_EQ(job.progress(), 1.0);
  // A bad option is an error message, not a crash.
  o.rolls = 0;
  job.start(m, defaultGripper(m->diagonal), o);
  out.reset();
  for (int i = 0; i < 2000 && !out; ++i) {
    out = job.take();
    if (!out) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(out);
  EXPECT_FALSE(out->result);
  EXPECT_NE(out->error.find("rolls"), std::string::npos) << out->error;
  // Destroying a running job cancels and joins it.
  o.rolls = 3600;
  auto job2 = std::make_unique<PlannerJob>();
  job2->start(m, defaultGripper(m->diagonal), o);
  job2.reset();
}

TEST(ViewerModelLoader, LoadsInTheBackgroundAndKeepsOnlyTheLatest) {
  auto waitFor = [](ModelLoader& l) {
    std::optional<ModelLoader::Outcome> out;
    for (int i = 0; i < 4000 && !out; ++i) {
      out = l.take();
      if (!out) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return out;
  };
  ModelLoader loader;
  EXPECT_FALSE(loader.pending());
  EXPECT_FALSE(loader.take());
  ModelLoader::Request r;
  r.path = kAssets + "fig1-offcentre-notch.obj";
  r.scenes = DisplayToggles{};
  loader.start(r);
  EXPECT_TRUE(loader.pending());
  EXPECT_EQ(loader.pendingPath(), r.path);
  auto out = waitFor(loader);
  ASSERT_TRUE(out);
  EXPECT_FALSE(loader.pending());
  ASSERT_TRUE(out->model) << out->error;
  ASSERT_TRUE(out->mesh);
  EXPECT_EQ(out->model->faces.size(), 10u);
  // The scenes built on the thread are the UI thread's (same builders, same toggles).
  ASSERT_TRUE(out->scenes);
  const render::Scene real = render::buildRealScene(*out->model, {}, realSceneOptions(DisplayToggles{}));
  EXPECT_EQ((*out->scenes)[0].opaque.size(), real.opaque.size());
  EXPECT_EQ((*out->scenes)[0].radius, real.radius);
  EXPECT_FALSE(loader.take());  // once
  // A bad file: its error, no model.
  r.path = kAssets + "no-such-file.obj";
  loader.start(r);
  out = waitFor(loader);
  ASSERT_TRUE(out);
  EXPECT_FALSE(out->model);
  EXPECT_NE(out->error.find("no-such-file.obj"), std::string::npos) << out->error;
  // A newer request supersedes the pending one: only the cube arrives.
  r.path = kAssets + "fig1-offcentre-notch.obj";
  loader.start(r);
  r.path = kAssets + "cube.obj";
  loader.start(r);
  out = waitFor(loader);
  ASSERT_TRUE(out);
  ASSERT_TRUE(out->model);
  EXPECT_EQ(out->request.path, kAssets + "cube.obj");
  EXPECT_EQ(out->model->faces.size(), 6u);
  // Cancel discards: nothing arrives; the threads finish and are joined.
  loader.start(r);
  loader.cancel();
  EXPECT_FALSE(loader.pending());
  for (int i = 0; i < 4000 && loader.working() > 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(loader.working(), 0);
  EXPECT_FALSE(loader.take());
  // Destroying a loader with a load in flight joins it.
  auto l2 = std::make_unique<ModelLoader>();
  l2->start(r);
  l2.reset();
}

// The highlight drawn apart from the scenes must be what the scene builders draw for it: the
// builders with Overlay::highlight_* set are the oracle, their highlight-coloured items against
// the small scenes, and the real view's recoloured face triangles against the face runs.
TEST(ViewerHighlight, MatchesWhatTheSceneBuildersDraw) {
  const DualModel m = loadDualModel(kAssets + "fig1-offcentre-notch.obj");
  const render::DualSceneOptions dop;
  const render::Color hc = render::palette::kHighlight;
  auto isHigh = [&](const float* c) { return std::abs(c[0] - hc[0]) + std::abs(c[1] - hc[1]) + std::abs(c[2] - hc[2]) < 1e-6f; };
  auto lineKey = [](const render::LineInstance& l) {
    return std::vector<double>{l.a[0], l.a[1], l.a[2], l.b[0], l.b[1], l.b[2], l.width, double(l.id), l.color[3]};
  };
  auto pointKey = [](const render::PointInstance& p) {
    return std::vector<double>{p.center[0], p.center[1], p.center[2], p.radius, double(p.id), p.color[3]};
  };
  auto triKey = [](const render::TriangleVertex& v) {
    return std::vector<double>{v.position[0], v.position[1], v.position[2], double(v.id), v.color[3]};
  };
  auto highOf = [&](const auto& items, auto key) {
    std::vector<std::vector<double>> out;
    for (const auto& x : items)
      if (isHigh(x.color)) out.push_back(key(x));
    std::sort(out.begin(), out.end());
    return out;
  };
  auto all = [](const auto& items, auto key) {
    std::vector<std::vector<double>> out;
    for (const auto& x : items) out.push_back(key(x));
    std::sort(out.begin(), out.end());
    return out;
  };
  // A convex edge: the fig. 1 model draws every edge, so the builder's line is replaced, not added.
  const int face = 4, vertex = 3, edge = 5;
  for (const Link& l : {Link{face, -1, -1}, Link{-1, vertex, -1}, Link{-1, -1, edge}}) {
    SCOPED_TRACE(describeLink(m, l));
    render::Overlay base, lit;
    highlight(lit, l);
    const render::Scene r0 = render::buildRealScene(m, base), r1 = render::buildRealScene(m, lit);
    const render::Scene d0 = render::buildDualScene(m, base, dop), d1 = render::buildDualScene(m, lit, dop);
    const render::HighlightScenes h = highlightScenes(m, base, {l}, dop);
    EXPECT_TRUE(h.any);
    // Nothing highlight-coloured without the highlight, so the comparison below is the highlight.
    EXPECT_TRUE(highOf(r0.lines, lineKey).empty());
    EXPECT_TRUE(highOf(d0.points, pointKey).empty());
    EXPECT_EQ(highOf(r1.lines, lineKey), all(h.real.lines, lineKey));
    EXPECT_EQ(highOf(r1.points, pointKey), all(h.real.points, pointKey));
    EXPECT_EQ(highOf(d1.lines, lineKey), all(h.dual.lines, lineKey));
    EXPECT_EQ(highOf(d1.points, pointKey), all(h.dual.points, pointKey));
    EXPECT_EQ(highOf(d1.translucent, triKey), all(h.dual.translucent, triKey));
    EXPECT_FALSE(h.real.lines.empty() && h.real.points.empty() && h.dual.points.empty() && h.dual.translucent.empty());
    // The real view's faces: the builder's recoloured triangles are exactly the face's runs.
    const std::vector<int> faces = highlightedFaces(base, {l});
    EXPECT_EQ(faces, l.face >= 0 ? std::vector<int>{l.face} : std::vector<int>{});
    const std::vector<FaceRun> runs = faceRuns(r0);
    const render::Color fc = render::palette::kHighlightFace;
    size_t recoloured = 0;
    for (size_t i = 0; i < r1.opaque.size(); ++i)
      if (r1.opaque[i].color[0] == fc[0] && r1.opaque[i].color[1] == fc[1] && r1.opaque[i].color[2] == fc[2]) {
        ++recoloured;
        EXPECT_EQ(r1.opaque[i].id, render::makeId(render::IdKind::Face, std::uint32_t(face)));
      }
    size_t in_runs = 0;
    for (int f : faces) {
      const auto [b, e] = runsOf(runs, f);
      ASSERT_LT(b, e);
      for (size_t k = b; k < e; ++k) {
        in_runs += size_t(runs[k].count);
        for (int i = runs[k].first; i < runs[k].first + runs[k].count; ++i)
          EXPECT_EQ(r0.opaque[size_t(i)].id, render::makeId(render::IdKind::Face, std::uint32_t(f)));
      }
    }
    EXPECT_EQ(recoloured, in_runs);
    EXPECT_EQ(r0.opaque.size(), r1.opaque.size());
  }
  // Every face has its runs, and they cover each face's triangles once.
  const std::vector<FaceRun> runs = faceRuns(render::buildRealScene(m));
  for (int f = 0; f < int(m.faces.size()); ++f) {
    const auto [b, e] = runsOf(runs, f);
    int n = 0;
    for (size_t k = b; k < e; ++k) n += runs[k].count;
    EXPECT_EQ(n, 3 * int(m.faces[size_t(f)].triangles.size())) << f;
  }
  // A failing face keeps the failure colour: not recoloured; nothing to draw for no links.
  render::Overlay failing;
  failing.fail_faces = {face};
  EXPECT_TRUE(highlightedFaces(failing, {Link{face, -1, -1}}).empty());
  EXPECT_FALSE(highlightScenes(m, {}, {}, dop).any);
}

TEST(ViewerScript, ParsesAndRefusesBadLines) {
  const auto cmds = parseScript("# demo\nopen assets/my model.obj\n\nroll 30\n! open missing.obj\nhover face 3\nscreenshot /tmp/a b.png\nquit\n", "s.txt");
  ASSERT_EQ(cmds.size(), 6u);
  EXPECT_EQ(cmds[0].verb, "open");
  EXPECT_EQ(cmds[0].args, std::vector<std::string>{"assets/my model.obj"});
  EXPECT_EQ(cmds[0].line, 2);
  EXPECT_DOUBLE_EQ(scriptNumber(cmds[1], 0), 30);
  EXPECT_TRUE(cmds[2].expect_fail);
  EXPECT_EQ(cmds[3].args.size(), 2u);
  EXPECT_EQ(scriptInt(cmds[3], 1), 3);
  EXPECT_EQ(cmds[4].args[0], "/tmp/a b.png");
  EXPECT_THROW(parseScript("frobnicate 3\n", "s.txt"), Error);
  const auto bench = parseScript("start-planner\nbench-frames 20 orbit\nwait-planner\nmsaa auto\n", "s.txt");
  ASSERT_EQ(bench.size(), 4u);
  EXPECT_EQ(bench[1].args, (std::vector<std::string>{"20", "orbit"}));
  EXPECT_THROW(parseScript("bench-frames 20\n", "s.txt"), Error);
  EXPECT_THROW(parseScript("msaa\n", "s.txt"), Error);
  EXPECT_THROW(parseScript("pair\n", "s.txt"), Error);
  EXPECT_THROW(parseScript("pair 1 2\n", "s.txt"), Error);
  const auto more = parseScript("open-async a b.stl\nwait-load\ncancel-load\nexpect-loading\norbit 10 -5\n"
                                "rotation-mode arcball\nexpect-rotation-mode turntable\n", "s.txt");
  ASSERT_EQ(more.size(), 7u);
  EXPECT_EQ(more[0].args, std::vector<std::string>{"a b.stl"});
  EXPECT_EQ(more[4].args, (std::vector<std::string>{"10", "-5"}));
  EXPECT_THROW(parseScript("orbit 10\n", "s.txt"), Error);
  EXPECT_THROW(parseScript("rotation-mode\n", "s.txt"), Error);
  EXPECT_THROW(parseScript("wait-load now\n", "s.txt"), Error);
  try {
    parseScript("quit\nbogus\n", "s.txt");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("s.txt: line 2"), std::string::npos) << e.what();
  }
  ScriptCommand c;
  c.verb = "pair";
  c.args = {"x1"};
  EXPECT_THROW(scriptInt(c, 0), Error);
  c.args = {"nan"};
  EXPECT_THROW(scriptNumber(c, 0), Error);
}

TEST(ViewerNumbers, NeverMinusZero) {
  // A face normal's zero component is often −0.0 after a cross product; the tables print num().
  for (double z : {-0.0, 0.0, -1e-14, 1e-14, -4e-13})
    for (int prec : {3, 4}) EXPECT_EQ(num(z, prec), "0") << z;
  EXPECT_EQ(vec(Vec3(-0.0, 1.0, -0.0)), "(0, 1, 0)");
  EXPECT_EQ(num(-0.5), "-0.5");  // a real negative keeps its sign
  EXPECT_EQ(num(std::nan("")), "?");
}

// A hand-made plan: pairs with the sets, faces and valid counts the filter tests against.
PlanResult filterPlan() {
  PlanResult r;
  const struct { int fi, fj; PairSet set; int valid; } rows[] = {
      {0, 1, PairSet::ch, 3}, {1, 2, PairSet::d, 0}, {2, 3, PairSet::s, 0}, {0, 3, PairSet::s, 5},
      {3, 4, PairSet::d, 1},  {1, 4, PairSet::ch, 0}};
  for (const auto& row : rows) {
    PairResult p;
    p.fi = row.fi, p.fj = row.fj, p.set = row.set, p.valid_poses = row.valid, p.poses = 8;
    p.points.resize(2);
    r.pairs.push_back(p);
  }
  for (int k = 0; k < int(r.pairs.size()); ++k)
    for (int v = 0; v < r.pairs[size_t(k)].valid_poses; ++v) {
      Grasp g;
      g.pair = k, g.point = v % 2, g.roll_index = v;
      r.grasps.push_back(g);
    }
  return r;
}

TEST(ViewerPairFilter, StepsVisitExactlyTheAdmittedPairs) {
  const PlanResult r = filterPlan();
  PairFilter valid, s_set, face3, none_pass;
  valid.valid_only = true;
  s_set.set = PairSet::s;
  face3.face = 3;
  none_pass.set = PairSet::ch;
  none_pass.face = 3;  // no FPO_ch pair has face 3
  const std::vector<std::pair<PairFilter, std::vector<int>>> cases = {
      {PairFilter{}, {0, 1, 2, 3, 4, 5}}, {valid, {0, 3, 4}}, {s_set, {2, 3}}, {face3, {2, 3, 4}}};
  for (const auto& [f, want] : cases) {
    EXPECT_EQ(admittedPairs(r, f), want);
    // Forwards from before the first pair: each admitted pair once, in order, then wrapping.
    StepState s{-1, 0, 0};
    for (size_t k = 0; k < 2 * want.size(); ++k) {
      s = stepPair(r, s, 1, f);
      EXPECT_EQ(s.pair, want[k % want.size()]);
      EXPECT_EQ(s.point, 0);
    }
    for (size_t k = 1; k <= want.size(); ++k) {
      s = stepPair(r, s, -1, f);
      EXPECT_EQ(s.pair, want[(2 * want.size() - 1 - k) % want.size()]);
    }
    // Next valid stays on admitted pairs.
    StepState v{-1, 0, 0};
    for (int k = 0; k < 12; ++k) {
      const auto n = nextValidPose(r, {}, v, f);
      const bool any_valid = std::any_of(want.begin(), want.end(), [&](int p) { return r.pairs[size_t(p)].valid_poses > 0; });
      ASSERT_EQ(n.has_value(), any_valid);
      if (!n) break;
      EXPECT_TRUE(admits(f, r.pairs[size_t(n->pair)]));
      v = *n;
    }
  }
  // Nothing passes: the step stays where it is and next valid finds nothing.
  EXPECT_TRUE(admittedPairs(r, none_pass).empty());
  EXPECT_EQ(stepPair(r, {1, 1, 2}, 1, none_pass).pair, 1);
  EXPECT_EQ(admittedStep(r, {1, 1, 2}, none_pass).point, 1);
  EXPECT_FALSE(nextValidPose(r, {}, {0, 0, 0}, none_pass));
  // Setting a filter moves to the first admitted pair at or after the current one.
  EXPECT_EQ(admittedStep(r, {5, 1, 0}, valid).pair, 0);
  EXPECT_EQ(admittedStep(r, {3, 1, 4}, valid).point, 1);  // already admitted: unchanged
}

// CIE L*a*b* of a display (sRGB) colour, D65: the ΔE*76 distance below is perceptual.
std::array<double, 3> lab(const render::Color& c) {
  auto lin = [](double u) { return u <= 0.04045 ? u / 12.92 : std::pow((u + 0.055) / 1.055, 2.4); };
  const double r = lin(c[0]), g = lin(c[1]), b = lin(c[2]);
  const double x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047, y = 0.2126 * r + 0.7152 * g + 0.0722 * b,
               z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
  auto f = [](double t) { return t > 216.0 / 24389 ? std::cbrt(t) : (24389.0 / 27 * t + 16) / 116; };
  return {116 * f(y) - 16, 500 * (f(x) - f(y)), 200 * (f(y) - f(z))};
}
double deltaE(const render::Color& a, const render::Color& b) {
  const auto p = lab(a), q = lab(b);
  return std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]);
}

TEST(ViewerPalette, FaceColoursStayClearOfTheHighlight) {
  namespace pal = render::palette;
  // ΔE*76 ≥ 20: two colours a viewer tells apart at a glance (2.3 is just noticeable).
  const double kApart = 20;
  for (const render::Color& c : pal::kFacePalette) {
    EXPECT_GE(deltaE(c, pal::kHighlight), kApart);
    EXPECT_GE(deltaE(c, pal::kHighlightFace), kApart);
    EXPECT_GE(deltaE(c, pal::kPair), kApart);
    EXPECT_GE(deltaE(c, pal::kFailFace), kApart);
  }
  // Neighbouring entries (faces f and f+1) differ too.
  const size_t n = std::size(pal::kFacePalette);
  for (size_t k = 0; k < n; ++k) EXPECT_GE(deltaE(pal::kFacePalette[k], pal::kFacePalette[(k + 1) % n]), kApart) << k;
  // The real view's face-colors draw takes its colours from that palette, and only from it.
  const DualModel m = loadDualModel(kAssets + "fig12-comb.obj");
  render::RealSceneOptions o;
  o.face_colors = true;
  const render::Scene s = render::buildRealScene(m, {}, o);
  ASSERT_FALSE(s.opaque.empty());
  for (const render::TriangleVertex& v : s.opaque) {
    if (render::idKind(v.id) != render::IdKind::Face) continue;
    const bool in = std::any_of(std::begin(pal::kFacePalette), std::end(pal::kFacePalette), [&](const render::Color& c) {
      return c[0] == v.color[0] && c[1] == v.color[1] && c[2] == v.color[2];
    });
    ASSERT_TRUE(in) << "face " << render::idIndex(v.id);
  }
}

}  // namespace
}  // namespace dg::viewer
