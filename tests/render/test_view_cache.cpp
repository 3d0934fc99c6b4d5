// What the renderer leaves out of a frame without changing it (render/renderer.h): a view drawn
// with ViewDraw::keep keeps the last frame's pixels, IDs and text while the other views are drawn
// again — the frame equals a full render; the keep is refused (everything drawn) after a size
// change or a frame with panels drawn into it. The translucent pass, limited to where its
// triangles project, still covers a surface that runs behind the eye. Ids taken from the colour
// pass (FrameOptions::ids_from_color) are the ID pass's, less its translucent surfaces.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "core/dual_model.h"
#include "render/model_scene.h"

#include "render/gl.h"
#include "render/ids.h"
#include "render_fixture.h"

using namespace dg;
using namespace dg::render;
using dg::testing::gl;

namespace {

// An opaque face, a translucent one in front of part of it, an edge, a point and an anchored
// label: every pass of a view has something to draw.
Scene sampleScene(const Color& face) {
  Scene s;
  addTriangle(s.opaque, Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(0, 1, 0), face, makeId(IdKind::Face, 0));
  addTriangle(s.translucent, Vec3(-0.2, -0.8, 0.3), Vec3(1.2, -0.5, 0.3), Vec3(0.5, 0.9, 0.3), {0.2f, 0.4f, 0.9f, 0.4f},
              makeId(IdKind::Hull, 0));
  addLine(s.lines, Vec3(-1, -1, 0), Vec3(1, -1, 0), {0.1f, 0.1f, 0.1f, 1}, 2.0f, makeId(IdKind::Edge, 0));
  addPoint(s.points, Vec3(0, 1, 0), {0.8f, 0.2f, 0.2f, 1}, 5.0f, makeId(IdKind::Vertex, 0));
  Label l;
  l.position = Vec3(0, -0.3, 0);
  l.text = "F";
  l.anchor = makeId(IdKind::Face, 0);
  s.labels.push_back(l);
  s.legend.push_back({face, "face"});
  return s;
}

Camera cameraAt(double azimuth) {
  Camera c;
  c.rotation = {azimuth, 10};
  c.distance = 5;
  c.near_plane = 0.1;
  c.far_plane = 20;
  return c;
}

FrameOptions options(int w = 400, int h = 200) {
  FrameOptions o;
  o.width = w;
  o.height = h;
  o.samples = 1;
  o.id_pass = true;
  return o;
}

std::vector<ViewDraw> twoViews(const Scene& a, const GpuScene& ga, const Camera& ca, const Scene& b, const GpuScene& gb,
                               const Camera& cb, int w = 400, int h = 200) {
  return {{&a, &ga, ca, {0, 0, w / 2, h}}, {&b, &gb, cb, {w / 2, 0, w - w / 2, h}}};
}

// Colour bytes of the columns [x0, x1) that differ between two frames of the same size.
long differing(const Frame& f, const Frame& g, int x0, int x1) {
  long n = 0;
  for (int y = 0; y < f.color.height; ++y)
    for (int x = x0; x < x1; ++x)
      for (int k = 0; k < 4; ++k) n += f.color.pixel(x, y)[k] != g.color.pixel(x, y)[k];
  return n;
}

// Same colours, text and panels, and (with `ids`) the same ID image.
void expectSameFrame(const Frame& f, const Frame& g, bool ids = true) {
  ASSERT_EQ(f.color.rgba.size(), g.color.rgba.size());
  EXPECT_TRUE(f.color.rgba == g.color.rgba) << differing(f, g, 0, f.color.width) << " bytes differ";
  if (ids) EXPECT_TRUE(f.ids.ids == g.ids.ids);
  ASSERT_EQ(f.text.size(), g.text.size());
  for (size_t i = 0; i < f.text.size(); ++i) {
    EXPECT_EQ(f.text[i].text, g.text[i].text);
    EXPECT_EQ(f.text[i].box.x0, g.text[i].box.x0);
    EXPECT_EQ(f.text[i].box.y0, g.text[i].box.y0);
  }
  ASSERT_EQ(f.panels.size(), g.panels.size());
  for (size_t i = 0; i < f.panels.size(); ++i) EXPECT_EQ(f.panels[i].covered, g.panels[i].covered);
}

}  // namespace

