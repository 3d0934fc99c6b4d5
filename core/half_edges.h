#pragma once
// Half-edges of a triangle mesh: half-edge h = 3·t + k runs from tri[t][k] to tri[t][(k+1)%3],
// and its twin is the opposite half-edge of the same edge in the neighbouring triangle. The one
// rule for the mesh preparation (core/mesh.cpp, which refuses what is not a closed oriented
// 2-manifold) and the dual model (core/dual_model_steps.cpp, which walks faces and loops).
#include <array>
#include <cstddef>
#include <vector>

namespace dg {

using TriangleList = std::vector<std::array<int, 3>>;

inline int nextHalfEdge(int h) { return h - h % 3 + (h % 3 + 1) % 3; }
inline int prevHalfEdge(int h) { return h - h % 3 + (h % 3 + 2) % 3; }
inline int halfEdgeFrom(const TriangleList& tri, int h) { return tri[size_t(h / 3)][size_t(h % 3)]; }
inline int halfEdgeTo(const TriangleList& tri, int h) { return tri[size_t(h / 3)][size_t((h % 3 + 1) % 3)]; }

// Items 0..n−1 grouped by key(i) ∈ [0, nkeys) with a counting sort (stable: each group keeps
// increasing items): group k is order[first[k] .. first[k + 1]).
struct Buckets {
  std::vector<int> first, order;
  int size(size_t k) const { return first[k + 1] - first[k]; }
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

// Edges that keep a mesh from being a closed oriented 2-manifold, each counted once.
struct EdgeDefects {
  int non_manifold = 0;  // more than two half-edges
  int open = 0;          // one half-edge
  int inconsistent = 0;  // two half-edges in the same direction
  // The smallest half-edge of the first non-manifold, open and inconsistent edge; −1: none.
  std::array<int, 3> first = {-1, -1, -1};
  int count() const { return non_manifold + open + inconsistent; }
};

struct HalfEdges {
  std::vector<int> twin;  // per half-edge; −1 on an edge with defects
  Buckets outgoing;       // per vertex, the half-edges leaving it (increasing)
  EdgeDefects defects;
  // The smallest half-edge leaving v, −1 when v is in no triangle.
  int firstOutgoing(int v) const {
    return outgoing.size(size_t(v)) > 0 ? outgoing.order[size_t(outgoing.first[size_t(v)])] : -1;
  }
};

// Twins of the triangles over vertices 0..vertex_count−1: an edge whose two half-edges run in
// opposite directions is matched; every other edge is counted in `defects`. Linear in the
// half-edges, with no scan that grows with a vertex's valence beyond its own edges (a cap
// fanned from one centre vertex has a valence in the hundreds of thousands).
HalfEdges matchHalfEdges(const TriangleList& triangles, int vertex_count);

}  // namespace dg
