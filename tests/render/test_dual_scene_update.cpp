// The dual view moved to another dualization origin (§3.2) the way an origin drag moves it:
// buildDualScene written into a scene that held another origin's dual (or another overlay's)
// equals a scene built from scratch for the new origin, field by field, and reuses its storage;
// a GpuScene whose buffers are replaced in place with that scene (GpuScene::replace) draws
// exactly the colour and ID image a new GpuScene of it draws; a scene of another structure is
// refused and the buffers are left as they were.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <numbers>

#include <unistd.h>

#include "core/dualization_origin.h"
#include "core/feature_names.h"
#include "core/mesh.h"
#include "core/mesh_factory.h"
#include "render/ids.h"
#include "render/model_scene.h"
#include "render/palette.h"
#include "render_fixture.h"

using namespace dg;
using namespace dg::render;
using dg::testing::gl;

namespace {

const std::string kAssets = std::string(DUALGRASP_SOURCE_DIR) + "/assets/";

// The rippled sphere (nearly every triangle its own face: past the 80-label cut, past the
// 3 000 edges beyond which only feature edges are drawn, with a polar of many faces), written
// to a temporary binary STL.
std::string rippledSphere(int nu, int nv) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("dg_dual_scene_update_" + std::to_string(::getpid()) + ".stl")).string();
  writeBinaryStl(test::rippledSphere(nu, nv), path, "rippled sphere");
  return path;
}

DualModel loadSphere() {
  const std::string path = rippledSphere(60, 30);
  DualModel m = loadDualModel(path);
  std::filesystem::remove(path);
  return m;
}

// `model` moved to the origin `offset` (model frame, about the current origin).
DualModel movedBy(const DualModel& model, const Vec3& offset) {
  DualModel m = model;
  moveDualizationOrigin(m, m.frame.toFile(offset));
  return m;
}

template <class T>
bool sameBytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

void expectSameScene(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.title, b.title);
  EXPECT_EQ(a.radius, b.radius);
  EXPECT_TRUE(sameBytes(a.opaque, b.opaque));
  EXPECT_TRUE(sameBytes(a.translucent, b.translucent)) << a.translucent.size() << " vs " << b.translucent.size();
  EXPECT_TRUE(sameBytes(a.lines, b.lines)) << a.lines.size() << " vs " << b.lines.size();
  EXPECT_TRUE(sameBytes(a.points, b.points)) << a.points.size() << " vs " << b.points.size();
  EXPECT_TRUE(sameBytes(a.xray_lines, b.xray_lines));
  EXPECT_TRUE(sameBytes(a.xray_points, b.xray_points));
  ASSERT_EQ(a.decals.size(), b.decals.size());
  for (size_t k = 0; k < a.decals.size(); ++k) {
    EXPECT_EQ(a.decals[k].loops, b.decals[k].loops);
    EXPECT_EQ(a.decals[k].color, b.decals[k].color);
    EXPECT_EQ(a.decals[k].id, b.decals[k].id);
  }
  ASSERT_EQ(a.labels.size(), b.labels.size());
  for (size_t k = 0; k < a.labels.size(); ++k) {
    const Label &x = a.labels[k], &y = b.labels[k];
    EXPECT_EQ(x.text, y.text) << k;
    EXPECT_EQ(x.position, y.position) << x.text;
    EXPECT_EQ(x.color, y.color) << x.text;
    EXPECT_EQ(x.anchor, y.anchor) << x.text;
    EXPECT_EQ(x.also_anchors, y.also_anchors) << x.text;
    EXPECT_EQ(x.offset_x, y.offset_x) << x.text;
    EXPECT_EQ(x.offset_y, y.offset_y) << x.text;
    EXPECT_EQ(x.priority, y.priority) << x.text;
  }
  ASSERT_EQ(a.legend.size(), b.legend.size());
  for (size_t k = 0; k < a.legend.size(); ++k) {
    EXPECT_EQ(a.legend[k].text, b.legend[k].text);
    EXPECT_EQ(a.legend[k].color, b.legend[k].color);
    EXPECT_EQ(a.legend[k].shape, b.legend[k].shape);
  }
  EXPECT_EQ(a.notes, b.notes);
}

int plusPoints(const Scene& s) {
  int n = 0;
  for (const PointInstance& p : s.points)
    n += idKind(p.id) == IdKind::DualPoint && std::equal(p.color, p.color + 4, palette::kPlus.begin());
  return n;
}

}  // namespace

