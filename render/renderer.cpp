#include "render/renderer.h"


#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <ctime>
#include <map>
#include <numbers>
#include <string>

#include "core/error.h"
#include "render/gl.h"
#include "render/ids.h"
#include "render/shaders.h"
#include "render/text_layout.h"

namespace dg::render {

bool ViewTransform::project(const Vec3& p, Vec2& pixel) const {
  Eigen::Vector4f c = projection * view * Eigen::Vector4f(float(p.x()), float(p.y()),
                                                          float(p.z()), 1.0f);
  if (!(c.w() > 1e-9f)) return false;
  double nx = c.x() / c.w(), ny = c.y() / c.w();
  pixel = Vec2(viewport.x + (nx * 0.5 + 0.5) * viewport.width,
               viewport.y + (0.5 - ny * 0.5) * viewport.height);
  return std::isfinite(pixel.x()) && std::isfinite(pixel.y());
}

// ---------------------------------------------------------------- text (render/font.h)

namespace {

struct UiVertex {
  float x, y;
  float color[4];
  float u = -1, v = -1;  // atlas coordinates; u < 0: a solid fill
};

// Triangles of one kind: solid fills (px 0) or glyphs of the atlas for pixel size px.
struct UiBatch {
  int px = 0;
  std::vector<UiVertex> v;
};
std::vector<UiVertex>& batch(std::vector<UiBatch>& out, int px) {
  if (out.empty() || out.back().px != px) out.push_back({px, {}});
  return out.back().v;
}

void appendQuad(std::vector<UiVertex>& out, const GlyphQuad& q, const Color& c) {
  UiVertex a{q.x0, q.y0, {c[0], c[1], c[2], c[3]}, q.s0, q.t0},
      b{q.x1, q.y0, {c[0], c[1], c[2], c[3]}, q.s1, q.t0},
      d{q.x1, q.y1, {c[0], c[1], c[2], c[3]}, q.s1, q.t1},
      e{q.x0, q.y1, {c[0], c[1], c[2], c[3]}, q.s0, q.t1};
  out.insert(out.end(), {a, b, d, a, d, e});
}

void appendRect(std::vector<UiVertex>& out, float x0, float y0, float x1, float y1,
                const Color& c) {
  appendQuad(out, {x0, y0, x1, y1, -1, -1, -1, -1}, c);
}

// A segment a → b `w` pixels wide (leader lines).
void appendSegment(std::vector<UiVertex>& out, const Vec2& a, const Vec2& b, float w, const Color& c) {
  Vec2 d = b - a;
  const double len = d.norm();
  if (len < 1e-6) return;
  const Vec2 n = Vec2(-d.y(), d.x()) / len * (0.5 * w);
  auto vert = [&](const Vec2& p) { return UiVertex{float(p.x()), float(p.y()), {c[0], c[1], c[2], c[3]}}; };
  out.insert(out.end(), {vert(a + n), vert(b + n), vert(b - n), vert(a + n), vert(b - n), vert(a - n)});
}

void appendDisc(std::vector<UiVertex>& out, float cx, float cy, float r, const Color& c) {
  const int n = 20;
  for (int i = 0; i < n; ++i) {
    float a0 = float(2 * std::numbers::pi * i / n), a1 = float(2 * std::numbers::pi * (i + 1) / n);
    UiVertex o{cx, cy, {c[0], c[1], c[2], c[3]}};
    UiVertex p{cx + r * std::cos(a0), cy + r * std::sin(a0), {c[0], c[1], c[2], c[3]}};
    UiVertex q{cx + r * std::cos(a1), cy + r * std::sin(a1), {c[0], c[1], c[2], c[3]}};
    out.insert(out.end(), {o, p, q});
  }
}

// The text size in pixels for text_scale ts: 10 px per unit (the bitmap font's glyphs at scale
// ts stood about 7·ts pixels tall, as DejaVu's capitals do at 10·ts).
float textPixels(float ts) { return 10.0f * ts; }

}  // namespace

int textWidth(const std::string& text, float scale) {
  return int(std::ceil(Font::standard().width(text, textPixels(scale))));
}
int textHeight(float scale) { return int(std::ceil(Font::standard().lineHeight(textPixels(scale)))); }

float autoTextScale(int view_width, int view_height) {
  return std::max(1.2f, float(std::min(view_width, view_height)) / 400.0f);
}

float autoWidthScale(int view_width, int view_height) {
  return std::max(1.0f, float(std::min(view_width, view_height)) / 800.0f);
}

namespace {
// The labels' and legend's pixel size in a view of area `a`: one rule for layout and strip.
OverlayLayoutOptions overlayOptions(const Viewport& a, const FrameOptions& o) {
  OverlayLayoutOptions lo;
  lo.text_px = textPixels(o.text_scale > 0 ? o.text_scale : autoTextScale(a.width, a.height));
  lo.legend = o.legend;
  return lo;
}
// One view's width scale: the same for its ID and colour passes, so picking sees what is drawn.
float widthScale(const ViewDraw& d, const FrameOptions& o) {
  return o.width_scale > 0 ? o.width_scale : autoWidthScale(d.viewport.width + d.strip, d.viewport.height);
}
}  // namespace

Viewport geometryViewport(const Scene& scene, const Viewport& area, const FrameOptions& o) {
  Viewport v = area;
  if (o.legend != LegendMode::Margin) return v;
  v.width -= int(legendStrip(scene, Font::standard(), overlayOptions(area, o), float(area.width)));
  v.width = std::max(v.width, 1);
  return v;
}

// ---------------------------------------------------------------- GPU buffers

namespace {

void attrib(GLuint index, int size, size_t stride, size_t offset, bool integer, int divisor) {
  glEnableVertexAttribArray(index);
  if (integer)
    glVertexAttribIPointer(index, size, GL_UNSIGNED_INT, GLsizei(stride),
                           reinterpret_cast<void*>(offset));
  else
    glVertexAttribPointer(index, size, GL_FLOAT, GL_FALSE, GLsizei(stride),
                          reinterpret_cast<void*>(offset));
  glVertexAttribDivisor(index, divisor);
}

template <class T>
void upload(GpuScene::Buffer& b, const std::vector<T>& data) {
  glGenVertexArrays(1, &b.vao);
  glGenBuffers(1, &b.vbo);
  glBindVertexArray(b.vao);
  glBindBuffer(GL_ARRAY_BUFFER, b.vbo);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(T)),
               data.empty() ? nullptr : data.data(), GL_STATIC_DRAW);
  b.count = int(data.size());
}

// The vertices' bounding box (GpuScene::Buffer::lo, hi).
void bound(GpuScene::Buffer& b, const std::vector<TriangleVertex>& v) {
  b.lo = b.hi = Eigen::Vector3f::Zero();
  for (size_t i = 0; i < v.size(); ++i) {
    const Eigen::Vector3f p(v[i].position[0], v[i].position[1], v[i].position[2]);
    b.lo = i ? Eigen::Vector3f(b.lo.cwiseMin(p)) : p;
    b.hi = i ? Eigen::Vector3f(b.hi.cwiseMax(p)) : p;
  }
}

