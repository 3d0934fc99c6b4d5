// Point-on-face predicates (Thm 5.3.1, §6.4–6.8) against Boost.Geometry on hand-built models:
// prisms and frusta over random simple polygons with and without holes, non-convex, off-centre,
// moved rigidly and scaled, with the origin inside the solid.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <new>
#include <numbers>
#include <random>

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <boost/geometry/geometries/linestring.hpp>

#include "core/error.h"
#include "core/face_inclusion.h"

// Counts heap allocations so a test can assert that queries allocate nothing.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
static std::atomic<long> g_allocations{0};
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace bg = boost::geometry;
using BPoint = bg::model::d2::point_xy<double>;
using BPolygon = bg::model::polygon<BPoint>;
using BLine = bg::model::linestring<BPoint>;

namespace dg {
namespace {

using Ring2 = std::vector<Vec2>;

struct Shape {
  Ring2 outer;               // counter-clockwise
  std::vector<Ring2> holes;  // clockwise
};

BPolygon toBoost(const Ring2& outer, const std::vector<Ring2>& holes) {
  BPolygon poly;
  for (const Vec2& p : outer) poly.outer().push_back(BPoint(p.x(), p.y()));
  for (const Ring2& h : holes) {
    poly.inners().emplace_back();
    for (const Vec2& p : h) poly.inners().back().push_back(BPoint(p.x(), p.y()));
  }
  bg::correct(poly);
  return poly;
}

// A random star-shaped (hence simple), generally non-convex polygon, counter-clockwise.
Ring2 starPolygon(std::mt19937& rng, const Vec2& c, double rmin, double rmax, int n) {
  std::uniform_real_distribution<double> U(0, 1);
  // Sorted angles kept apart so no edge is tiny.
  std::vector<double> ang(n);
  for (int i = 0; i < n; ++i) ang[i] = (i + 0.25 + 0.5 * U(rng)) * 2 * std::numbers::pi / n;
  Ring2 r;
  for (double a : ang) {
    const double rad = rmin + (rmax - rmin) * U(rng);
    r.push_back(c + rad * Vec2(std::cos(a), std::sin(a)));
  }
  return r;
}

Ring2 convexPolygon(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> U(0, 1);
  Ring2 r;
  const double phase = U(rng);
  for (int i = 0; i < n; ++i) {
    const double a = (i + phase + 0.3 * U(rng)) * 2 * std::numbers::pi / n;
    r.push_back(Vec2(1.2 * std::cos(a), 0.8 * std::sin(a)));
  }
  return r;
}

double ringDistance(const Vec2& p, const Ring2& ring) {
  BLine ls;
  for (const Vec2& q : ring) ls.push_back(BPoint(q.x(), q.y()));
  ls.push_back(BPoint(ring[0].x(), ring[0].y()));
  return bg::distance(BPoint(p.x(), p.y()), ls);
}

Shape randomShape(std::mt19937& rng, bool allow_holes, bool convex = false) {
  std::uniform_real_distribution<double> U(0, 1);
  Shape s;
  s.outer = convex ? convexPolygon(rng, 3 + static_cast<int>(U(rng) * 9))
                   : starPolygon(rng, Vec2::Zero(), 0.4, 1.2, 4 + static_cast<int>(U(rng) * 14));
  if (!allow_holes) return s;
  const int nh = static_cast<int>(U(rng) * 4);
  const BPolygon outer = toBoost(s.outer, {});
  for (int tries = 0; tries < 200 && static_cast<int>(s.holes.size()) < nh; ++tries) {
    const Vec2 c(U(rng) * 1.6 - 0.8, U(rng) * 1.6 - 0.8);
    const double r = 0.04 + 0.12 * U(rng);
    Ring2 h = starPolygon(rng, c, 0.5 * r, r, 3 + static_cast<int>(U(rng) * 6));
    const BPolygon hp = toBoost(h, {});
    if (!bg::within(hp, outer)) continue;
    bool ok = true;
    for (const Vec2& p : h) ok = ok && ringDistance(p, s.outer) > 0.03;
    for (const Ring2& o : s.holes) {
      for (const Vec2& p : h) ok = ok && ringDistance(p, o) > 0.03;
      for (const Vec2& p : o) ok = ok && ringDistance(p, h) > 0.03;
      ok = ok && !bg::intersects(hp, toBoost(o, {}));
    }
    if (!ok) continue;
    std::reverse(h.begin(), h.end());
    s.holes.push_back(h);
  }
  return s;
}

struct Motion {
  Mat3 rot = Mat3::Identity();
  Vec3 trans = Vec3::Zero();
  double scale = 1;
  Vec3 apply(const Vec3& x) const { return scale * (rot * x) + trans; }
};

Motion randomMotion(std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  Motion m;
  Eigen::Quaterniond q(U(rng), U(rng), U(rng), U(rng));
  m.rot = q.normalized().toRotationMatrix();
  m.trans = Vec3(U(rng), U(rng), U(rng)) * 5;
  m.scale = std::exp(U(rng) * 3);
  return m;
}

// A solid as loops of vertex ids over positions in a "design" frame.
struct Solid {
  std::vector<Vec3> pos;
  std::vector<std::vector<std::vector<int>>> loops;  // per face: outer, holes
};

// Frustum over a shape: bottom at z0, top at z1 scaled by lambda about c (lambda = 1: prism).
Solid frustum(const Shape& s, double z0, double z1, double lambda, const Vec2& c) {
  Solid so;
  std::vector<const Ring2*> rings{&s.outer};
  for (const Ring2& h : s.holes) rings.push_back(&h);
  std::vector<std::vector<int>> bot(rings.size()), top(rings.size());
  for (size_t l = 0; l < rings.size(); ++l)
    for (const Vec2& p : *rings[l]) {
      bot[l].push_back(static_cast<int>(so.pos.size()));
      so.pos.push_back(Vec3(p.x(), p.y(), z0));
      top[l].push_back(static_cast<int>(so.pos.size()));
      const Vec2 q = c + lambda * (p - c);
      so.pos.push_back(Vec3(q.x(), q.y(), z1));
    }
  std::vector<std::vector<int>> top_face, bot_face;
  for (size_t l = 0; l < rings.size(); ++l) {
    top_face.push_back(top[l]);
    std::vector<int> b = bot[l];
    std::reverse(b.begin(), b.end());
    bot_face.push_back(b);
  }
  so.loops.push_back(bot_face);
  so.loops.push_back(top_face);
  for (size_t l = 0; l < rings.size(); ++l) {
    const int n = static_cast<int>(rings[l]->size());
    for (int i = 0; i < n; ++i) {
      const int j = (i + 1) % n;
      so.loops.push_back({{bot[l][i], bot[l][j], top[l][j], top[l][i]}});
    }
  }
  return so;
}

// Builds the DualModel by hand (faces, vertices, neighbours) with `origin` (design frame) as the
// model origin, after the motion.
DualModel modelFromSolid(const Solid& so, const Vec3& origin, const Motion& m = {}) {
  DualModel model;
  model.source = "hand-built";
  const Vec3 o = m.apply(origin);
  Vec3 lo = Vec3::Constant(1e300), hi = -lo;
  for (const Vec3& x : so.pos) {
    Vertex v;
    v.position = m.apply(x) - o;
    lo = lo.cwiseMin(v.position);
    hi = hi.cwiseMax(v.position);
    model.vertices.push_back(v);
  }
  model.diagonal = (hi - lo).norm();
  std::map<std::pair<int, int>, int> directed;
  for (size_t f = 0; f < so.loops.size(); ++f)
    for (const auto& loop : so.loops[f])
      for (size_t k = 0; k < loop.size(); ++k)
        directed[{loop[k], loop[(k + 1) % loop.size()]}] = static_cast<int>(f);
  for (size_t f = 0; f < so.loops.size(); ++f) {
    Face face;
    face.name = "F" + std::to_string(f);
    face.loops = so.loops[f];
    // Newell normal of the outer loop.
    Vec3 n = Vec3::Zero(), centre = Vec3::Zero();
    const auto& outer = face.loops[0];
    for (size_t k = 0; k < outer.size(); ++k) {
      const Vec3& a = model.vertices[outer[k]].position;
      const Vec3& b = model.vertices[outer[(k + 1) % outer.size()]].position;
      n += a.cross(b);
      centre += a;
    }
    face.normal = n.normalized();
    face.offset = face.normal.dot(centre / static_cast<double>(outer.size()));
    face.dual = dualPoint(face.normal, face.offset);
    face.sign = dualSign(face.offset);
    for (const auto& loop : face.loops) {
      std::vector<int> nb;
      for (size_t k = 0; k < loop.size(); ++k)
        nb.push_back(directed.at({loop[(k + 1) % loop.size()], loop[k]}));
      face.neighbors.push_back(nb);
    }
    model.faces.push_back(face);
  }
  return model;
}

// A point inside the shape at least `margin` from its boundary and from every edge line (so no
// side plane passes near it), else nullopt.
std::optional<Vec2> interiorPoint(std::mt19937& rng, const Shape& s, double margin) {
  std::uniform_real_distribution<double> U(-1.2, 1.2);
  const BPolygon poly = toBoost(s.outer, s.holes);
  for (int tries = 0; tries < 2000; ++tries) {
    const Vec2 p(U(rng), U(rng));
    if (!bg::within(BPoint(p.x(), p.y()), poly)) continue;
    bool ok = ringDistance(p, s.outer) > margin;
    for (const Ring2& h : s.holes) ok = ok && ringDistance(p, h) > margin;
    auto lines_clear = [&](const Ring2& r) {
      for (size_t k = 0; k < r.size(); ++k) {
        const Vec2 a = r[k], b = r[(k + 1) % r.size()];
        const Vec2 t = (b - a).normalized();
        if (std::abs(Vec2(t.y(), -t.x()).dot(p - a)) < margin) return false;
      }
      return true;
    };
    ok = ok && lines_clear(s.outer);
    for (const Ring2& h : s.holes) ok = ok && lines_clear(h);
    if (ok) return p;
  }
  return std::nullopt;
}

// Independent 2-D frame of a face for the oracle: u along the first edge, w = n × u.
struct OracleFace {
  Vec3 n, u, w, x0;
  std::vector<Ring2> rings;  // rings[0] outer, then holes
  BPolygon poly;
  Vec2 lo, hi;
  Vec2 to2(const Vec3& x) const { return Vec2((x - x0).dot(u), (x - x0).dot(w)); }
  Vec3 to3(const Vec2& p, double off = 0) const { return x0 + p.x() * u + p.y() * w + off * n; }
  double boundaryDistance(const Vec2& p) const {
    double d = 1e300;
    for (const Ring2& r : rings) d = std::min(d, ringDistance(p, r));
    return d;
  }
};

OracleFace oracleFace(const DualModel& model, int f) {
  const Face& face = model.faces[f];
  OracleFace o;
  o.n = face.normal;
  // On the plane of the dual point (CAD vertices may sit off it by the coplanarity tolerance).
  o.x0 = projectOntoPlane(model.vertices[face.loops[0][0]].position, face.dual);
  o.u = (model.vertices[face.loops[0][1]].position - o.x0).normalized();
  o.u = (o.u - o.u.dot(o.n) * o.n).normalized();
  o.w = o.n.cross(o.u);
  o.lo = Vec2::Constant(1e300);
  o.hi = -o.lo;
  for (const auto& loop : face.loops) {
    Ring2 r;
    for (int id : loop) {
      r.push_back(o.to2(model.vertices[id].position));
      o.lo = o.lo.cwiseMin(r.back());
      o.hi = o.hi.cwiseMax(r.back());
    }
    o.rings.push_back(r);
  }
  std::vector<Ring2> holes(o.rings.begin() + 1, o.rings.end());
  o.poly = toBoost(o.rings[0], holes);
  return o;
}

// A sample on or near a face, with what the oracle says about it.
struct Sample {
  Vec3 q;
  Vec2 p2;
  double plane_offset = 0;
  double boundary_distance = 0;
  bool within = false;
};

Sample sampleFace(std::mt19937& rng, const OracleFace& o, double diag, double ptol) {
  std::uniform_real_distribution<double> U(0, 1);
  Sample s;
  const double kind = U(rng);
  const Vec2 ext = o.hi - o.lo;
  if (kind < 0.5) {
    s.p2 = o.lo - 0.1 * ext + Vec2(U(rng) * 1.2 * ext.x(), U(rng) * 1.2 * ext.y());
  } else {
    const Ring2& r = o.rings[static_cast<size_t>(U(rng) * o.rings.size()) % o.rings.size()];
    const size_t k = static_cast<size_t>(U(rng) * r.size()) % r.size();
    const Vec2 a = r[k], b = r[(k + 1) % r.size()];
    // log-uniform offsets from 1e-12 to 1e-2 of the diagonal
    const double off = diag * std::pow(10.0, -12 + 10 * U(rng)) * (U(rng) < 0.5 ? -1 : 1);
    if (kind < 0.8) {
      const Vec2 t = (b - a).normalized();
      s.p2 = a + U(rng) * (b - a) + off * Vec2(t.y(), -t.x());
    } else {
      const double ang = U(rng) * 2 * std::numbers::pi;
      s.p2 = a + off * Vec2(std::cos(ang), std::sin(ang));
    }
  }
  const double pk = U(rng);
  if (pk < 0.1) s.plane_offset = (3 + 100 * U(rng)) * ptol * (U(rng) < 0.5 ? -1 : 1);
  else if (pk < 0.3) s.plane_offset = 0.3 * ptol * (2 * U(rng) - 1);
  s.q = o.to3(s.p2, s.plane_offset);
  s.boundary_distance = o.boundaryDistance(s.p2);
  s.within = bg::within(BPoint(s.p2.x(), s.p2.y()), o.poly);
  return s;
}

// Checks one verdict against the oracle; returns false (and reports) on a disagreement.
bool agrees(Inclusion v, const Sample& s, double ptol, double btol, std::string* why) {
  if (std::abs(s.plane_offset) > 2 * ptol) {
    if (v == Inclusion::OffPlane) return true;
    *why = "expected off-plane";
    return false;
  }
  if (std::abs(s.plane_offset) < 0.5 * ptol && v == Inclusion::OffPlane) {
    *why = "on the plane but reported off-plane";
    return false;
  }
  if (v == Inclusion::OffPlane) return true;  // band around the plane tolerance
  if (s.boundary_distance <= 0.5 * btol) {
    if (v == Inclusion::Boundary) return true;
    *why = "within the boundary tolerance but not reported as boundary";
    return false;
  }
  if (s.boundary_distance >= 2 * btol) {
    const Inclusion want = s.within ? Inclusion::Inside : Inclusion::Outside;
    if (v == want) return true;
    *why = std::string("expected ") + inclusionName(want);
    return false;
  }
  if (s.within ? v != Inclusion::Outside : v != Inclusion::Inside) return true;
  *why = "wrong side in the boundary band";
  return false;
}

struct TestSolid {
  Shape shape;
  Solid solid;
  Vec3 origin;
};

// A random frustum or prism with the origin strictly inside, off-centre.
TestSolid randomSolid(std::mt19937& rng, bool holes, bool convex) {
  std::uniform_real_distribution<double> U(0, 1);
  for (;;) {
    TestSolid t;
    t.shape = randomShape(rng, holes, convex);
    const auto o2 = interiorPoint(rng, t.shape, 0.02);
    if (!o2) continue;
    const double z0 = -0.2 - U(rng), z1 = 0.2 + U(rng);
    const double lambda = U(rng) < 0.4 ? 1.0 : 0.6 + 0.8 * U(rng);
    // Scaling about the origin's own (x, y) keeps it inside every slice.
    const Vec2 c = *o2;
    t.solid = frustum(t.shape, z0, z1, lambda, c);
    t.origin = Vec3(o2->x(), o2->y(), z0 + (z1 - z0) * (0.3 + 0.4 * U(rng)));
    // No face plane near the origin.
    const DualModel m = modelFromSolid(t.solid, t.origin);
    bool ok = true;
    for (const Face& f : m.faces) ok = ok && std::abs(f.offset) > 0.01;
    if (ok) return t;
  }
}

// ---------------------------------------------------------------------------------------------

TEST(FaceInclusion, FaceRotationPutsTheDualPointOnTheWAxis) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(-3, 3);
  std::vector<Vec3> duals{Vec3(0, 0, 2), Vec3(0, 0, -0.5), Vec3(1, 0, 0), Vec3(0, -1, 0),
                          Vec3(1e-300, 0, 1)};
  for (int i = 0; i < 200; ++i) duals.push_back(Vec3(U(rng), U(rng), U(rng)));
  for (const Vec3& a : duals) {
    double alpha = 0, beta = 0;
    const Mat3 r = faceRotation(a, &alpha, &beta);
    EXPECT_TRUE(r.allFinite());
    EXPECT_NEAR((r * r.transpose() - Mat3::Identity()).norm(), 0, 1e-14);
    EXPECT_NEAR(r.determinant(), 1, 1e-14);
    const Vec3 ra = r * a;
    EXPECT_NEAR(ra.x(), 0, 1e-14 * a.norm());
    EXPECT_NEAR(ra.y(), 0, 1e-14 * a.norm());
    EXPECT_NEAR(ra.z(), a.norm(), 1e-14 * a.norm());
    EXPECT_GE(beta, 0);
    EXPECT_LE(beta, std::numbers::pi);
    if (std::abs(a.x()) > 1e-3) {
      EXPECT_NEAR(std::tan(alpha), a.y() / a.x(), 1e-12 * (1 + std::abs(a.y() / a.x())));  // (6.4.1)
    }
    if (std::abs(a.z()) > 1e-3) {
      EXPECT_NEAR(std::tan(beta), std::hypot(a.x(), a.y()) / a.z(), 1e-10);  // (6.4.2)
    }
    // (6.6): a point's dual plane rotates with the point, so the predicate value is unchanged.
    const Vec3 q(U(rng), U(rng), U(rng));
    EXPECT_NEAR(rotatePointDual(r, q).dot(r * a), q.dot(a), 1e-12 * (1 + q.norm() * a.norm()));
  }
}

TEST(FaceInclusion, PerpendicularProjectionMatchesEigen) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> U(-3, 3);
  for (int i = 0; i < 500; ++i) {
    const Vec3 dual(U(rng), U(rng), U(rng)), v(U(rng), U(rng), U(rng));
    const Vec3 vp = projectOntoPlane(v, dual);
    // Oracle: Eigen's hyperplane n·x + off = 0 with n = P'/|P'|, off = −1/|P'|.
    const Eigen::Hyperplane<double, 3> h(dual.normalized(), -1.0 / dual.norm());
    EXPECT_NEAR((vp - h.projection(v)).norm(), 0, 1e-12 * (1 + v.norm()));
    EXPECT_NEAR(vp.dot(dual), 1.0, 1e-12 * (1 + v.norm() * dual.norm()));  // (5.3.1)
    EXPECT_NEAR((vp - v).cross(dual).norm(), 0, 1e-12 * (1 + v.norm()) * dual.norm());
  }
}

