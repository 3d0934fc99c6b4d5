#include "core/mesh_steps.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numeric>

namespace dg::mesh_steps {

namespace {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string fmtPoint(const Vec3& p) {
  return "(" + fmt(p.x()) + ", " + fmt(p.y()) + ", " + fmt(p.z()) + ")";
}

// ---- welding: spatial hash grid with cells of at least twice the tolerance, so a point's
// neighbours within the tolerance lie in the 2×2×2 cells on its nearer sides ----
struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey&) const = default;
};
inline std::uint64_t cellHash(const CellKey& k) {
  std::uint64_t h = static_cast<std::uint64_t>(k.x) * 0x9E3779B97F4A7C15ull;
  h ^= static_cast<std::uint64_t>(k.y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
  h ^= static_cast<std::uint64_t>(k.z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
  return h ^ (h >> 29);
}

// Open-addressing map cell -> the most recent welded id in it, in one flat array of ids: a
// slot's key is the cell of the welded point it holds (`cell_of`), so the table stores no keys
// and grows with the number of occupied cells, not with the input's point count (an STL file
// repeats each point about six times; a table sized by its points was most of the weld's time,
// spent first-touching memory).
class CellTable {
public:
  CellTable(std::size_t expected_cells, const std::vector<CellKey>& cell_of) : cell_of_(cell_of) {
    std::size_t cap = 16;
    while (cap < 2 * expected_cells) cap *= 2;
    resize(cap);
  }
  // The slot of `key`: value(slot) is −1 when the cell is empty.
  std::size_t slot(const CellKey& key) const {
    std::size_t i = cellHash(key) & mask_;
    while (ids_[i] >= 0 && !(cell_of_[std::size_t(ids_[i])] == key)) i = (i + 1) & mask_;
    return i;
  }
  int value(std::size_t slot) const { return ids_[slot]; }
  // Sets the slot (from slot(key)) to welded id `id`, whose cell is key; may move the slots.
  void set(std::size_t at, int id) {
    const bool fresh = ids_[at] < 0;
    ids_[at] = id;
    if (fresh && 2 * ++used_ > ids_.size()) {
      std::vector<int> old;
      old.swap(ids_);
      resize(2 * old.size());
      for (int w : old)
        if (w >= 0) ids_[slot(cell_of_[std::size_t(w)])] = w;
    }
  }

private:
  void resize(std::size_t cap) {
    mask_ = cap - 1;
    ids_.assign(cap, -1);
  }
  const std::vector<CellKey>& cell_of_;
  std::size_t mask_ = 0, used_ = 0;
  std::vector<int> ids_;
};

}  // namespace

std::vector<int> weldVertices(const std::vector<Vec3>& pts, double tol, double diag,
                              std::vector<Vec3>& welded) {
  const std::size_t n = pts.size();
  // Cells no finer than 1e-12·diag keep the integer cell indices small.
  const double cell = std::max(2.0 * tol, 1e-12 * diag);
  const double tol2 = tol * tol;
  Vec3 lo = pts.empty() ? Vec3::Zero() : pts[0];
  for (const Vec3& p : pts) lo = lo.cwiseMin(p);

  // Reserved for every point, touched only as welded points appear.
  std::vector<CellKey> cell_of;  // welded id -> its cell
  cell_of.reserve(n);
  CellTable head(n / 8, cell_of);  // cell -> most recent welded id in it
  std::vector<int> next;  // welded id -> next welded id in the same cell
  next.reserve(n);
  welded.clear();
  welded.reserve(n);
  std::vector<int> map(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 q = (pts[i] - lo) / cell;
    const std::int64_t c[3] = {static_cast<std::int64_t>(std::floor(q.x())),
                               static_cast<std::int64_t>(std::floor(q.y())),
                               static_cast<std::int64_t>(std::floor(q.z()))};
    int side[3];
    for (int a = 0; a < 3; ++a) side[a] = (q[a] - static_cast<double>(c[a]) < 0.5) ? -1 : 1;
    int found = -1;
    for (int corner = 0; corner < 8 && found < 0; ++corner) {
      const CellKey key{c[0] + ((corner & 1) ? side[0] : 0), c[1] + ((corner & 2) ? side[1] : 0),
                        c[2] + ((corner & 4) ? side[2] : 0)};
      for (int w = head.value(head.slot(key)); w >= 0; w = next[w]) {
        if ((welded[w] - pts[i]).squaredNorm() <= tol2) {
          found = w;
          break;
        }
      }
    }
    if (found < 0) {
      found = static_cast<int>(welded.size());
      welded.push_back(pts[i]);
      const CellKey own{c[0], c[1], c[2]};
      const std::size_t slot = head.slot(own);
      next.push_back(head.value(slot));
      cell_of.push_back(own);
      head.set(slot, found);
    }
    map[i] = found;
  }
  return map;
}

TriangleList weldedTriangles(const TriangleList& triangles, const std::vector<int>& weldMap,
                             const std::vector<Vec3>& pos, double minArea2, int* degenerate) {
  TriangleList tri;
  tri.reserve(triangles.size());
  for (const auto& t : triangles) {
    const std::array<int, 3> w = {weldMap[t[0]], weldMap[t[1]], weldMap[t[2]]};
    const bool repeated = w[0] == w[1] || w[1] == w[2] || w[0] == w[2];
    if (repeated || (pos[w[1]] - pos[w[0]]).cross(pos[w[2]] - pos[w[0]]).norm() < minArea2) {
      if (degenerate) ++*degenerate;
      continue;
    }
    tri.push_back(w);
  }
  return tri;
}

std::string manifoldDefects(const EdgeDefects& d, const TriangleList& tri, const std::vector<Vec3>& pos) {
  const int h = d.first[0] >= 0 ? d.first[0] : d.first[1] >= 0 ? d.first[1] : d.first[2];
  const Vec3 mid = 0.5 * (pos[halfEdgeFrom(tri, h)] + pos[halfEdgeTo(tri, h)]);
  std::string msg = "not a closed 2-manifold solid: " + std::to_string(d.non_manifold) +
                    " non-manifold edges, " + std::to_string(d.open) + " open edges";
  if (d.inconsistent > 0) msg += ", " + std::to_string(d.inconsistent) + " inconsistently oriented edges";
  msg += " (one at " + fmtPoint(mid) + ")";
  return msg;
}

int splitPinchedVertices(TriangleList& tri, std::vector<Vec3>& pos, const HalfEdges& he) {
  const int nv = int(pos.size());
  const int nh = 3 * int(tri.size());
  const std::vector<int>&outStart = he.outgoing.first, &outList = he.outgoing.order, &opp = he.twin;
  int split = 0;
  std::vector<int> vertexOf(nh);  // vertex at the origin of each half-edge, after splitting
  for (int h = 0; h < nh; ++h) vertexOf[h] = halfEdgeFrom(tri, h);
  std::vector<char> seen(nh, 0);
  for (int v = 0; v < nv; ++v) {
    int fans = 0;
    for (int i = outStart[v]; i < outStart[v + 1]; ++i) {
      const int start = outList[i];
      if (seen[start]) continue;
      const int id = fans++ == 0 ? v : static_cast<int>(pos.size());
      if (id != v) pos.push_back(pos[v]);
      int g = start;
      do {
        seen[g] = 1;
        vertexOf[g] = id;
        g = opp[prevHalfEdge(g)];
      } while (g != start);
    }
    if (fans > 1) ++split;
  }
  for (int h = 0; h < nh; ++h) tri[h / 3][h % 3] = vertexOf[h];
  return split;
}

Bodies connectedBodies(const TriangleList& tri, const std::vector<int>& opp) {
  const int nt = int(tri.size());
  Bodies out;
  std::vector<int>& bodyOf = out.of;
  bodyOf.assign(nt, -1);
  std::vector<int> stack;
  for (int t0 = 0; t0 < nt; ++t0) {
    if (bodyOf[t0] >= 0) continue;
    const int b = out.count++;
    bodyOf[t0] = b;
    stack.push_back(t0);
    while (!stack.empty()) {
      const int t = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k) {
        const int n = opp[3 * t + k] / 3;
        if (bodyOf[n] < 0) {
          bodyOf[n] = b;
          stack.push_back(n);
        }
      }
    }
  }
  return out;
}