// fig1 across the notch wall E's plane (E's sign flips, so does its point's colour), the comb
// (dual faces drawn), the sphere (feature edges only, labels on the largest 80, a large polar).
TEST(DualSceneUpdate, WrittenIntoAnotherOriginsSceneEqualsAFreshBuild) {
  const DualModel fig1 = loadDualModel(kAssets + "fig1-offcentre-notch.obj");
  const int e = findFace(fig1, "E");
  ASSERT_GE(e, 0);
  const Face& E = fig1.faces[size_t(e)];
  const double step = 0.03 * fig1.diagonal;
  struct Case {
    std::string name;
    DualModel before, after;
  };
  std::vector<Case> cases;
  cases.push_back({"fig1", movedBy(fig1, (E.offset - step) * E.normal), movedBy(fig1, (E.offset + step) * E.normal)});
  const DualModel comb = loadDualModel(kAssets + "fig12-comb.obj");
  cases.push_back({"comb", movedBy(comb, Vec3(0.01, 0.02, -0.01) * comb.diagonal), movedBy(comb, Vec3(-0.02, 0.01, 0.02) * comb.diagonal)});
  const DualModel sphere = loadSphere();
  ASSERT_GT(sphere.edges.size(), 3000u);
  ASSERT_GT(sphere.faces.size(), 80u);
  cases.push_back({"sphere", movedBy(sphere, Vec3(0.05, 0.02, -0.03) * sphere.diagonal),
                   movedBy(sphere, Vec3(-0.04, 0.06, 0.01) * sphere.diagonal)});
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const Scene fresh = buildDualScene(c.after);
    // The storage of the other origin's scene, written again.
    Scene reused = buildDualScene(c.before);
    ASSERT_FALSE(sameBytes(reused.points, fresh.points)) << "the origins give the same dual: the test shows nothing";
    const TriangleVertex* storage = reused.translucent.data();
    buildDualScene(reused, c.after);
    expectSameScene(reused, fresh);
    if (reused.translucent.size() == buildDualScene(c.before).translucent.size()) {
      EXPECT_EQ(reused.translucent.data(), storage) << "the scene's storage was not reused";
    }
    // From a scene with a pair, its line and x-ray marks, and a highlight (more of everything).
    Overlay ov;
    ov.pair = std::array<int, 2>{0, 1};
    ov.highlight_faces = {0};
    ov.fail_edges = {0};
    Scene other = buildDualScene(c.before, ov);
    ASSERT_GT(other.lines.size(), fresh.lines.size());
    buildDualScene(other, c.after);
    expectSameScene(other, fresh);
    // And the other way: the overlay's scene written over the plain one.
    buildDualScene(reused, c.after, ov);
    expectSameScene(reused, buildDualScene(c.after, ov));
  }
  // E's point changed colour with its sign (§3.1.1), and nothing else did.
  const Scene b = buildDualScene(cases[0].before), a = buildDualScene(cases[0].after);
  EXPECT_EQ(cases[0].before.faces[size_t(e)].sign, 1);
  EXPECT_EQ(cases[0].after.faces[size_t(e)].sign, -1);
  EXPECT_EQ(plusPoints(a), plusPoints(b) - 1);
}

TEST(DualSceneUpdate, BuffersReplacedInPlaceDrawWhatNewBuffersDraw) {
  DG_REQUIRE_GL();
  const DualModel sphere = loadSphere();
  const Scene before = buildDualScene(movedBy(sphere, Vec3(0.05, 0.02, -0.03) * sphere.diagonal));
  const Scene after = buildDualScene(movedBy(sphere, Vec3(-0.04, 0.06, 0.01) * sphere.diagonal));
  ASSERT_FALSE(after.translucent.empty());
  ASSERT_FALSE(after.points.empty());
  ASSERT_FALSE(after.lines.empty());
  ASSERT_FALSE(after.xray_points.empty());
  Camera cam;
  cam.rotation = {30, 20};
  cam.distance = 3 * after.radius;
  cam.near_plane = 0.05 * after.radius;
  cam.far_plane = 10 * after.radius;
  FrameOptions o;
  o.width = 480;
  o.height = 400;
  o.samples = 1;
  auto draw = [&](const Scene& s, const GpuScene& g) { return gl().renderer->render({{&s, &g, cam, {0, 0, o.width, o.height}}}, o); };

  GpuScene replaced(before);
  const Frame old_frame = draw(before, replaced);
  ASSERT_TRUE(replaced.replace(after));
  const GpuScene fresh(after);
  const Frame a = draw(after, replaced), b = draw(after, fresh);
  EXPECT_TRUE(a.color.rgba == b.color.rgba);
  EXPECT_TRUE(a.ids.ids == b.ids.ids);
  EXPECT_EQ(replaced.translucent.lo, fresh.translucent.lo);
  EXPECT_EQ(replaced.translucent.hi, fresh.translucent.hi);
  long changed = 0;
  for (size_t k = 0; k < a.ids.ids.size(); ++k) changed += a.ids.ids[k] != old_frame.ids.ids[k];
  EXPECT_GT(changed, 500) << "the two origins draw alike: the test shows nothing";

  // Another structure (one more point): refused, the buffers still draw `after`.
  Scene more = after;
  addPoint(more.points, Vec3::Zero(), {1, 0, 0, 1}, 4, makeId(IdKind::Axis, 5));
  EXPECT_FALSE(replaced.replace(more));
  EXPECT_FALSE(replaced.replacePoints(replaced.points, more.points));
  const Frame c = draw(after, replaced);
  EXPECT_TRUE(c.ids.ids == b.ids.ids);
  EXPECT_TRUE(c.color.rgba == b.color.rgba);
}
