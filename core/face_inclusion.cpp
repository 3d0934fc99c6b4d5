#include "core/face_inclusion.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"

namespace dg {

const char* inclusionName(Inclusion v) {
  switch (v) {
    case Inclusion::OffPlane: return "off-plane";
    case Inclusion::Outside: return "outside";
    case Inclusion::Boundary: return "boundary";
    case Inclusion::Inside: return "inside";
  }
  return "unknown";
}

namespace {

bool finite(const Vec3& v) { return v.allFinite(); }

// Length scale the relative tolerances multiply: the options' scale, else the model's diagonal,
// else the bounding-box diagonal of its vertices.
double lengthScale(const DualModel& model, const InclusionOptions& options) {
  if (options.scale > 0) return options.scale;
  if (model.diagonal > 0) return model.diagonal;
  if (model.vertices.empty()) return 1.0;
  Vec3 lo = model.vertices[0].position, hi = lo;
  for (const Vertex& v : model.vertices) {
    lo = lo.cwiseMin(v.position);
    hi = hi.cwiseMax(v.position);
  }
  const double d = (hi - lo).norm();
  return d > 0 ? d : 1.0;
}

const Face& checkedFace(const DualModel& model, int f) {
  if (f < 0 || f >= static_cast<int>(model.faces.size()))
    throw Error(model.source, "face index " + std::to_string(f) + " out of range (" +
                                  std::to_string(model.faces.size()) + " faces)");
  return model.faces[f];
}

std::string faceLabel(const DualModel& model, int f) {
  const std::string& name = model.faces[f].name;
  return "face " + (name.empty() ? std::to_string(f) : name);
}

// Thm 5.3.1 over any range of dual points given by an accessor.
template <class DualAt>
Inclusion convexObjectTest(int n, int k, const Vec3& q, double plane_tol, double boundary_tol,
                           DualAt dual_at) {
  const Vec3& pk = dual_at(k);
  // Q' passes through P'_k: q on plane k (5.3.6, first line).
  if (std::abs(intersectionValue(q, pk)) > plane_tol * pk.norm()) return Inclusion::OffPlane;
  bool boundary = false;
  for (int i = 0; i < n; ++i) {
    if (i == k) continue;
    const Vec3& pi = dual_at(i);
    const double v = intersectionValue(q, pi);  // > 0: position vector of P'_i intersects Q'
    const double r = boundary_tol * pi.norm();
    if (v > r) return Inclusion::Outside;
    if (v >= -r) boundary = true;
  }
  return boundary ? Inclusion::Boundary : Inclusion::Inside;
}

}  // namespace

// ---- single steps ----

Vec3 projectOntoPlane(const Vec3& v, const Vec3& dual) {
  const double s = (1.0 - dual.dot(v)) / dual.squaredNorm();  // (5.3.5)
  return v + s * dual;                                        // (5.3.2)
}

Mat3 faceRotation(const Vec3& dual, double* alpha, double* beta) {
  const double au = dual.x(), av = dual.y(), aw = dual.z();
  const double rho = std::hypot(au, av);
  const double a = rho == 0 ? 0.0 : std::atan2(av, au);  // (6.4.1); any α works on the w axis
  const double b = std::atan2(rho, aw);                  // (6.4.2), in [0, π]
  if (alpha) *alpha = a;
  if (beta) *beta = b;
  Mat3 rot_w, rot_v;
  rot_w << std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1;  // Rot[w, −α]
  rot_v << std::cos(b), 0, -std::sin(b), 0, 1, 0, std::sin(b), 0, std::cos(b);  // Rot[v, −β]
  return rot_v * rot_w;                                                          // (6.4.3)
}

std::optional<Vec2> projectEdgeDual(const Vec3& face_dual, const Vec3& edge_plane_dual,
                                    const Mat3& rotation) {
  const Vec3 a = rotation * face_dual;
  const Vec3 l = rotation * edge_plane_dual - a;  // (6.5.1)
  const double ln = l.norm();
  if (!(ln > 0) || std::abs(l.z()) <= 1e-12 * ln) return std::nullopt;
  const double t = -a.z() / l.z();                                  // (6.5.4)
  const Vec2 c(a.x() + t * l.x(), a.y() + t * l.y());  // (6.5.5), (6.5.6); a.xy ≈ 0 after [ROT]
  if (!c.allFinite()) return std::nullopt;
  return c;
}

std::optional<Vec2> edgeLineDual(const Vec2& a, const Vec2& b) {
  const Vec2 t = b - a;
  const double tn = t.norm();
  if (!(tn > 0)) return std::nullopt;
  const Vec2 n(t.y(), -t.x());
  const double h = n.dot(a);  // |h|/|t| is the distance of the line from the origin
  if (std::abs(h) <= 1e-14 * tn * std::max(a.norm(), b.norm())) return std::nullopt;
  return Vec2(n / h);
}

std::optional<Vec2> shiftLineDual(const Vec2& c, const Vec2& o) {
  const double den = 1.0 - c.dot(o);
  if (std::abs(den) <= 1e-14 * (1.0 + c.norm() * o.norm())) return std::nullopt;
  return Vec2(c / den);
}

bool onDualEdge(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& p, double tol) {
  const double nb = b.norm(), na = a.norm(), nc = c.norm();
  if (!(nb > 0 && na > 0 && nc > 0)) return false;
  if (std::abs(p.dot(b) - 1.0) > tol * nb) return false;  // (6.7.3)/(6.7.5) 1.: P' through B'
  // Signed distances beyond lines A and C (> 0: the position vector of A' intersects P').
  const double da = (p.dot(a) - 1.0) / na;
  const double dc = (p.dot(c) - 1.0) / nc;
  const double sa = b.y() * a.x() - b.x() * a.y();  // A' against the line OB' (6.7.1)
  const double sc = b.y() * c.x() - b.x() * c.y();
  if (sa * sc > 0)  // (6.7.2): exactly one of A', C' intersected
    return std::max(-da, dc) <= tol || std::max(da, -dc) <= tol;
  // (6.7.4): A' and C' on opposite sides of OB'. The edge's points are the lines through B'
  // outside the angle A'B'C', so A' and C' lie on one side of P'. The thesis says neither is
  // intersected; that holds when segment A'C' crosses OB' on the origin's side of B'. When it
  // crosses beyond B' the origin is on the other side of P' and both are intersected.
  const double tau = sa / (sa - sc);
  const Vec2 x = a + tau * (c - a);  // on the line OB'
  if ((x - b).dot(b) < 0) return std::max(da, dc) <= tol;  // neither
  return std::min(da, dc) >= -tol;                          // both
}

// ---- convex tests ----

Inclusion locateOnConvexObjectFace(std::span<const Vec3> duals, int k, const Vec3& q,
                                   double tol) {
  const int n = static_cast<int>(duals.size());
  if (k < 0 || k >= n)
    throw Error("convex face test: face index " + std::to_string(k) + " out of range");
  return convexObjectTest(n, k, q, tol, tol, [&](int i) -> const Vec3& { return duals[i]; });
}

Inclusion locateOnConvexObjectFace(const DualModel& model, int k, const Vec3& q,
                                   const InclusionOptions& options) {
  checkedFace(model, k);
  const double scale = lengthScale(model, options);
  return convexObjectTest(static_cast<int>(model.faces.size()), k, q, options.on_plane * scale,
                          options.on_boundary * scale,
                          [&](int i) -> const Vec3& { return model.faces[i].dual; });
}

Inclusion locateOnConvexFaceLocal(const DualModel& model, int f, const Vec3& q,
                                  const InclusionOptions& options) {
  const Face& face = checkedFace(model, f);
  if (face.loops.size() != 1 || face.loops[0].size() < 3)
    throw Error(model.source, faceLabel(model, f) + ": local convex test needs one loop");
  const std::vector<int>& loop = face.loops[0];
  const int n = static_cast<int>(loop.size());
  if (face.neighbors.size() != 1 || static_cast<int>(face.neighbors[0].size()) != n)
    throw Error(model.source, faceLabel(model, f) + ": neighbour table missing or wrong size");
  const int nv = static_cast<int>(model.vertices.size());
  for (int k = 0; k < n; ++k) {
    if (loop[k] < 0 || loop[k] >= nv)
      throw Error(model.source, faceLabel(model, f) + ": vertex id out of range");
    checkedFace(model, face.neighbors[0][k]);
  }
  const double scale = lengthScale(model, options);
  const double plane_tol = options.on_plane * scale, tol = options.on_boundary * scale;
  const Vec3 nf = outwardNormal(face.dual, face.sign);
  auto pos = [&](int k) -> const Vec3& { return model.vertices[loop[(k + n) % n]].position; };
  // Convex polygon: every corner turns counter-clockwise about the outward normal (loops run
  // counter-clockwise seen from outside).
  double size = 0;
  for (int k = 0; k < n; ++k) size = std::max(size, (pos(k + 1) - pos(k)).norm());
  for (int k = 0; k < n; ++k) {
    const double turn = (pos(k) - pos(k - 1)).cross(pos(k + 1) - pos(k)).dot(nf);
    if (turn < -1e-12 * size * size)
      throw Error(model.source, faceLabel(model, f) + " is not a convex polygon");
  }
  if (std::abs(signedPlaneDistance(q, face.dual)) > plane_tol) return Inclusion::OffPlane;
  bool boundary = false;
  for (int k = 0; k < n; ++k) {
    const Face& g = model.faces[face.neighbors[0][k]];
    // Into the face from edge k: the loop is counter-clockwise about nf, so left of the edge.
    const Vec3 inward = nf.cross(pos(k + 1) - pos(k));
    const Vec3 ng = outwardNormal(g.dual, g.sign);
    const double kappa = ng.dot(inward) < 0 ? 1.0 : -1.0;  // +1 convex edge, −1 concave
    const double v = kappa * g.sign * intersectionValue(q, g.dual);
    const double r = tol * g.dual.norm();
    if (v > r) return Inclusion::Outside;
    if (v >= -r) boundary = true;
  }
  return boundary ? Inclusion::Boundary : Inclusion::Inside;
}

// ---- the general test ----

FaceInclusion::FaceInclusion(const DualModel& model, const InclusionOptions& options)
    : faces_(model.faces.size()), source_(model.source) {
  const double scale = lengthScale(model, options);
  plane_tol_ = options.on_plane * scale;
  boundary_tol_ = options.on_boundary * scale;
  foot_clearance_ = std::max(options.foot_clearance, kMinOriginClearance);
  for (int f = 0; f < static_cast<int>(model.faces.size()); ++f) build(model, f);
}

FaceInclusion::FaceInclusion(const DualModel& model, int f, const InclusionOptions& options)
    : faces_(model.faces.size()), source_(model.source) {
  checkedFace(model, f);
  const double scale = lengthScale(model, options);
  plane_tol_ = options.on_plane * scale;
  boundary_tol_ = options.on_boundary * scale;
  foot_clearance_ = std::max(options.foot_clearance, kMinOriginClearance);
  build(model, f);
}

void FaceInclusion::build(const DualModel& model, int f) {
  const Face& face = model.faces[f];
  const std::string label = faceLabel(model, f);
  if (!finite(face.dual) || !(face.dual.norm() > 0))
    throw Error(model.source, label + ": dual point is zero or not finite");
  if (face.loops.empty()) throw Error(model.source, label + ": no boundary loop");
  const int nv = static_cast<int>(model.vertices.size());
  for (const auto& loop : face.loops) {
    if (loop.size() < 3) throw Error(model.source, label + ": loop with fewer than 3 vertices");
    for (int id : loop)
      if (id < 0 || id >= nv) throw Error(model.source, label + ": vertex id out of range");
  }

  FaceData& F = faces_[f];
  F = FaceData{};
  F.dual = face.dual;
  F.sign = face.sign;
  const Mat3 rot = faceRotation(face.dual, &F.alpha, &F.beta);
  F.row_x = rot.row(0).transpose();
  F.row_y = rot.row(1).transpose();
  F.axis = rot.row(2).transpose();  // = A'/|A'|
  F.height = 1.0 / face.dual.norm();
  F.neighbors = face.neighbors;

  // 2-D vertices in the rotated (x', y'), foot of the perpendicular at (0, 0).
  std::vector<std::vector<Vec2>> abs(face.loops.size());
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::max()), hi = -lo;
  for (size_t l = 0; l < face.loops.size(); ++l) {
    for (int id : face.loops[l]) {
      const Vec3& x = model.vertices[id].position;
      if (!finite(x)) throw Error(model.source, label + ": vertex position not finite");
      const Vec2 p(F.row_x.dot(x), F.row_y.dot(x));
      abs[l].push_back(p);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  F.size = (hi - lo).norm();
  if (!(F.size > 0)) throw Error(model.source, label + ": all vertices coincide in its plane");

  // Edge lines (unit normal m, offset h: m·p = h) in the rotated frame, for the origin choice.
  struct Line { Vec2 m; double h; };
  std::vector<Line> lines;
  for (const auto& loop : abs)
    for (size_t k = 0; k < loop.size(); ++k) {
      const Vec2 t = loop[(k + 1) % loop.size()] - loop[k];
      const double tn = t.norm();
      if (!(tn > 0)) continue;
      const Vec2 m = Vec2(t.y(), -t.x()) / tn;
      lines.push_back({m, m.dot(loop[k])});
    }
  auto clearance = [&](const Vec2& o) {
    double best = std::numeric_limits<double>::max();
    for (const Line& ln : lines) best = std::min(best, std::abs(ln.m.dot(o) - ln.h));
    return best / F.size;
  };

  // §7.2: the foot is ill-conditioned when an edge line passes near it; pick a clear origin.
  Vec2 origin = Vec2::Zero();
  double clear = clearance(origin);
  F.origin_is_foot = true;
  if (clear < foot_clearance_) {
    std::vector<Vec2> candidates;
    Vec2 mean = Vec2::Zero();
    for (const Vec2& p : abs[0]) mean += p;
    candidates.push_back(mean / static_cast<double>(abs[0].size()));
    // Area centroid of the face (outer loop minus holes; loops are oppositely oriented).
    double area = 0;
    Vec2 moment = Vec2::Zero();
    for (const auto& loop : abs)
      for (size_t k = 0; k < loop.size(); ++k) {
        const Vec2& a = loop[k];
        const Vec2& b = loop[(k + 1) % loop.size()];
        const double cr = a.x() * b.y() - a.y() * b.x();
        area += cr;
        moment += cr * (a + b);
      }
    if (std::abs(area) > 1e-12 * F.size * F.size) candidates.push_back(moment / (3.0 * area));
    candidates.push_back(0.5 * (lo + hi));
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j)
        candidates.push_back(lo + Vec2((i + 0.5) / 5.0 * (hi.x() - lo.x()),
                                       (j + 0.5) / 5.0 * (hi.y() - lo.y())));
    // A Halton sequence over the box in case every candidate above sits on a line.
    auto halton = [](int i, int base) {
      double f = 1, r = 0;
      for (; i > 0; i /= base) {
        f /= base;
        r += f * (i % base);
      }
      return r;
    };
    double best = -1;
    Vec2 best_o = origin;
    for (size_t i = 0; i < candidates.size() + 256; ++i) {
      Vec2 o;
      if (i < candidates.size()) {
        o = candidates[i];
      } else {
        if (best >= kMinOriginClearance) break;
        const int h = static_cast<int>(i - candidates.size()) + 1;
        o = lo + Vec2(halton(h, 2) * (hi.x() - lo.x()), halton(h, 3) * (hi.y() - lo.y()));
      }
      if (!o.allFinite()) continue;
      const double c = clearance(o);
      if (c > best) {
        best = c;
        best_o = o;
      }
    }
    if (best > clear) {
      origin = best_o;
      clear = best;
      F.origin_is_foot = false;
    }
    if (clear < kMinOriginClearance)
      throw Error(model.source, label + ": no 2-D origin clear of its edge lines");
  }
  F.origin = origin;
  F.clearance = clear;
  F.lo = lo - origin;
  F.hi = hi - origin;

  // Dual-frame vertices and the edge lines n·p = c (dual point n/c), from the vertices: stable
  // whatever the neighbour's plane, unlike the projection (6.5.5) when B' ≈ A'.
  F.loop_begin = static_cast<int>(loops_.size());
  for (const auto& loop : abs) {
    LoopData L;
    L.begin = static_cast<int>(vertices_.size());
    L.edge_begin = static_cast<int>(edges_.size());
    L.n = static_cast<int>(loop.size());
    for (const Vec2& p : loop) vertices_.push_back(p - origin);
    vertices_.push_back(loop[0] - origin);
    for (int k = 0; k < L.n; ++k) {
      const Vec2& a = vertices_[L.begin + k];
      const Vec2& b = vertices_[L.begin + k + 1];
      EdgeData e;
      const Vec2 t = b - a;
      e.len = t.norm();
      if (e.len > 0) {
        e.t = t / e.len;
        e.n = Vec2(e.t.y(), -e.t.x());
        e.c = e.n.dot(a);
      } else {
        // A zero-length edge: never straddles x = p_x, and a length below −tol keeps it out of
        // the boundary check (its vertex is on the neighbouring edges).
        e.t = e.n = Vec2::Zero();
        e.c = 0;
        e.len = -2.0 * boundary_tol_ - 1.0;
      }
      edges_.push_back(e);
    }
    loops_.push_back(L);
  }
  F.loop_end = static_cast<int>(loops_.size());
  F.built = true;
}

const FaceInclusion::FaceData& FaceInclusion::face(int f) const {
  if (f < 0 || f >= static_cast<int>(faces_.size()) || !faces_[f].built)
    throw Error(source_, "face " + std::to_string(f) + " is not built for inclusion tests");
  return faces_[f];
}

double FaceInclusion::planeDistance(int f, const Vec3& q) const {
  const FaceData& F = face(f);
  return F.axis.dot(q) - F.height;
}

Vec3 FaceInclusion::fromFace2D(int f, const Vec2& p) const {
  const FaceData& F = face(f);
  return (p.x() + F.origin.x()) * F.row_x + (p.y() + F.origin.y()) * F.row_y + F.height * F.axis;
}

// Jordan count (6.8.1) with the half-line from P parallel to the 2-D y axis, away from the x
// axis (direction σ = sgn p_y, + for p_y = 0). Each edge line n·p = c has the dual point e = n/c,
// and P' is p_x u + p_y v = 1.
//  - PI: the half-line meets the line of e iff (1 − p·e)·e_y·σ > 0, evaluated as
//    c²·(1 − p·e)·e_y = (c − n·p)·n_y so no division is needed (recorded in the trace).
//  - §6.7 for the meeting point X: X is on the edge iff the edge's end vertices lie on opposite
//    sides of the vertical line x = p_x (dual point (1/p_x, 0)); such an edge is counted when X
//    lies on the half-line, i.e. beyond P in direction σ. The side of each vertex is one
//    half-open predicate, v_x > p_x (the basic predicate against that line multiplied by p_x, so
//    P on the y axis needs no special case), computed once per vertex and shared by its two
//    edges: a half-line through a vertex counts it once or not at all as the crossing demands,
//    and a horizontal or vertical edge is never counted twice.
//  - Before counting, P within the boundary tolerance of an edge segment is Boundary (on face).
template <bool kTrace>
Inclusion FaceInclusion::locate2DImpl(const FaceData& F, const Vec2& p,
                                      InclusionTrace* trace) const {
  const double bt = boundary_tol_;
  if constexpr (kTrace) {
    trace->point2 = p;
    trace->candidates.clear();
    trace->count = 0;
    trace->boundary_loop = trace->boundary_edge = -1;
  }
  const double sigma = p.y() >= 0 ? 1.0 : -1.0;
  if constexpr (kTrace) trace->direction = static_cast<int>(sigma);
  if (p.x() < F.lo.x() - bt || p.x() > F.hi.x() + bt || p.y() < F.lo.y() - bt ||
      p.y() > F.hi.y() + bt) {
    if constexpr (kTrace) trace->verdict = Inclusion::Outside;
    return Inclusion::Outside;
  }
  int count = 0;
  for (int l = F.loop_begin; l < F.loop_end; ++l) {
    const LoopData& L = loops_[l];
    const Vec2* v = vertices_.data() + L.begin;
    const EdgeData* edge = edges_.data() + L.edge_begin;
    bool s0 = v[0].x() > p.x();
    for (int k = 0; k < L.n; ++k) {
      const bool s1 = v[k + 1].x() > p.x();
      const EdgeData& e = edge[k];
      const double d = e.n.dot(p) - e.c;  // signed distance from the edge line = c·(p·e − 1)
      if (std::abs(d) <= bt) {
        const double a = e.t.dot(p - v[k]);
        if (a >= -bt && a <= e.len + bt) {
          if constexpr (kTrace) {
            trace->count = count;
            trace->boundary_loop = l - F.loop_begin;
            trace->boundary_edge = k;
            trace->verdict = Inclusion::Boundary;
          }
          return Inclusion::Boundary;
        }
      }
      const double meets = -d * e.n.y() * sigma;  // > 0: in PI
      bool crossed = false;
      double yx = 0;
      if (s0 != s1) {
        // The meeting point X, interpolated between the edge's ends at x = p_x (dx ≠ 0 since
        // the ends straddle). Its side of P is decided from X, not from the sign of `meets`,
        // which is lost for an edge nearly parallel to the half-line when P is on its line's
        // extension; X itself is accurate, and X within tolerance of P was Boundary above.
        const double dx = v[k + 1].x() - v[k].x();
        yx = v[k].y() + (p.x() - v[k].x()) / dx * (v[k + 1].y() - v[k].y());
        crossed = (yx - p.y()) * sigma > 0;
        if (crossed) ++count;
      }
      if constexpr (kTrace) {
        if (meets > 0 || crossed) {
          InclusionTrace::Candidate cand;
          cand.loop = l - F.loop_begin;
          cand.edge = k;
          // (6.8.1) as printed: p·e − 1 ≤ 0 and e_y·σ > 0, i.e. d·c ≤ 0 and n_y·c·σ > 0.
          cand.printed_set = d * e.c <= 0 && e.n.y() * e.c * sigma > 0;
          cand.crossed = crossed;
          if (crossed) cand.crossing = Vec2(p.x(), yx);
          trace->candidates.push_back(cand);
        }
      }
      s0 = s1;
    }
  }
  const Inclusion verdict = (count & 1) ? Inclusion::Inside : Inclusion::Outside;
  if constexpr (kTrace) {
    trace->count = count;
    trace->verdict = verdict;
  }
  return verdict;
}

Inclusion FaceInclusion::locate(int f, const Vec3& q) const {
  const FaceData& F = face(f);
  if (!(std::abs(F.axis.dot(q) - F.height) <= plane_tol_)) return Inclusion::OffPlane;
  const Vec2 p(F.row_x.dot(q) - F.origin.x(), F.row_y.dot(q) - F.origin.y());  // §6.6
  return locate2DImpl<false>(F, p, nullptr);
}

Inclusion FaceInclusion::locate(int f, const Vec3& q, InclusionTrace& trace) const {
  const FaceData& F = face(f);
  trace = InclusionTrace{};
  trace.face = f;
  trace.point = q;
  trace.plane_distance = F.axis.dot(q) - F.height;
  trace.point2 = Vec2(F.row_x.dot(q) - F.origin.x(), F.row_y.dot(q) - F.origin.y());
  if (!(std::abs(trace.plane_distance) <= plane_tol_)) {
    trace.verdict = Inclusion::OffPlane;
    return Inclusion::OffPlane;
  }
  return locate2DImpl<true>(F, trace.point2, &trace);
}

Inclusion FaceInclusion::locate2D(int f, const Vec2& p) const {
  const FaceData& F = face(f);
  if (!p.allFinite()) return Inclusion::Outside;
  return locate2DImpl<false>(F, p, nullptr);
}

FacePicture FaceInclusion::picture(int f) const {
  const FaceData& F = face(f);
  FacePicture pic;
  pic.face = f;
  pic.dual = F.dual;
  pic.sign = F.sign;
  pic.alpha = F.alpha;
  pic.beta = F.beta;
  pic.rotation.row(0) = F.row_x.transpose();
  pic.rotation.row(1) = F.row_y.transpose();
  pic.rotation.row(2) = F.axis.transpose();
  pic.height = F.height;
  pic.origin = F.origin;
  pic.origin_is_foot = F.origin_is_foot;
  pic.clearance = F.clearance;
  pic.size = F.size;
  pic.neighbors = F.neighbors;
  for (int l = F.loop_begin; l < F.loop_end; ++l) {
    const LoopData& L = loops_[l];
    std::vector<Vec2> vs(vertices_.begin() + L.begin, vertices_.begin() + L.begin + L.n);
    std::vector<Vec2> es;
    for (int k = 0; k < L.n; ++k) {
      const EdgeData& e = edges_[L.edge_begin + k];
      // |c| ≥ clearance·size > 0 for every non-degenerate edge, so n/c is finite.
      es.push_back(e.len > 0 ? Vec2(e.n / e.c) : Vec2::Zero());
    }
    pic.vertices.push_back(std::move(vs));
    pic.edge_duals.push_back(std::move(es));
  }
  return pic;
}

Inclusion locateOnFace(const DualModel& model, int f, const Vec3& q,
                       const InclusionOptions& options, InclusionTrace* trace) {
  const FaceInclusion fi(model, f, options);
  return trace ? fi.locate(f, q, *trace) : fi.locate(f, q);
}

}  // namespace dg