TEST(FaceInclusion, TwoDimensionalLineDuals) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-2, 2);
  for (int i = 0; i < 500; ++i) {
    const Vec2 a(U(rng), U(rng)), b(U(rng), U(rng)), o(U(rng), U(rng));
    const auto e = edgeLineDual(a, b);
    ASSERT_TRUE(e.has_value());
    EXPECT_NEAR(e->dot(a), 1, 1e-9);
    EXPECT_NEAR(e->dot(b), 1, 1e-9);
    const auto s = shiftLineDual(*e, o);
    const auto direct = edgeLineDual(a - o, b - o);
    if (s && direct && std::abs(1 - e->dot(o)) > 1e-3) {
      EXPECT_NEAR((*s - *direct).norm(), 0, 1e-8 * direct->norm());
    }
  }
  EXPECT_FALSE(edgeLineDual(Vec2(1, 1), Vec2(2, 2)).has_value());  // through the origin
  EXPECT_FALSE(edgeLineDual(Vec2(1, 1), Vec2(1, 1)).has_value());
  EXPECT_FALSE(shiftLineDual(Vec2(1, 0), Vec2(1, 5)).has_value());  // x = 1 through o
}

TEST(FaceInclusion, DualEdgeBoundariesOfSection67) {
  // Against the distance to the segment, for edges with the origin on either side.
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> U(-2, 2), U01(0, 1);
  int case2 = 0, case4 = 0, case4_both = 0, on = 0;
  for (int i = 0; i < 4000; ++i) {
    const Vec2 va(U(rng), U(rng)), vc(U(rng), U(rng));  // edge B from va to vc
    const Vec2 wa(U(rng), U(rng)), wc(U(rng), U(rng));  // other points of lines A and C
    const auto b = edgeLineDual(va, vc), a = edgeLineDual(wa, va), c = edgeLineDual(vc, wc);
    if (!a || !b || !c) continue;
    // Only well-posed: lines clear of the origin and bounding lines not nearly parallel to B.
    const Vec2 t = (vc - va).normalized();
    const Vec2 ta = (va - wa).normalized(), tc = (wc - vc).normalized();
    if (std::abs(t.x() * ta.y() - t.y() * ta.x()) < 0.2) continue;
    if (std::abs(t.x() * tc.y() - t.y() * tc.x()) < 0.2) continue;
    if (b->norm() > 5 || a->norm() > 5 || c->norm() > 5) continue;
    const double s = U01(rng) * 1.6 - 0.3;  // parameter along the edge
    const Vec2 p = va + s * (vc - va);
    const double tol = 1e-9;
    const double sa = b->y() * a->x() - b->x() * a->y(), sc = b->y() * c->x() - b->x() * c->y();
    (sa * sc > 0 ? case2 : case4)++;
    // (6.7.4) with the origin beyond both bounding lines: both A' and C' intersected.
    if (sa * sc < 0 && p.dot(*a) > 1 && p.dot(*c) > 1 && s > 0.01 && s < 0.99) ++case4_both;
    const double len = (vc - va).norm();
    const double along = s * len;
    if (along > 1e-3 && along < len - 1e-3) {
      EXPECT_TRUE(onDualEdge(*a, *b, *c, p, tol)) << i;
      ++on;
    } else if (along < -1e-3 || along > len + 1e-3) {
      EXPECT_FALSE(onDualEdge(*a, *b, *c, p, tol)) << i;
    }
    // Off the line: never on the edge.
    EXPECT_FALSE(onDualEdge(*a, *b, *c, p + 1e-3 * Vec2(t.y(), -t.x()), tol));
  }
  EXPECT_GT(case2, 100);  // both cases (6.7.2) and (6.7.4) exercised
  EXPECT_GT(case4, 100);
  EXPECT_GT(case4_both, 20);  // the sub-case (6.7.4) as printed gets wrong
  EXPECT_GT(on, 100);
}

