#include "core/dual_model_steps.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/parallel.h"

namespace dg::model_steps {

namespace {

// Point in a convex polygon (counter-clockwise about n), with margin inside.
bool insideConvexPolygon(const std::vector<Vec3>& poly, const Vec3& n, const Vec3& p, double margin) {
  for (size_t k = 0; k < poly.size(); ++k) {
    Vec3 a = poly[k], b = poly[(k + 1) % poly.size()];
    Vec3 e = b - a;
    if (e.norm() == 0) continue;
    Vec3 inward = n.cross(e).normalized();
    if ((p - a).dot(inward) < margin) return false;
  }
  return true;
}

}  // namespace

// ---- 1. Planar faces: grow regions of edge-adjacent coplanar triangles (§3.1, DESIGN.md).
PlanarFaces mergeCoplanarTriangles(const TriangleMesh& fm, const std::vector<int>& twin, const Tolerances& tol,
                                   double diag, double position_error) {
  const int nt = int(fm.triangles.size());
  const int nv = int(fm.positions.size());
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
  const double off_tol = tol.coplanar_offset * diag;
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
        int u = twin[3 * t + k] / 3;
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
  PlanarFaces out;
  out.decision_margin = margin;
  // Face ids by smallest triangle index: they follow the file, not the coordinates.
  std::vector<int> first_tri(nregions, nt);
  for (int t = 0; t < nt; ++t) first_tri[region[t]] = std::min(first_tri[region[t]], t);
  std::vector<int> rorder(nregions);
  std::iota(rorder.begin(), rorder.end(), 0);
  std::sort(rorder.begin(), rorder.end(), [&](int a, int b) { return first_tri[a] < first_tri[b]; });
  std::vector<int> rank(nregions);
  for (int i = 0; i < nregions; ++i) rank[rorder[i]] = i;
  std::vector<int>& tri_face = out.tri_face;
  tri_face.resize(nt);
  for (int t = 0; t < nt; ++t) tri_face[t] = rank[region[t]];
  const int nf = nregions;

  std::vector<std::vector<int>>& face_tris = out.triangles;
  face_tris.resize(nf);
  {
    std::vector<int> count(size_t(nf), 0);  // each list allocated once, at its size
    for (int t = 0; t < nt; ++t) ++count[size_t(tri_face[t])];
    for (int f = 0; f < nf; ++f) face_tris[size_t(f)].reserve(size_t(count[size_t(f)]));
  }
  for (int t = 0; t < nt; ++t) face_tris[tri_face[t]].push_back(t);

  // Plane of each face fitted to all of its vertices (file frame; DESIGN.md: fit to all).
  std::vector<PlaneFit>& plane = out.plane;
  plane.resize(nf);
  std::vector<double>& area = out.area;
  area.assign(nf, 0);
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
  out.plane_class = planeClasses(plane, tol.coplanar_angle, off_tol);
  return out;
}

std::vector<int> planeClasses(const std::vector<PlaneFit>& plane, double angle, double off_tol) {
  const int nf = int(plane.size());
  const double cos_tol = std::cos(angle);
  std::vector<int> plane_class(nf);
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
  const NormalGrid grid(normals, angle);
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
  return plane_class;
}

// ---- 2. Vertex table (§3.1.2): faces around each vertex in cyclic order, counter-clockwise
// seen from outside. From half-edge v→a of triangle (v,a,b), the next triangle around v is
// the one holding v→b, the twin of b→v.
VertexTable vertexTable(const TriangleMesh& fm, const HalfEdges& he, const PlanarFaces& faces) {
  return vertexTable(fm, he.twin, faces);
}

VertexTable vertexTable(const TriangleMesh& fm, const std::vector<int>& twin, const PlanarFaces& faces) {
  const int nv = int(fm.positions.size());
  // The smallest half-edge leaving each vertex (HalfEdges::firstOutgoing), −1 for none.
  std::vector<int> first_out(size_t(nv), -1);
  for (int h = 3 * int(fm.triangles.size()); h-- > 0;) first_out[size_t(halfEdgeFrom(fm.triangles, h))] = h;
  VertexTable out;
  std::vector<std::vector<int>>& vfaces = out.faces;
  vfaces.resize(nv);
  out.planes.assign(nv, 0);
  std::vector<int> seen, fl;  // fl: the walk's list, copied out at its size (one allocation)
  for (int v = 0; v < nv; ++v) {
    int h0 = first_out[size_t(v)];
    if (h0 < 0) continue;
    fl.clear();
    int h = h0;
    do {
      int f = faces.tri_face[h / 3];
      if (fl.empty() || fl.back() != f) fl.push_back(f);
      h = twin[size_t(prevHalfEdge(h))];
    } while (h != h0);
    while (fl.size() > 1 && fl.front() == fl.back()) fl.pop_back();
    vfaces[size_t(v)].assign(fl.begin(), fl.end());
    seen.clear();
    for (int f : fl) seen.push_back(faces.plane_class[f]);
    std::sort(seen.begin(), seen.end());
    out.planes[v] = int(std::unique(seen.begin(), seen.end()) - seen.begin());
  }
  return out;
}

// ---- 3. Boundary loops of each face from half-edges whose twin lies in another face.
FaceLoops boundaryLoops(const TriangleMesh& fm, const std::vector<int>& twin, const PlanarFaces& faces) {
  const int nt = int(fm.triangles.size());
  const int nf = faces.size();
  const std::vector<int>& tri_face = faces.tri_face;
  std::vector<char> is_boundary(3 * nt, 0);
  for (int h = 0; h < 3 * nt; ++h) is_boundary[h] = tri_face[h / 3] != tri_face[twin[h] / 3];
  FaceLoops loops_he(nf);  // half-edges per loop
  std::vector<char> used(3 * nt, 0);
  std::vector<int> loop;  // the walk's list, copied out at its size (one allocation)
  for (int f = 0; f < nf; ++f) {
    for (int t : faces.triangles[f])
      for (int k = 0; k < 3; ++k) {
        int h0 = 3 * t + k;
        if (!is_boundary[h0] || used[h0]) continue;
        loop.clear();
        int h = h0;
        do {
          used[h] = 1;
          loop.push_back(h);
          int g = nextHalfEdge(h);
          while (!is_boundary[g]) g = nextHalfEdge(twin[g]);  // rotate about the end vertex
          h = g;
        } while (h != h0 && !used[h]);
        loops_he[f].emplace_back(loop.begin(), loop.end());
      }
  }
  return loops_he;
}

ModelVertices modelVertices(const TriangleMesh& fm, const VertexTable& table, const FaceLoops& loops_he) {
  const int nv = int(fm.positions.size());
  const std::vector<int>& nplanes = table.planes;
  ModelVertices out;
  std::vector<char>& keep = out.keep;
  keep.assign(nv, 0);
  for (int v = 0; v < nv; ++v) keep[v] = nplanes[v] >= 3 || (nplanes[v] == 2 && table.faces[v].size() > 2);
  for (const auto& face_loops : loops_he)
    for (const auto& loop : face_loops) {
      int kept = 0;
      for (int h : loop) kept += keep[fm.triangles[h / 3][h % 3]];
      if (kept < 3)
        for (int h : loop) keep[fm.triangles[h / 3][h % 3]] = 1;
    }
  out.id.assign(nv, -1);
  for (int v = 0; v < nv; ++v)
    if (keep[v]) out.id[v] = out.count++;
  for (int v = 0; v < nv; ++v) out.dropped += !keep[v] && nplanes[v] == 2;
  return out;
}

// ---- 4. Origin (§3.2): the volume centroid, moved when a face plane passes too close.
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

bool noReflexEdge(const TriangleMesh& m, const std::vector<int>& twin, double margin) {
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& T = m.triangles[t];
    const Vec3& a = m.positions[size_t(T[0])];
    const Vec3 n = (m.positions[size_t(T[1])] - a).cross(m.positions[size_t(T[2])] - a);
    const double len = n.norm();
    if (!(len > 0)) continue;
    for (int k = 0; k < 3; ++k) {
      const int tw = twin[3 * t + size_t(k)];
      const int opposite = m.triangles[size_t(tw / 3)][size_t((tw % 3 + 2) % 3)];
      if (n.dot(m.positions[size_t(opposite)] - a) > margin * len) return false;
    }
  }
  return true;
}

