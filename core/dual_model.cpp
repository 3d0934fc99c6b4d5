#include "core/dual_model.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <future>
#include <limits>
#include <numeric>
#include <cstdio>

#include "core/error.h"
#include "core/parallel.h"

namespace dg {

namespace {

// Half-edge h = 3t + k runs from tri[t][k] to tri[t][(k+1)%3].
inline int nextHe(int h) { return h - h % 3 + (h % 3 + 1) % 3; }
inline int prevHe(int h) { return h - h % 3 + (h % 3 + 2) % 3; }

struct HalfEdges {
  std::vector<int> twin;     // twin half-edge of each half-edge
  std::vector<int> vert_he;  // one half-edge leaving each vertex
};

// Items 0..n−1 grouped by key(i) ∈ [0, nkeys) with a counting sort (stable: each group keeps
// increasing items): group k is order[first[k] .. first[k + 1]).
struct Buckets {
  std::vector<int> first, order;
};
template <class Key>
Buckets bucketBy(int n, size_t nkeys, Key key) {
  Buckets b;
  b.first.assign(nkeys + 1, 0);
  for (int i = 0; i < n; ++i) ++b.first[size_t(key(i)) + 1];
  for (size_t k = 0; k < nkeys; ++k) b.first[k + 1] += b.first[k];
  b.order.resize(size_t(n));
  std::vector<int> fill(b.first.begin(), b.first.end() - 1);
  for (int i = 0; i < n; ++i) b.order[size_t(fill[size_t(key(i))]++)] = i;
  return b;
}

// Twins by bucketing each edge's half-edges on its lower vertex and sorting each bucket on the
// higher one: near-linear, no per-edge allocation, and no scan that grows with a vertex's
// valence (a cap fanned from one centre puts 250 000 edges on it). The mesh is a closed
// oriented 2-manifold (prepareMesh guarantees it), so every edge occurs exactly twice.
HalfEdges buildHalfEdges(const TriangleMesh& m) {
  const int nh = int(m.triangles.size()) * 3;
  const size_t nv = m.positions.size();
  auto from = [&](int h) { return m.triangles[size_t(h / 3)][size_t(h % 3)]; };
  auto to = [&](int h) { return m.triangles[size_t(h / 3)][size_t((h % 3 + 1) % 3)]; };
  const Buckets by_lower = bucketBy(nh, nv, [&](int h) { return std::min(from(h), to(h)); });
  HalfEdges he;
  he.twin.assign(size_t(nh), -1);
  std::vector<std::pair<int, int>> bucket;  // (higher vertex, h) of one lower vertex
  for (size_t v = 0; v < nv; ++v) {
    bucket.clear();
    for (int i = by_lower.first[v]; i < by_lower.first[v + 1]; ++i) {
      const int h = by_lower.order[size_t(i)];
      bucket.emplace_back(std::max(from(h), to(h)), h);
    }
    std::sort(bucket.begin(), bucket.end());
    for (size_t i = 0; i < bucket.size(); i += 2) {
      if (i + 1 == bucket.size() || bucket[i].first != bucket[i + 1].first)
        throw Error("mesh is not closed (internal)");
      he.twin[size_t(bucket[i].second)] = bucket[i + 1].second;
      he.twin[size_t(bucket[i + 1].second)] = bucket[i].second;
    }
  }
  he.vert_he.assign(nv, -1);
  for (int h = nh - 1; h >= 0; --h) he.vert_he[size_t(from(h))] = h;  // the smallest h from each vertex
  return he;
}

// Volume centroid of a closed outward mesh (tetrahedra from a reference point).
Vec3 volumeCentroid(const TriangleMesh& m, double* volume) {
  Vec3 ref = m.positions.empty() ? Vec3::Zero() : m.positions[0];
  double vol = 0;
  Vec3 acc = Vec3::Zero();
  for (const auto& t : m.triangles) {
    Vec3 a = m.positions[t[0]] - ref, b = m.positions[t[1]] - ref, c = m.positions[t[2]] - ref;
    double v = a.dot(b.cross(c)) / 6.0;
    vol += v;
    acc += v * (a + b + c) / 4.0;
  }
  if (volume) *volume = vol;
  return vol != 0 ? Vec3(ref + acc / vol) : ref;
}

// True when no triangle's neighbour across an edge rises above the triangle's plane by more
// than `margin`: a cheap first test for convexity, before faces exist.
bool noReflexEdge(const TriangleMesh& m, const HalfEdges& he, double margin) {
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& T = m.triangles[t];
    const Vec3& a = m.positions[size_t(T[0])];
    const Vec3 n = (m.positions[size_t(T[1])] - a).cross(m.positions[size_t(T[2])] - a);
    const double len = n.norm();
    if (!(len > 0)) continue;
    for (int k = 0; k < 3; ++k) {
      const int tw = he.twin[3 * t + size_t(k)];
      const int opposite = m.triangles[size_t(tw / 3)][size_t((tw % 3 + 2) % 3)];
      if (n.dot(m.positions[size_t(opposite)] - a) > margin * len) return false;
    }
  }
  return true;
}

// Point in a convex polygon (counter-clockwise about n), with margin inside.
bool insideConvexPolygon(const std::vector<Vec3>& poly, const Vec3& n, const Vec3& p,
                         double margin) {
  for (size_t k = 0; k < poly.size(); ++k) {
    Vec3 a = poly[k], b = poly[(k + 1) % poly.size()];
    Vec3 e = b - a;
    if (e.norm() == 0) continue;
    Vec3 inward = n.cross(e).normalized();
    if ((p - a).dot(inward) < margin) return false;
  }
  return true;
}


// Roll 0 for a vertical grasp axis (DualModel::level_reference): from the resting facet's
// centroid towards its boundary point of lowest index, horizontal. Point indices follow the
// file, so this direction turns with the part under any rigid motion of the input.
Vec3 levelReference(const HullFacet& rest) {
  if (rest.polygon.size() < 3 || rest.polygon_ids.size() != rest.polygon.size()) return Vec3(0, 0, -1);
  const size_t lowest = size_t(std::min_element(rest.polygon_ids.begin(), rest.polygon_ids.end()) - rest.polygon_ids.begin());
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : rest.polygon) c += p;
  c /= double(rest.polygon.size());
  Vec3 d = rest.polygon[lowest] - c;
  d.y() = 0;  // the facet lies in the table plane, y = const in the model frame
  return d.norm() > 0 ? Vec3(d.normalized()) : Vec3(0, 0, -1);
}

