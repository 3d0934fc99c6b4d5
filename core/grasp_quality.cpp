#include "core/grasp_quality.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>
#include <thread>

namespace dg {

namespace {

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection §5.1.5).
Vec3 closestOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double den = va + vb + vc;
  if (!(std::abs(den) > 0)) return a;  // degenerate triangle
  const double v = vb / den, w = vc / den;
  return a + v * ab + w * ac;
}

// Squared distance between segments p1q1 and p2q2 (Ericson §5.1.9).
double segmentSegmentSq(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2) {
  const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  const double eps = 1e-300;
  double s = 0, t = 0;
  if (a <= eps && e <= eps) return r.squaredNorm();
  if (a <= eps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= eps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), den = a * e - b * b;
      s = den > 0 ? std::clamp((b * f - c * e) / den, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p1 + s * d1) - (p2 + t * d2)).squaredNorm();
}

double pointBoxSq(const Vec3& p, const GripperBox& b) {
  const Vec3 q = p.cwiseMax(b.lo).cwiseMin(b.hi);
  return (p - q).squaredNorm();
}

// Does segment pq meet the closed box? (slab test)
bool segmentHitsBox(const Vec3& p, const Vec3& q, const GripperBox& b) {
  double t0 = 0, t1 = 1;
  const Vec3 d = q - p;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-300) {
      if (p[k] < b.lo[k] || p[k] > b.hi[k]) return false;
      continue;
    }
    double a = (b.lo[k] - p[k]) / d[k], c = (b.hi[k] - p[k]) / d[k];
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
    if (t0 > t1) return false;
  }
  return true;
}

// Does segment pq cross triangle abc? (signed volumes)
bool segmentHitsTriangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  const double dp = n.dot(p - a), dq = n.dot(q - a);
  if ((dp > 0 && dq > 0) || (dp < 0 && dq < 0) || dp == dq) return false;
  const Vec3 x = p + (dp / (dp - dq)) * (q - p);
  const Vec3 e0 = (b - a).cross(x - a), e1 = (c - b).cross(x - b), e2 = (a - c).cross(x - c);
  return e0.dot(n) >= 0 && e1.dot(n) >= 0 && e2.dot(n) >= 0;
}

// Exact box–triangle distance, triangle in the box's frame: 0 when they meet; otherwise the
// minimum over vertex–face and edge–edge pairs, where two disjoint convex bodies are closest.
double boxTriangleDistance(const GripperBox& b, const std::array<Vec3, 3>& t) {
  std::array<Vec3, 8> corner;
  for (int k = 0; k < 8; ++k)
    corner[size_t(k)] = Vec3((k & 1) ? b.hi.x() : b.lo.x(), (k & 2) ? b.hi.y() : b.lo.y(), (k & 4) ? b.hi.z() : b.lo.z());
  for (int e = 0; e < 3; ++e)
    if (segmentHitsBox(t[size_t(e)], t[size_t((e + 1) % 3)], b)) return 0;
  for (int e = 0; e < 12; ++e) {
    const auto ends = boxEdgeCorners(e);
    if (segmentHitsTriangle(corner[size_t(ends[0])], corner[size_t(ends[1])], t[0], t[1], t[2])) return 0;
  }
  double best = std::numeric_limits<double>::infinity();
  for (const Vec3& v : t) best = std::min(best, pointBoxSq(v, b));
  for (const Vec3& c : corner) best = std::min(best, (c - closestOnTriangle(c, t[0], t[1], t[2])).squaredNorm());
  for (int e = 0; e < 12; ++e) {
    const auto ends = boxEdgeCorners(e);
    for (int k = 0; k < 3; ++k)
      best = std::min(best, segmentSegmentSq(corner[size_t(ends[0])], corner[size_t(ends[1])], t[size_t(k)],
                                             t[size_t((k + 1) % 3)]));
  }
  return std::sqrt(best);
}

template <class F>
void parallelFor(int n, int threads, const F& f) {
  int t = threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
  t = std::max(1, std::min(t, n));
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int k; (k = next.fetch_add(1)) < n;) f(k);
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < t; ++i) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
}

}  // namespace

double boxObjectDistance(const DualModel& model, const GripperBox& box, const Mat3& R, const Vec3& c) {
  const auto& P = model.mesh.positions;
  const auto& T = model.mesh.triangles;
  if (T.empty()) return 0;
  const Mat3 Rt = R.transpose();
  // A lower bound per triangle from its bounding sphere, then exact distances only for the
  // triangles whose bound beats the best so far, nearest bound first.
  std::vector<std::pair<double, int>> bound(T.size());
  for (size_t k = 0; k < T.size(); ++k) {
    const Vec3 &a = P[size_t(T[k][0])], &b = P[size_t(T[k][1])], &d = P[size_t(T[k][2])];
    const Vec3 m = (a + b + d) / 3.0;
    const double r = std::sqrt(std::max({(a - m).squaredNorm(), (b - m).squaredNorm(), (d - m).squaredNorm()}));
    bound[k] = {std::sqrt(pointBoxSq(Rt * (m - c), box)) - r, int(k)};
  }
  std::sort(bound.begin(), bound.end());
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [lb, k] : bound) {
    if (lb >= best) break;
    std::array<Vec3, 3> t;
    for (int v = 0; v < 3; ++v) t[size_t(v)] = Rt * (P[size_t(T[size_t(k)][size_t(v)])] - c);
    best = std::min(best, boxTriangleDistance(box, t));
    if (best == 0) break;
  }
  return best;
}