bool facesFormConvexSurface(const TriangleMesh& fm, const std::vector<int>& twin, const PlanarFaces& faces,
                            const FaceLoops& loops_he, const Vec3& centroid, double off_tol) {
  const int nt = int(fm.triangles.size());
  const std::vector<PlaneFit>& plane = faces.plane;
  const std::vector<int>& tri_face = faces.tri_face;
  bool convex_surface = true;
  for (int f = 0; f < faces.size() && convex_surface; ++f)
    convex_surface = loops_he[f].size() == 1 && plane[f].offset - plane[f].normal.dot(centroid) > off_tol;
  for (int h = 0; h < 3 * nt && convex_surface; ++h) {
    const int f = tri_face[h / 3], g = tri_face[twin[h] / 3];
    if (f == g) continue;
    const Vec3 dir = fm.positions[fm.triangles[h / 3][(h % 3 + 1) % 3]] - fm.positions[fm.triangles[h / 3][h % 3]];
    convex_surface = plane[f].normal.cross(plane[g].normal).dot(dir) >= 0;
  }
  return convex_surface;
}

double minPlaneClearance(const std::vector<PlaneFit>& planes, const Vec3& p) {
  double m = std::numeric_limits<double>::infinity();
  for (const PlaneFit& f : planes) m = std::min(m, std::abs(f.normal.dot(p) - f.offset));
  return m;
}

