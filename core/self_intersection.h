#pragma once
// Self-intersection of a closed triangle surface: the dual model assumes a simple polyhedron,
// so a surface that passes through itself (a vertex pushed through the opposite face, two
// overlapping boxes in one shell) must be refused, not modelled.
#include <optional>

#include "core/dual_space.h"
#include "core/mesh.h"

namespace dg {

struct SelfIntersection {
  int triangle_a = -1, triangle_b = -1;  // indices into mesh.triangles, triangle_a < triangle_b
  Vec3 point = Vec3::Zero();             // a point of their intersection (approximate, file frame)
};

// Finds a pair of triangles that meet anywhere other than in the vertices and edge they share.
// The decision is exact (orientation predicates with exact fallback on the double coordinates):
// triangles sharing an edge intersect only when folded onto each other (coplanar, on the same
// side); triangles sharing a vertex only when one's opposite edge meets the other; vertices at
// the same position count as shared, so a surface that touches itself at a single vertex (a
// pinched vertex split by prepareMesh) is not an intersection, but touching along a segment or
// at a vertex lying on another triangle is. Among all intersecting pairs the smallest
// (triangle_a, triangle_b) is returned, so the answer does not depend on the thread count.
// The search is complete: pairs sharing a vertex are found around that vertex (the arcs they
// project to on a sphere about it), pairs sharing nothing in a bounding-volume hierarchy of the
// triangles; neither degrades on fans of long triangles from one vertex (a gear's caps).
// O(n log n) for the usual meshes, on every hardware thread. Each node of the hierarchy bounds
// its triangles in an oriented box too (its largest triangle's normal and longest edge), so long
// triangles lying diagonally across their boxes in parallel slabs or side by side in one plane
// (the flanks and caps of a gear or comb of thousands of needle-thin teeth) are told apart,
// and a pair goes to the exact test only when neither triangle lies certainly beyond the
// other's plane. A safeguard remains: after 32 pair tests a triangle (+ 10⁷) that passed every
// filter the search stops and `complete` says false (a pair may have gone unseen); no known
// input reaches it. With a `tolerance` (file units) a
// pair counts only when each triangle reaches through the other's plane by more than it:
// crossings within the input's rounding (a vertex that lies on a face in the file, moved a hair
// across by float32 rounding far from the origin) are contact, not intersection.
std::optional<SelfIntersection> findSelfIntersection(const TriangleMesh& mesh, double tolerance = 0,
                                                     bool* complete = nullptr);

// Throws dg::Error(source, "the surface intersects itself at (x, y, z) ...") when
// findSelfIntersection finds a pair, the message ending with `hint` (roundingHint, core/precision.h).
// A search that stopped early (see above) and found nothing passes; returns whether the search
// was complete (false: the body was only partly checked, which the model summary says).
bool requireNoSelfIntersection(const TriangleMesh& mesh, const std::string& source, double tolerance = 0,
                               const std::string& hint = {});

}  // namespace dg
