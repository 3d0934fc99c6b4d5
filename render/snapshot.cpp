#include "render/snapshot.h"

#include <algorithm>
#include <cmath>
#include <future>
#include <numbers>

#include "core/error.h"

namespace dg::render {

namespace {
// Below this many faces a scene takes milliseconds and a thread costs more than it saves.
constexpr size_t kParallelSceneFaces = 5000;
constexpr int kMinViewForLegendMargin = 320;
}  // namespace

void validateSnapshotOptions(const SnapshotOptions& o) {
  auto side = [](int v) { return v >= kMinSnapshotSide && v <= kMaxSnapshotSide; };
  if (!side(o.width) || !side(o.height))
    throw Error("snapshot", "image size " + std::to_string(o.width) + "x" +
                                std::to_string(o.height) + " is out of range (each side " +
                                std::to_string(kMinSnapshotSide) + ".." +
                                std::to_string(kMaxSnapshotSide) + " pixels)");
  if (o.samples < 1 || o.samples > 64)
    throw Error("snapshot", "samples must be 1..64, not " + std::to_string(o.samples));
  if (!(o.real_zoom > 0) || !(o.dual_zoom > 0) || !std::isfinite(o.real_zoom) ||
      !std::isfinite(o.dual_zoom))
    throw Error("snapshot", "zoom must be a positive number");
  if (o.distance && !(*o.distance > 0 && std::isfinite(*o.distance)))
    throw Error("snapshot", "camera distance must be a positive number");
  if (!std::isfinite(o.rotation.azimuth_deg) || !std::isfinite(o.rotation.elevation_deg) ||
      std::abs(o.rotation.elevation_deg) > 90)
    throw Error("snapshot", "camera elevation must be within -90..90 degrees");
}

std::optional<ViewMode> parseViewMode(const std::string& t) {
  if (t == "both") return ViewMode::Both;
  if (t == "real") return ViewMode::Real;
  if (t == "dual") return ViewMode::Dual;
  return std::nullopt;
}

SnapshotScenes buildSnapshotScenes(const DualModel& model, const Overlay& overlay,
                                   const SnapshotOptions& o) {
  validateSnapshotOptions(o);
  SnapshotScenes s;
  if (o.view == ViewMode::Both && model.faces.size() >= kParallelSceneFaces) {
    // The two scenes share nothing but the (const) model: the dual one builds beside the real.
    std::future<Scene> dual = std::async(std::launch::async, [&] { return buildDualScene(model, overlay, o.dual); });
    try {
      s.real = buildRealScene(model, overlay, o.real);
    } catch (...) {
      dual.wait();
      throw;
    }
    s.dual = dual.get();
    return s;
  }
  if (o.view != ViewMode::Dual) s.real = buildRealScene(model, overlay, o.real);
  if (o.view != ViewMode::Real) s.dual = buildDualScene(model, overlay, o.dual);
  return s;
}

Snapshot renderSnapshot(Renderer& renderer, const DualModel& model, const Overlay& overlay,
                        const SnapshotOptions& o, const std::function<void()>& before_resolve) {
  return renderSnapshot(renderer, buildSnapshotScenes(model, overlay, o), o, before_resolve);
}

Snapshot renderSnapshot(Renderer& renderer, const SnapshotScenes& scenes, const SnapshotOptions& o,
                        const std::function<void()>& before_resolve) {
  validateSnapshotOptions(o);
  const std::optional<Scene>& real = scenes.real;
  const std::optional<Scene>& dual = scenes.dual;
  std::optional<GpuScene> real_gpu, dual_gpu;
  if (real) real_gpu.emplace(*real);
  if (dual) dual_gpu.emplace(*dual);

  std::vector<ViewDraw> views;
  const int half = o.width / 2;
  auto add = [&](const Scene& s, const GpuScene& g, Viewport vp, double zoom, bool is_real) {
    ViewDraw d;
    d.scene = &s;
    d.gpu = &g;
    // With the legend in a margin the geometry gets the area less the strip, fitted to it.
    d.viewport = geometryViewport(s, vp, o.frame);
    d.strip = vp.width - d.viewport.width;
    const double aspect = double(d.viewport.width) / double(d.viewport.height);
    d.camera = fitCamera(o.rotation, s.radius, aspect, zoom, 30, o.orthographic);
    if (is_real && o.distance) {
      d.camera.distance = *o.distance;
      d.camera.near_plane = std::max(*o.distance - 3 * s.radius, *o.distance * 1e-3);
      d.camera.far_plane = *o.distance + 3 * s.radius;
    }
    views.push_back(d);
  };
  if (real && dual) {
    add(*real, *real_gpu, {0, 0, half, o.height}, o.real_zoom, true);
    add(*dual, *dual_gpu, {half, 0, o.width - half, o.height}, o.dual_zoom, false);
  } else if (real) {
    add(*real, *real_gpu, {0, 0, o.width, o.height}, o.real_zoom, true);
  } else {
    add(*dual, *dual_gpu, {0, 0, o.width, o.height}, o.dual_zoom, false);
  }
  FrameOptions fo = o.frame;
  fo.width = o.width;
  fo.height = o.height;
  fo.samples = o.samples;
  auto anchored = [](const std::optional<Scene>& s) {
    return s && std::any_of(s->labels.begin(), s->labels.end(), [](const Label& l) { return l.anchor != 0; });
  };
  fo.id_pass = o.ids || anchored(real) || anchored(dual);
  Snapshot snap;
  snap.frame = renderer.render(views, fo, before_resolve);
  // The legend's corner covers geometry: fit the view's bounding circle into the larger of the
  // two strips beside and below/above the legend (moving it into the view's free margin first,
  // shrinking only what does not fit), then draw again.
  for (int attempt = 0; attempt < 3 && fo.legend == LegendMode::Corner; ++attempt) {
    bool again = false;
    for (size_t i = 0; i < views.size() && i < snap.frame.panels.size(); ++i) {
      const ViewPanel& p = snap.frame.panels[i];
      if (!p.shown || p.covered == 0) continue;
      ViewDraw& d = views[i];
      // Below 320 pixels a view has no margin to give: the legend stays where it covers least.
      if (std::min(d.viewport.width, d.viewport.height) < kMinViewForLegendMargin) continue;
      const double W = d.viewport.width, H = d.viewport.height, m = 4;
      const double half_h = d.camera.distance * std::tan(0.5 * d.camera.fov_y_deg * std::numbers::pi / 180.0);
      // The circle that holds the scene (pixels; scenes are fitted about the origin), its centre.
      const double R = 1.04 * d.scene->radius / half_h * 0.5 * H;
      Vec2 c;
      if (!snap.frame.views[i].project(Vec3::Zero(), c)) break;
      c -= Vec2(d.viewport.x, d.viewport.y);
      const bool left = !(p.corner & 1), top = !(p.corner & 2);
      const double bx = left ? p.box.x1 - d.viewport.x : W - (p.box.x0 - d.viewport.x);  // panel extent from its side
      const double by = top ? p.box.y1 - d.viewport.y : H - (p.box.y0 - d.viewport.y);
      const double r_side = std::min(R, 0.5 * (W - m - bx)), r_below = std::min(R, 0.5 * (H - m - by));
      Vec2 target = c;
      double r = R;
      if (r_side >= r_below) {
        r = std::max(r_side, 0.2 * R);
        target.x() = left ? bx + r : W - bx - r;
        target.y() = std::clamp(c.y(), r + m, H - m - r);
      } else {
        r = std::max(r_below, 0.2 * R);
        target.y() = top ? by + r : H - by - r;
        target.x() = std::clamp(c.x(), r + m, W - m - r);
      }
      d.camera.distance *= R / r;
      d.camera.far_plane = d.camera.distance + 3 * d.scene->radius;
      // Where the circle's centre goes, as fractions of the new half-size (shiftCamera).
      const double zoom = R / r;
      const Vec2 from = Vec2(0.5 * W, 0.5 * H) + (c - Vec2(0.5 * W, 0.5 * H)) / zoom;
      shiftCamera(d.camera, W / H, (target.x() - from.x()) / (0.5 * W), (target.y() - from.y()) / (0.5 * H));
      again = true;
    }
    if (!again) break;
    snap.frame = renderer.render(views, fo, before_resolve);
  }
  size_t i = 0;
  if (real) snap.real = snap.frame.views[i++];
  if (dual) snap.dual = snap.frame.views[i++];
  return snap;
}

void usePlaneView(SnapshotOptions& o) {
  o.real.plane = o.dual.plane = true;
  o.rotation = Rotation{};
  o.rotation.azimuth_deg = 0;
  o.rotation.elevation_deg = 0;
  o.orthographic = true;
}

}  // namespace dg::render