// The general predicate against Boost.Geometry on every face of random solids.
TEST(FaceInclusion, RandomSolidsAgreeWithBoostGeometry) {
  std::mt19937 rng(5);
  long checked = 0, boundary = 0, inside = 0, offplane = 0, holes = 0;
  for (int s = 0; s < 36; ++s) {
    const TestSolid t = randomSolid(rng, /*holes=*/s % 3 != 0, /*convex=*/false);
    holes += static_cast<long>(t.shape.holes.size());
    const Motion m = s % 2 ? randomMotion(rng) : Motion{};
    const DualModel model = modelFromSolid(t.solid, t.origin, m);
    const FaceInclusion fi(model);
    const double ptol = fi.planeTolerance(), btol = fi.boundaryTolerance();
    for (int f = 0; f < static_cast<int>(model.faces.size()); ++f) {
      const OracleFace o = oracleFace(model, f);
      const int n = f < 2 ? 1500 : 150;  // caps carry the holes and the non-convexity
      for (int i = 0; i < n; ++i) {
        const Sample smp = sampleFace(rng, o, model.diagonal, ptol);
        const Inclusion v = fi.locate(f, smp.q);
        std::string why;
        ASSERT_TRUE(agrees(v, smp, ptol, btol, &why))
            << why << ": solid " << s << " face " << f << " got " << inclusionName(v)
            << " boundary distance " << smp.boundary_distance << " (tol " << btol << ")";
        ++checked;
        boundary += v == Inclusion::Boundary;
        inside += v == Inclusion::Inside;
        offplane += v == Inclusion::OffPlane;
      }
    }
  }
  EXPECT_GT(holes, 10);
  EXPECT_GT(boundary, checked / 20);
  EXPECT_GT(inside, checked / 10);
  EXPECT_GT(offplane, checked / 20);
}

