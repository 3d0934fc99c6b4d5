#include "core/self_intersection.h"

#include <atomic>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <tuple>
#include <vector>

#include "core/error.h"
#include "core/parallel.h"

namespace dg {
namespace {

// ---- exact arithmetic on expansions (sums of non-overlapping doubles, increasing magnitude;
// Shewchuk's grow-expansion with zero elimination), on the stack and without copies ----

template <int N>
struct Expansion {
  double v[N];  // v[0 .. n) are the components; the rest is never read
  int n = 0;
  int sign() const { return n == 0 || v[n - 1] == 0 ? 0 : (v[n - 1] > 0 ? 1 : -1); }
};

inline void twoSum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bv = x - a, av = x - bv;
  y = (a - av) + (b - bv);
}

// e += b exactly, in place (each output index is at most the input index being read).
template <int N>
void grow(Expansion<N>& e, double b) {
  double q = b;
  int k = 0;
  for (int i = 0; i < e.n; ++i) {
    double sum, err;
    twoSum(q, e.v[i], sum, err);
    q = sum;
    if (err != 0) e.v[k++] = err;
  }
  if (q != 0 || k == 0) e.v[k++] = q;
  e.n = k;
}

// acc += e·b exactly.
template <int N, int M>
void scaleAdd(Expansion<N>& acc, const Expansion<M>& e, double b) {
  for (int i = 0; i < e.n; ++i) {
    const double p = e.v[i] * b, err = std::fma(e.v[i], b, -p);  // p + err == e_i·b exactly
    grow(acc, err);
    grow(acc, p);
  }
}

Expansion<2> diff(double a, double b) {
  Expansion<2> e;
  double x, y;
  twoSum(a, -b, x, y);
  if (y != 0) e.v[e.n++] = y;
  if (x != 0 || e.n == 0) e.v[e.n++] = x;
  return e;
}

Expansion<8> product(const Expansion<2>& a, const Expansion<2>& b) {
  Expansion<8> out;
  for (int j = 0; j < b.n; ++j) scaleAdd(out, a, b.v[j]);
  return out;
}

int orient3dExact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  Expansion<2> ba[3], ca[3], da[3];
  for (int k = 0; k < 3; ++k) {
    ba[k] = diff(b[k], a[k]);
    ca[k] = diff(c[k], a[k]);
    da[k] = diff(d[k], a[k]);
  }
  // ba · (ca × da): at most 3 · 2 · 2 · 16 components.
  Expansion<192> det;
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    const Expansion<8> plus = product(ca[i], da[j]), minus = product(ca[j], da[i]);
    for (int m = 0; m < ba[k].n; ++m) {
      scaleAdd(det, plus, ba[k].v[m]);
      scaleAdd(det, minus, -ba[k].v[m]);
    }
  }
  return det.sign();
}

int orient2dExact(double ax, double ay, double bx, double by, double cx, double cy) {
  const Expansion<2> dx1 = diff(bx, ax), dy2 = diff(cy, ay), dy1 = diff(by, ay), dx2 = diff(cx, ax);
  Expansion<16> det;
  for (int m = 0; m < dy2.n; ++m) scaleAdd(det, dx1, dy2.v[m]);
  for (int m = 0; m < dx2.n; ++m) scaleAdd(det, dy1, -dx2.v[m]);
  return det.sign();
}

// Sign of det[b−a, c−a, d−a]: > 0 when d lies on the side of plane abc that its normal
// (b−a)×(c−a) points to. Floating-point with an error bound, exact when the bound is not met.
int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 ba = b - a, ca = c - a, da = d - a;
  const double t0 = ca.y() * da.z(), t1 = ca.z() * da.y();
  const double t2 = ca.z() * da.x(), t3 = ca.x() * da.z();
  const double t4 = ca.x() * da.y(), t5 = ca.y() * da.x();
  const double det = ba.x() * (t0 - t1) + ba.y() * (t2 - t3) + ba.z() * (t4 - t5);
  const double permanent = std::abs(ba.x()) * (std::abs(t0) + std::abs(t1)) +
                           std::abs(ba.y()) * (std::abs(t2) + std::abs(t3)) +
                           std::abs(ba.z()) * (std::abs(t4) + std::abs(t5));
  const double bound = 1e-15 * permanent;  // above Shewchuk's 7.8e-16 for this evaluation
  if (det > bound) return 1;
  if (det < -bound) return -1;
  if (permanent == 0) return 0;
  return orient3dExact(a, b, c, d);
}