TEST(ViewCache, KeptViewKeepsItsPixelsWhileTheOtherIsDrawn) {
  DG_REQUIRE_GL();
  const Scene a = sampleScene({0.8f, 0.7f, 0.3f, 1}), b = sampleScene({0.3f, 0.7f, 0.4f, 1});
  const GpuScene ga(a), gb(b);
  Renderer& r = *gl().renderer;
  Renderer reference;  // its own targets: never keeps anything
  r.render(twoViews(a, ga, cameraAt(20), b, gb, cameraAt(20)), options());
  // The dual side turns; the real side keeps: the same frame as drawing both.
  std::vector<ViewDraw> next = twoViews(a, ga, cameraAt(20), b, gb, cameraAt(50));
  next[0].keep = true;
  const Frame kept = r.render(next, options());
  next[0].keep = false;
  const Frame full = reference.render(next, options());
  expectSameFrame(kept, full);
  EXPECT_GT(differing(kept, reference.render(twoViews(a, ga, cameraAt(20), b, gb, cameraAt(20)), options()), 200, 400), 1000)
      << "the second view did not change: the test shows nothing";

  // The keep is a promise: a kept view whose camera did move still shows the last frame's
  // pixels (so the viewer must not keep a view that changed).
  next = twoViews(a, ga, cameraAt(80), b, gb, cameraAt(50));
  next[0].keep = true;
  const Frame stale = r.render(next, options());
  EXPECT_EQ(differing(stale, full, 0, 200), 0);
  next[0].keep = false;
  EXPECT_GT(differing(stale, reference.render(next, options()), 0, 200), 1000);
}

TEST(ViewCache, KeepIsRefusedWhenTheTargetsChanged) {
  DG_REQUIRE_GL();
  const Scene a = sampleScene({0.8f, 0.7f, 0.3f, 1}), b = sampleScene({0.3f, 0.7f, 0.4f, 1});
  const GpuScene ga(a), gb(b);
  Renderer r, reference;
  r.render(twoViews(a, ga, cameraAt(80), b, gb, cameraAt(20)), options());
  // Another size: the views move, nothing of the last frame is kept.
  std::vector<ViewDraw> next = twoViews(a, ga, cameraAt(20), b, gb, cameraAt(20), 360, 200);
  next[0].keep = true;
  const Frame resized = r.render(next, options(360, 200));
  next[0].keep = false;
  expectSameFrame(resized, reference.render(next, options(360, 200)));

  // Panels drawn into the frame (before_resolve, a screenshot's ImGui) are no view's: the next
  // frame draws every view again.
  next = twoViews(a, ga, cameraAt(20), b, gb, cameraAt(20));
  r.render(next, options(), [] {
    glClearColor(1, 0, 1, 1);
    glClear(GL_COLOR_BUFFER_BIT);
  });
  next[0].keep = true;
  const Frame after_panels = r.render(next, options());
  next[0].keep = false;
  expectSameFrame(after_panels, reference.render(next, options()));
}

TEST(ViewCache, TranslucentSurfaceRunningBehindTheEyeIsDrawnWhole) {
  DG_REQUIRE_GL();
  // A translucent floor from far in front of the eye to behind it: its corners behind the eye
  // do not project, and the pass must cover the whole lower half of the view.
  Scene s;
  const Color tint{0.9f, 0.1f, 0.1f, 0.5f};
  addTriangle(s.translucent, Vec3(-50, -1, -15), Vec3(50, -1, -15), Vec3(50, -1, 15), tint, 1);
  addTriangle(s.translucent, Vec3(-50, -1, -15), Vec3(50, -1, 15), Vec3(-50, -1, 15), tint, 1);
  const GpuScene g(s);
  Camera c;
  c.rotation = {0, 0};
  c.distance = 5;
  c.near_plane = 0.1;
  c.far_plane = 40;
  FrameOptions o = options(200, 200);
  const Frame f = gl().renderer->render({{&s, &g, c, {0, 0, 200, 200}}}, o);
  for (int x : {1, 100, 198}) {
    const auto* p = f.color.pixel(x, 198);  // the bottom row: the floor just in front of the eye
    EXPECT_GT(int(p[0]) - int(p[1]), 40) << "x " << x;
  }
  const auto* top = f.color.pixel(100, 5);  // above the horizon: background
  EXPECT_LT(std::abs(int(top[0]) - int(top[1])), 10);
}