void uploadTriangles(GpuScene::Buffer& b, const std::vector<TriangleVertex>& v) {
  upload(b, v);
  bound(b, v);
  const size_t s = sizeof(TriangleVertex);
  attrib(0, 3, s, offsetof(TriangleVertex, position), false, 0);
  attrib(1, 3, s, offsetof(TriangleVertex, normal), false, 0);
  attrib(2, 4, s, offsetof(TriangleVertex, color), false, 0);
  attrib(3, 1, s, offsetof(TriangleVertex, id), true, 0);
}

// Instances [first, first + n) of `v` as `texels` RGBA32F texels each and one uint id each.
template <class T, class Pack>
void packChunk(const std::vector<T>& v, size_t first, size_t n, int texels, Pack pack, std::vector<float>& data,
               std::vector<std::uint32_t>& ids) {
  data.assign(n * size_t(texels) * 4, 0.0f);
  ids.resize(n);
  for (size_t i = 0; i < n; ++i) ids[i] = pack(v[first + i], &data[i * size_t(texels) * 4]);
}

// Packs `n` instances of `texels` RGBA32F texels each (plus one uint id) into buffer-texture
// chunks no larger than the context allows.
template <class T, class Pack>
void uploadPulled(GpuScene::Pulled& out, const std::vector<T>& v, int texels, Pack pack) {
  out.count = int(v.size());
  if (v.empty()) return;
  GLint max_texels = 65536;  // the GL 3.3 minimum
  glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &max_texels);
  const size_t per_chunk = std::max<size_t>(1, size_t(max_texels) / size_t(texels));
  std::vector<float> data;
  std::vector<std::uint32_t> ids;
  for (size_t first = 0; first < v.size(); first += per_chunk) {
    const size_t n = std::min(per_chunk, v.size() - first);
    packChunk(v, first, n, texels, pack, data, ids);
    GpuScene::Pulled::Chunk c;
    c.count = int(n);
    auto make = [](GLuint& buf, GLuint& tex, GLenum format, const void* bytes, size_t size) {
      glGenBuffers(1, &buf);
      glBindBuffer(GL_TEXTURE_BUFFER, buf);
      glBufferData(GL_TEXTURE_BUFFER, GLsizeiptr(size), bytes, GL_STATIC_DRAW);
      glGenTextures(1, &tex);
      glBindTexture(GL_TEXTURE_BUFFER, tex);
      glTexBuffer(GL_TEXTURE_BUFFER, format, buf);
    };
    make(c.data_buffer, c.data_texture, GL_RGBA32F, data.data(), data.size() * sizeof(float));
    make(c.id_buffer, c.id_texture, GL_R32UI, ids.data(), ids.size() * sizeof(std::uint32_t));
    out.chunks.push_back(c);
  }
  glBindBuffer(GL_TEXTURE_BUFFER, 0);
  glBindTexture(GL_TEXTURE_BUFFER, 0);
}

// Replaces the instances of `out`, made by uploadPulled from as many instances, in place: the
// same chunks, each packed again and written over its buffers.
template <class T, class Pack>
void replacePulled(GpuScene::Pulled& out, const std::vector<T>& v, int texels, Pack pack) {
  std::vector<float> data;
  std::vector<std::uint32_t> ids;
  size_t first = 0;
  for (const GpuScene::Pulled::Chunk& c : out.chunks) {
    packChunk(v, first, size_t(c.count), texels, pack, data, ids);
    glBindBuffer(GL_TEXTURE_BUFFER, c.data_buffer);
    glBufferSubData(GL_TEXTURE_BUFFER, 0, GLsizeiptr(data.size() * sizeof(float)), data.data());
    glBindBuffer(GL_TEXTURE_BUFFER, c.id_buffer);
    glBufferSubData(GL_TEXTURE_BUFFER, 0, GLsizeiptr(ids.size() * sizeof(std::uint32_t)), ids.data());
    first += size_t(c.count);
  }
  glBindBuffer(GL_TEXTURE_BUFFER, 0);
}

// Line: (a, width), (b, 0), colour.
constexpr int kLineTexels = 3;
std::uint32_t packLine(const LineInstance& l, float* d) {
  std::copy(l.a, l.a + 3, d);
  d[3] = l.width;
  std::copy(l.b, l.b + 3, d + 4);
  std::copy(l.color, l.color + 4, d + 8);
  return l.id;
}
void uploadLines(GpuScene::Pulled& b, const std::vector<LineInstance>& v) { uploadPulled(b, v, kLineTexels, packLine); }

// Point: (centre, radius), colour.
constexpr int kPointTexels = 2;
std::uint32_t packPoint(const PointInstance& p, float* d) {
  std::copy(p.center, p.center + 3, d);
  d[3] = p.radius;
  std::copy(p.color, p.color + 4, d + 4);
  return p.id;
}
void uploadPoints(GpuScene::Pulled& b, const std::vector<PointInstance>& v) { uploadPulled(b, v, kPointTexels, packPoint); }

void release(GpuScene::Pulled& b) {
  for (auto& c : b.chunks) {
    GLuint bufs[2] = {c.data_buffer, c.id_buffer}, tex[2] = {c.data_texture, c.id_texture};
    glDeleteTextures(2, tex);
    glDeleteBuffers(2, bufs);
  }
  b = {};
}

void release(GpuScene::Buffer& b) {
  if (b.vbo) glDeleteBuffers(1, &b.vbo);
  if (b.vao) glDeleteVertexArrays(1, &b.vao);
  b = {};
}

}  // namespace

GpuScene::GpuScene(const Scene& scene) {
  uploadTriangles(opaque, scene.opaque);
  uploadTriangles(translucent, scene.translucent);
  // Decals: a fan per loop from one common anchor; the stencil's even-odd parity then fills
  // exactly the polygon, holes and several pieces included (no triangulation needed).
  std::vector<TriangleVertex> fans;
  for (const Decal& d : scene.decals) {
    int first = int(fans.size());
    if (!d.loops.empty() && !d.loops[0].empty()) {
      const Vec3 anchor = d.loops[0][0];
      for (const auto& loop : d.loops)
        for (size_t i = 0; i < loop.size(); ++i)
          addTriangle(fans, anchor, loop[i], loop[(i + 1) % loop.size()], d.color, d.id);
      for (size_t k = size_t(first); k < fans.size(); ++k)
        for (int j = 0; j < 3; ++j) fans[k].normal[j] = float(d.normal[j]);
    }
    decal_ranges.emplace_back(first, int(fans.size()) - first);
  }
  uploadTriangles(decals, fans);
  uploadLines(lines, scene.lines);
  uploadPoints(points, scene.points);
  uploadLines(xray_lines, scene.xray_lines);
  uploadPoints(xray_points, scene.xray_points);
  glBindVertexArray(0);
}

