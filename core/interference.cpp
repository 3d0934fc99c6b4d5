#include "core/interference.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Geometry>

#include "core/error.h"

namespace dg {

const char* hitKindName(HitKind k) {
  switch (k) {
    case HitKind::vertex_inside: return "vertex_inside";
    case HitKind::edge_crosses_face: return "edge_crosses_face";
    case HitKind::box_edge_pierces: return "box_edge_pierces";
    case HitKind::box_inside_object: return "box_inside_object";
    default: return "none";
  }
}

std::array<int, 2> boxEdgeCorners(int edge) {
  const int a = edge / 4, m = edge % 4;
  const int b = (a + 1) % 3, c = (a + 2) % 3;
  const int c1 = ((m & 1) << b) | (((m >> 1) & 1) << c);
  return {c1, c1 | (1 << a)};
}

namespace {

constexpr int kLeafSize = 4;
constexpr int kStackSize = 96;  // median splits keep the depth near log2(n/4) + 1

// Far above the rounding of the plane sides and of the bound tests (~1e-16 of the coordinates),
// far below any feature: the pruning tests below give way by this much, so they never reject
// what triangleHitsBox's arithmetic would accept.
double pruneMargin(const PlacedBox& q, double diagonal) {
  return 1e-9 * (q.center.cwiseAbs().maxCoeff() + q.ext.maxCoeff() + diagonal);
}

// Node box (float centre and half extents, rounded outward) against the oriented box: the
// separating axes of the node's AABB (3) and of the box (3). Conservative (never rejects an
// overlap).
inline bool nodeOverlaps(const float* center, const float* half, const PlacedBox& q,
                         double margin) {
  const Vec3 d(double(center[0]) - q.center[0], double(center[1]) - q.center[1],
               double(center[2]) - q.center[2]);
  const Vec3 e(half[0], half[1], half[2]);
  for (int k = 0; k < 3; ++k)
    if (std::abs(d[k]) > e[k] + q.ext[k] + margin) return false;
  for (int j = 0; j < 3; ++j)
    if (std::abs(q.R.col(j).dot(d)) > q.half[j] + q.absR.col(j).dot(e) + margin) return false;
  return true;
}

// Float bounds of the double interval [lo, hi], rounded outward: center ± half contains it.
// Coordinates beyond float's range get an unbounded box (every test then passes it).
void floatBounds(double lo, double hi, float* center, float* half) {
  const float c = static_cast<float>(0.5 * lo + 0.5 * hi);
  const double h = std::max(hi - double(c), double(c) - lo);
  // One float step up covers the float rounding of h and the double rounding of the differences.
  const float hf = std::nextafter(static_cast<float>(h), INFINITY);
  if (std::isfinite(c) && std::isfinite(hf)) {
    *center = c;
    *half = hf;
  } else {
    *center = 0;
    *half = INFINITY;
  }
}

// The closed triangle p (9 coordinates) wholly beyond one side of the box's widened model-frame
// AABB: a cheap reject before the six dual plane sides are evaluated.
inline bool triangleOutsideAabb(const double* p, const PlacedBox& q) {
  for (int k = 0; k < 3; ++k) {
    const double lo = q.lo[k], hi = q.hi[k];
    if ((p[k] < lo && p[3 + k] < lo && p[6 + k] < lo) || (p[k] > hi && p[3 + k] > hi && p[6 + k] > hi)) return true;
  }
  return false;
}

// Triangle (closed) against the open box: vertex inside, edge crossing a face, box edge
// piercing the triangle. s[v][k] are the signed sides of the triangle's vertices for the box's
// six planes, evaluated with the dual predicate (planeSide); < 0 is inside.
// The box's corners in the model frame, computed when a triangle first needs them (most
// queries settle every triangle by the plane sides alone).
class BoxCorners {
public:
  explicit BoxCorners(const PlacedBox& q) : q_(q) {}
  const std::array<Vec3, 8>& get() {
    if (!ready_) {
      const GripperBox& b = q_.local;
      for (int k = 0; k < 8; ++k) {
        const Vec3 l((k & 1) ? b.hi.x() : b.lo.x(), (k & 2) ? b.hi.y() : b.lo.y(),
                     (k & 4) ? b.hi.z() : b.lo.z());
        corners_[k] = q_.R * l + q_.c;
      }
      ready_ = true;
    }
    return corners_;
  }

private:
  const PlacedBox& q_;
  std::array<Vec3, 8> corners_;
  bool ready_ = false;
};

inline bool triangleHitsBox(const Vec3* V, const int32_t* vid, const PlacedBox& q,
                            BoxCorners& box_corners, InterferenceHit* hit) {
  double s[3][6];
  for (int k = 0; k < 6; ++k) {
    bool all_out = true;
    for (int v = 0; v < 3; ++v) {
      s[v][k] = planeSide(q.planes[k], V[v]);
      all_out = all_out && s[v][k] >= 0;
    }
    if (all_out) return false;  // the closed triangle lies beyond one face plane
  }
  // (6.9.1): inside the convex box = on the inner side of every one of its planes.
  for (int v = 0; v < 3; ++v) {
    bool inside = true;
    for (int k = 0; k < 6 && inside; ++k) inside = s[v][k] < 0;
    if (inside) {
      if (hit) {
        hit->kind = HitKind::vertex_inside;
        hit->mesh_vertex = vid[v];
        hit->point = V[v];
      }
      return true;
    }
  }
  // §6.2: an edge whose endpoints lie strictly on both sides of a face plane, crossing it at
  // a point inside that face (strictly inside every other plane).
  for (int e = 0; e < 3; ++e) {
    const int a = e, b = (e + 1) % 3;
    for (int k = 0; k < 6; ++k) {
      const double sa = s[a][k], sb = s[b][k];
      if (!((sa > 0 && sb < 0) || (sa < 0 && sb > 0))) continue;
      const double t = sa / (sa - sb);
      bool inside = true;
      for (int m = 0; m < 6 && inside; ++m)
        if (m != k) inside = s[a][m] + t * (s[b][m] - s[a][m]) < 0;
      if (inside) {
        if (hit) {
          hit->kind = HitKind::edge_crosses_face;
          hit->mesh_edge = {vid[a], vid[b]};
          hit->box_face = k;
          hit->point = V[a] + t * (V[b] - V[a]);
        }
        return true;
      }
    }
  }
  // §6.2 the other way: a box edge with its corners strictly on both sides of the triangle's
  // plane, meeting the plane inside the closed triangle.
  const Vec3 e1 = V[1] - V[0], e2 = V[2] - V[0];
  const Vec3 n = e1.cross(e2);
  const std::array<Vec3, 8>& corners = box_corners.get();
  double side[8];
  bool pos = false, neg = false;
  for (int k = 0; k < 8; ++k) {
    side[k] = n.dot(corners[k] - V[0]);
    pos = pos || side[k] > 0;
    neg = neg || side[k] < 0;
  }
  if (!(pos && neg)) return false;
  for (int be = 0; be < 12; ++be) {
    const auto [c1, c2] = boxEdgeCorners(be);
    const double a = side[c1], b = side[c2];
    if (!((a > 0 && b < 0) || (a < 0 && b > 0))) continue;
    const double t = a / (a - b);
    const Vec3 p = corners[c1] + t * (corners[c2] - corners[c1]);
    if (n.dot((V[1] - V[0]).cross(p - V[0])) >= 0 && n.dot((V[2] - V[1]).cross(p - V[1])) >= 0 &&
        n.dot((V[0] - V[2]).cross(p - V[2])) >= 0) {
      if (hit) {
        hit->kind = HitKind::box_edge_pierces;
        hit->box_edge = be;
        hit->point = p;
      }
      return true;
    }
  }
  return false;
}

// Fixed skew ray directions for the parity test (no component near zero or near another).
const Vec3 kRayDirs[] = {Vec3(0.5219, 0.7418, 0.4213).normalized(),
                         Vec3(-0.6133, 0.3371, 0.7142).normalized(),
                         Vec3(0.2917, -0.8443, 0.4497).normalized(),
                         Vec3(-0.4051, -0.5177, -0.7536).normalized()};

}  // namespace

InterferenceChecker::InterferenceChecker(const TriangleMesh& mesh, double diagonal,
                                         std::vector<Vec3> hull_duals)
    : hull_duals_(std::move(hull_duals)), diagonal_(diagonal > 0 ? diagonal : 1.0) {
  const int n = static_cast<int>(mesh.triangles.size());
  const int nv = static_cast<int>(mesh.positions.size());
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= nv) throw Error("interference: triangle vertex id out of range");
  std::vector<Vec3> centroids(n);
  for (int i = 0; i < n; ++i) {
    const auto& t = mesh.triangles[i];
    centroids[i] = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3.0;
  }
  tri_ids_.resize(n);
  std::iota(tri_ids_.begin(), tri_ids_.end(), 0);
  nodes_.reserve(n > 0 ? 2 * (n / kLeafSize + 1) : 1);
  // Store positions first (original order) so build() can bound nodes; permute after.
  tri_pos_.resize(9 * static_cast<size_t>(n));
  tri_vid_.resize(3 * static_cast<size_t>(n));
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = mesh.positions[mesh.triangles[i][k]];
      for (int d = 0; d < 3; ++d) tri_pos_[9 * i + 3 * k + d] = p[d];
      tri_vid_[3 * i + k] = mesh.triangles[i][k];
    }
  if (n > 0) {
    nodes_.push_back(Node{});
    build(0, n, centroids);
  }
  // Permute the flat triangle arrays into tree order.
  std::vector<double> pos(tri_pos_.size());
  std::vector<int32_t> vid(tri_vid_.size());
  for (int s = 0; s < n; ++s) {
    const int i = tri_ids_[s];
    std::copy_n(&tri_pos_[9 * static_cast<size_t>(i)], 9, &pos[9 * static_cast<size_t>(s)]);
    std::copy_n(&tri_vid_[3 * static_cast<size_t>(i)], 3, &vid[3 * static_cast<size_t>(s)]);
  }
  tri_pos_.swap(pos);
  tri_vid_.swap(vid);
}

