#include "core/hull.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <array>
#include <cstdint>
#include <cstdio>

#include <Eigen/Dense>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "core/error.h"
#include "core/parallel.h"

namespace dg {

namespace {

// qhull's facets, flattened: facet f has the point indices ids[first[f] .. first[f + 1]).
struct RawFacets {
  std::vector<Vec3> normal;
  std::vector<double> offset;
  std::vector<int> first{0};
  std::vector<int> ids;
  std::vector<int> cfirst{0};  // points qhull keeps as coplanar with facet f (Qc): the
  std::vector<int> cids;       // cids[cfirst[f] .. cfirst[f + 1])
  size_t size() const { return normal.size(); }
};

// Runs qhull with `options` on coords (x y z per point, shifted by −centre); errors go to err
// (stderr when null). Returns qhull's exit code; on success `raw` holds its facets.
int runQhull(std::vector<coordT>& coords, const Vec3& centre, const char* options, FILE* err,
             RawFacets& raw) {
  qhT qh_storage;
  qhT* qh = &qh_storage;
  QHULL_LIB_CHECK
  qh_zero(qh, err);
  char flags[64];
  std::snprintf(flags, sizeof flags, "qhull %s", options);
  const int code = qh_new_qhull(qh, 3, int(coords.size() / 3), coords.data(), False, flags, nullptr, err);
  raw = RawFacets{};
  if (!code) {
    raw.normal.reserve(size_t(qh->num_facets));
    raw.offset.reserve(size_t(qh->num_facets));
    raw.first.reserve(size_t(qh->num_facets) + 1);
    raw.ids.reserve(3 * size_t(qh->num_facets));
    facetT* facet;
    FORALLfacets {
      if (facet->upperdelaunay) continue;
      const Vec3 n(facet->normal[0], facet->normal[1], facet->normal[2]);
      raw.normal.push_back(n);
      raw.offset.push_back(-facet->offset + n.dot(centre));  // qhull: n·x + offset = 0
      vertexT *vertex, **vertexp;
      FOREACHvertex_(facet->vertices) raw.ids.push_back(qh_pointid(qh, vertex->point));
      raw.first.push_back(int(raw.ids.size()));
      pointT *point, **pointp;
      FOREACHpoint_(facet->coplanarset) raw.cids.push_back(qh_pointid(qh, point));
      raw.cfirst.push_back(int(raw.cids.size()));
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong, totlong;
  qh_memfreeshort(qh, &curlong, &totlong);
  return code;
}

// The boundary of a convex planar point set, counter-clockwise about n: Andrew's monotone
// chain in the plane's coordinates, so points inside the facet (qhull without merging reports
// coplanar points as vertices) and collinear points drop out.
void facetPolygon(const std::vector<Vec3>& points, const std::vector<int>& ids, const Vec3& n,
                  std::vector<std::pair<Vec2, int>>& scratch, std::vector<size_t>& chain,
                  std::vector<int>& out) {
  const Vec3 a = (std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(n).normalized();
  const Vec3 b = n.cross(a);
  const Vec3 o = points[size_t(ids[0])];
  scratch.clear();
  for (int i : ids) {
    const Vec3 d = points[size_t(i)] - o;
    scratch.push_back({Vec2(d.dot(a), d.dot(b)), i});
  }
  std::sort(scratch.begin(), scratch.end(), [](const auto& p, const auto& q) {
    return p.first.x() < q.first.x() || (p.first.x() == q.first.x() && p.first.y() < q.first.y());
  });
  auto cross = [](const Vec2& o, const Vec2& p, const Vec2& q) {
    return (p - o).x() * (q - o).y() - (p - o).y() * (q - o).x();
  };
  const size_t m = scratch.size();
  chain.assign(2 * m + 1, 0);
  size_t k = 0;
  for (size_t i = 0; i < m; ++i) {  // lower chain
    while (k >= 2 && cross(scratch[chain[k - 2]].first, scratch[chain[k - 1]].first, scratch[i].first) <= 0) --k;
    chain[k++] = i;
  }
  for (size_t i = m - 1, lower = k + 1; i-- > 0;) {  // upper chain
    while (k >= lower && cross(scratch[chain[k - 2]].first, scratch[chain[k - 1]].first, scratch[i].first) <= 0) --k;
    chain[k++] = i;
  }
  out.clear();
  for (size_t i = 0; i + 1 < k; ++i) out.push_back(scratch[chain[i]].second);  // last = first
  if (out.empty()) out.push_back(ids[0]);
}

double polygonArea(const std::vector<Vec3>& poly, const Vec3& n) {
  Vec3 s = Vec3::Zero();
  for (size_t k = 0; k < poly.size(); ++k) s += poly[k].cross(poly[(k + 1) % poly.size()]);
  return 0.5 * std::abs(s.dot(n));
}

// A facet from its point indices (in `ids`, any order, repeats allowed) and an outward normal
// estimate: the plane refitted to all its points (least squares) so merged pieces share one
// plane, the boundary polygon, area and dual point. Scratch space is kept between facets.
struct FacetBuilder {
  std::vector<int> ids, boundary;
  std::vector<std::pair<Vec2, int>> scratch;
  std::vector<size_t> chain;

  // `fitted`: outward and offset are that plane already (no refit).
  void finish(const std::vector<Vec3>& points, const Vec3& outward, HullFacet& h,
              const double* fitted_offset = nullptr) {
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    if (fitted_offset) {
      h.normal = outward;
      h.offset = *fitted_offset;
    } else {
      const PlaneFit p = fitPlane(points, ids, outward);
      h.normal = p.normal;
      h.offset = p.offset;
    }
    h.points = ids;
    facetPolygon(points, ids, h.normal, scratch, chain, boundary);
    h.polygon_ids = boundary;
    h.polygon.clear();
    h.polygon.reserve(boundary.size());
    for (int k : boundary) h.polygon.push_back(points[size_t(k)]);
    h.area = polygonArea(h.polygon, h.normal);
    h.dual = std::abs(h.offset) > 0 ? Vec3(h.normal / h.offset) : Vec3::Zero();
  }
};

// Deterministic order: by point lists (smallest index first), whatever the source's order was.
// Sorted through an index on the first point, so most comparisons touch no list.
void sortFacets(std::vector<HullFacet>& facets) {
  std::vector<std::pair<int, int>> key(facets.size());
  for (size_t i = 0; i < facets.size(); ++i)
    key[i] = {facets[i].points.empty() ? -1 : facets[i].points[0], int(i)};
  std::sort(key.begin(), key.end(), [&](const auto& a, const auto& b) {
    if (a.first != b.first) return a.first < b.first;
    return facets[size_t(a.second)].points < facets[size_t(b.second)].points;
  });
  // Permuted in place, cycle by cycle: facet i takes the one at key[i] (no second array).
  std::vector<char> done(facets.size(), 0);
  for (size_t i = 0; i < facets.size(); ++i) {
    if (done[i]) continue;
    size_t j = i;
    HullFacet held = std::move(facets[i]);
    while (true) {
      done[j] = 1;
      const size_t from = size_t(key[j].second);
      if (from == i) break;
      facets[j] = std::move(facets[from]);
      j = from;
    }
    facets[j] = std::move(held);
  }
}

// ---- The steps of convexHull.

// qhull's facets of the points (shifted by −centre while it runs): joggled first, qhull's own
// merging where that fails. Throws dg::Error when the points span no volume.
RawFacets qhullFacets(const std::vector<Vec3>& points, const Vec3& centre, double diag) {
  std::vector<coordT> coords;
  auto centred = [&]() -> std::vector<coordT>& {
    coords.resize(points.size() * 3);
    for (size_t i = 0; i < points.size(); ++i)
      for (int k = 0; k < 3; ++k) coords[3 * i + k] = points[i][k] - centre[k];
    return coords;
  };
  // QJ: qhull on joggled input, so every facet is a simplex and no point is exactly coplanar;
  // the merge below (tolerances far above the joggle) rebuilds the planar facets. Unjoggled runs
  // are quadratic on flat facets with many points: qhull's own merging ("Qt") in the points of
  // a gear's cap, and without it ("Qt Q0") in its coplanar horizon search once float rounding
  // has moved the cap's rim points off a common circle. The joggle starts at 1e-8 of the
  // diagonal, a hundredth of the offset tolerance: qhull's default (~1e-11 of the extent) lies
  // far below the float32 rounding of an STL's coordinates, meets precision errors there and
  // reruns the whole hull with more joggle each time (three runs of a 1 M-triangle curved
  // part, 12 s); at 1e-7 the joggle starts to swallow real vertices (a gear's tips 2.6e-5 mm
  // proud of their neighbours). Qc: points the joggle moved just inside a facet stay with it
  // as coplanar points, so no extreme point is lost. Where the joggled run fails, qhull's
  // default merging decides.
  RawFacets raw;
  FILE* quiet = std::fopen("/dev/null", "w");
  char joggled[64];
  std::snprintf(joggled, sizeof joggled, "QJ%.3g Qc", 1e-8 * diag);
  int code = runQhull(centred(), centre, joggled, quiet, raw);
  if (quiet) std::fclose(quiet);
  if (code || raw.size() == 0) code = runQhull(centred(), centre, "Qt", nullptr, raw);
  if (code || raw.size() == 0) throw Error("the points span no volume (qhull could not build a hull)");
  return raw;
}

// Facets in the order of their sorted point lists, so that the result does not depend on
// the order of qhull's facet list; renumbered so that facet i is the i-th.
void sortRawFacets(RawFacets& raw) {
  const size_t nraw = raw.size();
  std::vector<int> key(raw.ids);
  for (size_t f = 0; f < nraw; ++f) std::sort(key.begin() + raw.first[f], key.begin() + raw.first[f + 1]);
  std::vector<int> ord(nraw);
  std::iota(ord.begin(), ord.end(), 0);
  std::sort(ord.begin(), ord.end(), [&](int a, int b) {
    return std::lexicographical_compare(key.begin() + raw.first[a], key.begin() + raw.first[a + 1],
                                        key.begin() + raw.first[b], key.begin() + raw.first[b + 1]);
  });
  RawFacets sorted;
  sorted.normal.reserve(nraw);
  sorted.offset.reserve(nraw);
  sorted.first.reserve(nraw + 1);
  sorted.ids.reserve(raw.ids.size());
  for (size_t i = 0; i < nraw; ++i) {
    const int f = ord[i];
    sorted.normal.push_back(raw.normal[f]);
    sorted.offset.push_back(raw.offset[f]);
    sorted.ids.insert(sorted.ids.end(), raw.ids.begin() + raw.first[f], raw.ids.begin() + raw.first[f + 1]);
    sorted.first.push_back(int(sorted.ids.size()));
    sorted.cids.insert(sorted.cids.end(), raw.cids.begin() + raw.cfirst[f], raw.cids.begin() + raw.cfirst[f + 1]);
    sorted.cfirst.push_back(int(sorted.cids.size()));
  }
  raw = std::move(sorted);
}

std::vector<char> refitTriangles(RawFacets& raw, const std::vector<Vec3>& points, double angle, double off_tol) {
  const size_t nraw = raw.size();
  // Each triangle's plane again from the input points (qhull's normals are of the joggled
  // points). A sliver, whose height is so small that moving a point by the offset tolerance
  // tilts it beyond the angle (three nearly collinear rim points of a gear's cap), has no
  // trustworthy normal: it joins a facet that holds its points within the offset instead.
  std::vector<char> sliver(nraw, 0);
  const double min_height = off_tol / std::max(angle, 1e-12);
  for (size_t f = 0; f < nraw; ++f) {
    if (raw.first[f + 1] - raw.first[f] != 3) continue;
    const int* t = raw.ids.data() + raw.first[f];
    const Vec3 &a = points[size_t(t[0])], &b = points[size_t(t[1])], &c = points[size_t(t[2])];
    const Vec3 n = (b - a).cross(c - a);
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    if (!(n.norm() > min_height * longest)) {  // height = |n| / longest edge
      sliver[f] = 1;
      continue;
    }
    raw.normal[f] = n.dot(raw.normal[f]) < 0 ? Vec3(-n.normalized()) : Vec3(n.normalized());
    raw.offset[f] = raw.normal[f].dot(a);
  }
  return sliver;
}

// Groups of coplanar facets, each with its seed: facet i's group is group[i] (−1: a sliver not
// yet placed), members[g] its facets, seed[g] the facet whose plane decides membership.
struct FacetGroups {
  std::vector<int> group;
  std::vector<size_t> seed;
  std::vector<std::vector<size_t>> members;
};

FacetGroups groupCoplanarFacets(const RawFacets& raw, const std::vector<char>& sliver, const std::vector<Vec3>& points,
                                double angle, double off_tol) {
  const size_t nraw = raw.size();
  const double cos_tol = std::cos(angle);
  FacetGroups fg;
  std::vector<int>& group = fg.group;
  group.assign(nraw, -1);
  std::vector<size_t>& seed = fg.seed;
  std::vector<std::vector<size_t>>& members = fg.members;
  // Seeds and members of each group: the seed's plane decides membership, so no chain of
  // nearly coplanar facets on a curved surface drifts into one.
  {
    std::vector<Vec3> normals(raw.normal);
    for (size_t f = 0; f < nraw; ++f)
      if (sliver[f]) normals[f] = Vec3::Constant(1e9);  // far from every unit normal's cells
    NormalGrid grid(normals, angle);
    std::vector<int> candidates;
    for (size_t i = 0; i < nraw; ++i) {
      if (group[i] >= 0 || sliver[i]) continue;
      group[i] = int(seed.size());
      seed.push_back(i);
      members.push_back({i});
      const Vec3 ni = raw.normal[i];
      const double oi = raw.offset[i];
      // Every facet before i is grouped already, so the ungrouped ones near i are the j > i.
      candidates.clear();
      grid.near(ni, [&](int c) {
        // Drop the grouped facets as we go so no cell is scanned for them again.
        int* m = grid.members.data();
        int e = grid.start[size_t(c)];
        for (int k = grid.start[size_t(c)]; k < grid.end[size_t(c)]; ++k)
          if (group[size_t(m[k])] < 0) m[e++] = m[k];
        grid.end[size_t(c)] = e;
        candidates.insert(candidates.end(), m + grid.start[size_t(c)], m + e);
      });
      std::sort(candidates.begin(), candidates.end());
      for (int cj : candidates) {
        const size_t j = size_t(cj);
        // Coplanar only when every point of the other facet lies on this facet's plane: curved
        // surfaces have neighbouring hull facets within the angle that must stay apart.
        bool coplanar = raw.normal[j].dot(ni) > cos_tol;
        for (int k = raw.first[j]; k < raw.first[j + 1] && coplanar; ++k)
          coplanar = std::abs(ni.dot(points[size_t(raw.ids[size_t(k)])]) - oi) < off_tol;
        if (coplanar) {
          group[j] = group[i];
          members.back().push_back(j);
        }
      }
    }
  }
  return fg;
}

void placeSlivers(const RawFacets& raw, const std::vector<char>& sliver, const std::vector<Vec3>& points,
                  double off_tol, FacetGroups& fg) {
  const size_t nraw = raw.size();
  std::vector<int>& group = fg.group;
  std::vector<size_t>& seed = fg.seed;
  std::vector<std::vector<size_t>>& members = fg.members;
  // Slivers: into the group, among those holding one of their points, whose seed plane is
  // nearest to all three points (within the offset). Breadth first, since a fan of slivers
  // (a cap's rim) reaches a group only through other slivers; what is left over forms groups
  // of its own.
  {
    std::vector<std::vector<int>> groups_of(points.size()), slivers_at(points.size());
    auto noteGroup = [&](size_t f, int g) {
      for (int k = raw.first[f]; k < raw.first[f + 1]; ++k) {
        auto& v = groups_of[size_t(raw.ids[size_t(k)])];
        if (std::find(v.begin(), v.end(), g) == v.end()) v.push_back(g);
      }
    };
    for (size_t g = 0; g < members.size(); ++g)
      for (size_t f : members[g]) noteGroup(f, int(g));
    std::vector<size_t> queue;
    for (size_t f = 0; f < nraw; ++f)
      if (sliver[f]) {
        queue.push_back(f);
        for (int k = raw.first[f]; k < raw.first[f + 1]; ++k) slivers_at[size_t(raw.ids[size_t(k)])].push_back(int(f));
      }
    // The group whose seed plane is nearest to all points of f (within the offset), and that
    // distance; −1 when none is.
    auto place = [&](size_t f, double& best_d) {
      int best = -1;
      best_d = off_tol;
      for (int k = raw.first[f]; k < raw.first[f + 1]; ++k)
        for (int g : groups_of[size_t(raw.ids[size_t(k)])]) {
          const size_t s0 = seed[size_t(g)];
          double d = 0;
          for (int q = raw.first[f]; q < raw.first[f + 1]; ++q)
            d = std::max(d, std::abs(raw.normal[s0].dot(points[size_t(raw.ids[size_t(q)])]) - raw.offset[s0]));
          if (d < best_d || (d == best_d && best >= 0 && g < best)) best = g, best_d = d;
        }
      return best;
    };
    std::vector<double> dist(nraw, 0);
    for (size_t head = 0; head < queue.size(); ++head) {
      const size_t f = queue[head];
      if (group[f] >= 0) continue;
      const int g = place(f, dist[f]);
      if (g < 0) continue;
      group[f] = g;
      noteGroup(f, g);
      for (int k = raw.first[f]; k < raw.first[f + 1]; ++k)
        for (int o : slivers_at[size_t(raw.ids[size_t(k)])])
          if (group[size_t(o)] < 0) queue.push_back(size_t(o));
    }
    // A sliver along an edge of the hull (three rim points of a cap) is within the offset of
    // both planes there and may have met the side first: move it where it lies nearest, now
    // that every group it touches is known.
    for (int sweep = 0; sweep < 4; ++sweep) {
      bool moved = false;
      for (size_t f = 0; f < nraw; ++f) {
        if (!sliver[f] || group[f] < 0) continue;
        double d;
        const int g = place(f, d);
        if (g >= 0 && g != group[f] && d < dist[f]) {
          group[f] = g, dist[f] = d, moved = true;
          noteGroup(f, g);
        }
      }
      if (!moved) break;
    }
    for (size_t f = 0; f < nraw; ++f) {
      if (!sliver[f]) continue;
      if (group[f] < 0) {  // a thin facet of its own (qhull's normal; none better)
        group[f] = int(seed.size());
        seed.push_back(f);
        members.push_back({});
      }
      members[size_t(group[f])].push_back(f);
    }
  }
}

// One facet per group: its points (vertices and qhull's coplanar points), qhull's triangles,
// the plane refitted to all points along the seed's normal, boundary, area, dual point.
std::vector<HullFacet> mergedFacets(const RawFacets& raw, const FacetGroups& fg, const std::vector<Vec3>& points) {
  const std::vector<size_t>& seed = fg.seed;
  const std::vector<std::vector<size_t>>& members = fg.members;
  std::vector<HullFacet> out;
  out.reserve(members.size());
  FacetBuilder build;
  for (size_t g = 0; g < members.size(); ++g) {
    HullFacet h;
    std::vector<int>& ids = build.ids;
    ids.clear();
    for (size_t f : members[g]) {
      ids.insert(ids.end(), raw.ids.begin() + raw.first[f], raw.ids.begin() + raw.first[f + 1]);
      ids.insert(ids.end(), raw.cids.begin() + raw.cfirst[f], raw.cids.begin() + raw.cfirst[f + 1]);
      if (raw.first[f + 1] - raw.first[f] == 3) {
        const int* t = raw.ids.data() + raw.first[f];
        h.triangles.push_back({t[0], t[1], t[2]});
      }
    }
    build.finish(points, raw.normal[seed[g]], h);
    out.push_back(std::move(h));
  }
  return out;
}

}  // namespace

PlaneFit fitPlane(const std::vector<Vec3>& points, const std::vector<int>& ids, const Vec3& outward) {
  Vec3 c = Vec3::Zero();
  for (int k : ids) c += points[size_t(k)];
  c /= double(ids.size());
  Vec3 n = outward;
  if (ids.size() > 3) {
    Mat3 cov = Mat3::Zero();
    for (int k : ids) cov += (points[size_t(k)] - c) * (points[size_t(k)] - c).transpose();
    Eigen::SelfAdjointEigenSolver<Mat3> es(cov);
    const Vec3 e = es.eigenvectors().col(0);
    if (e.allFinite() && e.norm() > 0.5) n = e.dot(outward) < 0 ? -e : e;
  }
  n.normalize();
  return {n, n.dot(c)};
}

std::vector<HullFacet> convexHull(const std::vector<Vec3>& points, const HullOptions& options) {
  if (points.size() < 4) throw Error("convex hull needs at least 4 points");
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double diag = (hi - lo).norm();
  const Vec3 centre = 0.5 * (lo + hi);  // qhull works best near the origin
  RawFacets raw = qhullFacets(points, centre, diag);
  // Merge triangles of one plane: equal normals within the angle and equal offsets.
  const double off_tol = options.coplanar_offset * diag;
  sortRawFacets(raw);
  const std::vector<char> sliver = refitTriangles(raw, points, options.coplanar_angle, off_tol);
  FacetGroups groups = groupCoplanarFacets(raw, sliver, points, options.coplanar_angle, off_tol);
  placeSlivers(raw, sliver, points, off_tol, groups);
  std::vector<HullFacet> out = mergedFacets(raw, groups, points);
  sortFacets(out);
  return out;
}

std::vector<HullFacet> hullOfConvexSurface(const std::vector<Vec3>& points, const ConvexSurface& surface) {
  std::vector<HullFacet> out(surface.planes());
  parallelChunks(out.size(), 20000, [&](size_t begin, size_t end) {
    FacetBuilder build;
    for (size_t k = begin; k < end; ++k) {
      HullFacet& h = out[k];
      const auto t0 = surface.triangles.begin() + surface.first[k], t1 = surface.triangles.begin() + surface.first[k + 1];
      h.triangles.assign(t0, t1);
      h.faces.assign(surface.faces.begin() + surface.face_first[k], surface.faces.begin() + surface.face_first[k + 1]);
      build.ids.clear();
      for (auto t = t0; t != t1; ++t) build.ids.insert(build.ids.end(), t->begin(), t->end());
      build.finish(points, surface.outward[k], h, surface.fitted[k] ? &surface.offset[k] : nullptr);
    }
  });
  sortFacets(out);
  return out;
}

bool isHullPlane(const Vec3& dual, const std::vector<Vec3>& points, double eps) {
  for (const Vec3& p : points)
    if (positionVectorIntersects(dual, p, eps)) return false;
  return true;
}

HullSupport::HullSupport(const std::vector<Vec3>& points, const std::vector<HullFacet>& hull)
    : points_(points) {
  // Each point's neighbours along the triangles' edges, sorted and without repeats (CSR).
  std::vector<int> count(points.size() + 1, 0);
  for (const HullFacet& h : hull)
    for (const auto& t : h.triangles)
      for (int k = 0; k < 3; ++k) count[size_t(t[k]) + 1] += 2;
  for (size_t i = 0; i < points.size(); ++i) count[i + 1] += count[i];
  std::vector<int> adj(size_t(count.back()));
  {
    std::vector<int> fill(count.begin(), count.end() - 1);
    for (const HullFacet& h : hull)
      for (const auto& t : h.triangles)
        for (int k = 0; k < 3; ++k) {
          adj[size_t(fill[size_t(t[k])]++)] = t[(k + 1) % 3];
          adj[size_t(fill[size_t(t[k])]++)] = t[(k + 2) % 3];
        }
  }
  first_.assign(points.size() + 1, 0);
  next_.reserve(adj.size() / 2);
  for (size_t i = 0; i < points.size(); ++i) {
    auto b = adj.begin() + count[i], e = adj.begin() + count[i + 1];
    std::sort(b, e);
    next_.insert(next_.end(), b, std::unique(b, e));
    first_[i + 1] = int(next_.size());
    if (any_ < 0 && first_[i + 1] > first_[i]) any_ = int(i);
  }
}

int HullSupport::support(const Vec3& d, int start) const {
  int v = start >= 0 ? start : any_;
  if (v < 0) return -1;
  double best = d.dot(points_[v]);
  for (bool moved = true; moved;) {
    moved = false;
    for (int k = first_[v]; k < first_[v + 1]; ++k) {
      double x = d.dot(points_[next_[k]]);
      if (x > best) {
        best = x;
        v = next_[k];
        moved = true;
      }
    }
  }
  return v;
}

bool HullSupport::isHullPlane(const Vec3& dual, const Vec3& origin, double eps, int start) const {
  int v = support(dual, start);
  return v < 0 || !positionVectorIntersects(dual, points_[v] - origin, eps);
}

bool insideHull(const std::vector<HullFacet>& hull, const Vec3& p, double margin) {
  for (const HullFacet& h : hull)
    if (h.normal.dot(p) - h.offset > -margin) return false;
  return true;
}

}  // namespace dg