void GpuScene::updateOpaque(size_t first, const std::vector<TriangleVertex>& vertices) {
  if (vertices.empty() || opaque.vbo == 0) return;
  if (first + vertices.size() > size_t(opaque.count))
    throw Error("renderer", "vertex update past the end of the opaque buffer");
  glBindBuffer(GL_ARRAY_BUFFER, opaque.vbo);
  glBufferSubData(GL_ARRAY_BUFFER, GLintptr(first * sizeof(TriangleVertex)),
                  GLsizeiptr(vertices.size() * sizeof(TriangleVertex)), vertices.data());
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

bool GpuScene::replaceTriangles(Buffer& buffer, const std::vector<TriangleVertex>& vertices) {
  if (vertices.size() != size_t(buffer.count)) return false;
  if (vertices.empty()) return true;
  glBindBuffer(GL_ARRAY_BUFFER, buffer.vbo);
  glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(vertices.size() * sizeof(TriangleVertex)), vertices.data());
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  bound(buffer, vertices);
  return true;
}

bool GpuScene::replaceLines(Pulled& buffer, const std::vector<LineInstance>& lines) {
  if (lines.size() != size_t(buffer.count)) return false;
  replacePulled(buffer, lines, kLineTexels, packLine);
  return true;
}

bool GpuScene::replacePoints(Pulled& buffer, const std::vector<PointInstance>& points) {
  if (points.size() != size_t(buffer.count)) return false;
  replacePulled(buffer, points, kPointTexels, packPoint);
  return true;
}

bool GpuScene::replace(const Scene& scene) {
  // Every count first: a scene of another structure changes nothing here.
  if (scene.opaque.size() != size_t(opaque.count) || scene.translucent.size() != size_t(translucent.count) ||
      scene.lines.size() != size_t(lines.count) || scene.points.size() != size_t(points.count) ||
      scene.xray_lines.size() != size_t(xray_lines.count) || scene.xray_points.size() != size_t(xray_points.count) ||
      !scene.decals.empty() || decals.count != 0)
    return false;
  replaceTriangles(opaque, scene.opaque);
  replaceTriangles(translucent, scene.translucent);
  replaceLines(lines, scene.lines);
  replacePoints(points, scene.points);
  replaceLines(xray_lines, scene.xray_lines);
  replacePoints(xray_points, scene.xray_points);
  return true;
}

GpuScene::~GpuScene() {
  for (Buffer* b : {&opaque, &translucent, &decals}) release(*b);
  for (Pulled* b : {&lines, &points, &xray_lines, &xray_points}) release(*b);
}

// ---------------------------------------------------------------- renderer

namespace {
constexpr float kLineBias = 6e-4f, kPointBias = 8e-4f, kDecalBias = 3e-4f;
// Translucent surfaces are pushed slightly away: where one lies on an opaque face (a hull facet
// on the object's own face) it hides behind it instead of z-fighting in stripes.
constexpr float kTranslucentBias = -4e-4f;

struct Programs {
  explicit Programs(const std::string& mode)
      : mesh("mesh_vert.glsl", "mesh_frag.glsl", mode),
        line("line_vert.glsl", "line_frag.glsl", mode),
        point("point_vert.glsl", "point_frag.glsl", mode) {}
  Program mesh, line, point;
};
}  // namespace