struct P2 {
  double x, y;
};

int orient2d(const P2& a, const P2& b, const P2& c) {
  const double l = (b.x - a.x) * (c.y - a.y), r = (b.y - a.y) * (c.x - a.x);
  const double det = l - r, bound = 1e-15 * (std::abs(l) + std::abs(r));
  if (det > bound) return 1;
  if (det < -bound) return -1;
  if (l == 0 && r == 0) return 0;
  return orient2dExact(a.x, a.y, b.x, b.y, c.x, c.y);
}

bool mixed(int a, int b, int c) { return (a > 0 || b > 0 || c > 0) && (a < 0 || b < 0 || c < 0); }

// r lies within the box of segment pq (r collinear with pq).
bool inBox(const P2& p, const P2& q, const P2& r) {
  return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
         r.y <= std::max(p.y, q.y);
}

bool segSeg2(const P2& p, const P2& q, const P2& r, const P2& s) {
  const int o1 = orient2d(p, q, r), o2 = orient2d(p, q, s), o3 = orient2d(r, s, p), o4 = orient2d(r, s, q);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && inBox(p, q, r)) || (o2 == 0 && inBox(p, q, s)) || (o3 == 0 && inBox(r, s, p)) ||
         (o4 == 0 && inBox(r, s, q));
}

bool inTri2(const P2& p, const P2& a, const P2& b, const P2& c) {
  return !mixed(orient2d(a, b, p), orient2d(b, c, p), orient2d(c, a, p));
}

// Dropping the coordinate along which abc's normal is largest keeps the projection one-to-one
// on its plane; the projection is exact.
int dropAxis(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a).cwiseAbs();
  return n.x() >= n.y() && n.x() >= n.z() ? 0 : n.y() >= n.z() ? 1 : 2;
}

P2 project(const Vec3& p, int axis) {
  return axis == 0 ? P2{p.y(), p.z()} : axis == 1 ? P2{p.z(), p.x()} : P2{p.x(), p.y()};
}

// Closed segment pq against closed triangle abc; on a hit, *at receives a point near it.
bool segmentTriangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c, Vec3* at) {
  const int sp = orient3d(a, b, c, p), sq = orient3d(a, b, c, q);
  if (sp * sq > 0) return false;
  if (sp == 0 && sq == 0) {
    const int k = dropAxis(a, b, c);
    const P2 P = project(p, k), Q = project(q, k), A = project(a, k), B = project(b, k), C = project(c, k);
    const bool hit = inTri2(P, A, B, C) || inTri2(Q, A, B, C) || segSeg2(P, Q, A, B) || segSeg2(P, Q, B, C) ||
                     segSeg2(P, Q, C, A);
    if (hit) *at = 0.5 * (p + q);
    return hit;
  }
  if (mixed(orient3d(p, q, a, b), orient3d(p, q, b, c), orient3d(p, q, c, a))) return false;
  const Vec3 n = (b - a).cross(c - a);
  const double dp = n.dot(p - a), dq = n.dot(q - a);
  *at = dp == dq ? p : Vec3(p + (q - p) * (dp / (dp - dq)));
  return true;
}

struct Box {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());
  void add(const Box& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  bool overlaps(const Box& b) const {
    return lo.x() <= b.hi.x() && b.lo.x() <= hi.x() && lo.y() <= b.hi.y() && b.lo.y() <= hi.y() &&
           lo.z() <= b.hi.z() && b.lo.z() <= hi.z();
  }
};

struct Node {
  Box box;
  int left = -1, right = -1;  // children, or −1 for a leaf
  int begin = 0, end = 0;     // leaf: range in the triangle order
};