namespace {

// The ids a scene's translucent triangles carry, and those its other geometry carries.
std::set<std::uint32_t> translucentIds(const Scene& s) {
  std::set<std::uint32_t> out;
  for (const auto& v : s.translucent) out.insert(v.id);
  return out;
}
std::set<std::uint32_t> solidIds(const Scene& s) {
  std::set<std::uint32_t> out;
  for (const auto& v : s.opaque) out.insert(v.id);
  for (const auto* list : {&s.points, &s.xray_points})
    for (const auto& p : *list) out.insert(p.id);
  for (const auto* list : {&s.lines, &s.xray_lines})
    for (const auto& l : *list) out.insert(l.id);
  return out;
}

// `from_color` against the ID pass's `full`: equal wherever the ID pass shows something other
// than a translucent surface, 0 where it shows a surface only translucent triangles carry (an
// id carried by both may read either).
void expectIdsOfTheColourPass(const Frame& from_color, const Frame& full, const std::set<std::uint32_t>& translucent,
                              const std::set<std::uint32_t>& solid) {
  ASSERT_TRUE(from_color.ids_solid_only);
  ASSERT_FALSE(full.ids_solid_only);
  ASSERT_EQ(from_color.ids.ids.size(), full.ids.ids.size());
  long equal_solid = 0, zero_translucent = 0, wrong = 0;
  for (size_t i = 0; i < full.ids.ids.size(); ++i) {
    const std::uint32_t a = from_color.ids.ids[i], b = full.ids.ids[i];
    if (translucent.count(b) && !solid.count(b)) {
      zero_translucent += a == 0;
      wrong += a != 0;
    } else if (translucent.count(b) && a == 0) {
      continue;
    } else if (a == b) {
      equal_solid += b != 0;
    } else {
      ++wrong;
    }
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(equal_solid, 1000) << "no solid geometry in view: the test shows nothing";
  EXPECT_GT(zero_translucent, 100) << "no translucent surface in view: the test shows nothing";
}

}  // namespace

TEST(ViewCache, IdsFromTheColourPassAreTheIdPassLessTranslucentSurfaces) {
  DG_REQUIRE_GL();
  // The Fig. 1 object and its dual (faces, edges, vertices, dual points and edges, the
  // translucent dual faces and polar, anchored labels), and the sample scene with an x-ray point.
  const DualModel m = loadDualModel(std::string(DUALGRASP_SOURCE_DIR) + "/assets/fig1-offcentre-notch.obj");
  const Scene real = buildRealScene(m), dual = buildDualScene(m);
  Scene sample = sampleScene({0.8f, 0.7f, 0.3f, 1});
  for (auto& v : sample.translucent) v.id = makeId(IdKind::Hull, 999);  // no other geometry's id
  addPoint(sample.xray_points, Vec3(0, -0.5, -0.5), {0.1f, 0.6f, 0.6f, 1}, 6.0f, makeId(IdKind::GraspPoint, 3));
  const GpuScene g_real(real), g_dual(dual), g_sample(sample);
  const int w = 900, h = 300;
  const std::vector<ViewDraw> views = {
      {&real, &g_real, fitCamera({}, real.radius, 1.0), {0, 0, 300, h}},
      {&dual, &g_dual, fitCamera({}, 1.2 * dual.radius, 1.0), {300, 0, 300, h}},
      {&sample, &g_sample, cameraAt(20), {600, 0, 300, h}}};
  std::set<std::uint32_t> translucent, solid;
  for (const Scene* s : {&real, &dual, static_cast<const Scene*>(&sample)}) {
    translucent.merge(translucentIds(*s));
    solid.merge(solidIds(*s));
  }
  Renderer a, b;  // separate targets: neither frame keeps anything of the other
  FrameOptions o = options(w, h);
  const Frame full = a.render(views, o);
  o.ids_from_color = true;
  const Frame from_color = b.render(views, o);
  expectIdsOfTheColourPass(from_color, full, translucent, solid);
  // The colours, the labels shown (their visibility reads the ids) and the panels are the same.
  expectSameFrame(from_color, full, false);
  EXPECT_GT(from_color.text.size(), 10u);

  // With more samples the option is ignored: the ID pass runs, ids complete.
  o.samples = 4;
  const Frame ms = b.render(views, o);
  EXPECT_FALSE(ms.ids_solid_only);
  o.ids_from_color = false;
  EXPECT_TRUE(ms.ids.ids == a.render(views, o).ids.ids);
}
