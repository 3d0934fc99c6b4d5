#pragma once
// Small closed meshes built in code for tests: boxes, prisms over simple polygons (ear
// clipping), convex hulls of random points, UV spheres. Triangles counter-clockwise seen from outside.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "core/hull.h"
#include "core/mesh.h"

namespace dg::test {

inline double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Ear clipping of a simple counter-clockwise polygon: triangles as index triples.
inline std::vector<std::array<int, 3>> earClip(const std::vector<Vec2>& poly) {
  std::vector<int> idx(poly.size());
  for (size_t i = 0; i < poly.size(); ++i) idx[i] = int(i);
  std::vector<std::array<int, 3>> out;
  while (idx.size() > 3) {
    bool cut = false;
    for (size_t i = 0; i < idx.size() && !cut; ++i) {
      int a = idx[(i + idx.size() - 1) % idx.size()], b = idx[i], c = idx[(i + 1) % idx.size()];
      if (cross2(poly[b] - poly[a], poly[c] - poly[b]) <= 1e-12) continue;
      bool inside = false;
      for (int p : idx) {
        if (p == a || p == b || p == c) continue;
        if (cross2(poly[b] - poly[a], poly[p] - poly[a]) >= 0 && cross2(poly[c] - poly[b], poly[p] - poly[b]) >= 0 &&
            cross2(poly[a] - poly[c], poly[p] - poly[c]) >= 0)
          inside = true;
      }
      if (inside) continue;
      out.push_back({a, b, c});
      idx.erase(idx.begin() + long(i));
      cut = true;
    }
    if (!cut) break;
  }
  if (idx.size() == 3) out.push_back({idx[0], idx[1], idx[2]});
  return out;
}

// Prism over a simple polygon in the (x, z) plane (either orientation), extruded from y0 to
// y1. Bottom (−y) and top (+y) are single faces; triangles first bottom/top, then the sides.
inline TriangleMesh prismXZ(std::vector<Vec2> outline, double y0, double y1) {
  const int n = int(outline.size());
  double area = 0;
  for (int i = 0; i < n; ++i) area += cross2(outline[i], outline[(i + 1) % n]);
  if (area < 0) std::reverse(outline.begin(), outline.end());
  TriangleMesh m;
  for (const Vec2& p : outline) m.positions.push_back(Vec3(p.x(), y0, p.y()));
  for (const Vec2& p : outline) m.positions.push_back(Vec3(p.x(), y1, p.y()));
  // Counter-clockwise in (x, z) is counter-clockwise seen from −y, since x × z = −y.
  for (auto t : earClip(outline)) {
    m.triangles.push_back({t[0], t[1], t[2]});
    m.triangles.push_back({t[0] + n, t[2] + n, t[1] + n});
  }
  for (int i = 0; i < n; ++i) {
    int j = (i + 1) % n;
    m.triangles.push_back({i, j + n, j});
    m.triangles.push_back({i, i + n, j + n});
  }
  return m;
}

inline TriangleMesh box(const Vec3& lo, const Vec3& hi) {
  std::vector<Vec2> r = {{lo.x(), lo.z()}, {hi.x(), lo.z()}, {hi.x(), hi.z()}, {lo.x(), hi.z()}};
  return prismXZ(r, lo.y(), hi.y());
}

// Convex polyhedron: hull of random points on a sphere-ish shell, facets fanned.
inline TriangleMesh randomConvex(std::mt19937& rng, int npts, const Vec3& scale = Vec3(1, 1, 1)) {
  std::normal_distribution<double> g(0, 1);
  std::vector<Vec3> pts;
  for (int i = 0; i < npts; ++i) {
    Vec3 p(g(rng), g(rng), g(rng));
    pts.push_back(p.normalized().cwiseProduct(scale));
  }
  auto hull = convexHull(pts);
  TriangleMesh m;
  std::vector<int> map(pts.size(), -1);
  for (const auto& h : hull) {
    std::vector<int> ids;
    for (const Vec3& p : h.polygon) {
      int k = -1;
      for (size_t i = 0; i < pts.size(); ++i)
        if ((pts[i] - p).norm() == 0) k = int(i);
      if (map[k] < 0) {
        map[k] = int(m.positions.size());
        m.positions.push_back(pts[k]);
      }
      ids.push_back(map[k]);
    }
    for (size_t k = 1; k + 1 < ids.size(); ++k) m.triangles.push_back({ids[0], ids[k], ids[k + 1]});
  }
  return m;
}

inline LoadedMesh asLoaded(const TriangleMesh& m, const std::string& name = "test") {
  LoadedMesh l;
  l.source = name;
  l.mesh = m;
  BodyInfo b;
  b.triangles = int(m.triangles.size());
  b.vertices = int(m.positions.size());
  b.volume = signedVolume(m);
  l.bodies = {b};
  return l;
}

inline TriangleMesh transformed(const TriangleMesh& m, const Eigen::Matrix3d& R, const Vec3& t, double s) {
  TriangleMesh out = m;
  for (Vec3& p : out.positions) p = s * (R * p) + t;
  return out;
}

inline Eigen::Matrix3d randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> g(0, 1);
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  return q.normalized().toRotationMatrix();
}

