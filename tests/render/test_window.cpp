// The "glfw" context backend: a real window under X (xvfb-run -a in scripts/test.sh), the
// renderer drawing into it, the frame read back and shown in the window's own framebuffer.
// Skipped with a message when DISPLAY is unset. Run: xvfb-run -a build/bin/render_test_window
#include <gtest/gtest.h>

#include "render/gl.h"  // epoxy before GLFW, which then includes no GL header
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <numbers>

#include <array>
#include <cmath>
#include <cstdlib>
#include <map>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "core/dual_model.h"
#include "core/error.h"
#include "render/context.h"
#include "render/ids.h"
#include "render/model_scene.h"
#include "render/renderer.h"

using namespace dg;
using namespace dg::render;

namespace {

constexpr int kW = 320, kH = 240;

bool haveDisplay() {
  const char* d = std::getenv("DISPLAY");
  return d && *d;
}

#define DG_REQUIRE_DISPLAY()                                                                     \
  do {                                                                                           \
    if (!haveDisplay())                                                                          \
      GTEST_SKIP() << "DISPLAY is not set: the GLFW window test needs an X server; run it as "  \
                      "`xvfb-run -a build/bin/render_test_window` (scripts/test.sh does)";       \
  } while (0)

std::unique_ptr<Context> window(int w = kW, int h = kH) {
  ContextOptions o;
  o.backends = {"glfw"};
  o.width = w;
  o.height = h;
  o.visible = true;
  o.title = "render_test_window";
  return createContext(o);
}

// The frame's background as bytes (FrameOptions' default colour, rounded as the readback is).
std::array<int, 3> backgroundBytes() {
  const Color c = FrameOptions{}.background;
  return {int(c[0] * 255 + 0.5f), int(c[1] * 255 + 0.5f), int(c[2] * 255 + 0.5f)};
}

bool near(const std::uint8_t* p, const std::array<int, 3>& c, int tol = 2) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(int(p[k]) - c[size_t(k)]) > tol) return false;
  return true;
}

// A square of half-size 1 in the plane z = 0, facing +z, with a known id.
Scene square(const Color& c) {
  Scene s;
  const std::uint32_t id = makeId(IdKind::Face, 3);
  addTriangle(s.opaque, Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(1, 1, 0), c, id);
  addTriangle(s.opaque, Vec3(-1, -1, 0), Vec3(1, 1, 0), Vec3(-1, 1, 0), c, id);
  s.radius = 1.5;
  return s;
}

// Looking down −z from distance d: the square spans ±1/(d·tan 15°) of the half-height.
Camera headOn(double d) {
  Camera c;
  c.rotation = {0, 0};
  c.distance = d;
  c.near_plane = 0.1;
  c.far_plane = 50;
  return c;
}

}  // namespace

TEST(Window, GlfwContextIsARealWindowWithACoreProfile) {
  DG_REQUIRE_DISPLAY();
  auto ctx = window();
  EXPECT_EQ(ctx->backend(), "glfw");
  ASSERT_NE(ctx->window(), nullptr);
  auto* w = static_cast<GLFWwindow*>(ctx->window());
  int ww = 0, wh = 0;
  glfwGetWindowSize(w, &ww, &wh);
  EXPECT_EQ(ww, kW);
  EXPECT_EQ(wh, kH);
  EXPECT_EQ(glfwGetWindowAttrib(w, GLFW_OPENGL_PROFILE), GLFW_OPENGL_CORE_PROFILE);
  const int major = glfwGetWindowAttrib(w, GLFW_CONTEXT_VERSION_MAJOR);
  const int minor = glfwGetWindowAttrib(w, GLFW_CONTEXT_VERSION_MINOR);
  EXPECT_GE(major * 10 + minor, 33) << ctx->description();
  GLint gl_major = 0, gl_minor = 0, flags = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &gl_major);
  glGetIntegerv(GL_MINOR_VERSION, &gl_minor);
  glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &flags);
  EXPECT_GE(gl_major * 10 + gl_minor, 33) << ctx->description();
  EXPECT_TRUE(flags & GL_CONTEXT_CORE_PROFILE_BIT) << ctx->description();
  EXPECT_FALSE(ctx->description().empty());
}