constexpr int kLeaf = 4;

class Finder {
public:
  Finder(const TriangleMesh& m, double tolerance)
      : m_(m), tolerance_(tolerance), budget_(50 * (long long)m.triangles.size() + 1'000'000) {
    const int nt = int(m.triangles.size());
    // Vertices at the same position are one vertex for the sharing rules: sort by position,
    // each run of equal positions maps to its first vertex.
    std::vector<int> byPos(m.positions.size());
    for (size_t v = 0; v < byPos.size(); ++v) byPos[v] = int(v);
    auto less = [&](int a, int b) {
      const Vec3 &p = m.positions[size_t(a)], &q = m.positions[size_t(b)];
      return std::tie(p.x(), p.y(), p.z(), a) < std::tie(q.x(), q.y(), q.z(), b);
    };
    std::sort(byPos.begin(), byPos.end(), less);
    canon_.resize(m.positions.size());
    for (size_t i = 0; i < byPos.size(); ++i)
      canon_[size_t(byPos[i])] = i > 0 && m.positions[size_t(byPos[i])] == m.positions[size_t(byPos[i - 1])]
                                     ? canon_[size_t(byPos[i - 1])]
                                     : byPos[i];
    boxes_.resize(size_t(nt));
    order_.resize(size_t(nt));
    for (int t = 0; t < nt; ++t) {
      order_[size_t(t)] = t;
      for (int v : m.triangles[size_t(t)]) {
        boxes_[size_t(t)].lo = boxes_[size_t(t)].lo.cwiseMin(m.positions[size_t(v)]);
        boxes_[size_t(t)].hi = boxes_[size_t(t)].hi.cwiseMax(m.positions[size_t(v)]);
      }
    }
    nodes_.reserve(size_t(2 * nt / kLeaf + 2));
    if (nt > 0) build(0, nt);
  }

