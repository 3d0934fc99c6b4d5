#pragma once
// Exact interference between a closed triangle mesh (a solid, model frame) and oriented boxes
// (gripper parts), criterion 3 of §4.2 made exact (DESIGN.md, Validity): a box's open interior
// meets the solid's open interior exactly when
//   - an object vertex lies inside the box (the dual inside test (6.9.1)), or
//   - an object edge crosses a box face, or a box edge pierces an object face (§6.2, both ways),
//   - or, with no surface contact at all, the box lies inside the solid (ray parity, §6.3).
// An object wholly inside a box is caught by the vertex test. Pruning: an AABB tree over the
// triangles built once (flat arrays); queries allocate nothing and are const (thread-safe).
#include <array>
#include <cstdint>
#include <vector>

#include "core/gripper.h"
#include "core/mesh.h"

namespace dg {

enum class HitKind {
  none,
  vertex_inside,       // an object vertex strictly inside the box (6.9.1)
  edge_crosses_face,   // an object edge crosses a box face (§6.2)
  box_edge_pierces,    // a box edge pierces an object triangle (§6.2, the other way)
  box_inside_object,   // no surface contact; the box is inside the solid
};
const char* hitKindName(HitKind k);

struct InterferenceHit {
  HitKind kind = HitKind::none;
  int triangle = -1;                   // mesh triangle involved (−1 for box_inside_object)
  int mesh_vertex = -1;                // vertex_inside: the mesh vertex
  std::array<int, 2> mesh_edge{-1, -1};  // edge_crosses_face: the mesh edge's vertices
  int box_face = -1;                   // edge_crosses_face: 0..5 = −x, +x, −y, +y, −z, +z
  int box_edge = -1;                   // box_edge_pierces: 0..11 (see boxEdgeCorners)
  Vec3 point = Vec3::Zero();           // a witness point, model frame
};

// Corner k of a box: bit 0 → x hi, bit 1 → y hi, bit 2 → z hi. Box edge e joins these corners.
std::array<int, 2> boxEdgeCorners(int edge);

// A box placed in the model frame as the queries read it: its six dual planes (boxPlanes, in
// the order −x, +x, −y, +y, −z, +z), centre, half extents and axes. Made once a part by
// InterferenceChecker::place, so that a caller's fast path (vertexBehind on one of the planes)
// and the search share one computation of the planes.
struct PlacedBox {
  GripperBox local;                     // the box in its own (gripper) frame
  Mat3 R = Mat3::Identity();            // gripper → model rotation
  Vec3 c = Vec3::Zero();                // the gripper frame's origin, model frame
  std::array<GripperPlane, 6> planes;   // boxPlanes(local, R, c, the checker's diagonal)
  Vec3 center, half, ext;               // centre (model frame), half extents, AABB half extents
  Mat3 absR;                            // |R|, entrywise
  Vec3 lo, hi;                          // the model-frame AABB widened far beyond rounding
};

class InterferenceChecker {
public:
  // `mesh`: closed, outward-oriented triangles in the frame the boxes are given in (the model
  // frame). `diagonal`: its bounding-box diagonal (scale for the degenerate-plane guard).
  // `hull_duals`: optional dual points of the convex hull's facets (+ side, origin inside):
  // a point with q·h' − 1 > 0 for some facet is outside the hull, hence outside the solid.
  InterferenceChecker(const TriangleMesh& mesh, double diagonal,
                      std::vector<Vec3> hull_duals = {});

  // The box `local` (gripper frame) placed by rotation R and origin c (gripper → model frame).
  PlacedBox place(const GripperBox& local, const Mat3& R, const Vec3& c) const;

  // Does the open box `local` (gripper frame) placed by rotation R and origin c (gripper →
  // model frame) meet the solid's interior? Fills `hit` with the first witness found.
  bool intersects(const GripperBox& local, const Mat3& R, const Vec3& c,
                  InterferenceHit* hit = nullptr) const;
  bool intersects(const PlacedBox& box, InterferenceHit* hit = nullptr) const;
  // The same without the containment step: does the box's interior meet the surface?
  bool surfaceIntersects(const GripperBox& local, const Mat3& R, const Vec3& c,
                         InterferenceHit* hit = nullptr) const;
  bool surfaceIntersects(const PlacedBox& box, InterferenceHit* hit = nullptr) const;
  // Is p strictly inside the solid? Ray parity with a fixed skew direction, re-cast in
  // another direction when a ray grazes an edge or vertex. p must not lie on the surface.
  bool contains(const Vec3& p) const;
  // A mesh vertex strictly behind `plane` (planeSide < 0, the dual vertex test of §5.5.1), or
  // −1 when the whole mesh lies on or beyond it.
  int vertexBehind(const GripperPlane& plane) const;

  int triangleCount() const { return static_cast<int>(tri_ids_.size()); }
  int nodeCount() const { return static_cast<int>(nodes_.size()); }

private:
  // 32 bytes, two to a cache line: the bounds in float, rounded outward (a node's float box
  // contains its triangles' double box), so every test on them stays conservative.
  struct Node {
    float center[3], half[3];
    int32_t first;  // leaf: first triangle slot; inner: left child (right = left + 1)
    int32_t count;  // > 0 for a leaf
  };
  int build(int begin, int end, std::vector<Vec3>& centroids);
  bool rayParity(const Vec3& p, const Vec3& dir, bool* degenerate) const;

  std::vector<Node> nodes_;
  std::vector<double> tri_pos_;        // 9 doubles per triangle slot, in tree order
  std::vector<int32_t> tri_vid_;       // 3 vertex ids per slot
  std::vector<int32_t> tri_ids_;       // original triangle id per slot
  std::vector<Vec3> hull_duals_;
  Vec3 lo_ = Vec3::Zero(), hi_ = Vec3::Zero();  // the mesh's exact AABB (containment's reject)
  double diagonal_ = 1;
};

}  // namespace dg