struct Renderer::Impl {
  Programs color{"#define MODE_COLOR 1"}, id{"#define MODE_ID 1"};
  Program mesh_oit{"mesh_vert.glsl", "mesh_frag.glsl", "#define MODE_OIT 1"};
  Program composite{"composite_vert.glsl", "composite_frag.glsl", "#define MODE_COLOR 1"};
  Program ui{"ui_vert.glsl", "ui_frag.glsl", "#define MODE_COLOR 1"};
  GLuint empty_vao = 0, ui_vao = 0, ui_vbo = 0;
  const Font& font = Font::standard();
  struct GpuAtlas {
    FontAtlas atlas;
    GLuint texture = 0;
  };
  std::map<int, GpuAtlas> atlases;  // by pixel size, baked on first use
  const GpuAtlas& atlasFor(float px) {
    const int key = int(std::max(1.0f, std::round(px)));
    auto it = atlases.find(key);
    if (it != atlases.end()) return it->second;
    GpuAtlas g;
    g.atlas = font.bake(float(key));
    if (!g.atlas.coverage.empty()) {
      glGenTextures(1, &g.texture);
      glBindTexture(GL_TEXTURE_2D, g.texture);
      glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, g.atlas.width, g.atlas.height, 0, GL_RED,
                   GL_UNSIGNED_BYTE, g.atlas.coverage.data());
      glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
      glBindTexture(GL_TEXTURE_2D, 0);
    }
    return atlases.emplace(key, std::move(g)).first->second;
  }
  void appendText(std::vector<UiBatch>& out, const std::string& text, float x, float y, float px,
                  const Color& c) {
    if (text.empty()) return;
    const GpuAtlas& a = atlasFor(px);
    std::vector<GlyphQuad> quads;
    font.layout(text, x, y, px, a.atlas, quads);
    auto& v = batch(out, a.texture ? a.atlas.pixel_size : 0);
    for (const auto& q : quads) appendQuad(v, q, c);
  }
  // Text with a halo so it reads over faces, lines and background alike.
  void appendHaloText(std::vector<UiBatch>& out, const std::string& text, float x, float y,
                      float px, const Color& c, const Color& halo, float d) {
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (dx || dy) appendText(out, text, x + dx * d, y + dy * d, px, halo);
    appendText(out, text, x, y, px, c);
  }

  // Per-pass wall times (FrameOptions::profile): glFinish, then the time since the last mark.
  std::vector<Frame::PassTime>* timings = nullptr;
  std::chrono::steady_clock::time_point last_mark;
  double last_cpu = 0;
  static double cpuMs() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
  }
  void startMarks() {
    glFinish();
    last_mark = std::chrono::steady_clock::now();
    last_cpu = cpuMs();
  }
  void mark(const std::string& what) {
    if (!timings) return;
    glFinish();
    auto now = std::chrono::steady_clock::now();
    const double cpu = cpuMs();
    timings->push_back({what, std::chrono::duration<double, std::milli>(now - last_mark).count(),
                        cpu - last_cpu});
    last_mark = now;
    last_cpu = cpu;
  }

  int width = 0, height = 0, samples = 0;
  // What the last frame drew, for ViewDraw::keep.
  struct Last {
    bool valid = false, id_pass = false, ids_from_color = false;
    Color background{};
    std::vector<std::array<int, 4>> viewports;
    std::vector<std::vector<TextItem>> text;  // per draw
    std::vector<ViewPanel> panels;            // per draw
  } last;
  GLuint ms_fbo = 0, ms_color = 0, ms_depth = 0;
  // Weighted blended OIT runs single-sampled (its own depth, copied from the multisampled one):
  // translucent surfaces are faint, so their edges need no MSAA, and a software rasterizer then
  // shades and blends a quarter of the samples.
  GLuint oit_fbo = 0, oit_accum = 0, oit_weight = 0, oit_depth = 0;
  GLuint resolve_fbo = 0, resolve_color = 0;
  GLuint id_fbo = 0, id_color = 0, id_depth = 0;
  std::vector<std::uint32_t> id_readback;  // the ID image as read, bottom row first
  std::vector<std::uint8_t> color_readback;  // the colour image as read, bottom row first

  Impl() {
    glGenVertexArrays(1, &empty_vao);
    glGenVertexArrays(1, &ui_vao);
    glGenBuffers(1, &ui_vbo);
    glBindVertexArray(ui_vao);
    glBindBuffer(GL_ARRAY_BUFFER, ui_vbo);
    attrib(0, 2, sizeof(UiVertex), offsetof(UiVertex, x), false, 0);
    attrib(1, 4, sizeof(UiVertex), offsetof(UiVertex, color), false, 0);
    attrib(2, 2, sizeof(UiVertex), offsetof(UiVertex, u), false, 0);
    glBindVertexArray(0);
  }
  ~Impl() {
    for (auto& [px, a] : atlases) glDeleteTextures(1, &a.texture);
    freeTargets();
    glDeleteBuffers(1, &ui_vbo);
    glDeleteVertexArrays(1, &ui_vao);
    glDeleteVertexArrays(1, &empty_vao);
  }

  void freeTargets() {
    GLuint fbos[] = {ms_fbo, oit_fbo, resolve_fbo, id_fbo};
    glDeleteFramebuffers(4, fbos);
    GLuint rbs[] = {ms_color, ms_depth, resolve_color, id_color, id_depth, oit_depth};
    glDeleteRenderbuffers(6, rbs);
    GLuint tex[] = {oit_accum, oit_weight};
    glDeleteTextures(2, tex);
    ms_fbo = oit_fbo = resolve_fbo = id_fbo = 0;
    ms_color = ms_depth = resolve_color = id_color = id_depth = oit_accum = oit_weight = 0;
    oit_depth = 0;
    width = height = samples = 0;
  }

  static void check(const char* what) {
    GLenum s = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (s != GL_FRAMEBUFFER_COMPLETE)
      throw Error("OpenGL", std::string(what) + " framebuffer incomplete (status 0x" +
                                [&] {
                                  char b[16];
                                  std::snprintf(b, sizeof b, "%x", s);
                                  return std::string(b);
                                }() + ")");
  }

  void ensureTargets(int w, int h, int s) {
    if (w == width && h == height && s == samples) return;
    freeTargets();
    last.valid = false;
    width = w, height = h, samples = s;
    // One sample means a plain buffer: a multisample request for 1 may get the driver's smallest
    // real sample count (4 on llvmpipe).
    auto storage = [&](GLuint& rb, GLenum format) {
      glGenRenderbuffers(1, &rb);
      glBindRenderbuffer(GL_RENDERBUFFER, rb);
      if (s > 1) glRenderbufferStorageMultisample(GL_RENDERBUFFER, s, format, w, h);
      else glRenderbufferStorage(GL_RENDERBUFFER, format, w, h);
    };
    storage(ms_color, GL_RGBA8);
    storage(ms_depth, GL_DEPTH24_STENCIL8);
    glGenFramebuffers(1, &ms_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, ms_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, ms_color);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                              ms_depth);
    check("multisampled colour");

    auto texture = [&](GLuint& t, GLenum format, GLenum type) {
      glGenTextures(1, &t);
      glBindTexture(GL_TEXTURE_2D, t);
      glTexImage2D(GL_TEXTURE_2D, 0, GLint(format), w, h, 0, type, GL_HALF_FLOAT, nullptr);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    };
    texture(oit_accum, GL_RGBA16F, GL_RGBA);
    texture(oit_weight, GL_R16F, GL_RED);
    glBindTexture(GL_TEXTURE_2D, 0);
    // Translucent surfaces hide behind opaque ones: the OIT pass tests against the opaque
    // pass's depth (it never writes depth). A single-sampled image lends it its own depth
    // buffer; a multisampled one's is resolved into oit_depth before each translucent draw.
    if (s > 1) {
      glGenRenderbuffers(1, &oit_depth);
      glBindRenderbuffer(GL_RENDERBUFFER, oit_depth);
      glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, w, h);
    }
    glGenFramebuffers(1, &oit_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, oit_fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, oit_accum, 0);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_TEXTURE_2D, oit_weight, 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                              s > 1 ? oit_depth : ms_depth);
    const GLenum bufs[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glDrawBuffers(2, bufs);
    check("transparency (OIT)");

    glGenRenderbuffers(1, &resolve_color);
    glBindRenderbuffer(GL_RENDERBUFFER, resolve_color);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glGenFramebuffers(1, &resolve_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                              resolve_color);
    check("resolve");

    glGenRenderbuffers(1, &id_color);
    glBindRenderbuffer(GL_RENDERBUFFER, id_color);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_R32UI, w, h);
    glGenRenderbuffers(1, &id_depth);
    glBindRenderbuffer(GL_RENDERBUFFER, id_depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, w, h);
    glGenFramebuffers(1, &id_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, id_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, id_color);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                              id_depth);
    check("render-ID");
    if (s == 1) {
      // FrameOptions::ids_from_color: the colour pass writes its ids into the ID pass's own
      // image, as a second target of the (single-sampled) colour framebuffer.
      glBindFramebuffer(GL_FRAMEBUFFER, ms_fbo);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, id_color);
      colorTargets(false);
      check("colour with ids");
    }
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
  }

  // The colour framebuffer's targets: its colour alone, or with the ids beside it (only while
  // a frame takes its ids from the colour pass, and only for what the ID pass would draw).
  bool color_ids = false;
  void colorTargets(bool with_ids) {
    const GLenum bufs[2] = {GL_COLOR_ATTACHMENT0, with_ids ? GL_COLOR_ATTACHMENT1 : GL_NONE};
    glDrawBuffers(2, bufs);
  }

  void setViewport(const Viewport& v) {
    // Image rows run top-down, GL's bottom-up.
    int y = height - v.y - v.height;
    glViewport(v.x, y, v.width, v.height);
    glScissor(v.x, y, v.width, v.height);
  }

  float width_scale = 1;  // of the view being drawn (FrameOptions::width_scale)

  void setCommon(Program& p, const ViewDraw& d, float bias) {
    p.use();
    const float aspect = float(d.viewport.width) / float(std::max(d.viewport.height, 1));
    Eigen::Matrix4f view = d.camera.view(), proj = d.camera.projection(aspect);
    glUniformMatrix4fv(p.uniform("u_view"), 1, GL_FALSE, view.data());
    glUniformMatrix4fv(p.uniform("u_proj"), 1, GL_FALSE, proj.data());
    glUniform2f(p.uniform("u_viewport"), float(d.viewport.width), float(d.viewport.height));
    glUniform1f(p.uniform("u_depth_bias"), bias);
    glUniform1f(p.uniform("u_width_scale"), width_scale);
  }

  void drawTriangles(Program& p, const ViewDraw& d, const GpuScene::Buffer& b, bool lit,
                     float bias) {
    if (!b.count) return;
    setCommon(p, d, bias);
    glUniform1i(p.uniform("u_lit"), lit ? 1 : 0);
    glBindVertexArray(b.vao);
    glDrawArrays(GL_TRIANGLES, 0, b.count);
  }
  // Six vertices per instance, no vertex attributes: the shader fetches its instance's data
  // from texture units 2 (RGBA32F) and 3 (R32UI ids).
  void drawPulled(Program& p, const ViewDraw& d, const GpuScene::Pulled& b, float bias) {
    if (!b.count) return;
    setCommon(p, d, bias);
    glUniform1i(p.uniform("u_data"), 2);
    glUniform1i(p.uniform("u_ids"), 3);
    glBindVertexArray(empty_vao);
    for (const auto& c : b.chunks) {
      glActiveTexture(GL_TEXTURE2);
      glBindTexture(GL_TEXTURE_BUFFER, c.data_texture);
      glActiveTexture(GL_TEXTURE3);
      glBindTexture(GL_TEXTURE_BUFFER, c.id_texture);
      glDrawArrays(GL_TRIANGLES, 0, 6 * c.count);
    }
    glActiveTexture(GL_TEXTURE0);
  }
  void drawLines(Program& p, const ViewDraw& d, const GpuScene::Pulled& b) {
    drawPulled(p, d, b, kLineBias);
  }
  void drawPoints(Program& p, const ViewDraw& d, const GpuScene::Pulled& b) {
    drawPulled(p, d, b, kPointBias);
  }

  // Even-odd stencil fill of each decal using bit 0x2 (bit 0x1 marks opaque coverage in the
  // ID pass): toggle per fan triangle where the face is visible, then draw where set and clear.
  void drawDecals(Program& p, const ViewDraw& d, bool blend) {
    const GpuScene& g = *d.gpu;
    if (!g.decals.count) return;
    setCommon(p, d, kDecalBias);
    glUniform1i(p.uniform("u_lit"), 0);
    glUniform1i(p.uniform("u_cull_back"), 1);
    glBindVertexArray(g.decals.vao);
    glEnable(GL_STENCIL_TEST);
    glStencilMask(0x2);
    for (auto [first, count] : g.decal_ranges) {
      if (!count) continue;
      glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
      glDepthMask(GL_FALSE);
      glEnable(GL_DEPTH_TEST);
      glDepthFunc(GL_LEQUAL);
      glStencilFunc(GL_ALWAYS, 0, 0x2);
      glStencilOp(GL_KEEP, GL_KEEP, GL_INVERT);
      glDisable(GL_BLEND);
      glDrawArrays(GL_TRIANGLES, first, count);
      glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
      glDisable(GL_DEPTH_TEST);
      glStencilFunc(GL_EQUAL, 0x2, 0x2);
      glStencilOp(GL_KEEP, GL_KEEP, GL_INVERT);  // clears bit 0x2 where it drew
      if (blend) {
        glEnable(GL_BLEND);
        glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
      }
      glDrawArrays(GL_TRIANGLES, first, count);
    }
    glUniform1i(p.uniform("u_cull_back"), 0);
    glDisable(GL_BLEND);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glStencilMask(0xff);
    glDisable(GL_STENCIL_TEST);
  }

  void idPass(const ViewDraw& d) {
    const GpuScene& g = *d.gpu;
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_TRUE);
    glEnable(GL_STENCIL_TEST);
    glStencilMask(0x1);
    glStencilFunc(GL_ALWAYS, 0x1, 0x1);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    drawTriangles(id.mesh, d, g.opaque, false, 0);
    mark("id: opaque");
    glDisable(GL_STENCIL_TEST);
    drawDecals(id.mesh, d, false);
    mark("id: decals");
    glEnable(GL_STENCIL_TEST);
    glStencilMask(0x1);
    glStencilFunc(GL_ALWAYS, 0x1, 0x1);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    glDepthFunc(GL_LEQUAL);
    drawLines(id.line, d, g.lines);
    mark("id: lines");
    drawPoints(id.point, d, g.points);
    mark("id: points");
    // Translucent surfaces are picked only where nothing opaque was drawn: what shows solid
    // wins, a translucent face never hides the points and lines seen through it.
    glStencilFunc(GL_EQUAL, 0x0, 0x1);
    glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
    drawTriangles(id.mesh, d, g.translucent, false, kTranslucentBias);
    mark("id: translucent");
    glDisable(GL_STENCIL_TEST);
    glDepthFunc(GL_ALWAYS);
    drawLines(id.line, d, g.xray_lines);
    drawPoints(id.point, d, g.xray_points);
    mark("id: x-ray");
    glDepthFunc(GL_LESS);
  }

  struct Rect {  // GL window pixels (origin bottom left), [x0, x1) × [y0, y1)
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  };
  // The pixels of view d that triangles inside b's bounding box can cover: its eight corners
  // projected, widened by two pixels, within the viewport (all of it when a corner lies behind
  // the eye). False when that is empty. Pixels outside it receive no translucent fragment, so
  // compositing only inside it draws the same image.
  bool translucentRect(const ViewDraw& d, const GpuScene::Buffer& b, Rect& out) const {
    const int vy = height - d.viewport.y - d.viewport.height;
    out = {d.viewport.x, vy, d.viewport.x + d.viewport.width, vy + d.viewport.height};
    const float aspect = float(d.viewport.width) / float(std::max(d.viewport.height, 1));
    const Eigen::Matrix4f pv = d.camera.projection(aspect) * d.camera.view();
    double x0 = 1e30, y0 = 1e30, x1 = -1e30, y1 = -1e30;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector4f c = pv * Eigen::Vector4f(k & 1 ? b.hi.x() : b.lo.x(), k & 2 ? b.hi.y() : b.lo.y(),
                                                     k & 4 ? b.hi.z() : b.lo.z(), 1.0f);
      if (!(c.w() > 1e-6f * std::max(1.0f, c.head<3>().cwiseAbs().maxCoeff()))) return true;
      const double nx = c.x() / c.w(), ny = c.y() / c.w();
      x0 = std::min(x0, nx), x1 = std::max(x1, nx), y0 = std::min(y0, ny), y1 = std::max(y1, ny);
    }
    auto px = [&](double n, int origin, int size) { return origin + (n * 0.5 + 0.5) * size; };
    const double fx0 = std::floor(px(x0, d.viewport.x, d.viewport.width)) - 2,
                 fx1 = std::ceil(px(x1, d.viewport.x, d.viewport.width)) + 2,
                 fy0 = std::floor(px(y0, vy, d.viewport.height)) - 2,
                 fy1 = std::ceil(px(y1, vy, d.viewport.height)) + 2;
    if (!(std::isfinite(fx0) && std::isfinite(fx1) && std::isfinite(fy0) && std::isfinite(fy1))) return true;
    out.x0 = int(std::clamp(fx0, double(out.x0), double(out.x1)));
    out.x1 = int(std::clamp(fx1, double(out.x0), double(out.x1)));
    out.y0 = int(std::clamp(fy0, double(out.y0), double(out.y1)));
    out.y1 = int(std::clamp(fy1, double(out.y0), double(out.y1)));
    return out.x1 > out.x0 && out.y1 > out.y0;
  }

  void colorPass(const ViewDraw& d) {
    const GpuScene& g = *d.gpu;
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    drawTriangles(color.mesh, d, g.opaque, true, 0);
    mark("colour: opaque");
    drawDecals(color.mesh, d, true);
    mark("colour: decals");
    glDepthFunc(GL_LEQUAL);
    drawLines(color.line, d, g.lines);
    mark("colour: lines");
    drawPoints(color.point, d, g.points);
    mark("colour: points");
    Rect oit;
    if (g.translucent.count && translucentRect(d, g.translucent, oit)) {
      if (oit_depth) {
        // The opaque depth, resolved to one sample, within this view (the scissor limits the
        // blit). A sub-rectangle blit of a multisampled depth was tried and changed pixels at
        // its left edge on llvmpipe; the whole view's is exact.
        const int vy = height - d.viewport.y - d.viewport.height;
        glBindFramebuffer(GL_READ_FRAMEBUFFER, ms_fbo);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, oit_fbo);
        glBlitFramebuffer(d.viewport.x, vy, d.viewport.x + d.viewport.width, vy + d.viewport.height,
                          d.viewport.x, vy, d.viewport.x + d.viewport.width, vy + d.viewport.height,
                          GL_DEPTH_BUFFER_BIT, GL_NEAREST);
      }
      glBindFramebuffer(GL_FRAMEBUFFER, oit_fbo);
      // Accumulation, its clears and the composite only inside the rectangle the translucent
      // triangles project into: the same image (the scissor makes sure no fragment lands
      // outside it), at the cost of the rectangle instead of the view.
      // The clears reach one pixel further on every side: cleared exactly to the rectangle,
      // llvmpipe left stale accumulation in its left column and bottom row, which changed
      // the figures there (compared byte for byte). The extra pixels belong to this view or
      // to one already composited.
      {
        // Within the image: a view may lie partly outside it (a pick's one-pixel image).
        const int x0 = std::clamp(oit.x0 - 1, 0, width), x1 = std::clamp(oit.x1 + 1, 0, width),
                  y0 = std::clamp(oit.y0 - 1, 0, height), y1 = std::clamp(oit.y1 + 1, 0, height);
        glScissor(x0, y0, x1 - x0, y1 - y0);
      }
      const float zero[4] = {0, 0, 0, 0}, one[4] = {0, 0, 0, 1};
      glClearBufferfv(GL_COLOR, 0, one);
      glClearBufferfv(GL_COLOR, 1, zero);
      glScissor(oit.x0, oit.y0, oit.x1 - oit.x0, oit.y1 - oit.y0);
      glDepthMask(GL_FALSE);
      glEnable(GL_BLEND);
      glBlendFuncSeparate(GL_ONE, GL_ONE, GL_ZERO, GL_ONE_MINUS_SRC_ALPHA);
      drawTriangles(mesh_oit, d, g.translucent, true, kTranslucentBias);
      mark("colour: translucent (OIT)");
      glBindFramebuffer(GL_FRAMEBUFFER, ms_fbo);
      if (color_ids) colorTargets(false);  // the composite is no geometry: ids stay
      glDisable(GL_DEPTH_TEST);
      glBlendFunc(GL_ONE, GL_SRC_ALPHA);
      composite.use();
      glActiveTexture(GL_TEXTURE0);
      glBindTexture(GL_TEXTURE_2D, oit_accum);
      glActiveTexture(GL_TEXTURE1);
      glBindTexture(GL_TEXTURE_2D, oit_weight);
      glUniform1i(composite.uniform("u_accum"), 0);
      glUniform1i(composite.uniform("u_weight"), 1);
      glBindVertexArray(empty_vao);
      // The composite, a full-view pass, only where translucent fragments can be (the scissor
      // set above): elsewhere it would discard every pixel (nothing accumulated there).
      glDrawArrays(GL_TRIANGLES, 0, 3);
      mark("colour: OIT composite");
      glActiveTexture(GL_TEXTURE0);
      glDisable(GL_BLEND);
      glEnable(GL_DEPTH_TEST);
      glDepthMask(GL_TRUE);
      if (color_ids) colorTargets(true);
      setViewport(d.viewport);
    }
    glDisable(GL_DEPTH_TEST);
    drawLines(color.line, d, g.xray_lines);
    drawPoints(color.point, d, g.xray_points);
    mark("colour: x-ray");
    glEnable(GL_DEPTH_TEST);
  }

  void overlayPass(const ViewDraw& d, const ViewTransform& t, const IdImage* ids,
                   const FrameOptions& o, Frame& frame, int view_index) {
    const Scene& s = *d.scene;
    // The view's whole area: its geometry's viewport and the legend's strip beside it.
    Viewport area = d.viewport;
    area.width += d.strip;
    OverlayLayoutOptions lo = overlayOptions(area, o);
    lo.strip = float(d.strip);
    const OverlayLayout L = layoutOverlay(s, t, ids, font, lo);
    const Color halo{1, 1, 1, 0.92f}, ink{0.1f, 0.1f, 0.15f, 1};
    std::vector<UiBatch> b;
    const float px = lo.text_px;
    // Leader lines first, under every text.
    for (const auto& pl : L.labels) {
      if (!pl.leader) continue;
      const Label& l = s.labels[size_t(pl.label)];
      const Vec2 near(std::clamp(pl.anchor.x(), double(pl.box.x0), double(pl.box.x1)),
                      std::clamp(pl.anchor.y(), double(pl.box.y0), double(pl.box.y1)));
      Color c = l.color;
      c[3] *= 0.7f;
      appendSegment(batch(b, 0), pl.anchor, near, std::max(1.0f, px / 14), c);
    }
    for (const auto& pl : L.labels) {
      const Label& l = s.labels[size_t(pl.label)];
      appendHaloText(b, l.text, pl.x, pl.y, px, l.color, halo, L.halo);
    }
    if (L.has_panel) {
      appendRect(batch(b, 0), L.panel.x0, L.panel.y0, L.panel.x1, L.panel.y1, {1, 1, 1, 0.78f});
      for (size_t k = 0; k < L.lines.size(); ++k) {
        const auto& line = L.lines[k];
        const bool first_of_entry = line.role == TextRole::Legend &&
                                    (k == 0 || L.lines[k - 1].role != TextRole::Legend || L.lines[k - 1].entry != line.entry);
        if (first_of_entry) {
          const LegendEntry& e = s.legend[size_t(line.entry)];
          const float h = L.swatch, x = line.x - h - std::round(0.4f * px);
          const float cy = line.y + 0.5f * font.lineHeight(px);
          auto& v = batch(b, 0);
          switch (e.shape) {
            case LegendEntry::Shape::Dot: appendDisc(v, x + 0.5f * h, cy, h * 0.45f, e.color); break;
            case LegendEntry::Shape::Line: appendRect(v, x, cy - 0.08f * h - 0.5f, x + h, cy + 0.08f * h + 0.5f, e.color); break;
            case LegendEntry::Shape::Swatch: appendRect(v, x, cy - 0.5f * h, x + h, cy + 0.5f * h, e.color); break;
          }
        }
        appendText(b, line.text, line.x, line.y, line.px,
                   line.role == TextRole::Note ? Color{0.3f, 0.3f, 0.35f, 1} : ink);
      }
    }
    // A view that does not start at the left edge gets a divider line there.
    if (d.viewport.x > 0) appendRect(batch(b, 0), 0, 0, 2, float(d.viewport.height), {0.55f, 0.55f, 0.58f, 1});
    // The legend's strip starts at a thin line, so the cut-off geometry reads as a margin.
    if (d.strip > 0)
      appendRect(batch(b, 0), float(d.viewport.width), 0, float(d.viewport.width) + 1, float(d.viewport.height), {0.75f, 0.75f, 0.78f, 1});
    if (d.strip > 0) setViewport(area);
    drawUi(b, area);
    mark("labels and legend");

    // What went where, in image pixels.
    const float ox = float(d.viewport.x), oy = float(d.viewport.y);
    auto shifted = [&](TextBox x) { return TextBox{x.x0 + ox, x.y0 + oy, x.x1 + ox, x.y1 + oy}; };
    for (const auto& pl : L.labels)
      frame.text.push_back({view_index, TextRole::Label, s.labels[size_t(pl.label)].text, shifted(pl.box),
                            pl.anchor + Vec2(ox, oy), pl.leader, pl.label});
    for (const auto& line : L.lines)
      frame.text.push_back({view_index, line.role, line.text, shifted(line.box), Vec2::Zero(), false, -1});
    frame.panels.push_back({L.has_panel, shifted(L.panel), L.corner, L.covered, L.hidden});
  }

  void drawUi(const std::vector<UiBatch>& batches, const Viewport& vp) {
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    ui.use();
    glUniform2f(ui.uniform("u_viewport"), float(vp.width), float(vp.height));
    glUniform1i(ui.uniform("u_font"), 0);
    glBindVertexArray(ui_vao);
    glBindBuffer(GL_ARRAY_BUFFER, ui_vbo);
    glActiveTexture(GL_TEXTURE0);
    for (const UiBatch& u : batches) {
      if (u.v.empty()) continue;
      glBindTexture(GL_TEXTURE_2D, u.px ? atlases.at(u.px).texture : 0);
      glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(u.v.size() * sizeof(UiVertex)), u.v.data(),
                   GL_STREAM_DRAW);
      glDrawArrays(GL_TRIANGLES, 0, GLsizei(u.v.size()));
    }
    glBindTexture(GL_TEXTURE_2D, 0);
    glDisable(GL_BLEND);
    glEnable(GL_DEPTH_TEST);
  }
};