// Builds the subtree of the last pushed node over slots [begin, end) of tri_ids_ (median split
// of the centroids along the widest axis). Returns the node index.
int InterferenceChecker::build(int begin, int end, std::vector<Vec3>& centroids) {
  // Iterative over an explicit work list so a degenerate input cannot overflow the C++ stack.
  struct Work { int node, begin, end; };
  std::vector<Work> work{{static_cast<int>(nodes_.size()) - 1, begin, end}};
  while (!work.empty()) {
    const Work w = work.back();
    work.pop_back();
    Node node{};
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    Vec3 clo = Vec3::Constant(INFINITY), chi = Vec3::Constant(-INFINITY);
    for (int s = w.begin; s < w.end; ++s) {
      const int i = tri_ids_[s];
      for (int k = 0; k < 3; ++k)
        for (int d = 0; d < 3; ++d) {
          const double x = tri_pos_[9 * static_cast<size_t>(i) + 3 * k + d];
          lo[d] = std::min(lo[d], x);
          hi[d] = std::max(hi[d], x);
        }
      clo = clo.cwiseMin(centroids[i]);
      chi = chi.cwiseMax(centroids[i]);
    }
    for (int d = 0; d < 3; ++d) floatBounds(lo[d], hi[d], &node.center[d], &node.half[d]);
    if (w.node == 0) {
      lo_ = Vec3(lo[0], lo[1], lo[2]);
      hi_ = Vec3(hi[0], hi[1], hi[2]);
    }
    if (w.end - w.begin <= kLeafSize) {
      node.first = w.begin;
      node.count = w.end - w.begin;
      nodes_[w.node] = node;
      continue;
    }
    int axis = 0;
    const Vec3 span = chi - clo;
    if (span[1] > span[axis]) axis = 1;
    if (span[2] > span[axis]) axis = 2;
    const int mid = (w.begin + w.end) / 2;
    std::nth_element(tri_ids_.begin() + w.begin, tri_ids_.begin() + mid, tri_ids_.begin() + w.end,
                     [&](int a, int b) { return centroids[a][axis] < centroids[b][axis]; });
    const int left = static_cast<int>(nodes_.size());
    nodes_.push_back(Node{});
    nodes_.push_back(Node{});
    node.first = left;
    node.count = 0;
    nodes_[w.node] = node;
    work.push_back({left, w.begin, mid});
    work.push_back({left + 1, mid, w.end});
  }
  return 0;
}

