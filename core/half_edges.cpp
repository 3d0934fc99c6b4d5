#include "core/half_edges.h"

#include <algorithm>

namespace dg {

HalfEdges matchHalfEdges(const TriangleList& tri, int nv) {
  const int nh = 3 * int(tri.size());
  HalfEdges he;
  he.outgoing = bucketBy(nh, size_t(nv), [&](int h) { return halfEdgeFrom(tri, h); });
  // Incoming half-edges per vertex too, so each vertex's edges are counted in O(its degree).
  const Buckets incoming = bucketBy(nh, size_t(nv), [&](int h) { return halfEdgeTo(tri, h); });
  const std::vector<int>&outStart = he.outgoing.first, &outList = he.outgoing.order;
  const std::vector<int>&inStart = incoming.first, &inList = incoming.order;
  std::vector<int>& opp = he.twin;
  opp.assign(size_t(nh), -1);
  EdgeDefects& d = he.defects;
  auto noteFirst = [&](int k, int h) { d.first[k] = d.first[k] < 0 ? h : std::min(d.first[k], h); };
  // Per neighbour w of u: half-edges u→w (same) and w→u (reverse), the smallest of all of
  // them, and the last w→u. Each undirected edge is judged once, by its smallest half-edge.
  std::vector<int> same(nv, 0), reverse(nv, 0), minH(nv, nh), rev(nv, -1), touched;
  for (int u = 0; u < nv; ++u) {
    touched.clear();
    for (int i = outStart[u]; i < outStart[u + 1]; ++i) {
      const int g = outList[i], w = halfEdgeTo(tri, g);
      if (same[w] == 0 && reverse[w] == 0) touched.push_back(w);
      ++same[w];
      minH[w] = std::min(minH[w], g);
    }
    for (int i = inStart[u]; i < inStart[u + 1]; ++i) {
      const int g = inList[i], w = halfEdgeFrom(tri, g);
      if (same[w] == 0 && reverse[w] == 0) touched.push_back(w);
      ++reverse[w];
      minH[w] = std::min(minH[w], g);
      rev[w] = g;  // inList is in increasing order: the last one
    }
    for (int w : touched) {
      const int h = minH[w];
      if (halfEdgeFrom(tri, h) == u) {
        if (same[w] == 1 && reverse[w] == 1) {
          opp[h] = rev[w];
          opp[rev[w]] = h;
        } else if (same[w] + reverse[w] == 1) {
          ++d.open;
          noteFirst(1, h);
        } else if (same[w] + reverse[w] == 2) {
          ++d.inconsistent;
          noteFirst(2, h);
        } else {
          ++d.non_manifold;
          noteFirst(0, h);
        }
      }
      same[w] = reverse[w] = 0;
      minH[w] = nh;
      rev[w] = -1;
    }
  }
  return he;
}

}  // namespace dg