// Thm 5.3.1 agrees with the general test on convex objects.
TEST(FaceInclusion, ConvexTheoremAgreesWithGeneralTest) {
  std::mt19937 rng(6);
  long compared = 0;
  for (int s = 0; s < 20; ++s) {
    const TestSolid t = randomSolid(rng, false, /*convex=*/true);
    const DualModel model = modelFromSolid(t.solid, t.origin, randomMotion(rng));
    for (const Face& f : model.faces) ASSERT_EQ(f.sign, 1);
    const FaceInclusion fi(model);
    const double ptol = fi.planeTolerance(), btol = fi.boundaryTolerance();
    std::vector<Vec3> duals;
    for (const Face& f : model.faces) duals.push_back(f.dual);
    for (int f = 0; f < static_cast<int>(model.faces.size()); ++f) {
      const OracleFace o = oracleFace(model, f);
      for (int i = 0; i < 300; ++i) {
        const Sample smp = sampleFace(rng, o, model.diagonal, ptol);
        const Inclusion general = fi.locate(f, smp.q);
        const Inclusion convex = locateOnConvexObjectFace(model, f, smp.q);
        const Inclusion convex_span = locateOnConvexObjectFace(duals, f, smp.q, ptol);
        if (std::abs(smp.plane_offset) > 2 * ptol) {
          EXPECT_EQ(convex, Inclusion::OffPlane);
          continue;
        }
        if (std::abs(smp.plane_offset) > 0.5 * ptol) continue;
        // The convex test's band is tol from the neighbour planes; compare clear of the bands.
        if (smp.boundary_distance > 100 * btol) {
          ASSERT_EQ(general, convex) << "solid " << s << " face " << f;
          ASSERT_EQ(convex, convex_span);
          ++compared;
        } else if (smp.boundary_distance < 0.1 * btol) {
          EXPECT_EQ(convex, Inclusion::Boundary);
        }
      }
    }
  }
  EXPECT_GT(compared, 5000);
}

