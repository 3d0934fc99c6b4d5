#pragma once
// The OpenGL 3.3 core renderer: draws one or more views (each a Scene with its own camera and
// viewport) into an offscreen framebuffer with MSAA, resolves and reads it back, and runs the
// render-ID pass used for picking, label visibility and tests. Needs a current context
// (render/context.h). No global state: everything lives in the Renderer.
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "render/camera.h"
#include "render/image.h"
#include "render/scene.h"
#include "render/text_layout.h"

namespace dg::render {

struct Viewport {  // pixels, image coordinates (origin top left)
  int x = 0, y = 0, width = 0, height = 0;
};

// How a view was drawn: projects scene points to image pixels (tests, picking, the viewer).
struct ViewTransform {
  Eigen::Matrix4f view = Eigen::Matrix4f::Identity(), projection = Eigen::Matrix4f::Identity();
  Viewport viewport;
  // Image pixel (x right, y down) of p in the view's space; false when p is behind the camera.
  bool project(const Vec3& p, Vec2& pixel) const;
};

// A Scene's vertex buffers on the GPU. Create with a current context; keep while drawing it.
class GpuScene {
public:
  explicit GpuScene(const Scene& scene);
  ~GpuScene();
  GpuScene(const GpuScene&) = delete;
  GpuScene& operator=(const GpuScene&) = delete;
  struct Buffer {
    unsigned vao = 0, vbo = 0;
    int count = 0;
    // The vertices' bounding box in the scene's space (empty when count is 0): the translucent
    // pass limits its full-view work (depth copy, clears, composite) to where it projects.
    Eigen::Vector3f lo = Eigen::Vector3f::Zero(), hi = Eigen::Vector3f::Zero();
  };
  // Lines and points are pulled by the vertex shader from buffer textures (six vertices per
  // instance, instance = gl_VertexID / 6) rather than drawn instanced: software rasterizers
  // (llvmpipe) pay a per-instance cost that dominated frames with many short segments.
  struct Pulled {
    struct Chunk {
      unsigned data_buffer = 0, data_texture = 0, id_buffer = 0, id_texture = 0;
      int count = 0;
    };
    std::vector<Chunk> chunks;  // each within GL_MAX_TEXTURE_BUFFER_SIZE
    int count = 0;
  };
  Buffer opaque, translucent, decals;
  // Replaces the opaque vertices [first, first + vertices.size()) on the GPU in place (the
  // viewer recolours a hovered face without uploading the scene again). The range must lie
  // within the scene's opaque vertices; the context that made the buffers must be current.
  void updateOpaque(size_t first, const std::vector<TriangleVertex>& vertices);
  // Replace every vertex or instance of one of this scene's buffers in place (glBufferSubData,
  // no new buffers; the bounding box follows): `buffer` is opaque or translucent, lines or
  // xray_lines, points or xray_points. False, and nothing changed, when the count differs from
  // the buffer's. The context that made the buffers must be current.
  bool replaceTriangles(Buffer& buffer, const std::vector<TriangleVertex>& vertices);
  bool replaceLines(Pulled& buffer, const std::vector<LineInstance>& lines);
  bool replacePoints(Pulled& buffer, const std::vector<PointInstance>& points);
  // Makes these buffers what GpuScene(scene) would make, in place, when `scene` has the same
  // structure as the scene they hold (as many vertices and instances in every buffer, no decals):
  // the dual view during an origin drag. False, and nothing changed, otherwise.
  bool replace(const Scene& scene);
  Pulled lines, points, xray_lines, xray_points;
  std::vector<std::pair<int, int>> decal_ranges;  // (first vertex, count) per decal
};

struct FrameOptions {
  int width = 800, height = 600;  // pixels
  int samples = 4;                // MSAA samples, clamped to [1, GL_MAX_SAMPLES]
  Color background{0.975f, 0.975f, 0.965f, 1.0f};
  // Text size: 10·text_scale pixels (render/font.h); 0: from each view's size, so that text
  // scales with the image (autoTextScale).
  float text_scale = 0;
  // Line widths and point radii (Scene pixels) are multiplied by this; 0: from each view's size,
  // so that lines and dual points keep their share of a larger image (autoWidthScale).
  float width_scale = 0;
  LegendMode legend = LegendMode::Corner;  // where each view's title, legend and notes go
  bool id_pass = true;   // needed for anchored labels and Frame::ids
  // With id_pass and one sample: Frame::ids written by the colour pass itself (a second target)
  // instead of a separate ID pass, which draws every view's geometry a second time. That image
  // holds, at every pixel, the id the ID pass gives there when it is solid geometry, lines,
  // points or x-ray items, and 0 where the ID pass shows a translucent surface (which the
  // colour pass blends without a depth of its own): enough for labels and panels, and for
  // picking wherever it is not 0 (Frame::ids_solid_only). Ignored with more samples.
  bool ids_from_color = false;
  bool read_color = true;
  // Finish the GL work after each pass and record its wall time in Frame::timings (profiling;
  // the glFinish calls make the frame itself slower).
  bool profile = false;
};

struct ViewDraw {
  const Scene* scene = nullptr;
  const GpuScene* gpu = nullptr;
  Camera camera;
  Viewport viewport;  // where the geometry goes (image pixels)
  // LegendMode::Margin: the width of the strip right of `viewport` that holds the view's panel
  // (geometryViewport gives both); 0: the panel goes into a corner of the viewport.
  int strip = 0;
  // The caller's promise that this draw would give the pixels it gave in the last frame (same
  // scene, buffers and camera): its viewport is then left as the last frame drew it, colour and
  // IDs, and its text and panel are the last frame's. Honoured only when every draw in that
  // viewport keeps and the last frame had the same size, samples, background, ID pass and
  // draws at the same viewports, without before_resolve; otherwise the view is drawn.
  bool keep = false;
};

// A piece of text the frame drew, in image pixels (tests check that none is clipped or
// overlaps another).
struct TextItem {
  int view = 0;  // index into the views rendered
  TextRole role = TextRole::Label;
  std::string text;
  TextBox box;                   // labels: the text with its halo
  Vec2 anchor = Vec2::Zero();    // labels: the projected position they name
  bool leader = false;           // labels: moved off the anchor, joined by a line
  int label = -1;                // labels: index into the view's Scene::labels
};

// Each view's panel (title, legend, notes) and its label count.
struct ViewPanel {
  bool shown = false;
  TextBox box;
  int corner = 0;       // 0 top left, 1 top right, 2 bottom left, 3 bottom right
  int covered = 0;      // solid geometry under the panel (ID pixels; 0: none)
  int hidden_labels = 0;  // visible labels left out for lack of room
};

struct Frame {
  Image color;   // empty unless FrameOptions::read_color
  IdImage ids;   // empty unless FrameOptions::id_pass
  // The ids came from the colour pass (FrameOptions::ids_from_color): translucent surfaces read
  // 0, so a 0 there may hide one (a pick must ask the ID pass).
  bool ids_solid_only = false;
  std::vector<ViewTransform> views;
  std::vector<TextItem> text;     // every label and panel line drawn
  std::vector<ViewPanel> panels;  // one per view
  struct PassTime {
    std::string pass;
    double wall_ms = 0, cpu_ms = 0;  // cpu: this process, all threads (llvmpipe's included)
  };
  std::vector<PassTime> timings;  // when FrameOptions::profile
};

class Renderer {
public:
  Renderer();  // compiles the embedded shaders; throws dg::Error when they fail
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  int maxSamples() const;
  int maxSize() const;  // largest framebuffer side this context allows

