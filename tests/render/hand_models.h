#pragma once
// Dual models built by hand from planar polygons (no mesh loader or model builder involved), so
// the renderer's tests check pictures against geometry they state themselves.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/dual_model.h"

namespace dg::testing {

inline std::string letters(int i) {
  std::string s;
  for (++i; i > 0; i = (i - 1) / 26) s.insert(s.begin(), char('A' + (i - 1) % 26));
  return s;
}

// polys: counter-clockwise seen from outside; each must be star-shaped from its first vertex
// (its fan triangulation starts there). The origin must be inside; the object rests on its
// lowest (−y) hull facet.
inline DualModel handModel(const std::vector<Vec3>& verts,
                           const std::vector<std::vector<int>>& polys) {
  DualModel m;
  m.source = "hand-made";
  m.mesh.positions = verts;
  Vec3 lo = verts[0], hi = verts[0];
  for (const Vec3& p : verts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  m.diagonal = (hi - lo).norm();
  for (int f = 0; f < int(polys.size()); ++f) {
    const auto& P = polys[size_t(f)];
    Face face;
    face.name = letters(f);
    Vec3 n = Vec3::Zero();  // Newell's normal
    for (size_t i = 0; i < P.size(); ++i) n += verts[size_t(P[i])].cross(verts[size_t(P[(i + 1) % P.size()])]);
    face.area = 0.5 * n.norm();
    face.normal = n.normalized();
    face.offset = face.normal.dot(verts[size_t(P[0])]);
    face.dual = face.normal / face.offset;
    face.sign = face.offset > 0 ? 1 : -1;
    face.loops = {P};
    for (size_t i = 1; i + 1 < P.size(); ++i) {
      face.triangles.push_back(int(m.mesh.triangles.size()));
      m.mesh.triangles.push_back({P[0], P[i], P[i + 1]});
      m.triangle_face.push_back(f);
    }
    m.faces.push_back(face);
  }
  // Edges from twin half-edges.
  std::map<std::pair<int, int>, int> half;  // (a, b) → face with a→b
  for (int f = 0; f < int(polys.size()); ++f)
    for (size_t i = 0; i < polys[size_t(f)].size(); ++i)
      half[{polys[size_t(f)][i], polys[size_t(f)][(i + 1) % polys[size_t(f)].size()]}] = f;
  for (auto& [ab, f] : half) {
    if (ab.first > ab.second) continue;
    int g = half.at({ab.second, ab.first});
    Edge e;
    e.vertices = {ab.first, ab.second};
    e.faces = {f, g};
    // Convex when the other face's vertices lie behind face f's plane.
    const Face& F = m.faces[size_t(f)];
    double beyond = 0;
    for (int v : polys[size_t(g)]) beyond = std::max(beyond, F.normal.dot(verts[size_t(v)]) - F.offset);
    e.convex = beyond < 1e-9;
    m.convex = m.convex && e.convex;
    m.edges.push_back(e);
  }
  // Vertex table: walk the faces around each vertex through twin half-edges.
  for (int v = 0; v < int(verts.size()); ++v) {
    Vertex vx;
    vx.position = verts[size_t(v)];
    int start = -1;
    for (int f = 0; f < int(polys.size()) && start < 0; ++f)
      if (std::count(polys[size_t(f)].begin(), polys[size_t(f)].end(), v)) start = f;
    int f = start;
    do {
      vx.faces.push_back(f);
      const auto& P = polys[size_t(f)];
      size_t i = size_t(std::find(P.begin(), P.end(), v) - P.begin());
      int w = P[(i + 1) % P.size()];
      f = half.at({w, v});
    } while (f != start && vx.faces.size() < polys.size());
    m.vertices.push_back(vx);
  }
  // Hull by brute force over vertex triples (small models only).
  const int n = int(verts.size());
  const double eps = 1e-9 * m.diagonal;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      for (int c = b + 1; c < n; ++c) {
        Vec3 nn = (verts[size_t(b)] - verts[size_t(a)]).cross(verts[size_t(c)] - verts[size_t(a)]);
        if (nn.norm() < 1e-12) continue;
        nn.normalize();
        double d = nn.dot(verts[size_t(a)]);
        if (d < 0) nn = -nn, d = -d;
        bool support = true;
        for (const Vec3& p : verts) support = support && nn.dot(p) <= d + eps;
        if (!support) continue;
        bool dup = false;
        for (const auto& h : m.hull) dup = dup || ((h.normal - nn).norm() < 1e-9 && std::abs(h.offset - d) < eps);
        if (dup) continue;
        HullFacet h;
        h.normal = nn;
        h.offset = d;
        h.dual = nn / d;
        std::vector<int> on;  // indices of the points on the facet, as HullFacet keeps them
        for (int i = 0; i < n; ++i)
          if (std::abs(nn.dot(verts[size_t(i)]) - d) <= eps) on.push_back(i);
        h.points = on;
        Vec3 ctr = Vec3::Zero();
        for (int i : on) ctr += verts[size_t(i)];
        ctr /= double(on.size());
        Vec3 e1 = nn.unitOrthogonal(), e2 = nn.cross(e1);
        auto angle = [&](int i) { return std::atan2((verts[size_t(i)] - ctr).dot(e2), (verts[size_t(i)] - ctr).dot(e1)); };
        std::sort(on.begin(), on.end(), [&](int i, int j) { return angle(i) < angle(j); });
        h.polygon_ids = on;
        for (int i : on) h.polygon.push_back(verts[size_t(i)]);
        for (int f = 0; f < int(m.faces.size()); ++f)
          if ((m.faces[size_t(f)].normal - nn).norm() < 1e-9 && std::abs(m.faces[size_t(f)].offset - d) < eps) {
            h.faces.push_back(f);
            m.faces[size_t(f)].on_hull = true;
          }
        h.face = h.faces.empty() ? -1 : h.faces[0];
        m.hull.push_back(h);
      }
  for (int h = 0; h < int(m.hull.size()); ++h)
    if (m.hull[size_t(h)].normal.y() < -1 + 1e-9) {
      m.rest_hull_facet = h;
      m.rest_face = m.hull[size_t(h)].face;
      m.table_dual = m.hull[size_t(h)].dual;
    }
  return m;
}

// Axis-aligned box [lo, hi] (origin inside).
inline DualModel boxModel(const Vec3& lo, const Vec3& hi) {
  std::vector<Vec3> v;
  for (int i = 0; i < 8; ++i)
    v.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  return handModel(v, {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1},
                       {4, 5, 7, 6}});
}

// An L-shaped prism (one concave edge), its centroid at the origin.
inline DualModel lPrism() {
  const double cx = 2.5 / 3.0, cy = 2.5 / 3.0;
  // The L in x-y, counter-clockwise from +z, starting at the reflex corner (1, 1).
  const double L[6][2] = {{1, 1}, {1, 2}, {0, 2}, {0, 0}, {2, 0}, {2, 1}};
  std::vector<Vec3> v;
  for (int s = 0; s < 2; ++s)
    for (const auto& p : L) v.emplace_back(p[0] - cx, p[1] - cy, s == 0 ? 0.5 : -0.5);
  std::vector<std::vector<int>> polys = {{0, 1, 2, 3, 4, 5}, {6, 11, 10, 9, 8, 7}};
  for (int i = 0; i < 6; ++i) {
    int j = (i + 1) % 6;
    polys.push_back({i, 6 + i, 6 + j, j});
  }
  return handModel(v, polys);
}

}  // namespace dg::testing