// The per-face local variant on convex faces of non-convex objects (concave edges included).
TEST(FaceInclusion, LocalConvexFaceTestOnNonConvexObjects) {
  std::mt19937 rng(7);
  long compared = 0, concave_faces = 0;
  for (int s = 0; s < 20; ++s) {
    const TestSolid t = randomSolid(rng, true, false);
    const DualModel model = modelFromSolid(t.solid, t.origin, randomMotion(rng));
    const FaceInclusion fi(model);
    const double ptol = fi.planeTolerance(), btol = fi.boundaryTolerance();
    for (int f = 2; f < static_cast<int>(model.faces.size()); ++f) {  // the side quads
      const Face& face = model.faces[f];
      // Count faces that have a concave edge (a reflex corner of the shape or a hole wall).
      bool concave = false;
      const Vec3 nf = face.normal;
      for (size_t k = 0; k < 4; ++k) {
        const Vec3 a = model.vertices[face.loops[0][k]].position;
        const Vec3 b = model.vertices[face.loops[0][(k + 1) % 4]].position;
        concave = concave || model.faces[face.neighbors[0][k]].normal.dot(nf.cross(b - a)) > 0;
      }
      concave_faces += concave;
      const OracleFace o = oracleFace(model, f);
      for (int i = 0; i < 200; ++i) {
        const Sample smp = sampleFace(rng, o, model.diagonal, ptol);
        if (std::abs(smp.plane_offset) > 0.5 * ptol && std::abs(smp.plane_offset) < 2 * ptol)
          continue;
        const Inclusion local = locateOnConvexFaceLocal(model, f, smp.q);
        const Inclusion general = fi.locate(f, smp.q);
        if (general == Inclusion::OffPlane) {
          ASSERT_EQ(local, Inclusion::OffPlane);
          continue;
        }
        // The local band is tol/sin(dihedral) wide in the face plane: compare well clear of it.
        if (smp.boundary_distance > 1e4 * btol) {
          ASSERT_EQ(local, general) << "solid " << s << " face " << f;
          ++compared;
        }
      }
    }
    // The caps are non-convex (or have holes): the local test refuses them.
    bool cap_convex = t.shape.holes.empty();
    if (!cap_convex) {
      EXPECT_THROW(locateOnConvexFaceLocal(model, 1, Vec3::Zero()), Error);
    }
  }
  EXPECT_GT(compared, 5000);
  EXPECT_GT(concave_faces, 20);
}

// The literal projection (6.5.5)–(6.5.6) gives the same 2-D edge-line duals as the stable
// computation from the edge's vertices wherever it is well conditioned.
TEST(FaceInclusion, ProjectedDualEdgesMatchStableEdgeDuals) {
  std::mt19937 rng(8);
  long compared = 0, nulls = 0;
  for (int s = 0; s < 20; ++s) {
    const TestSolid t = randomSolid(rng, true, false);
    const DualModel model = modelFromSolid(t.solid, t.origin, randomMotion(rng));
    const FaceInclusion fi(model);
    for (int f = 0; f < static_cast<int>(model.faces.size()); ++f) {
      const FacePicture pic = fi.picture(f);
      const Face& face = model.faces[f];
      ASSERT_EQ(pic.vertices.size(), face.loops.size());
      for (size_t l = 0; l < face.loops.size(); ++l) {
        const size_t n = face.loops[l].size();
        for (size_t k = 0; k < n; ++k) {
          const Vec3& b = model.faces[face.neighbors[l][k]].dual;
          const auto c = projectEdgeDual(face.dual, b, pic.rotation);
          if (!c) {
            ++nulls;
            continue;
          }
          // Conditioning of (6.5.5): the dual edge must not be nearly parallel to the u–v plane.
          const Vec3 lw = pic.rotation * (b - face.dual);
          if (std::abs(lw.z()) < 0.05 * lw.norm()) continue;
          // In the foot-origin frame c·v = 1 at both ends of the edge ...
          const Vec2 v0 = pic.vertices[l][k] + pic.origin;
          const Vec2 v1 = pic.vertices[l][(k + 1) % n] + pic.origin;
          EXPECT_NEAR(c->dot(v0), 1, 1e-9);
          EXPECT_NEAR(c->dot(v1), 1, 1e-9);
          // ... and moved to the chosen origin it is the picture's edge dual.
          const auto shifted = shiftLineDual(*c, pic.origin);
          ASSERT_TRUE(shifted.has_value());
          EXPECT_NEAR((*shifted - pic.edge_duals[l][k]).norm(), 0,
                      1e-9 * pic.edge_duals[l][k].norm());
          ++compared;
        }
      }
      // The picture's vertices are those of the face, rotated: back to the model frame.
      for (size_t l = 0; l < face.loops.size(); ++l)
        for (size_t k = 0; k < face.loops[l].size(); ++k)
          EXPECT_NEAR((fi.fromFace2D(f, pic.vertices[l][k]) -
                       model.vertices[face.loops[l][k]].position).norm(),
                      0, 1e-12 * model.diagonal);
    }
  }
  EXPECT_GT(compared, 1000);
  EXPECT_EQ(nulls, 0);  // no neighbour is parallel or coplanar in these solids
}

