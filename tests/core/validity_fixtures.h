#pragma once
// Small hand-built DualModels for the gripper and validity tests (the real builder is tested
// elsewhere): prisms extruded from a 2D profile, faces = triangles grouped by plane, origin at
// the volume centroid, +y up with the table under the lowest face.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "core/dual_model.h"

namespace dg::testing {

// Ear clipping of a simple counter-clockwise polygon (no three collinear vertices).
inline std::vector<std::array<int, 3>> earClip(const std::vector<Vec2>& poly) {
  std::vector<int> idx(poly.size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
  auto cross = [](const Vec2& a, const Vec2& b, const Vec2& c) {
    return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  };
  std::vector<std::array<int, 3>> tris;
  while (idx.size() > 3) {
    bool clipped = false;
    for (size_t k = 0; k < idx.size(); ++k) {
      const int a = idx[(k + idx.size() - 1) % idx.size()], b = idx[k], c = idx[(k + 1) % idx.size()];
      if (cross(poly[a], poly[b], poly[c]) <= 0) continue;
      bool empty = true;
      for (int o : idx) {
        if (o == a || o == b || o == c) continue;
        if (cross(poly[a], poly[b], poly[o]) >= 0 && cross(poly[b], poly[c], poly[o]) >= 0 &&
            cross(poly[c], poly[a], poly[o]) >= 0) { empty = false; break; }
      }
      if (!empty) continue;
      tris.push_back({a, b, c});
      idx.erase(idx.begin() + k);
      clipped = true;
      break;
    }
    if (!clipped) break;
  }
  if (idx.size() == 3) tris.push_back({idx[0], idx[1], idx[2]});
  return tris;
}

// Closed prism: the counter-clockwise profile in (x, y), extruded over z ∈ [0, depth].
inline TriangleMesh prism(const std::vector<Vec2>& profile, double depth) {
  TriangleMesh m;
  const int n = static_cast<int>(profile.size());
  for (const auto& p : profile) m.positions.emplace_back(p.x(), p.y(), 0.0);
  for (const auto& p : profile) m.positions.emplace_back(p.x(), p.y(), depth);
  for (const auto& t : earClip(profile)) {
    m.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});  // top cap, +z
    m.triangles.push_back({t[0], t[2], t[1]});              // bottom cap, −z
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.triangles.push_back({i, j, j + n});
    m.triangles.push_back({i, j + n, i + n});
  }
  return m;
}

inline double meshVolume(const TriangleMesh& m, Vec3* centroid) {
  double vol = 0;
  Vec3 c = Vec3::Zero();
  for (const auto& t : m.triangles) {
    const Vec3 &a = m.positions[t[0]], &b = m.positions[t[1]], &d = m.positions[t[2]];
    const double v = a.dot(b.cross(d)) / 6.0;
    vol += v;
    c += v * (a + b + d) / 4.0;
  }
  if (centroid) *centroid = c / vol;
  return vol;
}

// A DualModel from a closed outward mesh (file frame = model frame up to a translation to the
// volume centroid). Coplanar triangles share one face; convex faces get loops when `loops`.
inline DualModel modelFromMesh(TriangleMesh mesh, bool loops = true) {
  DualModel M;
  M.source = "fixture";
  Vec3 centroid;
  M.volume = meshVolume(mesh, &centroid);
  for (auto& p : mesh.positions) p -= centroid;
  M.frame.origin_in_file = centroid;
  M.frame.centroid_in_file = centroid;
  Vec3 lo = mesh.positions[0], hi = lo;
  for (const auto& p : mesh.positions) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
  M.diagonal = (hi - lo).norm();
  M.mesh = mesh;
  M.triangle_face.assign(mesh.triangles.size(), -1);
  std::map<std::array<long long, 4>, int> plane_face;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tr = mesh.triangles[t];
    const Vec3 &a = mesh.positions[tr[0]], &b = mesh.positions[tr[1]], &c = mesh.positions[tr[2]];
    const Vec3 n = (b - a).cross(c - a).normalized();
    const double d = n.dot(a);
    std::array<long long, 4> key{std::llround(n.x() * 1e6), std::llround(n.y() * 1e6),
                                 std::llround(n.z() * 1e6), std::llround(d * 1e6)};
    auto it = plane_face.find(key);
    if (it == plane_face.end()) {
      Face f;
      f.name = "F" + std::to_string(M.faces.size());
      f.normal = n;
      f.offset = d;
      f.dual = dualPoint(n, d);
      f.sign = dualSign(d);
      it = plane_face.emplace(key, static_cast<int>(M.faces.size())).first;
      M.faces.push_back(f);
    }
    Face& f = M.faces[it->second];
    f.triangles.push_back(static_cast<int>(t));
    f.area += 0.5 * (b - a).cross(c - a).norm();
    M.triangle_face[t] = it->second;
  }
  for (const auto& p : mesh.positions) M.vertices.push_back(Vertex{.position = p});
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      auto& fs = M.vertices[mesh.triangles[t][k]].faces;
      if (std::find(fs.begin(), fs.end(), M.triangle_face[t]) == fs.end())
        fs.push_back(M.triangle_face[t]);
    }
  if (loops) {
    // Loops for faces whose vertices are in convex position: sort by angle in the face plane.
    for (size_t f = 0; f < M.faces.size(); ++f) {
      std::vector<int> vs;
      for (size_t v = 0; v < M.vertices.size(); ++v)
        if (std::find(M.vertices[v].faces.begin(), M.vertices[v].faces.end(), (int)f) !=
            M.vertices[v].faces.end())
          vs.push_back(static_cast<int>(v));
      Vec3 c = Vec3::Zero();
      for (int v : vs) c += M.vertices[v].position;
      c /= vs.size();
      const Vec3 n = M.faces[f].normal;
      const Vec3 u = (M.vertices[vs[0]].position - c).normalized(), w = n.cross(u);
      std::sort(vs.begin(), vs.end(), [&](int a, int b) {
        const Vec3 pa = M.vertices[a].position - c, pb = M.vertices[b].position - c;
        return std::atan2(pa.dot(w), pa.dot(u)) < std::atan2(pb.dot(w), pb.dot(u));
      });
      M.faces[f].loops = {vs};
    }
  }
  // Table: the face with outward normal −y and the lowest plane.
  int rest = -1;
  for (size_t f = 0; f < M.faces.size(); ++f)
    if (M.faces[f].normal.y() < -0.999999 &&
        (rest < 0 || M.faces[f].offset > M.faces[rest].offset))
      rest = static_cast<int>(f);
  M.rest_face = rest;
  if (rest >= 0) M.table_dual = M.faces[rest].dual;
  return M;
}

inline DualModel boxModel(const Vec3& size) {
  return modelFromMesh(prism({{0, 0}, {size.x(), 0}, {size.x(), size.y()}, {0, size.y()}}, size.z()));
}

// Finds the face with outward normal n whose plane passes through point p (fixture frame
// before centring is not kept: p in model coordinates).
inline int findFace(const DualModel& M, const Vec3& n, const Vec3& p_file) {
  const Vec3 p = p_file - M.frame.origin_in_file;
  for (size_t f = 0; f < M.faces.size(); ++f)
    if (M.faces[f].normal.dot(n) > 0.999999 && std::abs(M.faces[f].normal.dot(p) - M.faces[f].offset) < 1e-9)
      return static_cast<int>(f);
  return -1;
}

}  // namespace dg::testing
