#pragma once
// Point-on-face predicates in the dual domain: the convex test of Thm 5.3.1, a per-face local
// variant for convex faces of non-convex objects, and the general test of §6.4–6.8 (rotate the
// face's dual point onto the w axis, project the dual edges to the u–v plane, count crossings of
// the point's half-line with the Jordan corollary). The 2-D dual picture of every face is kept as
// data so the viewer can draw it, and a query can leave a trace of what it looked at.
//
// Frames and units: every 3-D point and dual point is in the model frame (DualModel), lengths in
// the file's units. The "rotated frame" of a face is [ROT]·x with [ROT] of (6.4.3); the face plane
// is z' = height there. The face's "dual frame" is the rotated (x', y') minus the face's chosen
// 2-D dualization origin; every 2-D point and 2-D dual point of a face is in its dual frame, and
// a 2-D line {p : e·p = 1} there has the dual point e (Def 2.3.1, two-dimensional case).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/dual_model.h"
#include "core/dual_space.h"

namespace dg {

// Where a point lies relative to one face. Boundary means within the boundary tolerance of an
// edge (or vertex) of the face, in its plane: it counts as on the face.
enum class Inclusion : std::uint8_t { OffPlane, Outside, Boundary, Inside };

inline bool isOnFace(Inclusion v) { return v == Inclusion::Inside || v == Inclusion::Boundary; }
const char* inclusionName(Inclusion v);  // "off-plane", "outside", "boundary", "inside"

struct InclusionOptions {
  // Both tolerances are lengths relative to `scale` (DESIGN.md: relative to the diagonal).
  double on_plane = Tolerances{}.on_plane;     // |distance to the face plane| ≤ this: on the plane
  double on_boundary = Tolerances{}.on_plane;  // distance to an edge ≤ this: on the boundary
  double scale = 0;  // length the tolerances multiply; 0 = the model's diagonal (or its vertices')
  // Keep the thesis's 2-D origin (the foot of the perpendicular from the origin, §6.5) when its
  // distance to every edge line is at least this × the face size; otherwise take the best of the
  // candidates listed at FacePicture::origin. Never below kMinOriginClearance.
  double foot_clearance = 0.05;
};

// A 2-D origin closer than this (× face size) to an edge line is never used: that line's dual
// point would be at or near infinity (§7.2).
inline constexpr double kMinOriginClearance = 1e-6;

// ---- the single steps of §5.3.1 and §6.4–6.7, as functions ----

// Perpendicular projection of v onto the plane of dual point P' ((5.3.1)–(5.3.5)):
// V_p = V + s·P' with s = (1 − P'·V)/|P'|². Same frame and units as v.
Vec3 projectOntoPlane(const Vec3& v, const Vec3& dual);

// Face rotation (6.4.1)–(6.4.3): α = atan2(a_v, a_u) (0 when a_u = a_v = 0), β = atan2(√(a_u²+a_v²),
// a_w) ∈ [0, π], [ROT] = Rot[v,−β]·Rot[w,−α], so [ROT]·A' = (0, 0, |A'|). A proper rotation; real
// points rotate by the same matrix (dot products, hence the predicate, are unchanged).
Mat3 faceRotation(const Vec3& dual, double* alpha = nullptr, double* beta = nullptr);

// Point rotation (§6.6): the dual plane r·u = 1 of the real point R becomes ([ROT]·r)·u' = 1, i.e.
// the point itself is rotated. (6.6.6) as printed rotates (1/r_x, 1/r_y, 1/r_z), which is undefined
// when a coordinate is 0 and equals this only when [ROT] permutes axes; this is the rotation meant.
inline Vec3 rotatePointDual(const Mat3& rotation, const Vec3& r) { return rotation * r; }

// Literal face projection (6.5.1)–(6.5.7): the dual edge from the face's dual point A' to the edge
// plane's dual point B', rotated by `rotation` (= faceRotation(A')), meets the u–v plane at C: the
// dual of the plane through the edge perpendicular to the face, i.e. the 2-D edge line c·p = 1 in
// the rotated (x', y') with the foot of the perpendicular as origin. nullopt when the dual edge is
// (nearly) parallel to the u–v plane (|l_w| ≤ 1e-12·|L|): the edge line passes through the foot.
// Ill-conditioned when B' ≈ A' (nearly coplanar neighbour); the predicate uses edgeLineDual instead.
std::optional<Vec2> projectEdgeDual(const Vec3& face_dual, const Vec3& edge_plane_dual,
                                    const Mat3& rotation);

// Dual point of the 2-D line through a and b (e with e·a = e·b = 1), computed from the points so
// it stays accurate whatever the neighbour's plane; nullopt when the line passes within
// 1e-14·|b − a| of the origin, or a = b.
std::optional<Vec2> edgeLineDual(const Vec2& a, const Vec2& b);

// Moves the 2-D dualization origin: the line c·p = 1 becomes c'·(p − o) = 1 with
// c' = c / (1 − c·o); nullopt when the line passes (nearly) through o.
std::optional<Vec2> shiftLineDual(const Vec2& c, const Vec2& o);

// Dual edge boundaries (§6.7): is the 2-D point p (dual line P': p·u = 1) on the edge whose line
// has dual b, bounded by the lines with duals a and c? P' must pass through B' within `tol`
// (distance of p from line B) and lie in the angle at B' that does not hold the line OB': in case
// (6.7.2) exactly one of A', C' is intersected by the position vector test (ch. 2). In case
// (6.7.4) the thesis asks for neither; that is right only when segment A'C' crosses OB' on the
// origin's side of B'. When it crosses beyond B' (the origin lies beyond both bounding lines, seen
// from the edge) both must be intersected; this function does that. Side conditions are relaxed
// by `tol` (a length).
bool onDualEdge(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& p, double tol);

// ---- the convex tests ----

// Thm 5.3.1: q is on face k of a convex object containing the origin iff Q' passes through P'_k
// (|signed distance to plane k| ≤ tol) and no other face's position vector intersects Q'
// (Q·P'_i − 1 ≤ tol·|P'_i| for i ≠ k). Boundary when some i ≠ k is within tol. `duals` are the
// dual points of all faces (model frame); tol is a length.
Inclusion locateOnConvexObjectFace(std::span<const Vec3> duals, int k, const Vec3& q, double tol);
// The same over a model's faces, tolerances from options (on_plane for plane k, on_boundary for
// the rest). Correct only when the model is convex; throws dg::Error for a bad face id.
Inclusion locateOnConvexObjectFace(const DualModel& model, int k, const Vec3& q,
                                   const InclusionOptions& options = {});

// Local test for a face that is a convex polygon (one loop, no reflex corner) of any object:
// q on the plane and, for each edge, on the face's side of the neighbour's plane G. For edge e
// with κ_e = +1 when the solid's edge is convex, −1 when concave (reflex), the test is
//   κ_e · sgn[G'] · (Q·G' − 1) ≤ tol·|G'|,
// i.e. for a convex edge the position vector of a + neighbour must not intersect Q' (a − one
// must), and for a concave edge the reverse: there the face lies beyond the neighbour's plane.
// The band is tol measured from G's plane: tol/sin(dihedral) wide in the face plane. Throws
// dg::Error when the face is not a convex polygon or the neighbour table is missing.
Inclusion locateOnConvexFaceLocal(const DualModel& model, int face, const Vec3& q,
                                  const InclusionOptions& options = {});

// ---- the general test (§6.4–6.8) ----

// The 2-D dual picture of one face (for drawing and for tests).
struct FacePicture {
  int face = -1;
  Vec3 dual = Vec3::Zero();     // A', model frame
  int sign = 1;                 // sgn[A']; with sign −1 the loops run clockwise in the picture
  double alpha = 0, beta = 0;   // (6.4.1), (6.4.2), radians
  Mat3 rotation = Mat3::Identity();  // [ROT] of (6.4.3): rotation·A' = (0, 0, |A'|)
  double height = 0;            // the face plane is z' = height = 1/|A'| in the rotated frame
  // The 2-D dualization origin in the rotated (x', y'); (0, 0) is the thesis's choice, the foot of
  // the perpendicular from the origin. Candidates when the foot is too close to an edge line: the
  // outer loop's vertex mean, the face's area centroid, its bounding-box centre and a 5×5 grid in
  // the bounding box; the one farthest from every edge line wins.
  Vec2 origin = Vec2::Zero();
  bool origin_is_foot = true;
  double clearance = 0;         // min distance from origin to an edge line ÷ size
  double size = 0;              // diagonal of the face's 2-D bounding box, length units
  // Dual frame (rotated (x', y') − origin), per loop l as in Face::loops:
  std::vector<std::vector<Vec2>> vertices;    // vertices[l][k]: vertex loops[l][k]
  std::vector<std::vector<Vec2>> edge_duals;  // dual point of the line of edge loops[l][k] → [k+1]
                                              // ((0, 0) for a zero-length edge)
  std::vector<std::vector<int>> neighbors;    // copied from the face (may be empty)
};

// One query's record (§6.8) for the viewer.
struct InclusionTrace {
  struct Candidate {
    int loop = 0, edge = 0;     // edge loops[loop][edge] → [edge+1]
    bool printed_set = false;   // also in PI as (6.8.1) is printed (see below)
    bool crossed = false;       // counted: its endpoints lie on opposite sides of x = p_x
    Vec2 crossing = Vec2::Zero();  // where the half-line meets it (dual frame), when crossed
  };
  int face = -1;
  Vec3 point = Vec3::Zero();       // the query, model frame
  double plane_distance = 0;       // signed, beyond the plane away from the origin > 0
  Vec2 point2 = Vec2::Zero();      // its projection, dual frame; P' is p_x u + p_y v = 1
  int direction = 1;               // the half-line runs along +y (1) or −y (−1) from P
  // PI: edges whose lines the half-line meets, {e : (1 − p·e)·e_y·direction > 0} (plus any edge
  // counted as crossed that rounding left out). (6.8.1) as printed keeps only the lobe
  // p·e − 1 ≤ 0 of this double wedge and so misses edges whose line separates P from the 2-D
  // origin; printed_set says which lobe a candidate is in. For Boundary the lists stop at the
  // boundary edge.
  std::vector<Candidate> candidates;
  int count = 0;                   // crossings counted (Jordan corollary 6.3.2); odd: Inside
  int boundary_loop = -1, boundary_edge = -1;  // the edge P is on, for Boundary
  Inclusion verdict = Inclusion::OffPlane;
};

// Every face's 2-D picture, built once; locate() then costs O(edges of the face) and allocates
// nothing. Holds no reference to the model.
class FaceInclusion {
public:
  // Builds every face. Throws dg::Error (naming the model's source) for a face with no dual
  // point, a loop with fewer than 3 vertices, or a vertex id out of range.
  explicit FaceInclusion(const DualModel& model, const InclusionOptions& options = {});
  // Builds only `face` (the one-off path); locate() on any other face throws dg::Error.
  FaceInclusion(const DualModel& model, int face, const InclusionOptions& options);