BodyInfo BodyMeasure::info() const {
  BodyInfo info;
  info.triangles = triangles;
  info.vertices = vertices;
  info.volume = std::abs(v6) / 6.0;
  info.bbox_min = lo;
  info.bbox_max = hi;
  return info;
}

std::vector<BodyMeasure> measureBodies(const TriangleList& tri, const std::vector<Vec3>& pos, const Bodies& bodies) {
  const int nt = int(tri.size());
  const std::vector<int>& bodyOf = bodies.of;
  std::vector<BodyMeasure> acc(bodies.count);
  const Vec3 centre = [&] {
    Vec3 lo = pos[0], hi = pos[0];
    for (const Vec3& p : pos) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    return Vec3(0.5 * (lo + hi));
  }();
  for (int t = 0; t < nt; ++t) {
    BodyMeasure& a = acc[bodyOf[t]];
    a.v6 += tetVolume6(pos[tri[t][0]] - centre, pos[tri[t][1]] - centre, pos[tri[t][2]] - centre);
    ++a.triangles;
  }
  std::vector<int> vbody(pos.size(), -1);
  for (int t = 0; t < nt; ++t)
    for (int v : tri[t]) {
      BodyMeasure& a = acc[bodyOf[t]];
      if (vbody[v] < 0) {
        vbody[v] = bodyOf[t];
        ++a.vertices;
      }
      a.lo = a.lo.cwiseMin(pos[v]);
      a.hi = a.hi.cwiseMax(pos[v]);
    }
  return acc;
}