// A rigid motion and a uniform scale of the solid leave every verdict unchanged.
TEST(FaceInclusion, VerdictsInvariantUnderRigidMotionAndScale) {
  std::mt19937 rng(9);
  long compared = 0;
  for (int s = 0; s < 12; ++s) {
    const TestSolid t = randomSolid(rng, true, false);
    const DualModel a = modelFromSolid(t.solid, t.origin);
    const Motion m = randomMotion(rng);
    const DualModel b = modelFromSolid(t.solid, t.origin, m);
    const FaceInclusion fa(a), fb(b);
    const double btol = fa.boundaryTolerance();
    for (int f = 0; f < static_cast<int>(a.faces.size()); ++f) {
      const OracleFace o = oracleFace(a, f);
      for (int i = 0; i < 300; ++i) {
        const Sample smp = sampleFace(rng, o, a.diagonal, fa.planeTolerance());
        // Clear of the tolerance bands, where rounding could decide either way.
        if (std::abs(smp.boundary_distance - btol) < 0.5 * btol) continue;
        if (std::abs(std::abs(smp.plane_offset) - fa.planeTolerance()) <
            0.5 * fa.planeTolerance())
          continue;
        // The same material point after the motion (the model frame moves with the origin).
        const Vec3 qb = m.scale * (m.rot * smp.q);
        ASSERT_EQ(fa.locate(f, smp.q), fb.locate(f, qb)) << "solid " << s << " face " << f;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 10000);
}

// Edge lines through the foot of the perpendicular: the literal projection has no answer there,
// the predicate moves its 2-D origin and still agrees with Boost.
TEST(FaceInclusion, EdgeLinesThroughTheProjectedOrigin) {
  // Quadrilateral (0,0),(2,0),(2,2),(−1,2); origin above (0, 0.5): on the side face y = 0 the foot
  // (0, 0, z) lies on the vertical edge line through (0, 0, ·).
  Shape shape;
  shape.outer = {Vec2(0, 0), Vec2(2, 0), Vec2(2, 2), Vec2(-1, 2)};
  const Solid so = frustum(shape, -1, 1, 1.0, Vec2::Zero());
  const Vec3 origin(0, 0.5, 0);
  std::mt19937 rng(10);
  for (int pass = 0; pass < 2; ++pass) {
    const Motion m = pass ? randomMotion(rng) : Motion{};
    const DualModel model = modelFromSolid(so, origin, m);
    const FaceInclusion fi(model);
    int moved = 0;
    for (int f = 0; f < static_cast<int>(model.faces.size()); ++f) {
      const FacePicture pic = fi.picture(f);
      EXPECT_TRUE(pic.rotation.allFinite());
      for (const auto& loop : pic.edge_duals)
        for (const Vec2& e : loop) EXPECT_TRUE(e.allFinite());
      EXPECT_GE(pic.clearance, kMinOriginClearance);
      if (!pic.origin_is_foot) ++moved;
      const OracleFace o = oracleFace(model, f);
      for (int i = 0; i < 2000; ++i) {
        const Sample smp = sampleFace(rng, o, model.diagonal, fi.planeTolerance());
        std::string why;
        const Inclusion v = fi.locate(f, smp.q);
        ASSERT_TRUE(agrees(v, smp, fi.planeTolerance(), fi.boundaryTolerance(), &why))
            << why << " face " << f;
      }
    }
    // The side face y = 0 (the first outer edge: face 2) has its vertical edge line through
    // the foot; the literal (6.5) projection of that edge has no finite answer.
    const Face& side = model.faces[2];
    const FacePicture pic = fi.picture(2);
    EXPECT_FALSE(pic.origin_is_foot);
    int nulls = 0;
    for (size_t k = 0; k < 4; ++k)
      nulls += !projectEdgeDual(side.dual, model.faces[side.neighbors[0][k]].dual, pic.rotation)
                    .has_value();
    EXPECT_EQ(nulls, 1);
    EXPECT_GE(moved, 1);
    // Points exactly on that edge line inside the face: boundary.
    const Vec3 a = model.vertices[side.loops[0][0]].position;
    const Vec3 b = model.vertices[side.loops[0][3]].position;  // the vertical edge at (0,0)
    for (int i = 0; i <= 10; ++i) EXPECT_EQ(fi.locate(2, a + (b - a) * (i / 10.0)), Inclusion::Boundary);
  }
}

// Degenerate configurations, exactly: the half-line through vertices, points on horizontal and
// vertical edges, on vertices; rectilinear faces with holes, checked in the dual frame itself.
TEST(FaceInclusion, DegenerateHalfLinesCountExactly) {
  Shape shape;
  // An axis-aligned "comb" with a hole: many vertices share x and y coordinates.
  shape.outer = {Vec2(-2, -1), Vec2(2, -1), Vec2(2, 1),  Vec2(1, 1),   Vec2(1, 0),
                 Vec2(0, 0),   Vec2(0, 1),  Vec2(-1, 1), Vec2(-1, 0.5), Vec2(-2, 0.5)};
  shape.holes = {{Vec2(-1.5, -0.5), Vec2(-1.5, 0), Vec2(-0.5, 0), Vec2(-0.5, -0.5)},
                 {Vec2(0.5, -0.5), Vec2(0.5, -0.2), Vec2(1.5, -0.2), Vec2(1.5, -0.5)}};
  const Solid so = frustum(shape, -1, 1, 1.0, Vec2::Zero());
  const DualModel model = modelFromSolid(so, Vec3(0.25, -0.75, 0.1));
  const FaceInclusion fi(model);
  long checked = 0, vertex_lines = 0;
  for (int f = 0; f < static_cast<int>(model.faces.size()); ++f) {
    const FacePicture pic = fi.picture(f);
    std::vector<Ring2> holes(pic.vertices.begin() + 1, pic.vertices.end());
    const BPolygon poly = toBoost(pic.vertices[0], holes);
    std::vector<double> xs, ys;
    for (const auto& loop : pic.vertices)
      for (const Vec2& v : loop) {
        xs.push_back(v.x());
        ys.push_back(v.y());
      }
    // Mid-values too, and beyond the face.
    const size_t nx = xs.size(), ny = ys.size();
    for (size_t i = 0; i + 1 < nx; ++i) xs.push_back(0.5 * (xs[i] + xs[i + 1]) + 0.013);
    for (size_t i = 0; i + 1 < ny; ++i) ys.push_back(0.5 * (ys[i] + ys[i + 1]) - 0.017);
    for (double x : xs)
      for (double y : ys) {
        const Vec2 p(x, y);
        const Inclusion v = fi.locate2D(f, p);
        const BPoint bp(x, y);
        const bool covered = bg::covered_by(bp, poly), within = bg::within(bp, poly);
        if (covered && !within) {
          ASSERT_EQ(v, Inclusion::Boundary) << "face " << f << " at " << x << ", " << y;
        } else {
          double dist = 1e300;
          for (const auto& loop : pic.vertices) dist = std::min(dist, ringDistance(p, loop));
          if (dist <= fi.boundaryTolerance()) {
            ASSERT_EQ(v, Inclusion::Boundary);
          } else {
            ASSERT_EQ(v, within ? Inclusion::Inside : Inclusion::Outside)
                << "face " << f << " at " << x << ", " << y;
          }
        }
        ++checked;
        for (size_t k = 0; k < nx; ++k) vertex_lines += x == xs[k];
      }
  }
  EXPECT_GT(checked, 2000);
  EXPECT_GT(vertex_lines, 2000);  // many half-lines pass exactly through vertices
}

// The trace: PI, the crossed edges, the count; and a configuration where (6.8.1) as printed
// misses the only crossing (the edge line separates P from the 2-D origin).
TEST(FaceInclusion, TraceRecordsTheJordanCount) {
  Shape shape;
  shape.outer = {Vec2(-1, -1), Vec2(1, -1), Vec2(3, 1), Vec2(1.5, 3.5), Vec2(0.5, 0.5),
                 Vec2(-1, 0.5)};
  const Solid so = frustum(shape, -1, 2, 1.0, Vec2::Zero());
  const DualModel model = modelFromSolid(so, Vec3(0, 0, 0));
  InclusionOptions opt;
  opt.foot_clearance = 0.01;  // keep the thesis's origin (the foot) for this face
  const FaceInclusion fi(model, opt);
  const int top = 1;
  const FacePicture pic = fi.picture(top);
  ASSERT_TRUE(pic.origin_is_foot);
  ASSERT_NEAR(pic.rotation.norm(), std::sqrt(3.0), 1e-15);  // the identity: top face ⟂ z
  InclusionTrace tr;
  const Vec3 q(1.2, 1.3, 2.0);
  EXPECT_EQ(fi.locate(top, q, tr), Inclusion::Inside);
  EXPECT_EQ(tr.verdict, Inclusion::Inside);
  EXPECT_EQ(tr.count, 1);
  EXPECT_EQ(tr.direction, 1);
  EXPECT_NEAR((tr.point2 - Vec2(1.2, 1.3)).norm(), 0, 1e-15);
  int crossed = 0;
  for (const auto& c : tr.candidates) {
    if (!c.crossed) continue;
    ++crossed;
    // The line 3x − y = 1 (edge (1.5,3.5) → (0.5,0.5), index 3) crossed at (1.2, 2.6) ...
    EXPECT_EQ(c.edge, 3);
    EXPECT_NEAR((c.crossing - Vec2(1.2, 2.6)).norm(), 0, 1e-12);
    EXPECT_NEAR((pic.edge_duals[0][3] - Vec2(3, -1)).norm(), 0, 1e-12);
    // ... but p·e − 1 = 1.3 > 0: outside the set PI as (6.8.1) prints it.
    EXPECT_FALSE(c.printed_set);
  }
  EXPECT_EQ(crossed, 1);
  // Count parity = verdict and consistency with the untraced query, for many points.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1.5, 3.5);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(U(rng), U(rng), 2.0);
    const Inclusion v = fi.locate(top, p, tr);
    ASSERT_EQ(v, fi.locate(top, p));
    if (v == Inclusion::Boundary) {
      EXPECT_GE(tr.boundary_edge, 0);
      continue;
    }
    int n = 0;
    for (const auto& c : tr.candidates) n += c.crossed;
    EXPECT_EQ(n, tr.count);
    EXPECT_EQ(v == Inclusion::Inside, tr.count % 2 == 1);
  }
  EXPECT_EQ(fi.locate(top, Vec3(0, 0, 2.5), tr), Inclusion::OffPlane);
  EXPECT_NEAR(tr.plane_distance, 0.5, 1e-15);
}

// locate() promises no allocation (core/face_inclusion.h); its speed is a benchmark's business.
TEST(FaceInclusion, QueriesDoNotAllocate) {
  std::mt19937 rng(12);
  const TestSolid t = randomSolid(rng, true, false);
  const DualModel model = modelFromSolid(t.solid, t.origin, randomMotion(rng));
  const FaceInclusion fi(model);
  std::vector<Vec3> qs;
  std::vector<int> fs;
  std::vector<OracleFace> oracles;
  for (int f = 0; f < static_cast<int>(model.faces.size()); ++f)
    oracles.push_back(oracleFace(model, f));
  for (int i = 0; i < 200000; ++i) {
    const int f = i % static_cast<int>(model.faces.size());
    const OracleFace& o = oracles[f];
    const Vec2 ext = o.hi - o.lo;
    std::uniform_real_distribution<double> U(0, 1);
    qs.push_back(o.to3(o.lo + Vec2(U(rng) * ext.x(), U(rng) * ext.y())));
    fs.push_back(f);
  }
  const long before = g_allocations.load();
  long on = 0;
  for (size_t i = 0; i < qs.size(); ++i) on += fi.onFace(fs[i], qs[i]);
  EXPECT_EQ(g_allocations.load(), before);
  EXPECT_GT(on, 0);
}

TEST(FaceInclusion, OneOffCallMatchesTheClass) {
  std::mt19937 rng(13);
  const TestSolid t = randomSolid(rng, true, false);
  const DualModel model = modelFromSolid(t.solid, t.origin, randomMotion(rng));
  const FaceInclusion fi(model);
  for (int f = 0; f < static_cast<int>(model.faces.size()); ++f) {
    const OracleFace o = oracleFace(model, f);
    const FaceInclusion one(model, f, InclusionOptions{});
    if (f > 0) {
      EXPECT_THROW(one.locate(0, Vec3::Zero()), Error);
    }
    for (int i = 0; i < 50; ++i) {
      const Sample smp = sampleFace(rng, o, model.diagonal, fi.planeTolerance());
      InclusionTrace tr;
      EXPECT_EQ(locateOnFace(model, f, smp.q), fi.locate(f, smp.q));
      EXPECT_EQ(locateOnFace(model, f, smp.q, {}, &tr), fi.locate(f, smp.q));
      EXPECT_EQ(tr.verdict, fi.locate(f, smp.q));
    }
  }
}

TEST(FaceInclusion, BadInputIsRefused) {
  std::mt19937 rng(14);
  const TestSolid t = randomSolid(rng, false, false);
  const DualModel good = modelFromSolid(t.solid, t.origin);
  {
    DualModel m = good;
    m.faces[3].loops[0].resize(2);
    EXPECT_THROW(FaceInclusion{m}, Error);
  }
  {
    DualModel m = good;
    m.faces[0].loops[0][0] = 100000;
    EXPECT_THROW(FaceInclusion{m}, Error);
  }
  {
    DualModel m = good;
    m.faces[1].dual = Vec3::Zero();
    try {
      FaceInclusion fi(m);
      FAIL() << "a zero dual point was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("hand-built"), std::string::npos);
    }
  }
  const FaceInclusion fi(good);
  EXPECT_THROW(fi.locate(-1, Vec3::Zero()), Error);
  EXPECT_THROW(fi.locate(static_cast<int>(good.faces.size()), Vec3::Zero()), Error);
  EXPECT_THROW(locateOnConvexObjectFace(good, 99999, Vec3::Zero()), Error);
  const Vec3 nan(std::nan(""), 0, 0);
  EXPECT_EQ(fi.locate(0, nan), Inclusion::OffPlane);
  EXPECT_EQ(fi.locate2D(0, Vec2(std::nan(""), 0)), Inclusion::Outside);
}

}  // namespace
}  // namespace dg

