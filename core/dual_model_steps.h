#pragma once
// The steps of buildDualModel (core/dual_model.h), in the order of chapter 3: planar faces
// (coplanar merge), vertex table, boundary loops and model vertices, origin, hull, resting
// facet, model frame, face table, edges, hull in the model frame. Internal to core: each step
// takes what it reads and returns what it makes, so that each can be tested on its own.
//
// Frame: steps 1–6 work in the "centred" frame, the file frame moved by the centre of the
// body's box (so no difference of two far-off coordinates adds rounding); the face table,
// edges and hull come out in the model frame. Lengths in the file's units.
#include <optional>
#include <vector>

#include "core/dual_model.h"
#include "core/half_edges.h"
#include "core/hull.h"
#include "core/mesh.h"
#include "core/tolerances.h"

namespace dg::model_steps {

// ---- 1. Planar faces (§3.1, DESIGN.md "fit to all").
struct PlanarFaces {
  std::vector<int> tri_face;                  // face of each mesh triangle
  std::vector<std::vector<int>> triangles;    // each face's triangles, increasing
  std::vector<PlaneFit> plane;                // least-squares plane through all its vertices
  std::vector<double> area;                   // file units²
  std::vector<int> plane_class;               // equal planes share a class (B and C of Fig. 1)
  // The narrowest margin by which a merge decision cleared its threshold (DualModel::decision_margin);
  // infinite when no decision was taken.
  double decision_margin = 0;
  int size() const { return int(plane.size()); }
};

// Grows regions of edge-adjacent coplanar triangles from seeds in decreasing area, the plane
// refitted as a region grows; face ids follow the smallest triangle index (the file's order).
// Two triangles merge when the neighbour's vertices lie within tol.coplanar_offset × diagonal of
// the region's plane and its normal within tol.coplanar_angle (widened by the normal's
// uncertainty from `position_error`, the input's rounding). `twin` from matchHalfEdges.
PlanarFaces mergeCoplanarTriangles(const TriangleMesh& mesh, const std::vector<int>& twin, const Tolerances& tol,
                                   double diagonal, double position_error);

// Classes of equal planes: normals within `angle` (radians) and offsets within `offset_tol`
// (length), greedy in offset order. Class ids are dense, in order of first appearance by offset.
std::vector<int> planeClasses(const std::vector<PlaneFit>& planes, double angle, double offset_tol);

// ---- 2. Vertex table (§3.1.2).
struct VertexTable {
  std::vector<std::vector<int>> faces;  // per mesh vertex: faces around it, counter-clockwise
                                        // seen from outside, no face twice in a row
  std::vector<int> planes;              // per mesh vertex: distinct plane classes among them
};
VertexTable vertexTable(const TriangleMesh& mesh, const HalfEdges& he, const PlanarFaces& faces);
// The same from the twins alone (each vertex's walk starts at its smallest outgoing half-edge).
VertexTable vertexTable(const TriangleMesh& mesh, const std::vector<int>& twin, const PlanarFaces& faces);

// ---- 3. Boundary loops and model vertices (§3.1.2).
// Per face, its boundary loops as half-edges (those whose twin lies in another face), each in
// the triangles' order (counter-clockwise seen from outside for the outer loop).
using FaceLoops = std::vector<std::vector<std::vector<int>>>;
FaceLoops boundaryLoops(const TriangleMesh& mesh, const std::vector<int>& twin, const PlanarFaces& faces);

struct ModelVertices {
  std::vector<char> keep;  // per mesh vertex: a model vertex
  std::vector<int> id;     // per mesh vertex: its model vertex id, −1 if not kept
  int count = 0;
  int dropped = 0;         // boundary points on only two planes (DualModel::dropped_boundary_points)
};
// Model vertices: three or more distinct planes; a point on two planes touching three faces
// stays (each edge keeps one pair of faces); a loop left with fewer than three keeps all.
ModelVertices modelVertices(const TriangleMesh& mesh, const VertexTable& table, const FaceLoops& loops);

// ---- 4. Origin (§3.2, §7.2).
// Volume centroid of a closed outward mesh (tetrahedra from its first point), and its volume.
Vec3 volumeCentroid(const TriangleMesh& mesh, double* volume);

// True when no triangle's neighbour across an edge rises above the triangle's plane by more
// than `margin` (length): a cheap first test for convexity, before faces exist.
bool noReflexEdge(const TriangleMesh& mesh, const std::vector<int>& twin, double margin);

// Convex (§5.1): every edge between faces convex, every face one loop, the centroid strictly
// inside every face plane by `offset_tol`. The faces are then the hull's facets.
bool facesFormConvexSurface(const TriangleMesh& mesh, const std::vector<int>& twin, const PlanarFaces& faces,
                            const FaceLoops& loops, const Vec3& centroid, double offset_tol);

// The smallest distance of p from the face planes (length).
double minPlaneClearance(const std::vector<PlaneFit>& planes, const Vec3& p);

// The nearest point to the centroid on a fixed set of 26 directions, at radii 2·clearance ×
// 1.5^k below diagonal/4, that keeps every face plane `clearance` away and lies inside the hull
// by `clearance` (§7.2: a plane through the origin has no dual point); nullopt when none does.
std::optional<Vec3> clearOrigin(const std::vector<PlaneFit>& planes, const Vec3& centroid,
                                const std::vector<HullFacet>& hull, double clearance, double diagonal);

// ---- The hull (§5.6).
// The hull of a convex surface from its own faces (Tietze, hullOfConvexSurface): one facet per
// plane class, holding the class's faces.
std::vector<HullFacet> hullOfConvexFaces(const TriangleMesh& mesh, const PlanarFaces& faces);

// Fills each hull facet's faces (the model faces in its plane, decided by the dual predicate
// (7.1.6) / §5.6.2 about `centroid`) and its largest face `face`. For a hull from the faces
// (convex_surface) the facets hold their faces already and only `face` is set.
void assignHullFaces(std::vector<HullFacet>& hull, const TriangleMesh& mesh, const PlanarFaces& faces,
                     const Vec3& centroid, const Tolerances& tol, double diagonal, bool convex_surface);

// ---- 5. Resting facet (§3.2).
// The stable hull facet (the centroid's foot inside it by offset_tol) with the lowest centroid
// height; heights within offset_tol tie and go to the facet whose normal is nearest −y (the
// file's own "down"). Without any stable facet, the lowest.
int stableRestFacet(const std::vector<HullFacet>& hull, const Vec3& centroid, double offset_tol);

// The hull facet holding face f, −1 when f is not on the hull.
int hullFacetOfFace(const std::vector<HullFacet>& hull, int face);

// ---- 6. Model frame (§3.2).
// Rotation file → model (rows x, y, z): +y = −rest_normal (away from the table), x = the file's
// x projected onto the table plane (file z if x is vertical), z = x × y.
Mat3 modelRotation(const Vec3& rest_normal);

// ---- 7. The face table and vertex table in the model frame (§3.1.1, §3.1.2).
// Face f: label, normal R·n, offset from `origin` (centred frame), dual point n/d and sign,
// area, triangles (moved out of `faces`), loops of model vertex ids (outer first: the largest
// signed area about the normal) and the face across each loop edge.
std::vector<Face> modelFaces(const TriangleMesh& mesh, const std::vector<int>& twin, PlanarFaces& faces,
                             const FaceLoops& loops, const ModelVertices& vertices, const Mat3& R,
                             const Vec3& origin);
std::vector<Vertex> modelVertexTable(const std::vector<Vec3>& model_positions, const VertexTable& table,
                                     const ModelVertices& vertices);
// The same, the face lists moved out of `table` (the build's last read of them: no second copy of
// half a million small lists).
std::vector<Vertex> modelVertexTable(const std::vector<Vec3>& model_positions, VertexTable&& table,
                                     const ModelVertices& vertices);

// ---- 8. Edges (§3.1.2): one per pair of consecutive loop vertices, kept from the side of the
// lower face id; convex when the loop direction runs along n_f × n_g.
std::vector<Edge> modelEdges(const std::vector<Face>& faces, const std::vector<Vertex>& vertices);

// ---- 9. Hull in the model frame and the on-hull flags (§5.6.2, (7.1.6)).
// Moves `hull` (centred frame) into model.hull by model.frame's rotation and `origin`, sets each
// face's on_hull flag, the resting facet and face (its normal exactly −e_y), table_dual and
// level_reference.
void placeHull(DualModel& model, std::vector<HullFacet> hull, int rest, const Vec3& origin);

// Roll 0 for a vertical grasp axis (DualModel::level_reference): from the resting facet's
// centroid towards its boundary point of lowest index, horizontal (model frame).
Vec3 levelReference(const HullFacet& rest);

}  // namespace dg::model_steps