// The thesis's Fig. 1 cross-section (x, z): edges in cyclic order I, H, B, E, F, G, C, D.
// Notch from x = e2 (left wall G) to x = e1 (right wall E), floor at z = z1.
inline std::vector<Vec2> fig1Outline(double e2, double e1, double z1, double X = 30, double Z = 20) {
  // Counter-clockwise in the (x, z) plane: start at (−X, −Z), along I (z = −Z) to (X, −Z) ...
  return {{-X, -Z}, {X, -Z}, {X, Z}, {e1, Z}, {e1, z1}, {e2, z1}, {e2, Z}, {-X, Z}};
}

// A UV sphere of `rings` latitude rings and `segments` points a ring, poles fanned, outward;
// about 2·rings·segments triangles.
inline TriangleMesh uvSphere(int rings, int segments, double radius = 1) {
  TriangleMesh m;
  m.positions.push_back(Vec3(0, 0, radius));
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double th = std::numbers::pi * r / rings, ph = 2 * std::numbers::pi * s / segments;
      m.positions.push_back(radius * Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)));
    }
  m.positions.push_back(Vec3(0, 0, -radius));
  const int south = int(m.positions.size()) - 1;
  auto at = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s) m.triangles.push_back({0, at(1, s), at(1, s + 1)});
  for (int r = 1; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      m.triangles.push_back({at(r, s), at(r + 1, s), at(r + 1, s + 1)});
      m.triangles.push_back({at(r, s), at(r + 1, s + 1), at(r, s + 1)});
    }
  for (int s = 0; s < segments; ++s) m.triangles.push_back({south, at(rings - 1, s + 1), at(rings - 1, s)});
  return m;
}

// A UV sphere of radius 50 with nu × nv cells (as bench_viewer's) whose small ripple makes
// nearly every triangle its own face; triangle soup (three corners each), outward.
inline TriangleMesh rippledSphere(int nu, int nv) {
  auto point = [&](int i, int j) {
    const double th = std::numbers::pi * j / nv, ph = 2 * std::numbers::pi * i / nu;
    const double r = 50.0 * (1 + 0.002 * std::sin(7 * ph) * std::sin(5 * th));
    return Vec3(r * std::sin(th) * std::cos(ph), r * std::cos(th), r * std::sin(th) * std::sin(ph));
  };
  TriangleMesh mesh;
  auto tri = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
    const int first = int(mesh.positions.size());
    mesh.positions.insert(mesh.positions.end(), {a, b, c});
    mesh.triangles.push_back({first, first + 1, first + 2});
  };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      if (j > 0) tri(point(i, j), point(i + 1, j + 1), point(i + 1, j));
      if (j < nv - 1) tri(point(i, j), point(i, j + 1), point(i + 1, j + 1));
    }
  return mesh;
}

}  // namespace dg::test