namespace dg {
namespace {

// Under the sanitizers (CI's second pass) a twentieth of the points, and of the counts the test
// demands: the same code paths, in minutes rather than tens of minutes.
#if defined(__SANITIZE_ADDRESS__)
constexpr int kSampleDivisor = 20;
#else
constexpr int kSampleDivisor = 1;
#endif

// Every face of the corpus CAD parts (closed STL parts and the tube with annular faces): random
// points near and on each face agree with Boost.Geometry on the face's polygon with holes.
TEST(FaceInclusion, CorpusFacesAgreeWithBoostGeometry) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(DUALGRASP_CORPUS_DIR) / "trimesh";
  if (!fs::exists(dir)) GTEST_SKIP() << "corpus not found at " << dir;
  const std::vector<std::string> files = {
      "20mm-xyz-cube.stl", "7_8ths_cube.stl",  "ADIS16480.STL",   "angle_block.STL",
      "box.STL",           "featuretype.STL",  "idler_riser.STL", "large_block.STL",
      "octagonal_pocket.stl", "plate_holes.STL", "tube.obj"};
  std::mt19937 rng(15);
  long faces = 0, with_holes = 0, checked = 0, boundary = 0, inside = 0, invalid = 0;
  long moved = 0, projected = 0, ill_conditioned = 0, local_faces = 0, local_checked = 0;
  double min_clearance = 1e300, query_ns = 0, max_line_gap = 0;
  long timed = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    const DualModel model = loadDualModel((dir / file).string());
    const FaceInclusion fi(model);
    const double ptol = fi.planeTolerance(), btol = fi.boundaryTolerance();
    long file_checked = 0;
    for (int f = 0; f < static_cast<int>(model.faces.size()); ++f) {
      const OracleFace o = oracleFace(model, f);
      std::string reason;
      if (!bg::is_valid(o.poly, reason)) {
        ++invalid;
        ADD_FAILURE() << "face " << model.faces[f].name << ": Boost says " << reason;
        continue;
      }
      ++faces;
      with_holes += model.faces[f].loops.size() > 1;
      // The picture: finite, origin clear of every edge line; (6.5) agrees where conditioned.
      const FacePicture pic = fi.picture(f);
      moved += !pic.origin_is_foot;
      min_clearance = std::min(min_clearance, pic.clearance);
      ASSERT_GE(pic.clearance, kMinOriginClearance);
      const Face& face = model.faces[f];
      for (size_t l = 0; l < face.loops.size(); ++l)
        for (size_t k = 0; k < face.loops[l].size(); ++k) {
          ASSERT_TRUE(pic.edge_duals[l][k].allFinite());
          const Vec3& b = model.faces[face.neighbors[l][k]].dual;
          const Vec3 lw = pic.rotation * (b - face.dual);
          const auto c = projectEdgeDual(face.dual, b, pic.rotation);
          if (!c || std::abs(lw.z()) < 0.05 * lw.norm() || lw.norm() < 0.05 * face.dual.norm()) {
            ++ill_conditioned;
            continue;
          }
          // Real vertices sit off the fitted planes by up to the coplanarity tolerance, so the
          // planes' intersection line (6.5) and the line through the vertices differ by about
          // that much: compare as distances of the edge's ends from the projected line.
          const size_t n = face.loops[l].size();
          for (const Vec2& v : {pic.vertices[l][k], pic.vertices[l][(k + 1) % n]}) {
            const double dist = std::abs(c->dot(v + pic.origin) - 1) / c->norm();
            max_line_gap = std::max(max_line_gap, dist / model.diagonal);
            EXPECT_LT(dist, 1e-5 * model.diagonal) << "face " << face.name << " edge " << k;
          }
          ++projected;
        }
      const int n = (model.faces[f].loops.size() > 1 ? 3000 : 1000) / kSampleDivisor;
      // Convex single-loop faces also go through the local test (concave edges included).
      bool local = false;
      if (face.loops.size() == 1) {
        try {
          locateOnConvexFaceLocal(model, f, o.x0);
          local = true;
          ++local_faces;
        } catch (const Error&) {
        }
      }
      for (int i = 0; i < n; ++i) {
        const Sample smp = sampleFace(rng, o, model.diagonal, ptol);
        const Inclusion v = fi.locate(f, smp.q);
        if (local && std::abs(smp.plane_offset) < 0.5 * ptol &&
            smp.boundary_distance > 1e4 * btol) {
          ASSERT_EQ(locateOnConvexFaceLocal(model, f, smp.q), v) << "face " << face.name;
          ++local_checked;
        }
        std::string why;
        ASSERT_TRUE(agrees(v, smp, ptol, btol, &why))
            << why << ": face " << model.faces[f].name << " got " << inclusionName(v)
            << " boundary distance " << smp.boundary_distance << " (tol " << btol << ")";
        boundary += v == Inclusion::Boundary;
        inside += v == Inclusion::Inside;
        ++file_checked;
      }
    }
    checked += file_checked;
    // Query speed on this part: points spread over each face's bounding box.
    std::vector<std::pair<int, Vec3>> queries;
    std::uniform_real_distribution<double> U(-0.1, 1.1);
    for (int i = 0; i < 20000; ++i) {
      const int f = static_cast<int>(rng() % model.faces.size());
      const FacePicture pic = fi.picture(f);
      Vec2 lo = Vec2::Constant(1e300), hi = -lo;
      for (const Vec2& v : pic.vertices[0]) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
      queries.push_back({f, fi.fromFace2D(f, lo + Vec2(U(rng) * (hi - lo).x(), U(rng) * (hi - lo).y()))});
    }
    const auto q0 = std::chrono::steady_clock::now();
    long on = 0;
    for (const auto& [f, q] : queries) on += fi.onFace(f, q);
    query_ns += std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - q0).count();
    timed += static_cast<long>(queries.size());
    EXPECT_GT(on, 0);
    std::printf("%-22s %5zu faces %8ld points\n", file.c_str(), model.faces.size(), file_checked);
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("corpus: %ld faces (%ld with holes), %ld points, %.1f s; %.1f ns/query\n", faces,
              with_holes, checked, s, query_ns / timed);
  std::printf("2-D origin moved off the foot on %ld faces, min clearance %.3g of the face size; "
              "(6.5) projection compared on %ld edges (largest gap %.2g of the diagonal), %ld "
              "ill-conditioned skipped\n",
              moved, min_clearance, projected, max_line_gap, ill_conditioned);
  std::printf("local convex-face test compared on %ld faces, %ld points\n", local_faces,
              local_checked);
  EXPECT_GT(projected, 1000);
  EXPECT_GT(local_checked, 100000 / kSampleDivisor);
  EXPECT_EQ(invalid, 0);
  EXPECT_GT(with_holes, 20);
  EXPECT_GT(boundary, checked / 20);
  EXPECT_GT(inside, checked / 10);
}

}  // namespace
}  // namespace dg