double qualityScore(const GraspQuality& q, const GripperParams& g, double diagonal) {
  const double pad_area = g.finger_width * g.pad_length;
  const double contact = pad_area > 0 ? std::clamp(q.contact_area_min / pad_area, 0.0, 1.0) : 0.0;
  const double torque = diagonal > 0 ? 1.0 - std::min(1.0, q.com_distance / (0.5 * diagonal)) : 0.0;
  const double roll = std::clamp(q.roll_margin_deg / 180.0, 0.0, 1.0);
  const double clear =
      g.pad_length > 0 ? std::clamp(std::min(q.object_clearance, q.table_clearance) / g.pad_length, 0.0, 1.0) : 0.0;
  return (contact + torque + roll + clear) / 4.0;
}

GraspQuality graspQuality(const PoseChecker& checker, const DualModel& model, const GraspPose& pose, int fi, int fj) {
  GraspQuality q;
  const GripperParams& g = checker.gripper();
  // 3a's covered fractions times the pad's area (finger_width × pad_length, core/gripper.h).
  const auto frac = checker.padFractions(pose, fi, fj);
  for (int k = 0; k < 2; ++k) q.contact_area[size_t(k)] = frac[size_t(k)] * g.finger_width * g.pad_length;
  q.contact_area_min = std::min(q.contact_area[0], q.contact_area[1]);
  const Vec3 com = model.frame.toModel(model.frame.centroid_in_file);
  const Vec3 x = pose.axis.normalized();
  q.com_distance = (com - pose.center).cross(x).norm();
  const Mat3 R = gripperRotation(pose);
  const GripperGeometry G = gripperGeometry(g, pose.width);
  q.object_clearance = boxObjectDistance(model, G.parts[size_t(GripperPart::palm)], R, pose.center);
  // Height above the table plane: −(q·t' − 1)/|t'| (§5.5.2's predicate as a length).
  const Vec3& t = model.table_dual;
  const double tn = t.norm();
  q.table_clearance = std::numeric_limits<double>::infinity();
  if (tn > 0 && std::isfinite(tn)) {
    for (const GripperBox& b : G.parts)
      for (int k = 0; k < 8; ++k) {
        const Vec3 l((k & 1) ? b.hi.x() : b.lo.x(), (k & 2) ? b.hi.y() : b.lo.y(), (k & 4) ? b.hi.z() : b.lo.z());
        q.table_clearance = std::min(q.table_clearance, -intersectionValue(R * l + pose.center, t) / tn);
      }
  }
  if (!std::isfinite(q.table_clearance)) q.table_clearance = 0;  // no table recorded
  q.table_clearance = std::max(0.0, q.table_clearance);
  if (!std::isfinite(q.object_clearance)) q.object_clearance = 0;
  return q;
}

GraspAnalysis analyzeGrasps(const DualModel& model, const GripperParams& gripper, const PlannerOptions& po,
                            const PlanResult& result, const GraspAnalysisOptions& options) {
  GraspAnalysis a;
  const PoseChecker checker(model, gripper, po.validity);
  const int npairs = int(result.pairs.size());
  // The planner's verdicts per sample: a roll index is valid exactly when a grasp records it.
  std::vector<std::vector<std::vector<bool>>> valid(static_cast<size_t>(npairs));
  for (int k = 0; k < npairs; ++k)
    valid[size_t(k)].assign(result.pairs[size_t(k)].points.size(), std::vector<bool>(size_t(po.rolls), false));
  for (const Grasp& g : result.grasps) valid[size_t(g.pair)][size_t(g.point)][size_t(g.roll_index)] = true;
  std::vector<std::pair<int, int>> jobs;  // (pair, point) with at least one valid sample
  a.intervals.resize(size_t(npairs));
  for (int k = 0; k < npairs; ++k) {
    a.intervals[size_t(k)].resize(result.pairs[size_t(k)].points.size());
    for (size_t p = 0; p < valid[size_t(k)].size(); ++p)
      if (std::find(valid[size_t(k)][p].begin(), valid[size_t(k)][p].end(), true) != valid[size_t(k)][p].end())
        jobs.push_back({k, int(p)});
  }
  parallelFor(int(jobs.size()), options.threads, [&](int j) {
    const auto [k, p] = jobs[size_t(j)];
    const PairResult& pr = result.pairs[size_t(k)];
    a.intervals[size_t(k)][size_t(p)] =
        rollIntervals(checker, model, pr.fi, pr.fj, pr.points[size_t(p)], valid[size_t(k)][size_t(p)], options.roll);
  });
  a.quality.resize(result.grasps.size());
  parallelFor(int(result.grasps.size()), options.threads, [&](int i) {
    const Grasp& g = result.grasps[size_t(i)];
    const PairResult& pr = result.pairs[size_t(g.pair)];
    GraspQuality q = graspQuality(checker, model, g.pose, pr.fi, pr.fj);
    if (const RollInterval* r = intervalContaining(a.intervals[size_t(g.pair)][size_t(g.point)], g.roll_deg)) {
      q.roll_free_deg = r->length();
      if (r->full) {
        q.roll_margin_deg = 180;
      } else {
        double d = g.roll_deg;
        while (d < r->start_deg) d += 360;
        q.roll_margin_deg = std::max(0.0, std::min(d - r->start_deg, r->end_deg - d));
      }
    }
    q.score = qualityScore(q, gripper, model.diagonal);
    a.quality[size_t(i)] = q;
  });
  return a;
}

std::vector<int> qualityOrder(const std::vector<GraspQuality>& quality) {
  std::vector<int> order(quality.size());
  std::iota(order.begin(), order.end(), 0);
  // Scores on a 1e-12 grid, so that rounding between platforms cannot reorder ties.
  auto key = [&](int i) { return std::llround(quality[size_t(i)].score * 1e12); };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key(a) > key(b); });
  return order;
}

}  // namespace dg
