// Primitives drawn from hand-built Scenes: line width in pixels, round point impostors, widths
// that grow with the image (FrameOptions::width_scale), and order independence of the
// translucent pass.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "render/ids.h"
#include "render_fixture.h"

using namespace dg;
using namespace dg::render;
using dg::testing::gl;

namespace {

Frame draw(const Scene& s, int w = 200, int h = 200, double dist = 5, float width_scale = 0) {
  GpuScene g(s);
  ViewDraw d;
  d.scene = &s;
  d.gpu = &g;
  d.viewport = {0, 0, w, h};
  d.camera.rotation = {0, 0};  // looking down −z
  d.camera.distance = dist;
  d.camera.near_plane = 0.1;
  d.camera.far_plane = 20;
  FrameOptions o;
  o.width = w;
  o.height = h;
  o.width_scale = width_scale;
  return gl().renderer->render({d}, o);
}

}  // namespace

TEST(Primitives, ContextIsEglAndCoreProfile) {
  DG_REQUIRE_GL();
  EXPECT_EQ(gl().context->backend().rfind("egl-", 0), 0u) << gl().context->backend();
  EXPECT_FALSE(gl().context->description().empty());
  EXPECT_GE(gl().renderer->maxSamples(), 1);
  EXPECT_GE(gl().renderer->maxSize(), 4096);
}

TEST(Primitives, UnknownBackendIsReported) {
  ContextOptions o;
  o.backends = {"vulkan"};
  try {
    createContext(o);
    FAIL() << "no error";
  } catch (const dg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown backend 'vulkan'"), std::string::npos) << e.what();
  }
}

TEST(Primitives, LinesHaveTheirPixelWidth) {
  DG_REQUIRE_GL();
  for (float width : {1.0f, 3.0f, 9.0f}) {
    Scene s;
    addLine(s.lines, Vec3(-1, 0, 0), Vec3(1, 0, 0), {0, 0, 0, 1}, width, makeId(IdKind::Edge, 7));
    Frame f = draw(s);
    // Count the line's pixels down the middle column: the width in pixels.
    int n = 0;
    for (int y = 0; y < 200; ++y) n += f.ids.at(100, y) == makeId(IdKind::Edge, 7);
    EXPECT_NEAR(n, width, 1.0) << "width " << width;
  }
}

TEST(Primitives, PointsAreRoundSpritesOfTheirRadius) {
  DG_REQUIRE_GL();
  Scene s;
  addPoint(s.points, Vec3::Zero(), {1, 0, 0, 1}, 20, makeId(IdKind::Vertex, 3));
  Frame f = draw(s);
  int n = 0, x0 = 999, x1 = -1;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 200; ++x)
      if (f.ids.at(x, y) == makeId(IdKind::Vertex, 3)) ++n, x0 = std::min(x0, x), x1 = std::max(x1, x);
  EXPECT_NEAR(n, std::numbers::pi * 400, 0.08 * std::numbers::pi * 400);  // a disc, not the 40×40 square
  EXPECT_NEAR(x1 - x0 + 1, 40, 2);
  EXPECT_EQ(f.ids.at(100 - 18, 100 - 18), 0u);  // the sprite's corner is empty
}

// Scene widths are chosen for views of up to 800 pixels; a larger image scales them with its
// size (a 2400-pixel view: 3×), so a 4K figure's lines and dual points are not hairlines and
// specks. An explicit scale wins; the ID pass draws the same widths (picking sees them).
TEST(Primitives, WidthsGrowWithTheImage) {
  DG_REQUIRE_GL();
  Scene s;
  addLine(s.lines, Vec3(-1, 0.5, 0), Vec3(1, 0.5, 0), {0, 0, 0, 1}, 3, makeId(IdKind::Edge, 7));
  addPoint(s.points, Vec3(0, -0.5, 0), {1, 0, 0, 1}, 6, makeId(IdKind::Vertex, 3));
  auto measure = [&](int size, float scale) {
    const Frame f = draw(s, size, size, 5, scale);
    int line = 0, point = 0;
    for (int y = 0; y < size; ++y) line += f.ids.at(size / 2, y) == makeId(IdKind::Edge, 7);
    for (int x = 0; x < size; ++x) point += f.ids.at(x, int(std::lround(size * 0.5 + size * 0.5 * 0.5 / (5 * std::tan(std::numbers::pi / 12))))) == makeId(IdKind::Vertex, 3);
    return std::pair<int, int>(line, point);
  };
  EXPECT_FLOAT_EQ(autoWidthScale(800, 1600), 1.0f);
  EXPECT_FLOAT_EQ(autoWidthScale(2400, 2400), 3.0f);
  EXPECT_FLOAT_EQ(autoWidthScale(300, 200), 1.0f);
  const auto [line_small, point_small] = measure(400, 0);
  const auto [line_large, point_large] = measure(2400, 0);
  EXPECT_NEAR(line_small, 3, 1);
  EXPECT_NEAR(line_large, 9, 1);
  EXPECT_NEAR(point_small, 12, 2);  // the disc's diameter through its centre
  EXPECT_NEAR(point_large, 36, 2);
  const auto [line_fixed, point_fixed] = measure(2400, 1);
  EXPECT_NEAR(line_fixed, 3, 1);
  EXPECT_NEAR(point_fixed, 12, 2);
}

TEST(Primitives, TranslucencyDoesNotDependOnDrawOrder) {
  DG_REQUIRE_GL();
  // Two translucent quads that cross each other (neither is in front everywhere).
  auto quad = [](Scene& s, double tilt, const Color& c) {
    Vec3 a(-1, -1, -tilt), b(1, -1, tilt), cc(1, 1, tilt), d(-1, 1, -tilt);
    addTriangle(s.translucent, a, b, cc, c, 0);
    addTriangle(s.translucent, a, cc, d, c, 0);
  };
  const Color red{0.9f, 0.1f, 0.1f, 0.5f}, blue{0.1f, 0.2f, 0.9f, 0.5f};
  Scene s1, s2;
  quad(s1, 0.5, red), quad(s1, -0.5, blue);
  quad(s2, -0.5, blue), quad(s2, 0.5, red);
  Frame f1 = draw(s1), f2 = draw(s2);
  ASSERT_EQ(f1.color.rgba.size(), f2.color.rgba.size());
  int maxdiff = 0;
  for (size_t i = 0; i < f1.color.rgba.size(); ++i)
    maxdiff = std::max(maxdiff, std::abs(int(f1.color.rgba[i]) - int(f2.color.rgba[i])));
  EXPECT_LE(maxdiff, 1);
  // Both colours show through where they overlap: the centre is a mix of red and blue.
  const auto* p = f1.color.pixel(100, 100);
  EXPECT_GT(p[0], 60);
  EXPECT_GT(p[2], 60);
}