  // Draws `views` (ID pass, then colour: opaque, decals, lines, points, translucent OIT,
  // x-ray items, labels, legend) and reads the results back. `before_resolve`, when set, is
  // called with the multisampled framebuffer bound and the full-image viewport (ImGui panels).
  Frame render(const std::vector<ViewDraw>& views, const FrameOptions& options,
               const std::function<void()>& before_resolve = {});

  // Copies the last resolved frame to the default framebuffer (a GLFW window) of that size.
  void present(int window_width, int window_height);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Text in the standard font (render/font.h) at 10·scale pixels: width and line height in pixels.
int textWidth(const std::string& text, float scale);
int textHeight(float scale);
// The text scale a view of that size gets when FrameOptions::text_scale is 0: 1/400 of its
// shorter side (12 px text at 480, 20 px at 800, 48 px at 1920), at least 1.2.
float autoTextScale(int view_width, int view_height);
// The width scale a view of that size gets when FrameOptions::width_scale is 0: 1 up to a
// shorter side of 800 pixels (the size the scenes' pixel widths are chosen for), then in
// proportion (2 at 1600, 2.7 at 2160).
float autoWidthScale(int view_width, int view_height);

// The part of a view's `area` its geometry goes into (ViewDraw::viewport): all of it, except
// with LegendMode::Margin, where the strip for the legend at the right is taken off
// (text_layout.h, legendStrip; ViewDraw::strip = area.width − the result's width). Image
// pixels. Draws that share a view (a highlight over its base scene) use the base scene's.
Viewport geometryViewport(const Scene& scene, const Viewport& area, const FrameOptions& options);

}  // namespace dg::render
