#include "render/scene.h"

#include <cmath>

#include <Eigen/Geometry>

namespace dg::render {

namespace {
void put3(float* d, const Vec3& v) {
  d[0] = float(v.x());
  d[1] = float(v.y());
  d[2] = float(v.z());
}
void put4(float* d, const Color& c) {
  for (int i = 0; i < 4; ++i) d[i] = c[i];
}
}  // namespace

void addTriangle(std::vector<TriangleVertex>& out, const Vec3& a, const Vec3& b, const Vec3& c,
                 const Color& color, std::uint32_t id) {
  Vec3 n = (b - a).cross(c - a);
  double len = n.norm();
  if (!(len > 0) || !std::isfinite(len)) return;  // degenerate: nothing to draw
  n /= len;
  for (const Vec3* p : {&a, &b, &c}) {
    TriangleVertex v{};
    put3(v.position, *p);
    put3(v.normal, n);
    put4(v.color, color);
    v.id = id;
    out.push_back(v);
  }
}

void addLine(std::vector<LineInstance>& out, const Vec3& a, const Vec3& b, const Color& color,
             float width, std::uint32_t id) {
  if (!a.allFinite() || !b.allFinite()) return;
  LineInstance l{};
  put3(l.a, a);
  put3(l.b, b);
  put4(l.color, color);
  l.width = width;
  l.id = id;
  out.push_back(l);
}

void addPoint(std::vector<PointInstance>& out, const Vec3& p, const Color& color, float radius,
              std::uint32_t id) {
  if (!p.allFinite()) return;
  PointInstance q{};
  put3(q.center, p);
  put4(q.color, color);
  q.radius = radius;
  q.id = id;
  out.push_back(q);
}

void addPolygonFan(std::vector<TriangleVertex>& out, const std::vector<Vec3>& polygon,
                   const Color& color, std::uint32_t id) {
  if (polygon.size() < 3) return;
  if (polygon.size() == 3) {
    addTriangle(out, polygon[0], polygon[1], polygon[2], color, id);
    return;
  }
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : polygon) c += p;
  c /= double(polygon.size());
  for (size_t i = 0; i < polygon.size(); ++i)
    addTriangle(out, c, polygon[i], polygon[(i + 1) % polygon.size()], color, id);
}

void translateScene(Scene& s, const Vec3& offset) {
  const float o[3] = {float(offset.x()), float(offset.y()), float(offset.z())};
  auto move = [&](float* p) {
    for (int j = 0; j < 3; ++j) p[j] += o[j];
  };
  for (auto* tris : {&s.opaque, &s.translucent})
    for (TriangleVertex& v : *tris) move(v.position);
  for (Decal& d : s.decals)
    for (auto& loop : d.loops)
      for (Vec3& p : loop) p += offset;
  for (auto* lines : {&s.lines, &s.xray_lines})
    for (LineInstance& l : *lines) move(l.a), move(l.b);
  for (auto* points : {&s.points, &s.xray_points})
    for (PointInstance& p : *points) move(p.center);
  for (Label& l : s.labels) l.position += offset;
}

}  // namespace dg::render