std::optional<Vec3> clearOrigin(const std::vector<PlaneFit>& plane, const Vec3& centroid,
                                const std::vector<HullFacet>& hull, double clearance, double diag) {
  // Search outward on a fixed set of directions for the nearest point that keeps every plane
  // clear and stays inside the hull (§7.2: planes through the origin have no dual point).
  std::vector<Vec3> dirs;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x || y || z) dirs.push_back(Vec3(x, y, z).normalized());
  for (double r = 2 * clearance; r < 0.25 * diag; r *= 1.5)
    for (const Vec3& d : dirs) {
      Vec3 p = centroid + r * d;
      if (minPlaneClearance(plane, p) >= clearance && insideHull(hull, p, clearance)) return p;
    }
  return std::nullopt;
}

// ---- The hull (§5.6).
std::vector<HullFacet> hullOfConvexFaces(const TriangleMesh& fm, const PlanarFaces& faces) {
  const int nf = faces.size();
  // Faces grouped by plane class (each group keeps increasing face ids).
  ConvexSurface surface;
  const Buckets by_class = bucketBy(nf, size_t(nf), [&](int f) { return faces.plane_class[size_t(f)]; });
  surface.triangles.reserve(fm.triangles.size());
  surface.faces.reserve(size_t(nf));
  // At most one plane a face: reserved once (a million-face sphere has as many planes).
  surface.first.reserve(size_t(nf) + 1);
  surface.face_first.reserve(size_t(nf) + 1);
  surface.outward.reserve(size_t(nf));
  surface.fitted.reserve(size_t(nf));
  surface.offset.reserve(size_t(nf));
  for (size_t c = 0; c < size_t(nf); ++c) {
    const int b = by_class.first[c], e = by_class.first[c + 1];
    if (b == e) continue;
    for (int i = b; i < e; ++i) {
      const int f = by_class.order[size_t(i)];
      surface.faces.push_back(f);
      for (int t : faces.triangles[f]) surface.triangles.push_back(fm.triangles[t]);
    }
    const int f0 = by_class.order[size_t(b)];
    surface.first.push_back(int(surface.triangles.size()));
    surface.face_first.push_back(int(surface.faces.size()));
    surface.outward.push_back(faces.plane[f0].normal);
    surface.fitted.push_back(e - b == 1);  // step 1 fitted it to this face's points
    surface.offset.push_back(faces.plane[f0].offset);
  }
  return hullOfConvexSurface(fm.positions, surface);
}