TEST(Window, DrawsASceneReadsItBackAndPresentsItInTheWindow) {
  DG_REQUIRE_DISPLAY();
  auto ctx = window();
  Renderer renderer;
  auto* w = static_cast<GLFWwindow*>(ctx->window());
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(w, &fw, &fh);
  ASSERT_GT(fw, 0);
  ASSERT_GT(fh, 0);

  const Scene s = square({0.9f, 0.2f, 0.1f, 1});
  GpuScene gpu(s);
  // At distance d the view's half-height is d·tan 15° scene units: the square covers the
  // middle 1/(d·tan 15°) of it in each direction (of the height; of the width ÷ aspect).
  const double d = 8;
  const double half = 1.0 / (d * std::tan(15 * std::numbers::pi / 180));  // ≈ 0.466 of the half-height
  ViewDraw v{&s, &gpu, headOn(d), {0, 0, fw, fh}};
  FrameOptions o;
  o.width = fw;
  o.height = fh;
  const Frame f = renderer.render({v}, o);
  ASSERT_EQ(f.color.width, fw);
  ASSERT_EQ(f.color.height, fh);
  const auto bg = backgroundBytes();
  // The object at the centre (its id and a red colour), background in every corner.
  EXPECT_EQ(f.ids.at(fw / 2, fh / 2), makeId(IdKind::Face, 3));
  const std::uint8_t* c = f.color.pixel(fw / 2, fh / 2);
  EXPECT_GT(int(c[0]), int(c[1]) + 60) << "not the square's red";
  EXPECT_FALSE(near(c, bg, 10));
  for (auto [x, y] : {std::pair{2, 2}, {fw - 3, 2}, {2, fh - 3}, {fw - 3, fh - 3}}) {
    EXPECT_TRUE(near(f.color.pixel(x, y), bg)) << "corner " << x << "," << y;
    EXPECT_EQ(f.ids.at(x, y), 0u);
  }
  // The square's edge where the projection puts it: inside just within, outside just beyond.
  const int cy = fh / 2, in = int(fh / 2.0 * half * 0.9), out = int(fh / 2.0 * half * 1.1) + 2;
  EXPECT_EQ(f.ids.at(fw / 2, cy - in), makeId(IdKind::Face, 3));
  EXPECT_EQ(f.ids.at(fw / 2, cy - out), 0u);
  EXPECT_EQ(f.ids.at(fw / 2 + in, cy), makeId(IdKind::Face, 3));
  EXPECT_EQ(f.ids.at(fw / 2 + out, cy), 0u);

  // The same picture in the window's default framebuffer (bottom row first).
  renderer.present(fw, fh);
  std::vector<std::uint8_t> back(size_t(fw) * fh * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, fw, fh, GL_RGBA, GL_UNSIGNED_BYTE, back.data());
  ASSERT_EQ(glGetError(), GLenum(GL_NO_ERROR));
  auto windowPixel = [&](int x, int y) { return &back[(size_t(fh - 1 - y) * fw + x) * 4]; };
  for (auto [x, y] : {std::pair{fw / 2, fh / 2}, {2, 2}, {fw - 3, fh - 3}, {fw / 2 + in, cy}, {fw / 2, cy - out}}) {
    const std::uint8_t* a = f.color.pixel(x, y);
    EXPECT_TRUE(near(windowPixel(x, y), {a[0], a[1], a[2]}, 1)) << "window differs at " << x << "," << y;
  }
  glfwSwapBuffers(w);
  glfwPollEvents();
  EXPECT_FALSE(glfwWindowShouldClose(w));
}

TEST(Window, ModelSceneInTheWindowContext) {
  DG_REQUIRE_DISPLAY();
  auto ctx = window();
  Renderer renderer;
  const DualModel m = loadDualModel(std::string(DUALGRASP_SOURCE_DIR) + "/assets/cube.obj");
  RealSceneOptions ro;
  ro.table = false;
  ro.axes = false;
  ro.labels = false;
  const Scene s = buildRealScene(m, {}, ro);
  GpuScene gpu(s);
  const Rotation rot{30, 25};
  ViewDraw v{&s, &gpu, fitCamera(rot, s.radius, double(kW) / kH, 1.0), {0, 0, kW, kH}};
  FrameOptions o;
  o.width = kW;
  o.height = kH;
  const Frame f = renderer.render({v}, o);
  const auto bg = backgroundBytes();
  // The cube's centre projects to the middle: a face there; the lower corners (no legend) are
  // background.
  const std::uint32_t mid = f.ids.at(kW / 2, kH / 2);
  EXPECT_EQ(idKind(mid), IdKind::Face) << std::hex << mid;
  EXPECT_FALSE(near(f.color.pixel(kW / 2, kH / 2), bg, 10));
  EXPECT_TRUE(near(f.color.pixel(2, kH - 3), bg));
  EXPECT_TRUE(near(f.color.pixel(kW - 3, kH - 3), bg));
  // Three faces of a cube show from this corner view, each over a good share of pixels.
  std::map<std::uint32_t, int> faces;
  for (std::uint32_t id : f.ids.ids)
    if (idKind(id) == IdKind::Face) ++faces[id];
  EXPECT_EQ(faces.size(), 3u);
  for (auto [id, n] : faces) EXPECT_GT(n, kW * kH / 100) << std::hex << id;
  // Each vertex's point is drawn where the view transform projects it, except the one corner
  // hidden behind the cube (the farthest from the eye).
  const Vec3 eye = v.camera.eye();
  int farthest = 0;
  for (int k = 1; k < int(m.vertices.size()); ++k)
    if ((m.vertices[size_t(k)].position - eye).norm() > (m.vertices[size_t(farthest)].position - eye).norm()) farthest = k;
  int seen = 0;
  for (int k = 0; k < int(m.vertices.size()); ++k) {
    Vec2 px;
    ASSERT_TRUE(f.views.at(0).project(m.vertices[size_t(k)].position, px));
    bool here = false;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        here |= f.ids.at(int(px.x()) + dx, int(px.y()) + dy) == makeId(IdKind::Vertex, uint32_t(k));
    if (k == farthest) {
      EXPECT_FALSE(here) << "the hidden corner shows through";
    }
    seen += here;
  }
  EXPECT_EQ(seen, 7) << "a cube seen from a corner shows 7 of its 8 vertices";
}

TEST(Window, NoDisplayIsAClearError) {
  // glfwInit fails without an X display; the message says how to get one. Run in a child so
  // the parent's DISPLAY (and GLFW state) stay as they are.
  ::testing::FLAGS_gtest_death_test_style = "threadsafe";
  EXPECT_EXIT(
      {
        ::setenv("DISPLAY", "", 1);
        ::unsetenv("WAYLAND_DISPLAY");
        try {
          window();
        } catch (const dg::Error& e) {
          const std::string what = e.what();
          std::exit(what.find("xvfb-run") != std::string::npos && what.find("glfw") != std::string::npos ? 0 : 1);
        }
        std::exit(2);
      },
      ::testing::ExitedWithCode(0), "");
}
