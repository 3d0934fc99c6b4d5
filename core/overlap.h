#pragma once
// Criterion 2 (§4.2, §5.3, §7.1.3): the overlap polygon OP_ij of a parallel face pair — face j
// projected perpendicularly onto face i's plane ((5.3.1)–(5.3.5)) and intersected with face i —
// and the grasp points OPP_ij of §7.2. OP_ij can be non-convex, have holes or several pieces;
// the boolean is Boost.Geometry's. Everything in the model frame, file units.
#include <vector>

#include "core/dual_model.h"
#include "core/face_inclusion.h"

namespace dg {

// A polygon with holes in a plane: loops[0] the outer loop (counter-clockwise about the plane's
// normal), the rest holes (clockwise), in the plane's 2-D frame.
struct PlanePolygon {
  std::vector<std::vector<Vec2>> loops;
};

struct OverlapPolygon {
  int fi = -1, fj = -1;
  // Face i's plane: p = origin + x·u + y·v, with u × v = n_i (face i's outward normal).
  Vec3 origin = Vec3::Zero(), u = Vec3::UnitX(), v = Vec3::UnitY(), normal = Vec3::UnitZ();
  double grid = 0;  // the faces' plane coordinates are snapped to this grid (file units), 0: none
  std::vector<PlanePolygon> pieces;  // empty when the faces do not overlap
  double area = 0;                   // file units²

  Vec3 to3d(const Vec2& p) const { return origin + p.x() * u + p.y() * v; }
  Vec2 to2d(const Vec3& p) const { return Vec2((p - origin).dot(u), (p - origin).dot(v)); }
  // Every loop of every piece as model-frame points on face i's plane.
  std::vector<std::vector<Vec3>> loops3d() const;
  // All loop vertices of all pieces (2-D).
  std::vector<Vec2> vertices() const;
  // Inside (margin > 0: at least that far from the boundary; 0: the closed polygon).
  bool contains(const Vec2& p, double margin = 0) const;
  // The point of the closed polygon nearest p (p itself when inside).
  Vec2 nearestPoint(const Vec2& p) const;
};

// OP_ij for faces fi, fj of `model` (assumed parallel, criterion 1). Pieces whose area is below
// (on_plane × diagonal)² are dropped as numerical slivers.
OverlapPolygon overlapPolygon(const DualModel& model, int fi, int fj);

// (7.1.11) as the thesis builds it in the dual domain: the crossings of the two faces' 2-D dual
// edges (each crossing the dual of the line through two dual edge points, kept when it lies on
// both dual edges, §6.7), plus the vertices of each face that lie on the other (§6.8, through
// `inclusion`), all in face i's plane (model frame). Duplicates within the boundary tolerance
// are merged. Used to check the Boost.Geometry polygon.
std::vector<Vec3> overlapVertexSet(const DualModel& model, const FaceInclusion& inclusion, int fi, int fj);

struct GraspPointOptions {
  int max_points = 16;  // cap on OPP_ij
};

// OPP_ij (§7.2) on face i's plane (model frame), in this order: the pseudo-centre of each piece
// ((7.2.3)–(7.2.4): the mean of its vertices) when it lies on OP_ij, the point of OP_ij nearest
// the projection of the centroid, then pseudo-centres of vertex triples that lie on OP_ij
// (consecutive triples and triples spread around the outer loop). De-duplicated within
// on_plane × diagonal, at most max_points.
std::vector<Vec3> graspPoints(const DualModel& model, const OverlapPolygon& op,
                              const GraspPointOptions& options = {});

}  // namespace dg
