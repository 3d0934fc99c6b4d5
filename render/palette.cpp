#include "render/palette.h"

#include <algorithm>

namespace dg::render::palette {

Color inScheme(const Color& c, Scheme scheme) {
  if (scheme == Scheme::standard) return c;
  for (const SchemeEntry& e : kHighContrast)
    if (e.standard == c) return e.high_contrast;
  if (c[3] < 1) return {c[0], c[1], c[2], std::min(1.0f, 2 * c[3])};
  return {0.75f * c[0], 0.75f * c[1], 0.75f * c[2], c[3]};
}

namespace {

void recolour(float* rgba, Scheme scheme) {
  const Color c = inScheme({rgba[0], rgba[1], rgba[2], rgba[3]}, scheme);
  std::copy(c.begin(), c.end(), rgba);
}

}  // namespace

void applyScheme(Scene& s, Scheme scheme) {
  if (scheme == Scheme::standard) return;
  for (auto* tris : {&s.opaque, &s.translucent})
    for (TriangleVertex& v : *tris) recolour(v.color, scheme);
  for (auto* lines : {&s.lines, &s.xray_lines})
    for (LineInstance& l : *lines) recolour(l.color, scheme);
  for (auto* points : {&s.points, &s.xray_points})
    for (PointInstance& p : *points) recolour(p.color, scheme);
  for (Decal& d : s.decals) d.color = inScheme(d.color, scheme);
  for (Label& l : s.labels) l.color = inScheme(l.color, scheme);
  for (LegendEntry& e : s.legend) e.color = inScheme(e.color, scheme);
}

}  // namespace dg::render::palette
