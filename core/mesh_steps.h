#pragma once
// The steps of prepareMesh (core/mesh.h): weld, drop degenerate triangles, match half-edges
// (refusing what is not a closed oriented 2-manifold), split pinched vertices, find the
// connected bodies, measure and orient them, order them by volume, extract the chosen one.
// Internal to core; each step takes what it reads and returns what it makes. Positions in the
// file's frame and units.
#include <limits>
#include <string>
#include <vector>

#include "core/half_edges.h"
#include "core/mesh.h"

namespace dg::mesh_steps {

// Six times the signed volume of the tetrahedron (0, a, b, c).
inline double tetVolume6(const Vec3& a, const Vec3& b, const Vec3& c) { return a.dot(b.cross(c)); }

// 1. Maps each input point to a welded id: points within `tol` (length) of an earlier welded
// point join it. Ids follow first occurrence in the input, and each welded point sits at the
// position of its first input point (`welded`). A spatial hash with cells of at least twice
// the tolerance (and no finer than 1e-12 × diagonal) finds a point's neighbours in 2×2×2 cells.
std::vector<int> weldVertices(const std::vector<Vec3>& points, double tol, double diagonal,
                              std::vector<Vec3>& welded);

// 2. The triangles through the weld map, without those that repeat a welded vertex or whose
// |cross product| (twice the area) is below min_cross; `*degenerate` counts the dropped ones.
TriangleList weldedTriangles(const TriangleList& triangles, const std::vector<int>& weld_map,
                             const std::vector<Vec3>& welded, double min_cross, int* degenerate);

// 3. The refusal for a surface with edge defects: how many non-manifold, open and inconsistently
// oriented edges, and the midpoint of one (the first non-manifold, else open, else inconsistent).
std::string manifoldDefects(const EdgeDefects& defects, const TriangleList& triangles,
                            const std::vector<Vec3>& positions);

// 4. Pinched vertices: the half-edges leaving a vertex form cycles under h → twin(prev(h)); each
// cycle is one fan, and every fan after the first gets a new vertex (appended to `positions`,
// at the same place). Returns how many vertices were split. `he` from matchHalfEdges on a
// surface without defects.
int splitPinchedVertices(TriangleList& triangles, std::vector<Vec3>& positions, const HalfEdges& he);

// 5. Connected bodies: triangles connected across edges, numbered in order of their first
// triangle.
struct Bodies {
  std::vector<int> of;  // body of each triangle
  int count = 0;
};
Bodies connectedBodies(const TriangleList& triangles, const std::vector<int>& twin);

// 6. Each body's signed volume (×6, from the centre of all points' box), triangle and vertex
// counts and box; a negative volume means the body faces inward.
struct BodyMeasure {
  double v6 = 0;
  int triangles = 0, vertices = 0;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());
  BodyInfo info() const;  // volume |v6|/6
};
std::vector<BodyMeasure> measureBodies(const TriangleList& triangles, const std::vector<Vec3>& positions,
                                       const Bodies& bodies);

// 7. Body indices, largest volume first; equal volumes keep the file's order.
std::vector<int> bodiesByVolume(const std::vector<BodyMeasure>& bodies);

// 8. Appends body `body`'s triangles to `out` (flipped when `flip`), its vertices renumbered by
// first occurrence.
void extractBody(const TriangleList& triangles, const std::vector<Vec3>& positions, const Bodies& bodies,
                 int body, bool flip, TriangleMesh& out);

// 8'. The twins (core/half_edges.h) of the body that extractBody makes, from those of the whole
// surface: its triangles keep their order, and a flipped triangle (a, c, b) has its half-edges
// 0, 1, 2 where (a, b, c) had 2, 1, 0. Equal to matchHalfEdges on the extracted body, without
// matching again.
std::vector<int> bodyTwins(const std::vector<int>& twin, const Bodies& bodies, int body, bool flip);

// Steps 1–8 of prepareMesh: the chosen body, welded, closed and outward, not yet searched for
// self-intersection (core/self_intersection.h); `contact` (file units) and `hint` are what
// prepareMesh passes to requireNoSelfIntersection for it. loadDualModel runs that search beside
// the model build, which reads the same body.
struct UncheckedBody {
  LoadedMesh loaded;  // self_intersection_checked not yet known (true)
  double contact = 0;
  std::string hint;
  std::vector<int> twin;  // with keep_twins: loaded.mesh's twins (bodyTwins), for the model build
};
UncheckedBody prepareBody(const TriangleMesh& raw, const std::string& source, const LoadOptions& options,
                          bool keep_twins = false);

}  // namespace dg::mesh_steps