  double planeTolerance() const { return plane_tol_; }        // length units
  double boundaryTolerance() const { return boundary_tol_; }  // length units

  // Where q (model frame) lies relative to face f (§6.4–6.8). No allocation.
  Inclusion locate(int f, const Vec3& q) const;
  // The same, recording the steps (allocates for the trace only).
  Inclusion locate(int f, const Vec3& q, InclusionTrace& trace) const;
  // The 2-D part alone, for a point p already in f's dual frame (e.g. picked in the 2-D view).
  Inclusion locate2D(int f, const Vec2& p) const;
  bool onFace(int f, const Vec3& q) const { return isOnFace(locate(f, q)); }

  // f's dual frame → the point on f's plane (model frame).
  Vec3 fromFace2D(int f, const Vec2& p) const;
  // Signed distance of q from f's plane, positive away from the origin, length units.
  double planeDistance(int f, const Vec3& q) const;

  FacePicture picture(int f) const;  // allocates

private:
  struct FaceData {
    bool built = false;
    Vec3 row_x = Vec3::Zero(), row_y = Vec3::Zero(), axis = Vec3::Zero();  // rows of [ROT]
    double height = 0;
    Vec2 origin = Vec2::Zero();
    Vec2 lo = Vec2::Zero(), hi = Vec2::Zero();  // dual-frame bounding box
    int loop_begin = 0, loop_end = 0;           // into loops_
    // picture-only data
    Vec3 dual = Vec3::Zero();
    int sign = 1;
    double alpha = 0, beta = 0, clearance = 0, size = 0;
    bool origin_is_foot = true;
    std::vector<std::vector<int>> neighbors;
  };
  struct EdgeData {
    Vec2 n;      // unit normal of the edge line (zero for a zero-length edge)
    double c;    // n·V_k: the line is n·p = c, its dual point n/c
    Vec2 t;      // unit direction V_k → V_k+1
    double len;  // |V_k+1 − V_k|
  };
  // Loop l's vertices are vertices_[begin .. begin+n] (the first repeated at the end) and its
  // edges edges_[edge_begin .. edge_begin+n−1].
  struct LoopData {
    int begin = 0, edge_begin = 0, n = 0;
  };

  void build(const DualModel& model, int f);
  const FaceData& face(int f) const;
  template <bool kTrace>
  Inclusion locate2DImpl(const FaceData& F, const Vec2& p, InclusionTrace* trace) const;

  std::vector<FaceData> faces_;
  std::vector<LoopData> loops_;
  std::vector<Vec2> vertices_;
  std::vector<EdgeData> edges_;
  std::string source_;
  double plane_tol_ = 0, boundary_tol_ = 0, foot_clearance_ = 0.05;
};

// One-off call: builds face f's picture and locates q on it (trace optional).
Inclusion locateOnFace(const DualModel& model, int f, const Vec3& q,
                       const InclusionOptions& options = {}, InclusionTrace* trace = nullptr);

}  // namespace dg
