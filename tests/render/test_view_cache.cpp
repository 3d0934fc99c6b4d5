// What the renderer leaves out of a frame without changing it (render/renderer.h): a view drawn
// with ViewDraw::keep keeps the last frame's pixels, IDs and text while the other views are drawn
// again — the frame equals a full render; the keep is refused (everything drawn) after a size
// change or a frame with panels drawn into it. The translucent pass, limited to where its
// triangles project, still covers a surface that runs behind the eye.
#include <gtest/gtest.h>

#include <cmath>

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

void expectSameFrame(const Frame& f, const Frame& g) {
  ASSERT_EQ(f.color.rgba.size(), g.color.rgba.size());
  EXPECT_TRUE(f.color.rgba == g.color.rgba) << differing(f, g, 0, f.color.width) << " bytes differ";
  EXPECT_TRUE(f.ids.ids == g.ids.ids);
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