PlacedBox InterferenceChecker::place(const GripperBox& local, const Mat3& R, const Vec3& c) const {
  PlacedBox q;
  q.local = local;
  q.R = R;
  q.c = c;
  q.planes = boxPlanes(local, R, c, diagonal_);
  q.center = R * local.center() + c;
  q.half = local.halfExtents();
  q.absR = R.cwiseAbs();
  q.ext = q.absR * q.half;
  const double margin = pruneMargin(q, diagonal_);
  q.lo = q.center - q.ext - Vec3::Constant(margin);
  q.hi = q.center + q.ext + Vec3::Constant(margin);
  return q;
}

bool InterferenceChecker::surfaceIntersects(const GripperBox& local, const Mat3& R, const Vec3& c,
                                            InterferenceHit* hit) const {
  return surfaceIntersects(place(local, R, c), hit);
}

bool InterferenceChecker::surfaceIntersects(const PlacedBox& q, InterferenceHit* hit) const {
  if (nodes_.empty()) return false;
  const double margin = pruneMargin(q, diagonal_);
  auto overlaps = [&](const Node& node) { return nodeOverlaps(node.center, node.half, q, margin); };
  if (!overlaps(nodes_[0])) return false;
  BoxCorners corners(q);
  // Depth first, right child first; a child is tested before it is pushed, so the stack holds
  // only nodes that meet the box (the visiting order, hence the first witness, is that of a
  // search that tests each node when it pops it).
  int stack[kStackSize];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (node.count > 0) {
      for (int s = node.first; s < node.first + node.count; ++s) {
        const double* p = &tri_pos_[9 * static_cast<size_t>(s)];
        if (triangleOutsideAabb(p, q)) continue;
        const Vec3 V[3] = {Vec3(p[0], p[1], p[2]), Vec3(p[3], p[4], p[5]), Vec3(p[6], p[7], p[8])};
        if (triangleHitsBox(V, &tri_vid_[3 * static_cast<size_t>(s)], q, corners, hit)) {
          if (hit) hit->triangle = tri_ids_[s];
          return true;
        }
      }
    } else {
      if (overlaps(nodes_[node.first])) stack[top++] = node.first;
      if (overlaps(nodes_[node.first + 1])) stack[top++] = node.first + 1;
    }
  }
  return false;
}