double minPlaneClearance(const std::vector<PlaneFit>& planes, const Vec3& p) {
  double m = std::numeric_limits<double>::infinity();
  for (const PlaneFit& f : planes) m = std::min(m, std::abs(f.normal.dot(p) - f.offset));
  return m;
}

}  // namespace

std::string precisionWarning(const DualModel& m) {
  const PrecisionMultiples k;
  const double q = m.precision.quantization, e = m.precision.positionError();
  const bool small_features = q > 0 && m.feature_size < k.features * q;
  const bool close_decisions = e > 0 && m.decision_margin < k.decisions * e;
  if (small_features || close_decisions) {
    char buf[480];
    if (small_features)
      std::snprintf(buf, sizeof buf,
                    "the file is too coarse for the part's size: its %s coordinates resolve %.2g (file units) "
                    "here, and its shortest edge is %.2g, less than %g times that; faces may split or merge "
                    "differently in a finer file",
                    m.precision.encoding.c_str(), q, m.feature_size, k.features);
    else
      std::snprintf(buf, sizeof buf,
                    "the file is too coarse for the part's size: its %s coordinates resolve %.2g (file units) "
                    "here, and a coplanar merge cleared its threshold by only %.2g; faces may split or merge "
                    "differently in a finer file",
                    m.precision.encoding.c_str(), q, m.decision_margin);
    return buf;
  }
  return precisionNote(m.requested_tolerances, m.tolerances, m.precision, m.diagonal,
                       0.5 * (m.bbox_min + m.bbox_max));
}

std::string faceName(int index) {
  std::string s;
  int i = index;
  do {
    s.insert(s.begin(), char('A' + i % 26));
    i = i / 26 - 1;
  } while (i >= 0);
  return s;
}

Mat4 ModelFrame::modelToFile() const {
  Mat4 m = Mat4::Identity();
  m.block<3, 3>(0, 0) = rotation.transpose();
  m.block<3, 1>(0, 3) = origin_in_file;
  return m;
}

std::array<Vec3, 2> DualModel::dualEdge(int e) const {
  return {faces[edges[e].faces[0]].dual, faces[edges[e].faces[1]].dual};
}

std::vector<Vec3> DualModel::dualFace(int v) const {
  std::vector<Vec3> out;
  for (int f : vertices[v].faces) out.push_back(faces[f].dual);
  return out;
}

std::vector<int> DualModel::faceVertices(int f) const {
  std::vector<int> out;
  for (const auto& loop : faces[f].loops) out.insert(out.end(), loop.begin(), loop.end());
  return out;
}