std::vector<int> bodiesByVolume(const std::vector<BodyMeasure>& acc) {
  std::vector<int> order(acc.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return std::abs(acc[a].v6) > std::abs(acc[b].v6); });
  return order;
}

void extractBody(const TriangleList& tri, const std::vector<Vec3>& pos, const Bodies& bodies, int chosen,
                 bool flip, TriangleMesh& m) {
  std::vector<int> newId(pos.size(), -1);
  // Reserved at the body's size: grown by doubling, the arrays were copied a dozen times.
  const size_t count = size_t(std::count(bodies.of.begin(), bodies.of.end(), chosen));
  m.triangles.reserve(m.triangles.size() + count);
  m.positions.reserve(m.positions.size() + std::min(pos.size(), 3 * count));
  for (size_t t = 0; t < tri.size(); ++t) {
    if (bodies.of[t] != chosen) continue;
    std::array<int, 3> out{};
    for (int k = 0; k < 3; ++k) {
      int& id = newId[tri[t][k]];
      if (id < 0) {
        id = static_cast<int>(m.positions.size());
        m.positions.push_back(pos[tri[t][k]]);
      }
      out[k] = id;
    }
    if (flip) std::swap(out[1], out[2]);
    m.triangles.push_back(out);
  }
}

std::vector<int> bodyTwins(const std::vector<int>& twin, const Bodies& bodies, int chosen, bool flip) {
  const size_t nt = bodies.of.size();
  std::vector<int> renumbered(nt, -1);
  int count = 0;
  for (size_t t = 0; t < nt; ++t)
    if (bodies.of[t] == chosen) renumbered[t] = count++;
  // extractBody's flip swaps corners 1 and 2: half-edge k of (a, b, c) runs, reversed, as
  // half-edge 2 − k of (a, c, b).
  auto corner = [flip](int k) { return flip ? 2 - k : k; };
  std::vector<int> out(3 * size_t(count));
  for (size_t t = 0; t < nt; ++t) {
    if (renumbered[t] < 0) continue;
    for (int k = 0; k < 3; ++k) {
      const int h = twin[3 * t + size_t(k)];  // a twin lies in the same body
      out[3 * size_t(renumbered[t]) + size_t(corner(k))] = 3 * renumbered[size_t(h / 3)] + corner(h % 3);
    }
  }
  return out;
}

}  // namespace dg::mesh_steps
