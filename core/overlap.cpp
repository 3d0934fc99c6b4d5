#include "core/overlap.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "core/error.h"
#include "core/polygon_boolean.h"

namespace dg {

namespace {

// Face f as a Boost polygon in the plane frame of `op`, each vertex projected onto face i's
// plane along its normal ((5.3.1)–(5.3.5): V_p = V + s·P' with s = (1 − P'·V)/|P'|²).
BgPolygon facePolygon(const DualModel& m, int f, const OverlapPolygon& op, const Vec3& dual_i) {
  BgPolygon poly;
  const Face& F = m.faces[f];
  for (size_t l = 0; l < F.loops.size(); ++l) {
    std::vector<BgPoint> ring;
    for (int v : F.loops[l]) {
      Vec2 p = op.to2d(projectOntoPlane(m.vertices[v].position, dual_i));
      // On a grid of 1/16 of the contact tolerance: Boost.Geometry's answer for touching or
      // collinear edges turns on the last bits, which a rigid motion of the input changes; on
      // the grid the same part gives the same coordinates wherever it sits.
      const double g = op.grid;
      if (g > 0) p = Vec2(std::round(p.x() / g) * g, std::round(p.y() / g) * g);
      ring.push_back(BgPoint(p.x(), p.y()));
    }
    ring.push_back(ring.front());
    if (l == 0) {
      poly.outer().assign(ring.begin(), ring.end());
    } else {
      poly.inners().emplace_back(ring.begin(), ring.end());
    }
  }
  bg::correct(poly);  // orientation: face j's loops run the other way about n_i
  return poly;
}

std::vector<Vec2> ringToLoop(const auto& ring, bool outer) {
  std::vector<Vec2> out;
  for (size_t k = 0; k + 1 < ring.size(); ++k) out.push_back(Vec2(bg::get<0>(ring[k]), bg::get<1>(ring[k])));
  // Boost's rings are clockwise outside, counter-clockwise in holes; ours are the reverse.
  std::reverse(out.begin(), out.end());
  (void)outer;
  return out;
}

// Drops what the boolean leaves from edges that coincide up to rounding: vertices within tol of
// the previous one and vertices within tol of the line through their neighbours. Without this,
// the vertex count — hence the pseudo-centre (7.2.3) — would depend on rounding.
std::vector<Vec2> cleanLoop(std::vector<Vec2> loop, double tol) {
  for (bool changed = true; changed && loop.size() >= 3;) {
    changed = false;
    for (size_t k = 0; k < loop.size() && loop.size() >= 3; ++k) {
      const Vec2& a = loop[(k + loop.size() - 1) % loop.size()];
      const Vec2& p = loop[k];
      const Vec2& b = loop[(k + 1) % loop.size()];
      Vec2 ab = b - a;
      double off = ab.norm() > 0 ? std::abs(ab.x() * (p - a).y() - ab.y() * (p - a).x()) / ab.norm() : (p - a).norm();
      if ((p - a).norm() <= tol || off <= tol) {
        loop.erase(loop.begin() + long(k));
        changed = true;
        break;
      }
    }
  }
  return loop;
}

BgPolygon toBg(const PlanePolygon& p) {
  BgPolygon poly;
  for (size_t l = 0; l < p.loops.size(); ++l) {
    std::vector<BgPoint> ring;
    for (const Vec2& q : p.loops[l]) ring.push_back(BgPoint(q.x(), q.y()));
    ring.push_back(ring.front());
    if (l == 0) poly.outer().assign(ring.begin(), ring.end());
    else poly.inners().emplace_back(ring.begin(), ring.end());
  }
  bg::correct(poly);
  return poly;
}

double segmentDistance(const Vec2& p, const Vec2& a, const Vec2& b, Vec2* closest) {
  Vec2 ab = b - a;
  double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  Vec2 c = a + t * ab;
  if (closest) *closest = c;
  return (p - c).norm();
}

}  // namespace

std::vector<std::vector<Vec3>> OverlapPolygon::loops3d() const {
  std::vector<std::vector<Vec3>> out;
  for (const PlanePolygon& piece : pieces)
    for (const auto& loop : piece.loops) {
      std::vector<Vec3> l;
      for (const Vec2& p : loop) l.push_back(to3d(p));
      out.push_back(std::move(l));
    }
  return out;
}

std::vector<Vec2> OverlapPolygon::vertices() const {
  std::vector<Vec2> out;
  for (const PlanePolygon& piece : pieces)
    for (const auto& loop : piece.loops) out.insert(out.end(), loop.begin(), loop.end());
  return out;
}

bool OverlapPolygon::contains(const Vec2& p, double margin) const {
  for (const PlanePolygon& piece : pieces) {
    BgPolygon poly = toBg(piece);
    BgPoint q(p.x(), p.y());
    if (!bg::covered_by(q, poly)) continue;
    if (margin <= 0) return true;
    bool clear = true;
    for (const auto& loop : piece.loops)
      for (size_t k = 0; k < loop.size() && clear; ++k)
        clear = segmentDistance(p, loop[k], loop[(k + 1) % loop.size()], nullptr) >= margin;
    if (clear) return true;
  }
  return false;
}

Vec2 OverlapPolygon::nearestPoint(const Vec2& p) const {
  if (contains(p)) return p;
  Vec2 best = p;
  double bd = std::numeric_limits<double>::infinity();
  for (const PlanePolygon& piece : pieces)
    for (const auto& loop : piece.loops)
      for (size_t k = 0; k < loop.size(); ++k) {
        Vec2 c;
        double d = segmentDistance(p, loop[k], loop[(k + 1) % loop.size()], &c);
        if (d < bd) {
          bd = d;
          best = c;
        }
      }
  return best;
}

OverlapPolygon overlapPolygon(const DualModel& m, int fi, int fj) {
  const int nf = int(m.faces.size());
  if (fi < 0 || fj < 0 || fi >= nf || fj >= nf || fi == fj) throw Error(m.source, "bad face pair for the overlap polygon");
  OverlapPolygon op;
  op.fi = fi;
  op.fj = fj;
  const Face& Fi = m.faces[fi];
  op.normal = Fi.normal;
  op.origin = Fi.offset * Fi.normal;  // the foot of the perpendicular from the origin
  // u along face i's first loop edge: a direction of the part, not of the model frame.
  {
    const auto& l0 = Fi.loops.empty() ? std::vector<int>{} : Fi.loops[0];
    Vec3 e = l0.size() >= 2 ? Vec3(m.vertices[size_t(l0[1])].position - m.vertices[size_t(l0[0])].position) : Vec3::Zero();
    e -= e.dot(Fi.normal) * Fi.normal;
    op.u = e.norm() > 0 ? Vec3(e.normalized())
                        : Vec3((std::abs(Fi.normal.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(Fi.normal).normalized());
  }
  op.v = Fi.normal.cross(op.u);
  op.grid = m.tolerances.on_plane * m.diagonal / 16;
  BgPolygon pi = facePolygon(m, fi, op, Fi.dual);
  BgPolygon pj = facePolygon(m, fj, op, Fi.dual);
  BgMulti out;
  bg::intersection(pi, pj, out);
  const double tol = m.tolerances.on_plane * m.diagonal;
  const double min_area = tol * tol;
  for (const BgPolygon& poly : out) {
    double a = bg::area(poly);  // positive for Boost's clockwise outer rings
    if (std::abs(a) <= min_area) continue;
    // A sliver no wider than the contact tolerance is two edges that touch, not an overlap: its
    // area is the input's rounding times its length, so only its width can decide it the same
    // way wherever the part sits in its file.
    if (2 * std::abs(a) <= tol * bg::perimeter(poly)) continue;
    PlanePolygon piece;
    piece.loops.push_back(cleanLoop(ringToLoop(poly.outer(), true), tol));
    if (piece.loops[0].size() < 3) continue;
    for (const auto& inner : poly.inners()) {
      auto l = cleanLoop(ringToLoop(inner, false), tol);
      if (l.size() >= 3) piece.loops.push_back(std::move(l));
    }
    op.area += std::abs(a);
    op.pieces.push_back(std::move(piece));
  }
  // Boost starts each ring wherever its sweep did, which depends on the coordinates. Start every
  // loop at the vertex nearest face i's first vertex (then its second), so the loops — and the
  // grasp points taken from them — follow the model, not the frame.
  const Vec2 r0 = op.to2d(m.vertices[Fi.loops[0][0]].position);
  const Vec2 r1 = op.to2d(m.vertices[Fi.loops[0][1 % Fi.loops[0].size()]].position);
  const double tie = tol;  // distances equal up to the input's rounding tie
  for (PlanePolygon& piece : op.pieces)
    for (auto& loop : piece.loops) {
      size_t best = 0;
      for (size_t k = 1; k < loop.size(); ++k) {
        double dk = (loop[k] - r0).norm(), db = (loop[best] - r0).norm();
        if (dk < db - tie || (dk <= db + tie && (loop[k] - r1).norm() < (loop[best] - r1).norm() - tie)) best = k;
      }
      std::rotate(loop.begin(), loop.begin() + long(best), loop.end());
    }
  // Pieces in a fixed order too: by their first vertex's distance to the reference.
  std::stable_sort(op.pieces.begin(), op.pieces.end(), [&](const PlanePolygon& x, const PlanePolygon& y) {
    return (x.loops[0][0] - r0).norm() < (y.loops[0][0] - r0).norm() - tie;
  });
  return op;
}

std::vector<Vec3> overlapVertexSet(const DualModel& m, const FaceInclusion& inc, int fi, int fj) {
  const Face& Fi = m.faces[fi];
  OverlapPolygon frame;  // only for its plane frame
  frame.normal = Fi.normal;
  frame.origin = Fi.offset * Fi.normal;
  frame.u = (std::abs(Fi.normal.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(Fi.normal).normalized();
  frame.v = Fi.normal.cross(frame.u);
  const double tol = inc.boundaryTolerance();
  std::vector<Vec3> out;
  auto add = [&](const Vec3& p) {
    for (const Vec3& q : out)
      if ((p - q).norm() <= 10 * tol) return;
    out.push_back(p);
  };
  // The edges of both faces as segments in face i's plane, with the 2-D dual point of each
  // edge line about the plane's origin (the foot of the perpendicular, §6.5).
  struct Seg {
    Vec2 a, b;
  };
  auto segments = [&](int f) {
    std::vector<Seg> s;
    for (const auto& loop : m.faces[f].loops)
      for (size_t k = 0; k < loop.size(); ++k)
        s.push_back({frame.to2d(projectOntoPlane(m.vertices[loop[k]].position, Fi.dual)),
                     frame.to2d(projectOntoPlane(m.vertices[loop[(k + 1) % loop.size()]].position, Fi.dual))});
    return s;
  };
  const std::vector<Seg> si = segments(fi), sj = segments(fj);
  // A crossing of two edge lines c1·p = 1, c2·p = 1 is the dual of the line through the dual
  // points c1, c2 (§7.1.3); kept when it lies within both segments. Lines through the 2-D origin
  // have no dual point: their crossing is found from the other line's dual and the direction.
  for (const Seg& e : si)
    for (const Seg& g : sj) {
      Vec2 d1 = e.b - e.a, d2 = g.b - g.a;
      double den = d1.x() * d2.y() - d1.y() * d2.x();
      if (std::abs(den) <= 1e-12 * d1.norm() * d2.norm()) continue;  // parallel: shared ends are vertices
      std::optional<Vec2> c1 = edgeLineDual(e.a, e.b), c2 = edgeLineDual(g.a, g.b);
      Vec2 p;
      if (c1 && c2) {
        Eigen::Matrix2d A;
        A.row(0) = c1->transpose();
        A.row(1) = c2->transpose();
        p = A.partialPivLu().solve(Vec2(1, 1));
      } else {
        Vec2 w = g.a - e.a;
        double t = (w.x() * d2.y() - w.y() * d2.x()) / den;
        p = e.a + t * d1;
      }
      Vec2 c;
      if (segmentDistance(p, e.a, e.b, &c) <= tol && segmentDistance(p, g.a, g.b, &c) <= tol) add(frame.to3d(p));
    }
  // Vertices of one face on the other (the projected point tested on the face, §6.8).
  for (int v : m.faceVertices(fi)) {
    Vec3 q = m.vertices[v].position;
    if (isOnFace(inc.locate(fj, projectOntoPlane(q, m.faces[fj].dual)))) add(projectOntoPlane(q, Fi.dual));
  }
  for (int v : m.faceVertices(fj)) {
    Vec3 q = projectOntoPlane(m.vertices[v].position, Fi.dual);
    if (isOnFace(inc.locate(fi, q))) add(q);
  }
  return out;
}

std::vector<Vec3> graspPoints(const DualModel& m, const OverlapPolygon& op, const GraspPointOptions& options) {
  std::vector<Vec3> out;
  if (op.pieces.empty() || options.max_points < 1) return out;
  const double tol = m.tolerances.on_plane * m.diagonal;
  const double margin = 10 * tol;
  auto add = [&](const Vec2& p) {
    if (int(out.size()) >= options.max_points) return;
    Vec3 q = op.to3d(p);
    for (const Vec3& r : out)
      if ((q - r).norm() <= 100 * tol) return;
    out.push_back(q);
  };
  // (7.2.3)–(7.2.4): the dual pseudo-centre C' is the mean of the dual vertices' coefficient
  // rows; the dual of a 2-D point is the line with that point's coordinates as coefficients, so
  // C is the mean of the vertices.
  for (const PlanePolygon& piece : op.pieces) {
    Vec2 c = Vec2::Zero();
    int n = 0;
    for (const auto& loop : piece.loops)
      for (const Vec2& p : loop) {
        c += p;
        ++n;
      }
    if (n && op.contains(c / n, margin)) add(c / n);
  }
  // The point of OP_ij nearest the centroid's projection: keeps the grip near the centre of mass.
  {
    Vec3 centroid = m.frame.toModel(m.frame.centroid_in_file);
    Vec2 p = op.nearestPoint(op.to2d(centroid));
    if (!op.contains(p, margin)) {
      // On the boundary: step inside along the direction toward the piece's vertex mean.
      Vec2 mean = Vec2::Zero();
      auto verts = op.vertices();
      for (const Vec2& q : verts) mean += q;
      mean /= double(verts.size());
      for (double t = 1e-3; t < 1 && !op.contains(p, margin); t *= 2) p = p + t * (mean - p);
    }
    if (op.contains(p, margin)) add(p);
  }
  // Triples (§7.2): pseudo-centres of three vertices at a time, kept when on OP_ij. Consecutive
  // triples first (the ears), then triples spread a third of the loop apart.
  for (int pass = 0; pass < 2 && int(out.size()) < options.max_points; ++pass)
    for (const PlanePolygon& piece : op.pieces) {
      const auto& loop = piece.loops[0];
      const int n = int(loop.size());
      if (n < 3) continue;
      const int step = pass == 0 ? 1 : std::max(1, n / 3);
      for (int k = 0; k < n && int(out.size()) < options.max_points; ++k) {
        Vec2 c = (loop[k] + loop[(k + step) % n] + loop[(k + 2 * step) % n]) / 3.0;
        if (op.contains(c, margin)) add(c);
      }
    }
  return out;
}

}  // namespace dg