DualModel buildDualModel(const LoadedMesh& loaded, const ModelOptions& options) {
  const TriangleMesh& file_mesh = loaded.mesh;  // file frame
  const int nt = int(file_mesh.triangles.size());
  const int nv = int(file_mesh.positions.size());
  if (nt < 4) throw Error(loaded.source, "too few triangles for a solid");

  DualModel model;
  model.source = loaded.source;
  model.bodies = int(loaded.bodies.size());
  model.body = loaded.body;
  model.body_info = loaded.bodies;
  model.degenerate_triangles = loaded.degenerate_triangles;
  model.precision = file_mesh.precision;
  model.bbox_min = model.bbox_max = file_mesh.positions.empty() ? Vec3::Zero() : file_mesh.positions[0];
  for (const Vec3& p : file_mesh.positions) {
    model.bbox_min = model.bbox_min.cwiseMin(p);
    model.bbox_max = model.bbox_max.cwiseMax(p);
  }
  {
    Vec3 mean = Vec3::Zero();
    for (const Vec3& p : file_mesh.positions) mean += p;
    mean /= double(std::max<size_t>(1, file_mesh.positions.size()));
    double r2 = 0;
    for (const Vec3& p : file_mesh.positions) r2 = std::max(r2, (p - mean).squaredNorm());
    model.diagonal = 2 * std::sqrt(r2);
  }
  const double diag = model.diagonal;
  model.requested_tolerances = options.tolerances;
  model.tolerances = effectiveTolerances(options.tolerances, diag, model.precision);
  const Tolerances& tol = model.tolerances;

  // Everything below works in a frame centred on the part (the file frame moved by `centre`),
  // so that no difference of two far-off coordinates adds rounding to what the file carries.
  const Vec3 centre = 0.5 * (model.bbox_min + model.bbox_max);
  TriangleMesh centred;
  centred.triangles = file_mesh.triangles;
  centred.positions.resize(file_mesh.positions.size());
  for (size_t v = 0; v < centred.positions.size(); ++v) centred.positions[v] = file_mesh.positions[v] - centre;
  const TriangleMesh& fm = centred;

  // The hull needs only the vertices: from 2 000 of them qhull runs beside steps 1–3 (its own
  // qhT, so reentrant); an exception reaches get() below. Smaller ones build it in place: a
  // first thread in a process (stack, malloc arena) costs about as much as qhull's ~1 ms there.
  // A surface with no reflex edge between its triangles may be convex: its hull then comes from
  // its own faces (decided after step 3), and qhull runs only when that fails.
  const HullOptions hopt{tol.coplanar_angle, tol.coplanar_offset};  // the raised offset
  const HalfEdges he = buildHalfEdges(fm);
  const bool maybe_convex = noReflexEdge(fm, he, tol.coplanar_offset * diag);
  constexpr int kParallelHullVertices = 2000;
  std::future<std::vector<HullFacet>> hull_job;
  if (!maybe_convex)
    hull_job = std::async(nv >= kParallelHullVertices ? std::launch::async : std::launch::deferred,
                          [&fm, hopt] { return convexHull(fm.positions, hopt); });

  // ---- 1. Planar faces: grow regions of edge-adjacent coplanar triangles (§3.1, DESIGN.md).
  std::vector<Vec3> tri_n(nt);
  std::vector<double> tri_area(nt);
  for (int t = 0; t < nt; ++t) {
    const auto& T = fm.triangles[t];
    Vec3 c = (fm.positions[T[1]] - fm.positions[T[0]]).cross(fm.positions[T[2]] - fm.positions[T[0]]);
    tri_area[t] = 0.5 * c.norm();
    tri_n[t] = tri_area[t] > 0 ? Vec3(c.normalized()) : Vec3::Zero();
  }
  // Seeds in decreasing area: a large triangle's normal is the most reliable plane estimate.
  // Areas equal up to rounding (a grid-meshed face, a tessellated cylinder's strips) must tie,
  // so they are compared on a grid of 2^-20 of the largest area and ties go to the file order:
  // otherwise a rigid motion of the input would choose other seeds.
  std::vector<int> order(nt);
  {
    const double max_area = nt > 0 ? *std::max_element(tri_area.begin(), tri_area.end()) : 0.0;
    const double quantum = max_area > 0 ? std::ldexp(max_area, -20) : 1.0;
    std::vector<std::pair<double, int>> by_area(static_cast<size_t>(nt));
    for (int t = 0; t < nt; ++t) by_area[size_t(t)] = {-std::floor(tri_area[size_t(t)] / quantum), t};
    std::sort(by_area.begin(), by_area.end());
    for (int t = 0; t < nt; ++t) order[size_t(t)] = by_area[size_t(t)].second;
  }
  const double cos_tol = std::cos(tol.coplanar_angle);
  const double off_tol = tol.coplanar_offset * diag;
  const double position_error = model.precision.positionError();
  std::vector<int> region(nt, -1);
  int nregions = 0;
  std::vector<int> stack;
  double margin = std::numeric_limits<double>::infinity();  // see DualModel::feature_size
  for (int seed : order) {
    if (region[seed] >= 0) continue;
    const int r = nregions++;
    // The region's plane is refitted as it grows (area-weighted normal through the area-weighted
    // centroid): a small seed's normal carries its rounding across the whole face otherwise.
    Vec3 sum_n = tri_area[seed] * tri_n[seed];
    Vec3 sum_c = tri_area[seed] * (fm.positions[fm.triangles[seed][0]] + fm.positions[fm.triangles[seed][1]] +
                                   fm.positions[fm.triangles[seed][2]]) / 3.0;
    double sum_a = tri_area[seed];
    Vec3 n0 = tri_n[seed];
    double d0 = n0.dot(sum_c / sum_a);
    region[seed] = r;
    stack.assign(1, seed);
    while (!stack.empty()) {
      int t = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        int u = he.twin[3 * t + k] / 3;
        if (region[u] >= 0) continue;
        const auto& U = fm.triangles[u];
        double far = 0;
        for (int j = 0; j < 3; ++j) far = std::max(far, std::abs(n0.dot(fm.positions[U[j]]) - d0));
        const double longest = std::max({(fm.positions[U[0]] - fm.positions[U[1]]).norm(),
                                         (fm.positions[U[1]] - fm.positions[U[2]]).norm(),
                                         (fm.positions[U[2]] - fm.positions[U[0]]).norm()});
        const double height = longest > 0 ? 2 * tri_area[u] / longest : 0.0;  // the smallest
        // A triangle's normal is uncertain by about 2e/height from its vertices' rounding; a
        // sliver's own normal is noise, so its vertices on the plane decide.
        const double noise = height > 0 ? 2 * position_error / height : 1.0;
        const bool sliver = tri_area[u] < 1e-3 * longest * longest || noise >= tol.coplanar_angle;
        const double c = std::clamp(tri_n[u].dot(n0), -1.0, 1.0);
        const double angle = std::acos(c);
        const double angle_tol = tol.coplanar_angle + noise;
        const bool on_plane = far <= off_tol;
        const bool aligned = angle < angle_tol || (sliver && c > 0);
        // How far a vertex would move to turn this decision (angle margins as a height's tilt).
        const double m_off = std::abs(off_tol - far);
        const double m_ang = sliver ? std::numeric_limits<double>::infinity() : height * std::abs(angle - angle_tol);
        if (on_plane && aligned) {
          margin = std::min(margin, std::min(m_off, m_ang));
          region[u] = r;
          stack.push_back(u);
          sum_n += tri_area[u] * tri_n[u];
          sum_c += tri_area[u] * (fm.positions[U[0]] + fm.positions[U[1]] + fm.positions[U[2]]) / 3.0;
          sum_a += tri_area[u];
          if (sum_n.norm() > 0) n0 = sum_n.normalized();
          d0 = n0.dot(sum_c / sum_a);
        } else {
          margin = std::min(margin, std::max(on_plane ? 0.0 : m_off, aligned ? 0.0 : m_ang));
        }
      }
    }
  }
  // Face ids by smallest triangle index: they follow the file, not the coordinates.
  std::vector<int> first_tri(nregions, nt);
  for (int t = 0; t < nt; ++t) first_tri[region[t]] = std::min(first_tri[region[t]], t);
  std::vector<int> rorder(nregions);
  std::iota(rorder.begin(), rorder.end(), 0);
  std::sort(rorder.begin(), rorder.end(), [&](int a, int b) { return first_tri[a] < first_tri[b]; });
  std::vector<int> rank(nregions);
  for (int i = 0; i < nregions; ++i) rank[rorder[i]] = i;
  std::vector<int> tri_face(nt);
  for (int t = 0; t < nt; ++t) tri_face[t] = rank[region[t]];
  const int nf = nregions;

  std::vector<std::vector<int>> face_tris(nf);
  for (int t = 0; t < nt; ++t) face_tris[tri_face[t]].push_back(t);

  // Plane of each face fitted to all of its vertices (file frame; DESIGN.md: fit to all).
  std::vector<PlaneFit> plane(nf);
  std::vector<double> area(nf, 0);
  parallelChunks(size_t(nf), 20000, [&](size_t begin, size_t end) {
    std::vector<int> mark(nv, -1);
    std::vector<int> pts;
    for (int f = int(begin); f < int(end); ++f) {
      pts.clear();
      Vec3 hint = Vec3::Zero();
      for (int t : face_tris[f]) {
        hint += tri_area[t] * tri_n[t];
        area[f] += tri_area[t];
        for (int v : fm.triangles[t])
          if (mark[v] != f) {
            mark[v] = f;
            pts.push_back(v);
          }
      }
      plane[f] = fitPlane(fm.positions, pts, (hint.norm() > 0 ? hint : tri_n[face_tris[f][0]]).normalized());
    }
  });

  // Faces with equal planes (B and C of Fig. 1) are one plane for counting vertex planes.
  std::vector<int> plane_class(nf);
  {
    // Greedy in offset order; candidates come from a grid on the normals, since a window on the
    // offset alone is quadratic when all planes are at one distance (a sphere about the origin).
    // The grid holds offset ranks, so a cell's members are in offset order and the scan of one
    // stops at the first plane beyond the offset tolerance (curved CAD surfaces put dozens of
    // faces in one cell).
    std::vector<int> idx(nf);
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(), [&](int a, int b) { return plane[a].offset < plane[b].offset; });
    std::vector<Vec3> normals(nf);
    for (int i = 0; i < nf; ++i) normals[i] = plane[idx[i]].normal;
    const NormalGrid grid(normals, tol.coplanar_angle);
    std::vector<int> cls(nf, -1);  // by offset rank
    int ncls = 0;
    for (int i = 0; i < nf; ++i) {
      if (cls[i] >= 0) continue;
      cls[i] = ncls++;
      const PlaneFit& pa = plane[idx[i]];
      // Unclassified faces all come later in offset order than this one.
      grid.near(pa.normal, [&](int c) {
        const auto first = grid.members.begin() + grid.start[c], last = grid.members.begin() + grid.end[c];
        for (auto it = std::upper_bound(first, last, i); it != last; ++it) {
          const int r = *it;
          const PlaneFit& pb = plane[idx[r]];
          if (pb.offset - pa.offset > off_tol) break;
          if (cls[r] < 0 && pa.normal.dot(pb.normal) > cos_tol) cls[r] = cls[i];
        }
      });
    }
    for (int i = 0; i < nf; ++i) plane_class[idx[i]] = cls[i];
  }

  // ---- 2. Vertex table (§3.1.2): faces around each vertex in cyclic order, counter-clockwise
  // seen from outside. From half-edge v→a of triangle (v,a,b), the next triangle around v is
  // the one holding v→b, the twin of b→v.
  std::vector<std::vector<int>> vfaces(nv);
  std::vector<int> nplanes(nv, 0);
  {
    std::vector<int> seen;
    for (int v = 0; v < nv; ++v) {
      int h0 = he.vert_he[v];
      if (h0 < 0) continue;
      auto& fl = vfaces[v];
      int h = h0;
      do {
        int f = tri_face[h / 3];
        if (fl.empty() || fl.back() != f) fl.push_back(f);
        h = he.twin[prevHe(h)];
      } while (h != h0);
      while (fl.size() > 1 && fl.front() == fl.back()) fl.pop_back();
      seen.clear();
      for (int f : fl) seen.push_back(plane_class[f]);
      std::sort(seen.begin(), seen.end());
      nplanes[v] = int(std::unique(seen.begin(), seen.end()) - seen.begin());
    }
  }

  // ---- 3. Boundary loops of each face from half-edges whose twin lies in another face.
  std::vector<char> is_boundary(3 * nt, 0);
  for (int h = 0; h < 3 * nt; ++h) is_boundary[h] = tri_face[h / 3] != tri_face[he.twin[h] / 3];
  std::vector<std::vector<std::vector<int>>> loops_he(nf);  // half-edges per loop
  {
    std::vector<char> used(3 * nt, 0);
    for (int f = 0; f < nf; ++f) {
      for (int t : face_tris[f])
        for (int k = 0; k < 3; ++k) {
          int h0 = 3 * t + k;
          if (!is_boundary[h0] || used[h0]) continue;
          std::vector<int> loop;
          int h = h0;
          do {
            used[h] = 1;
            loop.push_back(h);
            int g = nextHe(h);
            while (!is_boundary[g]) g = nextHe(he.twin[g]);  // rotate about the end vertex
            h = g;
          } while (h != h0 && !used[h]);
          loops_he[f].push_back(std::move(loop));
        }
    }
  }

  // Model vertices: three or more distinct planes. A point on two planes but touching three
  // faces (two coplanar neighbours meet there) stays, so each edge keeps one pair of faces; a
  // loop that would keep fewer than three vertices keeps all of its points.
  std::vector<char> keep(nv, 0);
  for (int v = 0; v < nv; ++v) keep[v] = nplanes[v] >= 3 || (nplanes[v] == 2 && vfaces[v].size() > 2);
  for (int f = 0; f < nf; ++f)
    for (const auto& loop : loops_he[f]) {
      int kept = 0;
      for (int h : loop) kept += keep[fm.triangles[h / 3][h % 3]];
      if (kept < 3)
        for (int h : loop) keep[fm.triangles[h / 3][h % 3]] = 1;
    }
  std::vector<int> vid(nv, -1);
  int nmv = 0;
  for (int v = 0; v < nv; ++v)
    if (keep[v]) vid[v] = nmv++;
  {
    int dropped = 0;
    for (int v = 0; v < nv; ++v) dropped += !keep[v] && nplanes[v] == 2;
    model.dropped_boundary_points = dropped;
  }

  // ---- 4. Origin (§3.2): the volume centroid, moved when a face plane passes too close.
  double volume = 0;
  const Vec3 centroid = volumeCentroid(fm, &volume);
  model.volume = volume;
  // Convex (§5.1): every edge between faces convex, every face one loop with the centroid
  // strictly inside its plane. The faces are then the hull's facets, one per plane class.
  bool convex_surface = maybe_convex;
  for (int f = 0; f < nf && convex_surface; ++f)
    convex_surface = loops_he[f].size() == 1 && plane[f].offset - plane[f].normal.dot(centroid) > off_tol;
  for (int h = 0; h < 3 * nt && convex_surface; ++h) {
    const int f = tri_face[h / 3], g = tri_face[he.twin[h] / 3];
    if (f == g) continue;
    const Vec3 dir = fm.positions[fm.triangles[h / 3][(h % 3 + 1) % 3]] - fm.positions[fm.triangles[h / 3][h % 3]];
    convex_surface = plane[f].normal.cross(plane[g].normal).dot(dir) >= 0;
  }
  std::vector<HullFacet> hull_file;
  if (convex_surface) {
    // Faces grouped by plane class (each group keeps increasing face ids).
    ConvexSurface surface;
    const Buckets by_class = bucketBy(nf, size_t(nf), [&](int f) { return plane_class[size_t(f)]; });
    surface.triangles.reserve(size_t(nt));
    surface.faces.reserve(size_t(nf));
    for (size_t c = 0; c < size_t(nf); ++c) {
      const int b = by_class.first[c], e = by_class.first[c + 1];
      if (b == e) continue;
      for (int i = b; i < e; ++i) {
        const int f = by_class.order[size_t(i)];
        surface.faces.push_back(f);
        for (int t : face_tris[f]) surface.triangles.push_back(fm.triangles[t]);
      }
      const int f0 = by_class.order[size_t(b)];
      surface.first.push_back(int(surface.triangles.size()));
      surface.face_first.push_back(int(surface.faces.size()));
      surface.outward.push_back(plane[f0].normal);
      surface.fitted.push_back(e - b == 1);  // step 1 fitted it to this face's points
      surface.offset.push_back(plane[f0].offset);
    }
    hull_file = hullOfConvexSurface(fm.positions, surface);
    model.hull_from_faces = true;
  } else {
    hull_file = hull_job.valid() ? hull_job.get() : convexHull(fm.positions, hopt);
  }
  const double clearance = tol.plane_clearance * diag;
  Vec3 origin = centroid;
  if (options.origin_in_file) {
    origin = *options.origin_in_file - centre;
    if (!origin.allFinite()) throw Error(loaded.source, "origin is not finite");
    double c = minPlaneClearance(plane, origin);
    if (c < clearance) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "a face plane passes within %.3g file units of the chosen origin (needs %.3g)",
                    c, clearance);
      throw Error(loaded.source, buf + roundingHint(options.tolerances, tol, model.precision));
    }
  } else if (minPlaneClearance(plane, centroid) < clearance) {
    // Search outward on a fixed set of directions for the nearest point that keeps every plane
    // clear and stays inside the hull (§7.2: planes through the origin have no dual point).
    bool found = false;
    std::vector<Vec3> dirs;
    for (int x = -1; x <= 1; ++x)
      for (int y = -1; y <= 1; ++y)
        for (int z = -1; z <= 1; ++z)
          if (x || y || z) dirs.push_back(Vec3(x, y, z).normalized());
    for (double r = 2 * clearance; r < 0.25 * diag && !found; r *= 1.5)
      for (const Vec3& d : dirs) {
        Vec3 p = centroid + r * d;
        if (minPlaneClearance(plane, p) >= clearance && insideHull(hull_file, p, clearance)) {
          origin = p;
          found = true;
          break;
        }
      }
    if (!found) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "no origin near the centroid keeps every face plane clear by %.3g file units",
                    clearance);
      throw Error(loaded.source, buf + roundingHint(options.tolerances, tol, model.precision));
    }
  }
  model.frame.centroid_in_file = centroid;
  model.frame.origin_in_file = origin;
  model.frame.origin_shift = (origin - centroid).norm();

  // ---- 5. Resting face: the stable hull facet with the lowest centroid (§3.2, +y up).
  // Faces in each hull facet's plane, found through a hash of the facet normals (a face plane
  // that supports the object holds a hull facet, so only these can be hull planes).
  {
    // Candidates: facets with the face's normal and offset; the dual predicate (§5.6.2) run on
    // the hull's points decides, and the face joins its closest candidate facet (equal
    // offsets to the last bit: the nearer normal, then the lower facet index).
    // A convex surface's facets hold their faces already: every face plane is a hull plane.
    if (!convex_surface) {
      std::vector<Vec3> hull_normals(hull_file.size());
      for (size_t i = 0; i < hull_normals.size(); ++i) hull_normals[i] = hull_file[i].normal;
      const NormalGrid grid(hull_normals, tol.coplanar_angle);
      const HullSupport support(fm.positions, hull_file);
      for (int f = 0; f < nf; ++f) {
        const Vec3 n = plane[f].normal;
        // Offsets compared where the face is: far from the file's origin a tiny angle moves a
        // plane's offset a lot.
        const Vec3& at = fm.positions[fm.triangles[face_tris[f][0]][0]];
        int match = -1;
        double best = 16 * off_tol;  // merged facets are refitted; the dual test below is exact
        double best_cos = -2;
        grid.near(n, [&](int c) {
          for (int k = grid.start[size_t(c)]; k < grid.end[size_t(c)]; ++k) {
            const int i = grid.members[size_t(k)];
            const HullFacet& h = hull_file[size_t(i)];
            const double cos = n.dot(h.normal);
            if (!(cos > cos_tol)) continue;
            const double doff = std::abs(h.normal.dot(at) - h.offset);
            if (doff < best || (doff == best && (cos > best_cos || (cos == best_cos && i < match)))) {
              best = doff;
              best_cos = cos;
              match = i;
            }
          }
        });
        if (match < 0) continue;
        // Dualized about the centroid here; the model frame's origin may differ by the clearance
        // shift, which changes no side of any plane by more than the tolerance.
        const double d = plane[f].offset - plane[f].normal.dot(centroid);
        if (std::abs(d) > 0 && support.isHullPlane(dualPoint(plane[f].normal, d), centroid, off_tol / std::abs(d),
                                                   hull_file[match].polygon_ids[0]))
          hull_file[match].faces.push_back(f);
      }
    }
    for (HullFacet& h : hull_file) {
      double best = -1;
      for (int f : h.faces)
        if (area[f] > best) {
          best = area[f];
          h.face = f;
        }
    }
  }
  int rest = -1;
  if (options.rest_face >= 0) {
    if (options.rest_face >= nf)
      throw Error(loaded.source, "rest face " + std::to_string(options.rest_face) +
                                     " does not exist (faces 0.." + std::to_string(nf - 1) + ")");
    for (size_t i = 0; i < hull_file.size(); ++i)
      for (int f : hull_file[i].faces)
        if (f == options.rest_face) rest = int(i);
    if (rest < 0) {
      throw Error(loaded.source, "face " + std::to_string(options.rest_face) +
                                     " is not on the convex hull, so the object cannot rest on it" +
                                     roundingHint(options.tolerances, tol, model.precision));
    }
  } else {
    double best = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < hull_file.size(); ++i) {
      const HullFacet& h = hull_file[i];
      double height = h.offset - h.normal.dot(centroid);
      Vec3 foot = centroid + height * h.normal;
      if (!insideConvexPolygon(h.polygon, h.normal, foot, off_tol)) continue;
      // Equal heights (a box on any of two opposite faces): keep the file's own "down", the
      // facet whose normal is nearest −y, so a part drawn y-up rests on its bottom.
      // (Heights equal within the offset tolerance tie: it covers the input's rounding.)
      const bool lower = height < best - off_tol;
      const bool tie = !lower && height <= best + off_tol;
      if (lower || (tie && -h.normal.y() > -hull_file[rest].normal.y() + 1e-9)) {
        best = std::min(best, height);
        rest = int(i);
      }
    }
    if (rest < 0) {  // no strictly stable facet (cannot happen for a solid); take the lowest
      for (size_t i = 0; i < hull_file.size(); ++i) {
        double height = hull_file[i].offset - hull_file[i].normal.dot(centroid);
        if (height < best) {
          best = height;
          rest = int(i);
        }
      }
    }
  }

  // ---- 6. Model frame: +y = −(rest normal); x = the file's x projected onto the table plane
  // (file z if x is vertical), so a part drawn y-up keeps its axes.
  // The resting face's own fitted plane when there is one, so that its dual point lies on the
  // −v axis exactly (the hull facet is fitted to all of the facet's points, a slightly other
  // plane); the table plane is then that face's plane.
  const int rest_face = hull_file[rest].face;
  if (rest_face >= 0) {
    hull_file[rest].normal = plane[rest_face].normal;
    hull_file[rest].offset = plane[rest_face].offset;
  }
  const Vec3 y = -hull_file[rest].normal;
  Vec3 x = Vec3::UnitX() - y * y.x();
  if (x.norm() < 1e-6) x = Vec3::UnitZ() - y * y.z();
  x.normalize();
  const Vec3 z = x.cross(y);
  Mat3 R;
  R.row(0) = x;
  R.row(1) = y;
  R.row(2) = z;
  model.frame.rotation = R;

  // ---- 7. Everything into the model frame.
  model.mesh.positions.resize(nv);
  for (int v = 0; v < nv; ++v) model.mesh.positions[v] = model.frame.toModel(fm.positions[v]);
  model.mesh.triangles = fm.triangles;
  model.triangle_face = tri_face;

  model.faces.resize(nf);
  parallelChunks(size_t(nf), 20000, [&](size_t begin, size_t end) {
  std::vector<double> signed_area;  // per loop of the current face
  std::vector<size_t> by_area;
  for (int f = int(begin); f < int(end); ++f) {
    Face& F = model.faces[f];
    F.name = faceName(f);
    F.normal = R * plane[f].normal;
    F.offset = plane[f].offset - plane[f].normal.dot(origin);
    F.dual = dualPoint(F.normal, F.offset);
    F.sign = dualSign(F.offset);
    F.area = area[f];
    F.triangles = std::move(face_tris[f]);  // not needed any more
    // Loops: outer first (largest positive area about the normal), then holes. Written in
    // place (one allocation per loop and list); reordered only when a face has holes.
    const auto& lhe = loops_he[f];
    F.loops.resize(lhe.size());
    F.neighbors.resize(lhe.size());
    signed_area.assign(lhe.size(), 0);
    for (size_t l = 0; l < lhe.size(); ++l) {
      const auto& loop = lhe[l];
      auto vert = [&](size_t k) { return fm.triangles[size_t(loop[k] / 3)][size_t(loop[k] % 3)]; };
      Vec3 sum = Vec3::Zero();
      size_t kept = 0;
      for (size_t k = 0; k < loop.size(); ++k) {
        sum += (fm.positions[size_t(vert(k))] - origin).cross(fm.positions[size_t(vert((k + 1) % loop.size()))] - origin);
        kept += keep[size_t(vert(k))];
      }
      signed_area[l] = 0.5 * sum.dot(plane[f].normal);
      // Start the loop at a kept vertex; each kept vertex opens an edge to the next kept one
      // whose neighbour face is the face across its first half-edge.
      size_t start = 0;
      while (start < loop.size() && !keep[size_t(vert(start))]) ++start;
      auto& verts = F.loops[l];
      auto& nbrs = F.neighbors[l];
      verts.reserve(kept);
      nbrs.reserve(kept);
      for (size_t k = 0; k < loop.size(); ++k) {
        const size_t i = (start + k) % loop.size();
        const int v = vert(i);
        if (keep[size_t(v)]) {
          verts.push_back(vid[size_t(v)]);
          nbrs.push_back(tri_face[size_t(he.twin[size_t(loop[i])] / 3)]);
        }
      }
    }
    if (lhe.size() > 1) {
      by_area.resize(lhe.size());
      std::iota(by_area.begin(), by_area.end(), size_t(0));
      std::stable_sort(by_area.begin(), by_area.end(),
                       [&](size_t x, size_t y) { return signed_area[x] > signed_area[y]; });
      std::vector<std::vector<int>> loops(lhe.size()), nbrs(lhe.size());
      for (size_t i = 0; i < by_area.size(); ++i) {
        loops[i] = std::move(F.loops[by_area[i]]);
        nbrs[i] = std::move(F.neighbors[by_area[i]]);
      }
      F.loops = std::move(loops);
      F.neighbors = std::move(nbrs);
    }
  }
  });

  model.vertices.resize(nmv);
  for (int v = 0; v < nv; ++v)
    if (vid[v] >= 0) {
      model.vertices[vid[v]].position = model.mesh.positions[v];
      model.vertices[vid[v]].faces = vfaces[v];
    }

  // ---- 8. Edges (§3.1.2): one per pair of consecutive loop vertices, kept from the side
  // of the lower face id; convex when the loop direction runs along n_f × n_g.
  for (int f = 0; f < nf; ++f) {
    const Face& F = model.faces[f];
    for (size_t l = 0; l < F.loops.size(); ++l)
      for (size_t k = 0; k < F.loops[l].size(); ++k) {
        int g = F.neighbors[l][k];
        if (g < f) continue;
        int a = F.loops[l][k], b = F.loops[l][(k + 1) % F.loops[l].size()];
        Edge e;
        e.vertices = {a, b};
        e.faces = {f, g};
        Vec3 dir = model.vertices[b].position - model.vertices[a].position;
        e.convex = F.normal.cross(model.faces[g].normal).dot(dir) >= 0;
        model.edges.push_back(e);
      }
  }
  model.convex = model.bodies == 1 &&
                 std::all_of(model.edges.begin(), model.edges.end(), [](const Edge& e) { return e.convex; });

  // ---- 9. Hull in the model frame and the on-hull flags in the dual domain (§5.6.2, (7.1.6)).
  model.hull = std::move(hull_file);  // not needed in the file frame any more
  for (HullFacet& h : model.hull) {
    const double offset = h.offset - h.normal.dot(origin);
    h.normal = R * h.normal;
    h.offset = offset;
    h.dual = dualPoint(h.normal, h.offset);
    for (Vec3& p : h.polygon) p = model.frame.toModel(p);
  }
  for (const HullFacet& h : model.hull)
    for (int f : h.faces) model.faces[f].on_hull = true;
  model.rest_hull_facet = rest;
  model.rest_face = model.hull[rest].face;
  if (model.rest_face >= 0) {
    // R · n_rest = −e_y up to rounding; the rest face lies in the table plane by definition.
    Face& F = model.faces[size_t(model.rest_face)];
    F.normal = Vec3(0, -1, 0);
    F.dual = dualPoint(F.normal, F.offset);
    model.hull[rest].normal = F.normal;
    model.hull[rest].offset = F.offset;
    model.hull[rest].dual = F.dual;
  }
  model.table_dual = model.hull[rest].dual;
  model.level_reference = levelReference(model.hull[rest]);
  model.decision_margin = std::min(margin, diag);  // no decision at all: nothing to turn
  model.feature_size = diag;
  for (const Edge& e : model.edges)
    model.feature_size = std::min(
        model.feature_size, (model.vertices[size_t(e.vertices[0])].position - model.vertices[size_t(e.vertices[1])].position).norm());
  // Back to the file frame: the centred frame was the file frame moved by `centre`.
  model.frame.origin_in_file += centre;
  model.frame.centroid_in_file += centre;
  return model;
}

DualModel loadDualModel(const std::string& path, const ModelOptions& options) {
  LoadOptions lo;
  lo.weld = options.tolerances.weld;
  lo.degenerate_area = options.tolerances.degenerate_area;
  lo.body = options.body;
  return buildDualModel(loadMesh(path, lo), options);
}

}  // namespace dg