namespace dg {
namespace {

// Thm 5.3.1 agrees with the general test on the convex models of the corpus.
TEST(FaceInclusion, CorpusConvexModelsAgreeWithTheorem531) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(DUALGRASP_CORPUS_DIR);
  if (!fs::exists(dir / "MANIFEST.tsv")) GTEST_SKIP() << "corpus not found at " << dir;
  const std::vector<std::string> files = {
      "trimesh/large_block.STL", "geomview/dodec.off", "geomview/icosa.off",
      "hart-polyhedra/truncated_octahedron.off", "hart-polyhedra/snub_cuboctahedron.off",
      "hart-polyhedra/tetrakishexahedron.off", "libigl-tutorial-data/cube.obj"};
  std::mt19937 rng(16);
  long compared = 0;
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    const DualModel model = loadDualModel((dir / file).string());
    ASSERT_TRUE(model.convex);
    const FaceInclusion fi(model);
    for (int f = 0; f < static_cast<int>(model.faces.size()); ++f) {
      const OracleFace o = oracleFace(model, f);
      for (int i = 0; i < 500; ++i) {
        const Sample smp = sampleFace(rng, o, model.diagonal, fi.planeTolerance());
        if (std::abs(smp.plane_offset) > 0.5 * fi.planeTolerance()) continue;
        if (smp.boundary_distance < 1e4 * fi.boundaryTolerance()) continue;
        ASSERT_EQ(locateOnConvexObjectFace(model, f, smp.q), fi.locate(f, smp.q))
            << "face " << model.faces[f].name;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 10000);
}

}  // namespace
}  // namespace dg