bool InterferenceChecker::intersects(const GripperBox& local, const Mat3& R, const Vec3& c,
                                     InterferenceHit* hit) const {
  return intersects(place(local, R, c), hit);
}

bool InterferenceChecker::intersects(const PlacedBox& q, InterferenceHit* hit) const {
  if (surfaceIntersects(q, hit)) return true;
  // No surface point inside the open box: the box is wholly inside or wholly outside the solid
  // (the box is connected), so one point decides.
  const Vec3& p = q.center;
  if (contains(p)) {
    if (hit) {
      hit->kind = HitKind::box_inside_object;
      hit->triangle = -1;
      hit->point = p;
    }
    return true;
  }
  return false;
}

bool InterferenceChecker::rayParity(const Vec3& p, const Vec3& dir, bool* degenerate) const {
  *degenerate = false;
  const Vec3 inv(1.0 / dir.x(), 1.0 / dir.y(), 1.0 / dir.z());
  const double eps_len = 1e-12 * diagonal_;
  int count = 0;
  int stack[kStackSize];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    // Slab test of the ray p + t dir, t ≥ 0.
    double t0 = 0, t1 = INFINITY;
    for (int d = 0; d < 3; ++d) {
      const double lo = double(node.center[d]) - node.half[d], hi = double(node.center[d]) + node.half[d];
      double a = (lo - p[d]) * inv[d], b = (hi - p[d]) * inv[d];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
    }
    if (t0 > t1 + eps_len) continue;
    if (node.count == 0) {
      stack[top++] = node.first;
      stack[top++] = node.first + 1;
      continue;
    }
    for (int s = node.first; s < node.first + node.count; ++s) {
      const double* q = &tri_pos_[9 * static_cast<size_t>(s)];
      const Vec3 v0(q[0], q[1], q[2]), v1(q[3], q[4], q[5]), v2(q[6], q[7], q[8]);
      // Möller–Trumbore; any near-degenerate configuration asks for another direction.
      const Vec3 e1 = v1 - v0, e2 = v2 - v0;
      const Vec3 h = dir.cross(e2);
      const double det = e1.dot(h);
      const Vec3 sv = p - v0;
      if (std::abs(det) <= 1e-12 * e1.norm() * e2.norm()) {
        const Vec3 n = e1.cross(e2);
        if (std::abs(n.normalized().dot(sv)) <= eps_len) { *degenerate = true; return false; }
        continue;
      }
      const double u = sv.dot(h) / det;
      const Vec3 qv = sv.cross(e1);
      const double v = dir.dot(qv) / det;
      const double t = e2.dot(qv) / det;
      const double w = 1.0 - u - v;
      const double tol = 1e-10;
      if (u < -tol || v < -tol || w < -tol) continue;
      if (t < -eps_len) continue;
      if (u <= tol || v <= tol || w <= tol || t <= eps_len) { *degenerate = true; return false; }
      ++count;
    }
  }
  return (count & 1) == 1;
}