void assignHullFaces(std::vector<HullFacet>& hull_file, const TriangleMesh& fm, const PlanarFaces& faces,
                     const Vec3& centroid, const Tolerances& tol, double diag, bool convex_surface) {
  // Faces in each hull facet's plane, found through a hash of the facet normals (a face plane
  // that supports the object holds a hull facet, so only these can be hull planes).
  // Candidates: facets with the face's normal and offset; the dual predicate (§5.6.2) run on
  // the hull's points decides, and the face joins its closest candidate facet (equal
  // offsets to the last bit: the nearer normal, then the lower facet index).
  // A convex surface's facets hold their faces already: every face plane is a hull plane.
  const std::vector<PlaneFit>& plane = faces.plane;
  const double cos_tol = std::cos(tol.coplanar_angle);
  const double off_tol = tol.coplanar_offset * diag;
  if (!convex_surface) {
    std::vector<Vec3> hull_normals(hull_file.size());
    for (size_t i = 0; i < hull_normals.size(); ++i) hull_normals[i] = hull_file[i].normal;
    const NormalGrid grid(hull_normals, tol.coplanar_angle);
    const HullSupport support(fm.positions, hull_file);
    for (int f = 0; f < faces.size(); ++f) {
      const Vec3 n = plane[f].normal;
      // Offsets compared where the face is: far from the file's origin a tiny angle moves a
      // plane's offset a lot.
      const Vec3& at = fm.positions[fm.triangles[faces.triangles[f][0]][0]];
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
      if (faces.area[f] > best) {
        best = faces.area[f];
        h.face = f;
      }
  }
}

// ---- 5. Resting face: the stable hull facet with the lowest centroid (§3.2, +y up).
int stableRestFacet(const std::vector<HullFacet>& hull_file, const Vec3& centroid, double off_tol) {
  int rest = -1;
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
  return rest;
}

int hullFacetOfFace(const std::vector<HullFacet>& hull, int face) {
  int rest = -1;
  for (size_t i = 0; i < hull.size(); ++i)
    for (int f : hull[i].faces)
      if (f == face) rest = int(i);
  return rest;
}

// ---- 6. Model frame: +y = −(rest normal); x = the file's x projected onto the table plane
// (file z if x is vertical), so a part drawn y-up keeps its axes.
Mat3 modelRotation(const Vec3& rest_normal) {
  const Vec3 y = -rest_normal;
  Vec3 x = Vec3::UnitX() - y * y.x();
  if (x.norm() < 1e-6) x = Vec3::UnitZ() - y * y.z();
  x.normalize();
  const Vec3 z = x.cross(y);
  Mat3 R;
  R.row(0) = x;
  R.row(1) = y;
  R.row(2) = z;
  return R;
}

// ---- 7. Everything into the model frame.
std::vector<Face> modelFaces(const TriangleMesh& fm, const std::vector<int>& twin, PlanarFaces& faces,
                             const FaceLoops& loops_he, const ModelVertices& mv, const Mat3& R,
                             const Vec3& origin) {
  const int nf = faces.size();
  const std::vector<PlaneFit>& plane = faces.plane;
  const std::vector<int>& tri_face = faces.tri_face;
  const std::vector<char>& keep = mv.keep;
  const std::vector<int>& vid = mv.id;
  std::vector<Face> out(nf);
  parallelChunks(size_t(nf), 20000, [&](size_t begin, size_t end) {
  std::vector<double> signed_area;  // per loop of the current face
  std::vector<size_t> by_area;
  for (int f = int(begin); f < int(end); ++f) {
    Face& F = out[f];
    F.name = faceName(f);
    F.normal = R * plane[f].normal;
    F.offset = plane[f].offset - plane[f].normal.dot(origin);
    F.dual = dualPoint(F.normal, F.offset);
    F.sign = dualSign(F.offset);
    F.area = faces.area[f];
    F.triangles = std::move(faces.triangles[f]);  // not needed any more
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
          nbrs.push_back(tri_face[size_t(twin[size_t(loop[i])] / 3)]);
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
  return out;
}

std::vector<Vertex> modelVertexTable(const std::vector<Vec3>& model_positions, const VertexTable& table,
                                     const ModelVertices& mv) {
  VertexTable copy{table.faces, {}};
  return modelVertexTable(model_positions, std::move(copy), mv);
}

std::vector<Vertex> modelVertexTable(const std::vector<Vec3>& model_positions, VertexTable&& table,
                                     const ModelVertices& mv) {
  std::vector<Vertex> out(size_t(mv.count));
  for (size_t v = 0; v < mv.id.size(); ++v)
    if (mv.id[v] >= 0) {
      out[size_t(mv.id[v])].position = model_positions[v];
      out[size_t(mv.id[v])].faces = std::move(table.faces[v]);
    }
  return out;
}

// ---- 8. Edges (§3.1.2).
std::vector<Edge> modelEdges(const std::vector<Face>& faces, const std::vector<Vertex>& vertices) {
  // Counted first: a growing array would hold two copies at the build's peak.
  size_t count = 0;
  for (int f = 0; f < int(faces.size()); ++f)
    for (const auto& nbrs : faces[f].neighbors)
      for (int g : nbrs) count += g >= f;
  std::vector<Edge> edges;
  edges.reserve(count);
  for (int f = 0; f < int(faces.size()); ++f) {
    const Face& F = faces[f];
    for (size_t l = 0; l < F.loops.size(); ++l)
      for (size_t k = 0; k < F.loops[l].size(); ++k) {
        int g = F.neighbors[l][k];
        if (g < f) continue;
        int a = F.loops[l][k], b = F.loops[l][(k + 1) % F.loops[l].size()];
        Edge e;
        e.vertices = {a, b};
        e.faces = {f, g};
        Vec3 dir = vertices[b].position - vertices[a].position;
        e.convex = F.normal.cross(faces[g].normal).dot(dir) >= 0;
        edges.push_back(e);
      }
  }
  return edges;
}

// ---- 9. Hull in the model frame and the on-hull flags in the dual domain (§5.6.2, (7.1.6)).
void placeHull(DualModel& model, std::vector<HullFacet> hull, int rest, const Vec3& origin) {
  const Mat3& R = model.frame.rotation;
  model.hull = std::move(hull);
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
}

// Point indices follow the file, so this direction turns with the part under any rigid motion
// of the input.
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

}  // namespace dg::model_steps