  std::optional<SelfIntersection> run() {
    if (nodes_.empty()) return std::nullopt;
    // Split the self-test of the root into independent node pairs, then run them in parallel.
    std::vector<std::pair<int, int>> tasks{{0, 0}}, next;
    for (int round = 0; round < 6; ++round) {
      next.clear();
      for (const auto& [a, b] : tasks) expand(a, b, next, true);
      tasks.swap(next);
    }
    std::vector<SelfIntersection> found(tasks.size());
    parallelChunks(tasks.size(), 1, [&](size_t begin, size_t end) {
      std::vector<std::pair<int, int>> stack;
      for (size_t i = begin; i < end; ++i) {
        stack.assign(1, tasks[i]);
        while (!stack.empty() && !aborted_.load(std::memory_order_relaxed)) {
          const auto [a, b] = stack.back();
          stack.pop_back();
          if (!expand(a, b, stack, false)) leafPairs(a, b, found[i]);
        }
      }
    });
    std::optional<SelfIntersection> best;
    for (const SelfIntersection& s : found)
      if (s.triangle_a >= 0 && (!best || std::pair(s.triangle_a, s.triangle_b) < std::pair(best->triangle_a, best->triangle_b)))
        best = s;
    return best;
  }

private:
  int build(int begin, int end) {
    const int id = int(nodes_.size());
    nodes_.emplace_back();
    Box box, centres;
    for (int i = begin; i < end; ++i) {
      const Box& b = boxes_[size_t(order_[size_t(i)])];
      box.add(b);
      const Vec3 c = 0.5 * (b.lo + b.hi);
      centres.add(Box{c, c});
    }
    nodes_[size_t(id)].box = box;
    if (end - begin <= kLeaf) {
      nodes_[size_t(id)].begin = begin;
      nodes_[size_t(id)].end = end;
      return id;
    }
    const Vec3 ext = centres.hi - centres.lo;
    const int axis = ext.x() >= ext.y() && ext.x() >= ext.z() ? 0 : ext.y() >= ext.z() ? 1 : 2;
    const int mid = begin + (end - begin) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end, [&](int s, int t) {
      const double cs = boxes_[size_t(s)].lo[axis] + boxes_[size_t(s)].hi[axis];
      const double ct = boxes_[size_t(t)].lo[axis] + boxes_[size_t(t)].hi[axis];
      return cs < ct || (cs == ct && s < t);
    });
    const int l = build(begin, mid);
    const int r = build(mid, end);
    nodes_[size_t(id)].left = l;
    nodes_[size_t(id)].right = r;
    return id;
  }

  // Pushes the child pairs of (a, b) that may hold intersections; false when both are leaves
  // (or, with keep_leaves, re-pushes the pair itself so that it becomes a task).
  bool expand(int a, int b, std::vector<std::pair<int, int>>& out, bool keep_leaves) {
    const Node &A = nodes_[size_t(a)], &B = nodes_[size_t(b)];
    if (a != b && !A.box.overlaps(B.box)) return true;
    const bool la = A.left < 0, lb = B.left < 0;
    if (la && lb) {
      if (keep_leaves) out.emplace_back(a, b);
      return keep_leaves;
    }
    if (a == b) {
      out.emplace_back(A.left, A.left);
      out.emplace_back(A.right, A.right);
      out.emplace_back(A.left, A.right);
    } else if (lb || (!la && A.box.hi.x() - A.box.lo.x() + A.box.hi.y() - A.box.lo.y() + A.box.hi.z() - A.box.lo.z() >=
                                  B.box.hi.x() - B.box.lo.x() + B.box.hi.y() - B.box.lo.y() + B.box.hi.z() - B.box.lo.z())) {
      out.emplace_back(A.left, b);
      out.emplace_back(A.right, b);
    } else {
      out.emplace_back(a, B.left);
      out.emplace_back(a, B.right);
    }
    return true;
  }

  void leafPairs(int a, int b, SelfIntersection& best) const {
    const Node &A = nodes_[size_t(a)], &B = nodes_[size_t(b)];
    // A budget on pair tests: fans of long triangles from one vertex (a gear's caps) put every
    // pair's boxes over each other, which no hierarchy can separate.
    if (work_.fetch_add((long long)(A.end - A.begin) * (B.end - B.begin), std::memory_order_relaxed) > budget_) {
      aborted_.store(true, std::memory_order_relaxed);
      return;
    }
    for (int i = A.begin; i < A.end; ++i)
      for (int j = (a == b ? i + 1 : B.begin); j < B.end; ++j) {
        int s = order_[size_t(i)], t = order_[size_t(j)];
        if (s > t) std::swap(s, t);
        if (best.triangle_a >= 0 && std::pair(s, t) >= std::pair(best.triangle_a, best.triangle_b)) continue;
        if (!boxes_[size_t(s)].overlaps(boxes_[size_t(t)])) continue;
        Vec3 at;
        if (intersects(s, t, &at) && deeperThanTolerance(s, t)) best = SelfIntersection{s, t, at};
      }
  }

  // How far each triangle reaches through the other's plane, the smaller of the two: two
  // triangles that cross by no more than the input's rounding merely touch (a vertex on a face
  // in the file, moved a hair across by float32 rounding), and a fold lies in one plane.
  bool deeperThanTolerance(int s, int t) const {
    if (!(tolerance_ > 0)) return true;
    auto through = [&](const std::array<int, 3>& A, const std::array<int, 3>& B) {
      const auto& P = m_.positions;
      const Vec3& a = P[size_t(B[0])];
      Vec3 n = (P[size_t(B[1])] - a).cross(P[size_t(B[2])] - a);
      if (!(n.norm() > 0)) return 0.0;
      n.normalize();
      double above = 0, below = 0;
      for (int v : A) {
        const double d = n.dot(P[size_t(v)] - a);
        above = std::max(above, d);
        below = std::max(below, -d);
      }
      return std::min(above, below);
    };
    const auto& T = m_.triangles[size_t(s)];
    const auto& U = m_.triangles[size_t(t)];
    return std::min(through(T, U), through(U, T)) > tolerance_;
  }

  bool intersects(int s, int t, Vec3* at) const {
    const auto& T = m_.triangles[size_t(s)];
    const auto& U = m_.triangles[size_t(t)];
    const auto& P = m_.positions;
    // Shared corners by position: ks[i] is the corner of U equal to corner i of T, or −1.
    int ks[3] = {-1, -1, -1}, shared = 0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (canon_[size_t(T[i])] == canon_[size_t(U[j])]) {
          ks[i] = j;
          ++shared;
        }
    auto p = [&](int v) -> const Vec3& { return P[size_t(v)]; };
    if (shared == 0) {
      for (int i = 0; i < 3; ++i) {
        if (segmentTriangle(p(T[i]), p(T[(i + 1) % 3]), p(U[0]), p(U[1]), p(U[2]), at)) return true;
        if (segmentTriangle(p(U[i]), p(U[(i + 1) % 3]), p(T[0]), p(T[1]), p(T[2]), at)) return true;
      }
      return false;
    }
    if (shared == 1) {
      int i = 0;
      while (ks[i] < 0) ++i;
      const int j = ks[i];
      if (segmentTriangle(p(T[(i + 1) % 3]), p(T[(i + 2) % 3]), p(U[0]), p(U[1]), p(U[2]), at)) return true;
      return segmentTriangle(p(U[(j + 1) % 3]), p(U[(j + 2) % 3]), p(T[0]), p(T[1]), p(T[2]), at);
    }
    if (shared == 2) {
      int i = 0;
      while (ks[i] >= 0) ++i;  // T's corner off the shared edge
      int j = 0;
      while (j == ks[0] || j == ks[1] || j == ks[2]) ++j;  // U's
      const Vec3 &u = p(T[(i + 1) % 3]), &w = p(T[(i + 2) % 3]), &a = p(T[i]), &b = p(U[j]);
      // Folded onto each other = coplanar with the far corners on the same side of the edge.
      // A clearly obtuse dihedral angle (the usual case) needs no exact test.
      const Vec3 e = w - u;
      const Vec3 pa = (a - u) - e * (e.dot(a - u) / e.squaredNorm());
      const Vec3 pb = (b - u) - e * (e.dot(b - u) / e.squaredNorm());
      if (pa.dot(pb) < -1e-6 * pa.norm() * pb.norm()) return false;
      if (orient3d(u, w, a, b) != 0) return false;
      const int k = dropAxis(u, w, a);
      const P2 U2 = project(u, k), W2 = project(w, k);
      if (orient2d(U2, W2, project(a, k)) * orient2d(U2, W2, project(b, k)) <= 0) return false;
      *at = (u + w + a + b) / 4;
      return true;
    }
    *at = (p(T[0]) + p(T[1]) + p(T[2])) / 3;  // the same triangle twice
    return true;
  }

public:
  bool complete() const { return !aborted_.load(); }

private:
  const TriangleMesh& m_;
  double tolerance_ = 0;
  long long budget_ = 0;
  mutable std::atomic<long long> work_{0};
  mutable std::atomic<bool> aborted_{false};
  std::vector<int> canon_, order_;
  std::vector<Box> boxes_;
  std::vector<Node> nodes_;
};

}  // namespace

std::optional<SelfIntersection> findSelfIntersection(const TriangleMesh& mesh, double tolerance, bool* complete) {
  Finder f(mesh, tolerance);
  auto hit = f.run();
  if (complete) *complete = f.complete();
  return hit;
}

bool requireNoSelfIntersection(const TriangleMesh& mesh, const std::string& source, double tolerance) {
  bool complete = true;
  const auto hit = findSelfIntersection(mesh, tolerance, &complete);
  if (!hit) return complete;
  char buf[160];
  std::snprintf(buf, sizeof buf, "the surface intersects itself near (%.6g, %.6g, %.6g)", hit->point.x(),
                hit->point.y(), hit->point.z());
  throw Error(source, std::string(buf) + " (not a simple polyhedron)");
}

}  // namespace dg