bool InterferenceChecker::contains(const Vec3& p) const {
  if (nodes_.empty()) return false;
  // Outside the convex hull (dual test of §5.6.2: some facet's position vector is crossed).
  for (const Vec3& h : hull_duals_)
    if (intersectionValue(p, h) > 0) return false;
  for (int d = 0; d < 3; ++d)
    if (p[d] < lo_[d] || p[d] > hi_[d]) return false;
  bool inside = false;
  for (const Vec3& dir : kRayDirs) {
    bool degenerate = false;
    inside = rayParity(p, dir, &degenerate);
    if (!degenerate) return inside;
  }
  return inside;
}

int InterferenceChecker::vertexBehind(const GripperPlane& plane) const {
  if (nodes_.empty()) return -1;
  // planeSide is affine in q: side(q) = m·q − e with m, e from the primal plane; a node's lowest
  // side is m·centre − |m|·half − e, and it is skipped only when that lies beyond the margin.
  const Vec3& m = plane.normal;
  const double margin = 1e-9 * (std::abs(plane.offset) + diagonal_);
  auto behind = [&](const Node& node) {
    double lowest = -plane.offset;
    for (int d = 0; d < 3; ++d) lowest += m[d] * node.center[d] - std::abs(m[d]) * node.half[d];
    return !(lowest >= margin);  // an unbounded node (NaN) stays
  };
  if (!behind(nodes_[0])) return -1;
  int stack[kStackSize];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (node.count == 0) {
      if (behind(nodes_[node.first])) stack[top++] = node.first;
      if (behind(nodes_[node.first + 1])) stack[top++] = node.first + 1;
      continue;
    }
    for (int s = node.first; s < node.first + node.count; ++s)
      for (int k = 0; k < 3; ++k) {
        const double* q = &tri_pos_[9 * static_cast<size_t>(s) + 3 * k];
        if (planeSide(plane, Vec3(q[0], q[1], q[2])) < 0) return tri_vid_[3 * static_cast<size_t>(s) + k];
      }
  }
  return -1;
}

}  // namespace dg
