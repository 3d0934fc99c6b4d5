#pragma once
// The convex hull of the object (§5.6): computed with qhull, facets with coplanar triangles
// merged, and the dual-domain characterisation of hull planes (§5.6.2, (7.1.6)): the plane of a
// dual point P' is a hull plane exactly when its position vector intersects no dual vertex,
// i.e. no vertex V has V·P' − 1 > 0.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/dual_space.h"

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

struct HullOptions {
  double coplanar_angle = 4.47e-3;  // radians: qhull facets closer than this merge
  double coplanar_offset = 1e-6;    // × the points' bounding diagonal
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

// Unit normals bucketed on a grid of cells two angles wide (at least 2^-17), with exact cell
// keys: the normals within `angle` of a query lie in at most two cells per axis, and near()
// visits those cells.
// Cell c holds the indices members[start[c] .. end[c]) in increasing order; callers may
// shrink a cell by compacting its members and lowering end[c].
struct NormalGrid {
  using Key = uint64_t;  // the three cell indices, 21 bits each (cells are at least 2^-17 wide)
  NormalGrid(const std::vector<Vec3>& normals, double angle);  // angle in radians
  // Calls visit(c) for each non-empty cell that can hold a normal within the angle of n.
  template <class F>
  void near(const Vec3& n, F&& visit) const {
    int64_t lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      lo[k] = index(n[k] - reach);
      hi[k] = index(n[k] + reach);
    }
    for (int64_t x = lo[0]; x <= hi[0]; ++x)
      for (int64_t y = lo[1]; y <= hi[1]; ++y)
        for (int64_t z = lo[2]; z <= hi[2]; ++z)
          if (const int c = find(pack(x, y, z)); c >= 0) visit(c);
  }
  std::vector<int> start, end, members;

private:
  static constexpr int64_t kBias = int64_t(1) << 20;
  static Key pack(int64_t x, int64_t y, int64_t z) {
    return uint64_t(x + kBias) << 42 | uint64_t(y + kBias) << 21 | uint64_t(z + kBias);
  }
  static uint64_t hash(Key k) {
    k *= 0x9E3779B97F4A7C15ull;
    return k ^ (k >> 31);
  }
  // Cell index of one coordinate; unit normals (and the reach around them) stay far inside the
  // 21 bits, anything else is clamped to the outermost cells.
  int64_t index(double v) const {
    return int64_t(std::floor(std::clamp(v, -2.0, 2.0) / cell));
  }
  Key cellOf(const Vec3& n) const { return pack(index(n.x()), index(n.y()), index(n.z())); }
  int find(Key k) const {
    for (size_t s = hash(k) & mask; slots[s] >= 0; s = (s + 1) & mask)
      if (keys[size_t(slots[s])] == k) return slots[s];
    return -1;
  }
  double cell = 1, reach = 0;
  std::vector<Key> keys;    // one per cell, sorted
  std::vector<int> slots;   // open addressing: cell key → cell, −1 empty
  size_t mask = 0;
};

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
