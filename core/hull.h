#pragma once
// The convex hull of the object (§5.6): computed with qhull, facets with coplanar triangles
// merged, and the dual-domain characterisation of hull planes (§5.6.2, (7.1.6)): the plane of a
// dual point P' is a hull plane exactly when its position vector intersects no dual vertex,
// i.e. no vertex V has V·P' − 1 > 0.
#include <array>
#include <vector>

#include "core/dual_space.h"
#include "core/normal_grid.h"
#include "core/tolerances.h"

namespace dg {

// A facet of the convex hull with coplanar qhull facets merged. Frame: that of the points given.
struct HullFacet {
  Vec3 normal = Vec3::Zero();   // outward unit normal
  double offset = 0;            // n·x on the facet; > 0 when the origin is inside the hull
  Vec3 dual = Vec3::Zero();     // n/offset (§3.1.1); on the + side when the origin is inside
  std::vector<int> points;      // indices of the input points on the facet (sorted; may hold
                                // points inside the facet's polygon)
  std::vector<Vec3> polygon;    // the facet's convex boundary, counter-clockwise seen from
                                // outside, without collinear or inner points
  std::vector<int> polygon_ids; // the same boundary as indices of the input points
  std::vector<std::array<int, 3>> triangles;  // qhull's triangles of this facet (point indices)
  double area = 0;
  int face = -1;                // the model face in this plane (largest), −1: constructed facet
                                // (Def. 5.6.1)
  std::vector<int> faces;       // every model face in this plane (B and C of Fig. 1 share one)
};

// The coplanar tolerances of Tolerances (core/tolerances.h), which the model build passes in.
struct HullOptions {
  double coplanar_angle = Tolerances{}.coplanar_angle;    // radians: qhull facets closer than this merge
  double coplanar_offset = Tolerances{}.coplanar_offset;  // × the points' bounding diagonal
};

// Convex hull of points (any frame, any units) through qhull. Throws dg::Error when the points
// span no volume. Facets are ordered deterministically: by their sorted point lists compared
// lexicographically (so by smallest point index first).
std::vector<HullFacet> convexHull(const std::vector<Vec3>& points, const HullOptions& options = {});

// A plane n·x = offset, n unit.
struct PlaneFit {
  Vec3 normal = Vec3::Zero();
  double offset = 0;
};

// Least-squares plane through points[ids] (summed in the order given), its normal oriented
// along `outward`; with three points or fewer, `outward`'s direction through their centroid.
// Frame and units: the points'.
PlaneFit fitPlane(const std::vector<Vec3>& points, const std::vector<int>& ids, const Vec3& outward);

// A convex closed surface by planes, flat: plane k holds the triangles
// triangles[first[k] .. first[k + 1]) (point indices) and the model faces
// faces[face_first[k] .. face_first[k + 1]); `outward` is an outward normal per plane. Where
// fitted[k] is set, outward[k] (unit) and offset[k] are already the least-squares plane through
// exactly the plane's points (a plane of one face), n·x = offset.
struct ConvexSurface {
  std::vector<int> first{0};
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> face_first{0};
  std::vector<int> faces;
  std::vector<Vec3> outward;
  std::vector<char> fitted;
  std::vector<double> offset;
  size_t planes() const { return outward.size(); }
};

// The hull of a closed, connected surface without reflex edges is the surface itself (a
// locally convex closed surface bounds a convex body: Tietze's theorem), so its planes are the
// hull's facets. Builds them as convexHull does (least-squares plane through the points,
// boundary polygon, area, dual point, the same order) without running qhull; HullFacet::faces
// come from the surface. The caller vouches for convexity; frame and units: the points'.
std::vector<HullFacet> hullOfConvexSurface(const std::vector<Vec3>& points, const ConvexSurface& surface);

// (7.1.6) / §5.6.2 in the dual domain: true when no point's dual plane is intersected by the
// position vector of `dual` beyond eps (eps dimensionless: distance beyond the plane / plane
// distance). `points` in the frame of `dual`.
bool isHullPlane(const Vec3& dual, const std::vector<Vec3>& points, double eps);

// Support queries on the hull's vertex graph: the point of largest n·p found by a walk along
// hull edges, which is exact on a convex polytope (a local maximum of a linear function over its
// 1-skeleton is the global one). Lets (7.1.6) run on one vertex instead of all of them.
class HullSupport {
public:
  HullSupport(const std::vector<Vec3>& points, const std::vector<HullFacet>& hull);
  // Index (into the points given) of a point maximising direction·p, starting from `start`
  // (any hull point; −1 = the first).
  int support(const Vec3& direction, int start = -1) const;
  // (7.1.6) / §5.6.2 through the support point: no point beyond the plane of `dual` by more than
  // eps (dimensionless, as isHullPlane). `dual` in the points' frame shifted by `origin`.
  bool isHullPlane(const Vec3& dual, const Vec3& origin, double eps, int start = -1) const;

private:
  const std::vector<Vec3>& points_;
  std::vector<int> first_, next_;  // adjacency lists (CSR) over point indices
  int any_ = -1;
};

// True when p lies inside every facet plane by at least margin (length units).
bool insideHull(const std::vector<HullFacet>& hull, const Vec3& p, double margin = 0);

}  // namespace dg
