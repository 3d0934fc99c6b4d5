#include "render/figure_layout.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "core/error.h"
#include "render/text_layout.h"

namespace dg::render {

Scene captionScene(const std::string& title, const std::vector<std::string>& lines) {
  Scene s;
  s.title = title;
  s.notes = lines;
  return s;
}

int captionHeight(int lines, float ts) {
  // The renderer's panel (render/text_layout.h): 4 px inset, its padding on each side, the
  // title's line and one line per note; 6 px of air below.
  const PanelMetrics m = panelMetrics(Font::standard(), 10 * ts);
  return int(std::ceil(4 + 2 * m.pad + m.title_line + lines * m.line + 6));
}

Image renderFigure(Renderer& renderer, const std::vector<FigurePanel>& panels,
                   const FigureOptions& o) {
  if (o.width < 16 || o.height < 16) throw Error("figure", "image too small");
  Image out;
  out.width = o.width;
  out.height = o.height;
  out.rgba.resize(size_t(o.width) * o.height * 4);
  auto byte = [](float c) { return std::uint8_t(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f)); };
  const std::uint8_t bg[4] = {byte(o.background[0]), byte(o.background[1]), byte(o.background[2]), 255};
  for (size_t i = 0; i < out.rgba.size(); i += 4) std::memcpy(&out.rgba[i], bg, 4);

  for (const FigurePanel& p : panels) {
    const Viewport& r = p.rect;
    if (r.width < 1 || r.height < 1 || r.x < 0 || r.y < 0 || r.x + r.width > o.width ||
        r.y + r.height > o.height)
      throw Error("figure", "panel '" + p.scene.title + "' lies outside the image");
    GpuScene gpu(p.scene);
    ViewDraw d{&p.scene, &gpu, p.camera, {0, 0, r.width, r.height}};
    FrameOptions fo;
    fo.width = r.width;
    fo.height = r.height;
    fo.samples = o.samples;
    fo.background = o.background;
    fo.text_scale = p.text_scale;
    const Frame f = renderer.render({d}, fo);
    for (int y = 0; y < r.height; ++y)
      std::memcpy(&out.rgba[(size_t(r.y + y) * o.width + r.x) * 4], f.color.pixel(0, y),
                  size_t(r.width) * 4);
  }
  // Dividers on the inner borders: the left and top edge of every panel not on the image edge.
  const std::uint8_t dv[4] = {byte(o.divider[0]), byte(o.divider[1]), byte(o.divider[2]), 255};
  auto put = [&](int x, int y) {
    if (x >= 0 && y >= 0 && x < o.width && y < o.height)
      std::memcpy(&out.rgba[(size_t(y) * o.width + x) * 4], dv, 4);
  };
  for (const FigurePanel& p : panels) {
    const Viewport& r = p.rect;
    if (r.x > 0)
      for (int y = r.y; y < r.y + r.height; ++y) put(r.x, y), put(r.x + 1, y);
    if (r.y > 0)
      for (int x = r.x; x < r.x + r.width; ++x) put(x, r.y), put(x, r.y + 1);
  }
  return out;
}

Camera planarCamera(const Vec2& lo, const Vec2& hi, double aspect) {
  Camera c;
  c.rotation = {0, 0};  // eye on +z, up +y: x right, y up
  c.fov_y_deg = 30;
  const Vec2 mid = 0.5 * (lo + hi);
  const double half_h = std::max({0.5 * (hi.y() - lo.y()), 0.5 * (hi.x() - lo.x()) / std::max(aspect, 1e-3), 1e-12});
  c.target = Vec3(mid.x(), mid.y(), 0);
  c.distance = half_h / std::tan(0.5 * c.fov_y_deg * std::numbers::pi / 180.0);
  c.near_plane = 0.5 * c.distance;
  c.far_plane = 1.5 * c.distance;
  return c;
}

}  // namespace dg::render
