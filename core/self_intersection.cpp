#include "core/self_intersection.h"

#include <algorithm>
#include <atomic>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <thread>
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

// The sign of det[b−a, c−a, d−a] where floating point alone settles it, else 0 (undecided).
int orient3dFiltered(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, bool* zero_permanent = nullptr) {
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
  if (zero_permanent) *zero_permanent = permanent == 0;
  return 0;
}

// Sign of det[b−a, c−a, d−a]: > 0 when d lies on the side of plane abc that its normal
// (b−a)×(c−a) points to. Floating-point with an error bound, exact when the bound is not met.
int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  bool zero = false;
  const int sign = orient3dFiltered(a, b, c, d, &zero);
  if (sign != 0 || zero) return sign;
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
  void add(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void add(const Box& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  void widen(double d) {
    lo.array() -= d;
    hi.array() += d;
  }
  bool overlaps(const Box& b) const {
    return lo.x() <= b.hi.x() && b.lo.x() <= hi.x() && lo.y() <= b.hi.y() && b.lo.y() <= hi.y() &&
           lo.z() <= b.hi.z() && b.lo.z() <= hi.z();
  }
  double size() const { return (hi - lo).sum(); }
};

// Closed triangle abc against a box widened by `slack`, by separating axes (the box's three,
// the triangle's normal, the nine edge × axis crosses). A filter before the exact test: the
// slack, far above the rounding of these products, keeps it from separating what touches.
bool triangleMeetsBox(const Vec3& a, const Vec3& b, const Vec3& c, const Box& box, double slack) {
  const Vec3 centre = 0.5 * (box.lo + box.hi), h = 0.5 * (box.hi - box.lo) + Vec3::Constant(slack);
  const Vec3 v0 = a - centre, v1 = b - centre, v2 = c - centre;
  auto separates = [&](const Vec3& axis) {
    const double p0 = axis.dot(v0), p1 = axis.dot(v1), p2 = axis.dot(v2);
    const double r = h.dot(axis.cwiseAbs());
    return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
  };
  const Vec3 e0 = v1 - v0, e1 = v2 - v1, e2 = v0 - v2;
  if (separates(e0.cross(e1))) return false;
  for (const Vec3& e : {e0, e1, e2})
    if (separates(Vec3(0, -e.z(), e.y())) || separates(Vec3(e.z(), 0, -e.x())) || separates(Vec3(-e.y(), e.x(), 0)))
      return false;
  return true;
}

// Besides its box, a node bounds its triangles in an oriented box: along each of three
// orthonormal `axes` (its largest triangle's unit normal, longest edge, and their cross
// product) every vertex lies in [slo, shi]. Boxes of long triangles lying diagonally in parallel
// slabs (a gear's or a comb's needle-thin teeth, side by side or in one plane) all overlap;
// these do not.
struct Node {
  Box box;
  std::array<Vec3, 3> axes{Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  std::array<double, 3> slo{}, shi{};
  double largest = -1;        // twice the area of the triangle that gave the axes
  int left = -1, right = -1;  // children, or −1 for a leaf
  int begin = 0, end = 0;     // leaf: range in the triangle order
  int common = -1;            // a vertex (canonical id) of every triangle below, or −1
  int first = 0;              // the lowest triangle id below
  bool leaf() const { return left < 0; }
};

constexpr int kLeaf = 4;
constexpr unsigned kAllSlots = (1u << kLeaf) - 1;

// The number of nodes of the median-split hierarchy over n ≥ 1 triangles (a node of more than
// kLeaf splits into ⌊n/2⌋ and ⌈n/2⌉), so that the node array is reserved once: growing it would
// copy every node built so far and hold both copies (about 100 MB each at a million triangles).
// Each depth has at most two node sizes, so the count is a few steps a level.
std::size_t hierarchyNodeCount(int n) {
  std::vector<std::pair<int, std::size_t>> level{{n, 1}}, next;  // (size, how many)
  std::size_t total = 0;
  while (!level.empty()) {
    next.clear();
    for (const auto& [size, count] : level) {
      total += count;
      if (size <= kLeaf) continue;
      for (const int half : {size / 2, size - size / 2}) {
        auto it = std::find_if(next.begin(), next.end(), [half](const auto& e) { return e.first == half; });
        if (it == next.end()) next.emplace_back(half, count);
        else it->second += count;
      }
    }
    level.swap(next);
  }
  return total;
}

// A node pair of the hierarchy still to search; `mask`: the slots of a (when a leaf) whose
// triangles may still meet something below b.
struct Task {
  int a, b;
  unsigned mask;
};

// The smallest intersecting pair one thread found, as the key (a << 32 | b).
struct Found {
  std::uint64_t key = ~std::uint64_t(0);
  SelfIntersection hit;
};

// Every pair of triangles is searched by exactly one of two passes, by what the pair shares
// (vertices by position):
//   - a vertex or more: the star pass, around each vertex v of the pair (the lowest shared one
//     when they share an edge). Triangles through v meet away from v only where their central
//     projections from v — arcs on the unit sphere about v — meet, so a sweep over the arcs'
//     boxes finds the candidates; a fan of n long triangles from v has n short arcs;
//   - nothing: a hierarchy of triangle boxes searched in node pairs, skipping node pairs whose
//     triangles all pass through one common vertex (fans again) and, below a leaf, the nodes
//     that the leaf's triangles themselves (not only their boxes) miss.
// Both are exhaustive; the exact test decides every candidate.
class Finder {
public:
  Finder(const TriangleMesh& m, double tolerance) : m_(m), tolerance_(tolerance) {
    const int nt = int(m.triangles.size());
    budget_ = 32 * (long long)nt + 10'000'000;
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
    double max_abs = 0;
    for (const Vec3& p : m.positions) max_abs = std::max(max_abs, p.cwiseAbs().maxCoeff());
    slack_ = 1e-12 * max_abs;  // rounding of the box filter's products is below 1e-15 of this
    corners_.resize(size_t(nt));
    boxes_.resize(size_t(nt));
    order_.resize(size_t(nt));
    loose_.resize(size_t(nt));
    parallelChunks(size_t(nt), 20000, [&](size_t begin, size_t end) {
      for (size_t t = begin; t < end; ++t) {
        const auto& T = m.triangles[t];
        for (int k = 0; k < 3; ++k) {
          const int v = T[size_t(k)];
          corners_[t][size_t(k)] = canon_[size_t(v)];
          boxes_[t].add(m.positions[size_t(v)]);
        }
        // A triangle is a loose fit of its box when it covers little of the box's largest face
        // (a long, thin triangle across the box's diagonal, as in a fan): then the triangle
        // itself, not its box, is tested against other boxes.
        Vec3 ext = boxes_[t].hi - boxes_[t].lo;
        std::sort(ext.data(), ext.data() + 3);
        loose_[t] = !(crossOf(int(t)).norm() >= 0.25 * ext[1] * ext[2]);
      }
    });
  }

  std::optional<SelfIntersection> run() {
    if (corners_.empty()) return std::nullopt;
    const size_t threads = std::max(1u, std::thread::hardware_concurrency());
    std::vector<Found> found(threads);
    // The hierarchy is built beside the star pass.
    if (corners_.size() < 20000) {
      buildHierarchy();
      searchStars(found);
    } else {
      std::thread builder([this] { buildHierarchy(); });
      try {
        searchStars(found);
      } catch (...) {
        builder.join();
        throw;
      }
      builder.join();
    }
    searchHierarchy(found);
    const Found* best = nullptr;
    for (const Found& f : found)
      if (f.hit.triangle_a >= 0 && (!best || f.key < best->key)) best = &f;
    if (!best) return std::nullopt;
    return best->hit;
  }

private:
  // Twice triangle t's area, 0 when not finite; its unit normal (x for a degenerate triangle).
  // Computed where needed (the hierarchy's build), not stored: two arrays less a triangle.
  Vec3 crossOf(int t) const {
    const auto& T = m_.triangles[size_t(t)];
    const auto& P = m_.positions;
    return (P[size_t(T[1])] - P[size_t(T[0])]).cross(P[size_t(T[2])] - P[size_t(T[0])]);
  }
  double twiceArea(int t) const {
    const double a = crossOf(t).norm();
    return std::isfinite(a) ? a : 0;
  }

  bool has(int t, int v) const {
    const auto& c = corners_[size_t(t)];
    return c[0] == v || c[1] == v || c[2] == v;
  }
  int sharedCount(int s, int t) const {
    int n = 0;
    const auto& c = corners_[size_t(s)];
    for (int k = 0; k < 3; ++k)
      if ((k == 0 || c[k] != c[0]) && (k < 2 || c[2] != c[1]) && has(t, c[k])) ++n;
    return n;
  }
  bool sharesAny(int s, int t) const {
    const auto& c = corners_[size_t(s)];
    return has(t, c[0]) || has(t, c[1]) || has(t, c[2]);
  }
  bool meetsBox(int t, const Box& b) const {
    const auto& T = m_.triangles[size_t(t)];
    const auto& P = m_.positions;
    return triangleMeetsBox(P[size_t(T[0])], P[size_t(T[1])], P[size_t(T[2])], b, slack_);
  }

  // The exact decision on one candidate pair; keeps the smallest intersecting pair.
  void consider(int s, int t, Found& f) {
    if (s > t) std::swap(s, t);
    const std::uint64_t key = (std::uint64_t(s) << 32) | std::uint32_t(t);
    std::uint64_t best = best_.load(std::memory_order_relaxed);
    if (key >= best) return;
    Vec3 at;
    if (!intersects(s, t, &at) || !deeperThanTolerance(s, t)) return;
    if (key < f.key) f = Found{key, SelfIntersection{s, t, at}};
    while (key < best && !best_.compare_exchange_weak(best, key, std::memory_order_relaxed)) {
    }
  }

  // Runs work(thread, item) for items [0, n) on every hardware thread, items handed out in
  // blocks from a shared counter (the work per item varies widely).
  template <class Work>
  void parallelItems(size_t n, size_t block, size_t threads, Work work) {
    std::atomic<size_t> next{0};
    parallelChunks(n >= 2 * block ? threads : 1, 1, [&](size_t first_thread, size_t end_thread) {
      for (size_t th = first_thread; th < end_thread; ++th)
        for (size_t b = next.fetch_add(block); b < n; b = next.fetch_add(block))
          for (size_t i = b; i < std::min(n, b + block); ++i) work(th, i);
    });
  }

  // ---- pairs that share a vertex ----

  // The central projection from vertex v of triangle t onto the unit sphere about v (an arc
  // between the directions to its other corners), boxed: the arc strays from its chord by at
  // most 1 − cos(θ/2) = 1 − √(1 − c²/4) for a chord of length c.
  Box arcBox(int t, int v) const {
    const auto& P = m_.positions;
    const Vec3& o = P[size_t(v)];
    Vec3 d[2];
    int n = 0;  // distinct other corners; −1: one coincides with v in direction (none)
    const auto& c = corners_[size_t(t)];
    for (int k = 0; k < 3 && n >= 0; ++k) {
      if (c[k] == v || (k > 0 && c[k] == c[0]) || (k > 1 && c[k] == c[1])) continue;
      const Vec3 e = P[size_t(c[k])] - o;
      const double len = e.norm();
      if (!(len > 0) || !std::isfinite(len) || n == 2) {
        n = -1;
        break;
      }
      d[n++] = e / len;
    }
    Box b;
    if (n <= 0) {
      b.lo = Vec3::Constant(-2);
      b.hi = Vec3::Constant(2);
      return b;
    }
    b.add(d[0]);
    double sag = 0;
    if (n == 2) {
      b.add(d[1]);
      const double c2 = (d[0] - d[1]).squaredNorm();
      sag = 1 - std::sqrt(std::max(0.0, 1 - c2 / 4));
    }
    b.widen(sag + 1e-9);
    return b;
  }

  void searchStars(std::vector<Found>& found) {
    const size_t nv = m_.positions.size(), nt = corners_.size();
    std::vector<int> start(nv + 1, 0), star;
    auto distinct = [&](const std::array<int, 3>& c, int k) { return (k == 0 || c[k] != c[0]) && (k < 2 || c[2] != c[1]); };
    for (size_t t = 0; t < nt; ++t)
      for (int k = 0; k < 3; ++k)
        if (distinct(corners_[t], k)) ++start[size_t(corners_[t][size_t(k)]) + 1];
    for (size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
    star.resize(size_t(start[nv]));
    {
      std::vector<int> fill(start.begin(), start.end() - 1);
      for (size_t t = 0; t < nt; ++t)
        for (int k = 0; k < 3; ++k)
          if (distinct(corners_[t], k)) star[size_t(fill[size_t(corners_[t][size_t(k)])]++)] = int(t);
    }
    struct Scratch {
      std::vector<std::pair<int, int>> by_other;
      std::vector<Box> arcs;
      std::vector<int> order;
    };
    std::vector<Scratch> scratch(found.size());
    parallelItems(nv, 4096, found.size(), [&](size_t th, size_t v) {
      const int* S = star.data() + start[v];
      const int k = start[v + 1] - start[v];
      if (k < 2) return;
      Scratch& sc = scratch[th];
      Found& f = found[th];
      // Pairs sharing the edge (v, w), w > v: grouped by w.
      sc.by_other.clear();
      for (int i = 0; i < k; ++i)
        for (int j = 0; j < 3; ++j) {
          const int w = corners_[size_t(S[i])][size_t(j)];
          if (w > int(v) && distinct(corners_[size_t(S[i])], j)) sc.by_other.emplace_back(w, S[i]);
        }
      std::sort(sc.by_other.begin(), sc.by_other.end());
      for (size_t i = 0; i < sc.by_other.size();) {
        size_t j = i + 1;
        while (j < sc.by_other.size() && sc.by_other[j].first == sc.by_other[i].first) ++j;
        for (size_t a = i; a < j; ++a)
          for (size_t b = a + 1; b < j; ++b) consider(sc.by_other[a].second, sc.by_other[b].second, f);
        i = j;
      }
      // Pairs sharing v alone: their arcs' boxes must overlap.
      sc.arcs.resize(size_t(k));
      for (int i = 0; i < k; ++i) sc.arcs[size_t(i)] = arcBox(S[i], int(v));
      auto pair = [&](int i, int j) {
        if (sc.arcs[size_t(i)].overlaps(sc.arcs[size_t(j)]) && sharedCount(S[i], S[j]) == 1) consider(S[i], S[j], f);
      };
      if (k <= 16) {
        for (int i = 0; i < k; ++i)
          for (int j = i + 1; j < k; ++j) pair(i, j);
        return;
      }
      // Sweep along the axis where the arcs spread most.
      Box centres;
      for (const Box& b : sc.arcs) centres.add(0.5 * (b.lo + b.hi));
      int axis = 0;
      (centres.hi - centres.lo).maxCoeff(&axis);
      sc.order.resize(size_t(k));
      for (int i = 0; i < k; ++i) sc.order[size_t(i)] = i;
      std::sort(sc.order.begin(), sc.order.end(),
                [&](int a, int b) { return sc.arcs[size_t(a)].lo[axis] < sc.arcs[size_t(b)].lo[axis]; });
      for (int i = 0; i < k; ++i) {
        const double hi = sc.arcs[size_t(sc.order[size_t(i)])].hi[axis];
        for (int j = i + 1; j < k && sc.arcs[size_t(sc.order[size_t(j)])].lo[axis] <= hi; ++j)
          pair(sc.order[size_t(i)], sc.order[size_t(j)]);
      }
    });
  }

  // ---- pairs that share nothing ----

  // [min, max] of a·x over triangle t's corners.
  std::pair<double, double> triangleSpan(int t, const Vec3& a) const {
    const auto& T = m_.triangles[size_t(t)];
    const auto& P = m_.positions;
    const double d0 = a.dot(P[size_t(T[0])]), d1 = a.dot(P[size_t(T[1])]), d2 = a.dot(P[size_t(T[2])]);
    return {std::min({d0, d1, d2}), std::max({d0, d1, d2})};
  }

  // Triangle t's unit normal, unit longest edge and their cross product (the x, y, z axes for
  // a degenerate triangle).
  std::array<Vec3, 3> triangleAxes(int t) const {
    const auto& T = m_.triangles[size_t(t)];
    const auto& P = m_.positions;
    const Vec3 c = crossOf(t);
    const double twice_area = c.norm();
    if (!(twice_area > 0) || !std::isfinite(twice_area)) return {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
    Vec3 e = P[size_t(T[1])] - P[size_t(T[0])];
    for (const Vec3& f : {Vec3(P[size_t(T[2])] - P[size_t(T[1])]), Vec3(P[size_t(T[0])] - P[size_t(T[2])])})
      if (f.squaredNorm() > e.squaredNorm()) e = f;
    const Vec3 n = c / twice_area;
    e = (e - n * n.dot(e)).normalized();
    return {n, e, n.cross(e)};
  }

  // An interval holding a·x for every vertex x below node c (a unit): the tighter of what c's
  // box gives and what its oriented box gives along its axis b = ±c.axes[k] nearest a,
  // a·x = b·x + (a − b)·x with (a − b)·x bounded over the box. Widened by slack_, far above the
  // rounding of these dot products (~1e-16 of the coordinates): the bound never excludes a
  // vertex, whatever a is.
  std::pair<double, double> span(const Node& c, const Vec3& a) const {
    const Vec3 centre = 0.5 * (c.box.lo + c.box.hi), half = 0.5 * (c.box.hi - c.box.lo);
    const double ac = a.dot(centre), ar = a.cwiseAbs().dot(half);
    size_t k = 0;
    double best = -1;
    for (size_t j = 0; j < 3; ++j)
      if (std::abs(a.dot(c.axes[j])) > best) best = std::abs(a.dot(c.axes[j])), k = j;
    const bool flip = a.dot(c.axes[k]) < 0;
    const Vec3 b = flip ? Vec3(-c.axes[k]) : c.axes[k];
    const double l = flip ? -c.shi[k] : c.slo[k], h = flip ? -c.slo[k] : c.shi[k];
    const Vec3 d = a - b;
    const double dc = d.dot(centre), dr = d.cwiseAbs().dot(half);
    return {std::max(ac - ar, l + dc - dr) - slack_, std::min(ac + ar, h + dc + dr) + slack_};
  }

  // Nodes whose oriented boxes show that no vertex of one comes near the other's.
  bool slabsSeparate(const Node& a, const Node& b) const {
    for (size_t k = 0; k < 3; ++k) {
      const auto [blo, bhi] = span(b, a.axes[k]);
      if (bhi < a.slo[k] || blo > a.shi[k]) return true;
      const auto [alo, ahi] = span(a, b.axes[k]);
      if (ahi < b.slo[k] || alo > b.shi[k]) return true;
    }
    return false;
  }

  // Triangle s wholly outside node b's oriented box.
  bool offSlab(int s, const Node& b) const {
    for (size_t k = 0; k < 3; ++k) {
      const auto [lo, hi] = triangleSpan(s, b.axes[k]);
      if (hi < b.slo[k] || lo > b.shi[k]) return true;
    }
    return false;
  }

  // Triangle t wholly, and certainly (by the orientation filter), on one side of s's plane.
  bool beyondPlane(int s, int t) const {
    const auto& S = m_.triangles[size_t(s)];
    const auto& T = m_.triangles[size_t(t)];
    const auto& P = m_.positions;
    int side = 0;
    for (int k = 0; k < 3; ++k) {
      const int o = orient3dFiltered(P[size_t(S[0])], P[size_t(S[1])], P[size_t(S[2])], P[size_t(T[size_t(k)])]);
      if (o == 0 || (side != 0 && o != side)) return false;
      side = o;
    }
    return true;
  }

  // Median split of the box centres along their widest spread; node boxes bottom-up.
  struct Item {
    Vec3 centre2;  // lo + hi of the triangle's box
    int t;
  };
  int build(std::vector<Item>& items, int begin, int end) {
    const int id = int(nodes_.size());
    nodes_.emplace_back();
    if (end - begin <= kLeaf) {
      Node& n = nodes_[size_t(id)];
      n.begin = begin;
      n.end = end;
      n.first = items[size_t(begin)].t;
      for (int i = begin; i < end; ++i) {
        order_[size_t(i)] = items[size_t(i)].t;
        n.box.add(boxes_[size_t(order_[size_t(i)])]);
        n.first = std::min(n.first, order_[size_t(i)]);
      }
      int big = order_[size_t(begin)];
      for (int i = begin; i < end; ++i) {
        const int t = order_[size_t(i)];
        const double area2 = twiceArea(t);
        if (area2 > n.largest) {
          n.largest = area2;
          big = t;
        }
      }
      n.axes = triangleAxes(big);
      for (int k = 0; k < 3; ++k) {
        n.slo[size_t(k)] = std::numeric_limits<double>::infinity();
        n.shi[size_t(k)] = -n.slo[size_t(k)];
        for (int i = begin; i < end; ++i) {
          const auto [lo, hi] = triangleSpan(order_[size_t(i)], n.axes[size_t(k)]);
          n.slo[size_t(k)] = std::min(n.slo[size_t(k)], lo);
          n.shi[size_t(k)] = std::max(n.shi[size_t(k)], hi);
        }
        n.slo[size_t(k)] -= slack_;
        n.shi[size_t(k)] += slack_;
      }
      for (int v : corners_[size_t(order_[size_t(begin)])]) {
        bool all = true;
        for (int i = begin + 1; i < end && all; ++i) all = has(order_[size_t(i)], v);
        if (all) {
          n.common = v;
          break;
        }
      }
      return id;
    }
    Box centres;
    for (int i = begin; i < end; ++i) centres.add(items[size_t(i)].centre2);
    int axis = 0;
    (centres.hi - centres.lo).maxCoeff(&axis);
    const int mid = begin + (end - begin) / 2;
    std::nth_element(items.begin() + begin, items.begin() + mid, items.begin() + end, [axis](const Item& s, const Item& t) {
      return s.centre2[axis] < t.centre2[axis] || (s.centre2[axis] == t.centre2[axis] && s.t < t.t);
    });
    const int l = build(items, begin, mid);
    const int r = build(items, mid, end);
    Node& n = nodes_[size_t(id)];
    n.left = l;
    n.right = r;
    n.box = nodes_[size_t(l)].box;
    n.box.add(nodes_[size_t(r)].box);
    {
      const Node &L = nodes_[size_t(l)], &R = nodes_[size_t(r)];
      const Node& big = L.largest >= R.largest ? L : R;
      n.largest = big.largest;
      n.axes = big.axes;
      for (size_t k = 0; k < 3; ++k) {
        const auto [llo, lhi] = span(L, n.axes[k]);
        const auto [rlo, rhi] = span(R, n.axes[k]);
        n.slo[k] = std::min(llo, rlo);
        n.shi[k] = std::max(lhi, rhi);
      }
    }
    n.common = nodes_[size_t(l)].common == nodes_[size_t(r)].common ? nodes_[size_t(l)].common : -1;
    n.first = std::min(nodes_[size_t(l)].first, nodes_[size_t(r)].first);
    return id;
  }

  void buildHierarchy() {
    const int nt = int(boxes_.size());
    std::vector<Item> items(static_cast<size_t>(nt));
    for (int t = 0; t < nt; ++t) items[size_t(t)] = Item{boxes_[size_t(t)].lo + boxes_[size_t(t)].hi, t};
    if (nt > 0) {
      nodes_.reserve(hierarchyNodeCount(nt));
      build(items, 0, nt);
    }
  }

  // One step of the search of task t: either pushes the node pairs below it onto `out`, or
  // (split_only) keeps a pair that has a leaf as it is.
  void step(Task t, std::vector<Task>& out, Found* f) {
    const Node* A = &nodes_[size_t(t.a)];
    // Every pair below has a first triangle ≥ the lower node's first: none can beat a pair found
    // with a smaller first triangle.
    const int first = std::min(A->first, nodes_[size_t(t.b)].first);
    if ((std::uint64_t(first) << 32) > (best_.load(std::memory_order_relaxed) | 0xffffffffu)) return;
    if (t.a == t.b) {
      if (A->common >= 0) return;  // every pair shares that vertex: the star pass has them
      if (A->leaf()) {
        if (!f) return out.push_back(t);
        for (int i = A->begin; i < A->end; ++i)
          for (int j = i + 1; j < A->end; ++j) leafPair(order_[size_t(i)], order_[size_t(j)], *f);
        return;
      }
      out.push_back({A->left, A->left, kAllSlots});
      out.push_back({A->right, A->right, kAllSlots});
      out.push_back({A->left, A->right, kAllSlots});
      return;
    }
    const Node* B = &nodes_[size_t(t.b)];
    if (!A->box.overlaps(B->box)) return;
    if (A->common >= 0 && A->common == B->common) return;
    if (slabsSeparate(*A, *B)) return;
    if (!A->leaf() && !B->leaf()) {
      if (A->box.size() >= B->box.size()) {
        out.push_back({A->left, t.b, kAllSlots});
        out.push_back({A->right, t.b, kAllSlots});
      } else {
        out.push_back({t.a, B->left, kAllSlots});
        out.push_back({t.a, B->right, kAllSlots});
      }
      return;
    }
    if (!f) return out.push_back(t);
    if (!A->leaf()) {
      std::swap(t.a, t.b);
      std::swap(A, B);
    }
    // A is a leaf: keep those of its triangles that reach into B's box and do not pass through
    // B's common vertex.
    unsigned mask = 0;
    for (int i = A->begin; i < A->end; ++i) {
      const unsigned bit = 1u << (i - A->begin);
      const int s = order_[size_t(i)];
      if ((t.mask & bit) && !(B->common >= 0 && has(s, B->common)) && boxes_[size_t(s)].overlaps(B->box) &&
          !offSlab(s, *B) && (!loose_[size_t(s)] || meetsBox(s, B->box)))
        mask |= bit;
    }
    if (mask == 0) return;
    if (!B->leaf()) {
      out.push_back({t.a, B->left, mask});
      out.push_back({t.a, B->right, mask});
      return;
    }
    for (int i = A->begin; i < A->end; ++i)
      if (mask & (1u << (i - A->begin)))
        for (int j = B->begin; j < B->end; ++j) leafPair(order_[size_t(i)], order_[size_t(j)], *f);
  }

  void leafPair(int s, int t, Found& f) {
    if (sharesAny(s, t) || !boxes_[size_t(s)].overlaps(boxes_[size_t(t)])) return;
    if (beyondPlane(s, t) || beyondPlane(t, s)) return;  // parallel slabs end here
    if (work_.fetch_add(1, std::memory_order_relaxed) > budget_) {
      aborted_.store(true, std::memory_order_relaxed);
      return;
    }
    const Box &bs = boxes_[size_t(s)], &bt = boxes_[size_t(t)];
    if ((loose_[size_t(s)] && !meetsBox(s, bt)) || (loose_[size_t(t)] && !meetsBox(t, bs))) return;
    consider(s, t, f);
  }

  void searchHierarchy(std::vector<Found>& found) {
    // Split the self-search of the root into independent node pairs, then search them in parallel.
    std::vector<Task> tasks{{0, 0, kAllSlots}}, next;
    for (int round = 0; round < 8 && tasks.size() < 4096; ++round) {
      next.clear();
      for (const Task& t : tasks) step(t, next, nullptr);
      tasks.swap(next);
    }
    std::vector<std::vector<Task>> stacks(found.size());
    parallelItems(tasks.size(), 1, found.size(), [&](size_t th, size_t i) {
      std::vector<Task>& stack = stacks[th];
      stack.assign(1, tasks[i]);
      while (!stack.empty() && !aborted_.load(std::memory_order_relaxed)) {
        const Task t = stack.back();
        stack.pop_back();
        step(t, stack, &found[th]);
      }
    });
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

  const TriangleMesh& m_;
  double tolerance_ = 0, slack_ = 0;
  std::atomic<std::uint64_t> best_{~std::uint64_t(0)};  // smallest intersecting pair found so far
  // Pairs sharing nothing whose boxes overlap, tested so far, and the most that are: long
  // parallel slabs across their boxes' diagonals (the flanks of a gear with 60 000 needle-thin
  // teeth) still overlap pairwise in any box hierarchy.
  std::atomic<long long> work_{0};
  std::atomic<bool> aborted_{false};
  long long budget_ = 0;

public:
  bool complete() const { return !aborted_.load(); }

private:
  std::vector<int> canon_, order_;
  std::vector<std::array<int, 3>> corners_;  // each triangle's corners as canonical vertex ids
  std::vector<Box> boxes_;
  std::vector<char> loose_;  // the triangle fills little of its box (see the constructor)
  std::vector<Node> nodes_;
};

}  // namespace

std::optional<SelfIntersection> findSelfIntersection(const TriangleMesh& mesh, double tolerance, bool* complete) {
  Finder f(mesh, tolerance);
  auto hit = f.run();
  if (complete) *complete = f.complete();
  return hit;
}

bool requireNoSelfIntersection(const TriangleMesh& mesh, const std::string& source, double tolerance,
                               const std::string& hint) {
  bool complete = true;
  const auto hit = findSelfIntersection(mesh, tolerance, &complete);
  if (!hit) return complete;
  char buf[160];
  std::snprintf(buf, sizeof buf, "the surface intersects itself near (%.6g, %.6g, %.6g)", hit->point.x(),
                hit->point.y(), hit->point.z());
  throw Error(source, std::string(buf) + " (not a simple polyhedron)" + hint);
}

}  // namespace dg