Renderer::Renderer() {
  if (epoxy_gl_version() < 33)
    throw Error("OpenGL", "version " + std::to_string(epoxy_gl_version() / 10) + "." +
                              std::to_string(epoxy_gl_version() % 10) + " < 3.3 core");
  impl_ = std::make_unique<Impl>();
}
Renderer::~Renderer() = default;

int Renderer::maxSamples() const {
  GLint a = 1, b = 1, c = 1;
  glGetIntegerv(GL_MAX_SAMPLES, &a);
  glGetIntegerv(GL_MAX_COLOR_TEXTURE_SAMPLES, &b);
  glGetIntegerv(GL_MAX_DEPTH_TEXTURE_SAMPLES, &c);
  return std::max(1, std::min({a, b, c}));
}

int Renderer::maxSize() const {
  GLint rb = 0, tex = 0, vp[2] = {0, 0};
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &rb);
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &tex);
  glGetIntegerv(GL_MAX_VIEWPORT_DIMS, vp);
  return std::min({rb, tex, vp[0], vp[1]});
}

Frame Renderer::render(const std::vector<ViewDraw>& views, const FrameOptions& o,
                       const std::function<void()>& before_resolve) {
  Impl& m = *impl_;
  const int limit = maxSize();
  if (o.width < 1 || o.height < 1 || o.width > limit || o.height > limit)
    throw Error("render", "image size " + std::to_string(o.width) + "x" +
                              std::to_string(o.height) + " outside 1.." + std::to_string(limit));
  m.ensureTargets(o.width, o.height, std::clamp(o.samples, 1, maxSamples()));
  Frame frame;
  m.timings = o.profile ? &frame.timings : nullptr;
  if (m.timings) m.startMarks();
  for (const ViewDraw& d : views) {
    ViewTransform t;
    const float aspect = float(d.viewport.width) / float(std::max(d.viewport.height, 1));
    t.view = d.camera.view();
    t.projection = d.camera.projection(aspect);
    t.viewport = d.viewport;
    frame.views.push_back(t);
  }
  glDisable(GL_CULL_FACE);
  glEnable(GL_SCISSOR_TEST);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);

  // Which draws keep the last frame's pixels (ViewDraw::keep): all draws of their viewport
  // must keep, and the targets must hold exactly what the last frame left in them.
  // A view's whole area: its viewport and the legend's strip beside it (ViewDraw::strip).
  auto vpKey = [](const ViewDraw& d) {
    return std::array<int, 4>{d.viewport.x, d.viewport.y, d.viewport.width + d.strip, d.viewport.height};
  };
  std::vector<std::array<int, 4>> viewports;
  for (const ViewDraw& d : views) viewports.push_back(vpKey(d));
  const bool ids_from_color = o.id_pass && o.ids_from_color && m.samples == 1;
  const bool same_targets = m.last.valid && m.last.id_pass == o.id_pass &&
                            m.last.ids_from_color == ids_from_color && m.last.background == o.background &&
                            m.last.viewports == viewports && m.last.text.size() == views.size();
  std::vector<char> kept(views.size(), 0);
  bool any_kept = false;
  if (same_targets) {
    for (size_t i = 0; i < views.size(); ++i) {
      kept[i] = views[i].keep;
      for (size_t j = 0; j < views.size(); ++j)
        if (viewports[j] == viewports[i] && !views[j].keep) kept[i] = 0;
      any_kept |= kept[i] != 0;
    }
  }
  m.last.valid = false;  // until this frame is done
  // The clears: the whole image, or only the viewports drawn again when some are kept (the
  // rest of the image keeps the last frame's clear colour, which nothing draws over).
  auto clearDrawn = [&](const std::function<void()>& clear) {
    if (!any_kept) {
      glScissor(0, 0, o.width, o.height);
      clear();
      return;
    }
    std::vector<std::array<int, 4>> done;
    for (size_t i = 0; i < views.size(); ++i) {
      if (kept[i] || std::find(done.begin(), done.end(), viewports[i]) != done.end()) continue;
      done.push_back(viewports[i]);
      const auto& a = viewports[i];
      m.setViewport(Viewport{a[0], a[1], a[2], a[3]});
      clear();
    }
    glViewport(0, 0, o.width, o.height);
    glScissor(0, 0, o.width, o.height);
  };

  // The ID image, read back from id_color (rows flipped to image order).
  auto readIds = [&] {
    frame.ids.width = o.width;
    frame.ids.height = o.height;
    // Read into the renderer's own buffer, kept between frames: a fresh one of 4 bytes a pixel
    // costs its page faults every frame (7 ms at 1600 × 900 on a virtual machine).
    std::vector<std::uint32_t>& raw = m.id_readback;
    raw.resize(size_t(o.width) * o.height);
    glReadPixels(0, 0, o.width, o.height, GL_RED_INTEGER, GL_UNSIGNED_INT, raw.data());
    frame.ids.ids.resize(raw.size());
    for (int y = 0; y < o.height; ++y)
      std::memcpy(&frame.ids.ids[size_t(y) * o.width], &raw[size_t(o.height - 1 - y) * o.width],
                  size_t(o.width) * 4);
    m.mark("id: readback");
  };
  if (o.id_pass && !ids_from_color) {
    glBindFramebuffer(GL_FRAMEBUFFER, m.id_fbo);
    glViewport(0, 0, o.width, o.height);
    glScissor(0, 0, o.width, o.height);
    clearDrawn([] {
      const GLuint zero[4] = {0, 0, 0, 0};
      glClearBufferuiv(GL_COLOR, 0, zero);
      glClearBufferfi(GL_DEPTH_STENCIL, 0, 1.0f, 0);
    });
    m.mark("id: clear");
    for (size_t i = 0; i < views.size(); ++i) {
      if (kept[i]) continue;
      m.setViewport(views[i].viewport);
      m.width_scale = widthScale(views[i], o);
      m.idPass(views[i]);
    }
    readIds();
  }

  glBindFramebuffer(GL_FRAMEBUFFER, m.ms_fbo);
  glViewport(0, 0, o.width, o.height);
  glScissor(0, 0, o.width, o.height);
  glClearColor(o.background[0], o.background[1], o.background[2], o.background[3]);
  glClearDepth(1.0);
  glClearStencil(0);
  glStencilMask(0xff);
  glDepthMask(GL_TRUE);
  clearDrawn([&] {
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    if (ids_from_color) {
      m.colorTargets(true);
      const GLuint zero[4] = {0, 0, 0, 0};
      glClearBufferuiv(GL_COLOR, 1, zero);
      m.colorTargets(false);
    }
  });
  m.mark("colour: clear");
  std::vector<std::vector<TextItem>> text(views.size());
  std::vector<ViewPanel> panels(views.size());
  auto overlay = [&](size_t i) {
    Frame one;
    m.overlayPass(views[i], frame.views[i], o.id_pass ? &frame.ids : nullptr, o, one, int(i));
    text[i] = std::move(one.text);
    panels[i] = one.panels.at(0);
  };
  // Every draw's geometry first, then every view's labels and panel over it: text is never
  // covered by a highlight drawn after its view, and the labels may read ids the colour pass
  // wrote (ids_from_color) for the whole image.
  m.color_ids = ids_from_color;
  if (ids_from_color) m.colorTargets(true);
  for (size_t i = 0; i < views.size(); ++i) {
    if (kept[i]) continue;
    m.setViewport(views[i].viewport);
    m.width_scale = widthScale(views[i], o);
    m.colorPass(views[i]);
  }
  if (ids_from_color) {
    m.colorTargets(false);
    m.color_ids = false;
    glViewport(0, 0, o.width, o.height);
    glScissor(0, 0, o.width, o.height);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, m.ms_fbo);
    glReadBuffer(GL_COLOR_ATTACHMENT1);
    readIds();
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    frame.ids_solid_only = true;
  }
  for (size_t i = 0; i < views.size(); ++i) {
    if (kept[i]) {
      text[i] = m.last.text[i];
      panels[i] = m.last.panels[i];
    } else {
      m.setViewport(views[i].viewport);
      m.width_scale = widthScale(views[i], o);
      overlay(i);
    }
    frame.text.insert(frame.text.end(), text[i].begin(), text[i].end());
    frame.panels.push_back(panels[i]);
  }
  glViewport(0, 0, o.width, o.height);
  glScissor(0, 0, o.width, o.height);
  glDisable(GL_SCISSOR_TEST);
  if (before_resolve) {
    before_resolve();
    glBindFramebuffer(GL_FRAMEBUFFER, m.ms_fbo);
    glDisable(GL_SCISSOR_TEST);
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m.ms_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, m.resolve_fbo);
  glBlitFramebuffer(0, 0, o.width, o.height, 0, 0, o.width, o.height, GL_COLOR_BUFFER_BIT,
                    GL_NEAREST);
  m.mark("resolve");
  if (o.read_color) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, m.resolve_fbo);
    std::vector<std::uint8_t>& raw = m.color_readback;  // kept between frames, as the ids'
    raw.resize(size_t(o.width) * o.height * 4);
    glReadPixels(0, 0, o.width, o.height, GL_RGBA, GL_UNSIGNED_BYTE, raw.data());
    frame.color.width = o.width;
    frame.color.height = o.height;
    frame.color.rgba.resize(raw.size());
    const size_t row = size_t(o.width) * 4;
    for (int y = 0; y < o.height; ++y)
      std::memcpy(&frame.color.rgba[y * row], &raw[size_t(o.height - 1 - y) * row], row);
    m.mark("colour: readback");
  }
  m.timings = nullptr;
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  GLenum err = glGetError();
  if (err != GL_NO_ERROR) throw Error("OpenGL", "error 0x" + std::to_string(err) + " while rendering");
  // ImGui drawn into the multisampled image (before_resolve) is not any view's: the next frame
  // draws everything again.
  m.last = {!before_resolve, o.id_pass, ids_from_color, o.background, std::move(viewports), std::move(text), std::move(panels)};
  return frame;
}

void Renderer::present(int w, int h) {
  Impl& m = *impl_;
  if (!m.resolve_fbo) return;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m.resolve_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glBlitFramebuffer(0, 0, m.width, m.height, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_LINEAR);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

}  // namespace dg::render
