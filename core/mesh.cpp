// Mesh import (assimp) and preparation into one closed, outward-oriented 2-manifold body.
#include "core/mesh.h"

#include <Eigen/Geometry>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>

#include "core/error.h"
#include "core/import_guard.h"
#include "core/mesh_readers.h"
#include "core/self_intersection.h"

namespace dg {
namespace {

namespace fs = std::filesystem;

constexpr const char* kExtensions[] = {"obj", "stl", "ply", "off", "gltf", "glb"};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string fmtPoint(const Vec3& p) {
  return "(" + fmt(p.x()) + ", " + fmt(p.y()) + ", " + fmt(p.z()) + ")";
}

// assimp's messages repeat the path and end in odd punctuation; our Error already names the file.
std::string readableAssimpError(std::string msg, const std::string& path) {
  if (msg.rfind("No suitable reader found", 0) == 0)
    return "no importer accepts its contents (not a valid " +
           lower(fs::path(path).extension().string()).substr(1) + " file)";
  for (const std::string& p : {"\"" + path + "\"", "'" + path + "'", path}) {
    for (auto pos = msg.find(p); !p.empty() && pos != std::string::npos; pos = msg.find(p))
      msg.replace(pos, p.size(), "the file");
  }
  while (!msg.empty() && (std::isspace(static_cast<unsigned char>(msg.back())) || msg.back() == '.'))
    msg.pop_back();
  if (msg.empty()) msg = "unknown error";
  return "assimp could not read it: " + msg;
}

void appendMesh(const aiMesh& mesh, const aiMatrix4x4& m, TriangleMesh& out) {
  const int base = static_cast<int>(out.positions.size());
  for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
    const aiVector3D p = m * mesh.mVertices[v];
    out.positions.emplace_back(p.x, p.y, p.z);
  }
  for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
    const aiFace& face = mesh.mFaces[f];
    if (face.mNumIndices != 3) continue;  // points and lines carry no surface
    out.triangles.push_back({base + static_cast<int>(face.mIndices[0]),
                             base + static_cast<int>(face.mIndices[1]),
                             base + static_cast<int>(face.mIndices[2])});
  }
}

// glTF and others place meshes with node transforms; every instance is taken in the file frame.
void appendNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
                TriangleMesh& out, std::vector<char>& used, int depth) {
  if (depth > 1000) return;  // a cyclic or absurd node tree
  const aiMatrix4x4 m = parent * node.mTransformation;
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    const unsigned mi = node.mMeshes[i];
    if (mi >= scene.mNumMeshes || !scene.mMeshes[mi]) continue;
    used[mi] = 1;
    appendMesh(*scene.mMeshes[mi], m, out);
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    if (node.mChildren[c]) appendNode(scene, *node.mChildren[c], m, out, used, depth + 1);
}

void checkFinite(const std::vector<Vec3>& positions, const std::string& source) {
  std::size_t bad = 0, first = 0;
  for (std::size_t i = 0; i < positions.size(); ++i)
    if (!positions[i].allFinite()) {
      if (bad++ == 0) first = i;
    }
  if (bad > 0)
    throw Error(source, std::to_string(bad) + " vertices have non-finite coordinates (first: vertex " +
                            std::to_string(first) + ")");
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

// Open-addressing map cell -> int in one flat allocation (a node-based map allocates per cell).
class CellTable {
public:
  explicit CellTable(std::size_t n) {
    std::size_t cap = 16;
    while (cap < 2 * n + 16) cap *= 2;
    mask_ = cap - 1;
    keys_.resize(cap);
    values_.assign(cap, -1);
  }
  // The slot of `key`: values()[slot] is −1 when the cell is empty.
  std::size_t slot(const CellKey& key) const {
    std::size_t i = cellHash(key) & mask_;
    while (values_[i] >= 0 && !(keys_[i] == key)) i = (i + 1) & mask_;
    return i;
  }
  int value(std::size_t slot) const { return values_[slot]; }
  void set(std::size_t slot, const CellKey& key, int value) {
    keys_[slot] = key;
    values_[slot] = value;
  }

private:
  std::size_t mask_ = 0;
  std::vector<CellKey> keys_;
  std::vector<int> values_;
};

// Maps each input vertex to a welded id; ids follow first occurrence in the input, and each
// welded vertex sits at the position of its first input vertex.
std::vector<int> weldVertices(const std::vector<Vec3>& pts, double tol, double diag,
                              std::vector<Vec3>& welded) {
  const std::size_t n = pts.size();
  // Cells no finer than 1e-12·diag keep the integer cell indices small.
  const double cell = std::max(2.0 * tol, 1e-12 * diag);
  const double tol2 = tol * tol;
  Vec3 lo = pts.empty() ? Vec3::Zero() : pts[0];
  for (const Vec3& p : pts) lo = lo.cwiseMin(p);

  CellTable head(n);  // cell -> most recent welded id in it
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
      head.set(slot, own, found);
    }
    map[i] = found;
  }
  return map;
}

// Half-edge h = 3·t + k runs from tri[t][k] to tri[t][(k+1)%3].
inline int heFrom(const std::vector<std::array<int, 3>>& tri, int h) { return tri[h / 3][h % 3]; }
inline int heTo(const std::vector<std::array<int, 3>>& tri, int h) {
  return tri[h / 3][(h % 3 + 1) % 3];
}

double tetVolume6(const Vec3& a, const Vec3& b, const Vec3& c) { return a.dot(b.cross(c)); }

}  // namespace

double boundingDiagonal(const std::vector<Vec3>& positions) {
  if (positions.empty()) return 0.0;
  Vec3 lo = positions[0], hi = positions[0];
  for (const Vec3& p : positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

double signedVolume(const TriangleMesh& mesh) {
  if (mesh.positions.empty()) return 0.0;
  // Divergence theorem: Σ (a·(b×c))/6; measured from the box centre to limit cancellation.
  Vec3 lo = mesh.positions[0], hi = mesh.positions[0];
  for (const Vec3& p : mesh.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec3 o = 0.5 * (lo + hi);
  double v6 = 0;
  for (const auto& t : mesh.triangles)
    v6 += tetVolume6(mesh.positions[t[0]] - o, mesh.positions[t[1]] - o, mesh.positions[t[2]] - o);
  return v6 / 6.0;
}

TriangleMesh importMesh(const std::string& path) {
  checkImportInput(path);  // a regular file of bounded size; glTF depth and references, before assimp

  const std::string ext = lower(fs::path(path).extension().string());
  const std::string bare = ext.empty() ? std::string{} : ext.substr(1);
  if (std::find(std::begin(kExtensions), std::end(kExtensions), bare) == std::end(kExtensions)) {
    std::string list;
    for (const char* e : kExtensions) list += (list.empty() ? "" : " ") + std::string(e);
    throw Error(path, "unknown extension '" + ext + "' (supported: " + list + ")");
  }

  if (readsNatively(bare)) {
    TriangleMesh out = readMeshNative(path, bare);
    if (out.triangles.empty()) throw Error(path, "the file holds no triangles");
    return out;
  }

  Assimp::Importer importer;
  // Normals would keep corners apart (one normal per face), blocking the join.
  const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                         aiProcess_DropNormals | aiProcess_ValidateDataStructure;
  const aiScene* scene = nullptr;
  try {
    scene = importer.ReadFile(path, flags);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(path, readableAssimpError(e.what(), path));
  }
  if (!scene) throw Error(path, readableAssimpError(importer.GetErrorString(), path));
  if (scene->mNumMeshes == 0) throw Error(path, "the file holds no triangles");
  if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)
    throw Error(path, "assimp could only read it partially (incomplete scene)");

  TriangleMesh out;
  std::vector<char> used(scene->mNumMeshes, 0);
  if (scene->mRootNode) appendNode(*scene, *scene->mRootNode, aiMatrix4x4(), out, used, 0);
  // Meshes no node refers to (some loaders build no node tree) are taken untransformed.
  for (unsigned i = 0; i < scene->mNumMeshes; ++i)
    if (!used[i] && scene->mMeshes[i]) appendMesh(*scene->mMeshes[i], aiMatrix4x4(), out);

  // assimp holds coordinates in float32 and applies node transforms in float32: a unit of
  // rounding for the storage and one for the transform.
  out.precision.encoding = "float32";
  out.precision.max_abs = maxAbsCoordinate(out.positions);
  out.precision.quantization = 2 * float32Quantization(out.precision.max_abs);
  checkFinite(out.positions, path);
  if (out.triangles.empty()) throw Error(path, "the file holds no triangles");
  return out;
}

LoadedMesh prepareMesh(const TriangleMesh& raw, const std::string& source,
                       const LoadOptions& options) {
  LoadedMesh result;
  result.source = source;
  result.mesh.precision = raw.precision;
  result.raw_vertices = static_cast<int>(raw.positions.size());
  checkFinite(raw.positions, source);
  if (raw.positions.size() >= static_cast<std::size_t>(std::numeric_limits<int>::max() / 4) ||
      raw.triangles.size() >= static_cast<std::size_t>(std::numeric_limits<int>::max() / 4))
    throw Error(source, "mesh too large");
  for (const auto& t : raw.triangles)
    for (int v : t)
      if (v < 0 || v >= static_cast<int>(raw.positions.size()))
        throw Error(source, "triangle refers to vertex " + std::to_string(v) + " of " +
                                std::to_string(raw.positions.size()));
  if (raw.triangles.empty()) throw Error(source, "no triangles");
  if (!(options.weld >= 0) || !(options.degenerate_area >= 0))
    throw Error(source, "weld and degenerate_area tolerances must be non-negative");

  const double diag = boundingDiagonal(raw.positions);
  if (!(diag > 0)) throw Error(source, "all vertices coincide (zero bounding box)");
  checkResolvable(raw.precision, diag, source);

  // 1. Weld, never finer than two roundings of one point (core/precision.h).
  std::vector<Vec3> pos;
  const double weld = effectiveTolerances(Tolerances{.weld = options.weld}, diag, raw.precision).weld;
  const std::vector<int> weldMap = weldVertices(raw.positions, weld * diag, diag, pos);

  // 2. Remap triangles, skipping degenerate ones.
  const double minArea2 = 2.0 * options.degenerate_area * diag * diag;  // |cross| = 2·area
  std::vector<std::array<int, 3>> tri;
  tri.reserve(raw.triangles.size());
  for (const auto& t : raw.triangles) {
    const std::array<int, 3> w = {weldMap[t[0]], weldMap[t[1]], weldMap[t[2]]};
    const bool repeated = w[0] == w[1] || w[1] == w[2] || w[0] == w[2];
    if (repeated || (pos[w[1]] - pos[w[0]]).cross(pos[w[2]] - pos[w[0]]).norm() < minArea2) {
      ++result.degenerate_triangles;
      continue;
    }
    tri.push_back(w);
  }
  const std::string skipped =
      result.degenerate_triangles > 0
          ? " (" + std::to_string(result.degenerate_triangles) + " degenerate triangles skipped)"
          : std::string{};
  if (tri.empty()) throw Error(source, "no non-degenerate triangles" + skipped);

  const int nv = static_cast<int>(pos.size());
  const int nt = static_cast<int>(tri.size());
  const int nh = 3 * nt;

  // 3. Outgoing half-edges per vertex (CSR), then match each half-edge with its opposite.
  std::vector<int> outStart(nv + 1, 0), outList(nh);
  for (int h = 0; h < nh; ++h) ++outStart[heFrom(tri, h) + 1];
  std::partial_sum(outStart.begin(), outStart.end(), outStart.begin());
  {
    std::vector<int> fill(outStart.begin(), outStart.end() - 1);
    for (int h = 0; h < nh; ++h) outList[fill[heFrom(tri, h)]++] = h;
  }
  // Incoming half-edges per vertex too, so each vertex's edges are counted in O(its degree)
  // (a cap fanned from one centre vertex has a degree in the hundreds of thousands).
  std::vector<int> inStart(nv + 1, 0), inList(nh);
  for (int h = 0; h < nh; ++h) ++inStart[heTo(tri, h) + 1];
  std::partial_sum(inStart.begin(), inStart.end(), inStart.begin());
  {
    std::vector<int> fill(inStart.begin(), inStart.end() - 1);
    for (int h = 0; h < nh; ++h) inList[fill[heTo(tri, h)]++] = h;
  }
  std::vector<int> opp(nh, -1);
  int openEdges = 0, nonManifold = 0, inconsistent = 0;
  int firstBad[3] = {-1, -1, -1};  // a half-edge of the first non-manifold, open, inconsistent edge
  auto noteFirst = [&](int k, int h) { firstBad[k] = firstBad[k] < 0 ? h : std::min(firstBad[k], h); };
  {
    // Per neighbour w of u: half-edges u→w (same) and w→u (reverse), the smallest of all of
    // them, and the last w→u. Each undirected edge is judged once, by its smallest half-edge.
    std::vector<int> same(nv, 0), reverse(nv, 0), minH(nv, nh), rev(nv, -1), touched;
    for (int u = 0; u < nv; ++u) {
      touched.clear();
      for (int i = outStart[u]; i < outStart[u + 1]; ++i) {
        const int g = outList[i], w = heTo(tri, g);
        if (same[w] == 0 && reverse[w] == 0) touched.push_back(w);
        ++same[w];
        minH[w] = std::min(minH[w], g);
      }
      for (int i = inStart[u]; i < inStart[u + 1]; ++i) {
        const int g = inList[i], w = heFrom(tri, g);
        if (same[w] == 0 && reverse[w] == 0) touched.push_back(w);
        ++reverse[w];
        minH[w] = std::min(minH[w], g);
        rev[w] = g;  // inList is in increasing order: the last one
      }
      for (int w : touched) {
        const int h = minH[w];
        if (heFrom(tri, h) == u) {
          if (same[w] == 1 && reverse[w] == 1) {
            opp[h] = rev[w];
            opp[rev[w]] = h;
          } else if (same[w] + reverse[w] == 1) {
            ++openEdges;
            noteFirst(1, h);
          } else if (same[w] + reverse[w] == 2) {
            ++inconsistent;
            noteFirst(2, h);
          } else {
            ++nonManifold;
            noteFirst(0, h);
          }
        }
        same[w] = reverse[w] = 0;
        minH[w] = nh;
        rev[w] = -1;
      }
    }
  }
  if (openEdges + nonManifold + inconsistent > 0) {
    int h = firstBad[0] >= 0 ? firstBad[0] : firstBad[1] >= 0 ? firstBad[1] : firstBad[2];
    const Vec3 mid = 0.5 * (pos[heFrom(tri, h)] + pos[heTo(tri, h)]);
    std::string msg = "not a closed 2-manifold solid: " + std::to_string(nonManifold) +
                      " non-manifold edges, " + std::to_string(openEdges) + " open edges";
    if (inconsistent > 0)
      msg += ", " + std::to_string(inconsistent) + " inconsistently oriented edges";
    msg += " (one at " + fmtPoint(mid) + ")" + skipped;
    throw Error(source, msg);
  }

  // 4. Split pinched vertices: the outgoing half-edges of a vertex form cycles under
  // h -> opp(prev(h)); each cycle is one fan and gets its own vertex.
  std::vector<int> vertexOf(nh);  // vertex at the origin of each half-edge, after splitting
  for (int h = 0; h < nh; ++h) vertexOf[h] = heFrom(tri, h);
  {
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
          const int prev = 3 * (g / 3) + (g % 3 + 2) % 3;
          g = opp[prev];
        } while (g != start);
      }
      if (fans > 1) ++result.split_vertices;
    }
    for (int h = 0; h < nh; ++h) tri[h / 3][h % 3] = vertexOf[h];
  }

  // 5. Bodies: triangles connected across edges.
  std::vector<int> bodyOf(nt, -1);
  std::vector<int> bodyFirst;  // first triangle of each body (discovery order)
  {
    std::vector<int> stack;
    for (int t0 = 0; t0 < nt; ++t0) {
      if (bodyOf[t0] >= 0) continue;
      const int b = static_cast<int>(bodyFirst.size());
      bodyFirst.push_back(t0);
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
  }
  const int nb = static_cast<int>(bodyFirst.size());

  // 6. Per-body volume, bounding box and counts; flip inward bodies.
  struct Acc {
    double v6 = 0;
    int triangles = 0, vertices = 0;
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());
  };
  std::vector<Acc> acc(nb);
  const Vec3 centre = [&] {
    Vec3 lo = pos[0], hi = pos[0];
    for (const Vec3& p : pos) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    return Vec3(0.5 * (lo + hi));
  }();
  for (int t = 0; t < nt; ++t) {
    Acc& a = acc[bodyOf[t]];
    a.v6 += tetVolume6(pos[tri[t][0]] - centre, pos[tri[t][1]] - centre, pos[tri[t][2]] - centre);
    ++a.triangles;
  }
  {
    std::vector<int> vbody(pos.size(), -1);
    for (int t = 0; t < nt; ++t)
      for (int v : tri[t]) {
        Acc& a = acc[bodyOf[t]];
        if (vbody[v] < 0) {
          vbody[v] = bodyOf[t];
          ++a.vertices;
        }
        a.lo = a.lo.cwiseMin(pos[v]);
        a.hi = a.hi.cwiseMax(pos[v]);
      }
  }
  std::vector<char> flip(nb, 0);
  for (int b = 0; b < nb; ++b)
    if (acc[b].v6 < 0) {
      flip[b] = 1;
      ++result.flipped_bodies;
    }

  // 7. Largest volume first; ties keep the file's order.
  std::vector<int> order(nb);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return std::abs(acc[a].v6) > std::abs(acc[b].v6); });
  result.bodies.reserve(nb);
  for (int b : order) {
    BodyInfo info;
    info.triangles = acc[b].triangles;
    info.vertices = acc[b].vertices;
    info.volume = std::abs(acc[b].v6) / 6.0;
    info.bbox_min = acc[b].lo;
    info.bbox_max = acc[b].hi;
    result.bodies.push_back(info);
  }
  if (options.body >= nb || options.body < -1)
    throw Error(source, "body " + std::to_string(options.body) + " requested, but the file has " +
                            std::to_string(nb) + (nb == 1 ? " closed body" : " closed bodies") +
                            " (0.." + std::to_string(nb - 1) + ")");
  result.body = options.body < 0 ? 0 : options.body;
  const int chosen = order[result.body];
  const BodyInfo& info = result.bodies[result.body];
  // A closed surface enclosing nothing (e.g. two triangles back to back) is no solid.
  const Vec3 ext = info.bbox_max - info.bbox_min;
  if (!(info.volume > 1e-9 * ext.norm() * ext.squaredNorm()))
    throw Error(source, "body " + std::to_string(result.body) + " encloses no volume");

  // 8. Extract the chosen body, vertex ids by first occurrence in its triangles.
  std::vector<int> newId(pos.size(), -1);
  TriangleMesh& m = result.mesh;
  m.triangles.reserve(info.triangles);
  m.positions.reserve(info.vertices);
  for (int t = 0; t < nt; ++t) {
    if (bodyOf[t] != chosen) continue;
    std::array<int, 3> out{};
    for (int k = 0; k < 3; ++k) {
      int& id = newId[tri[t][k]];
      if (id < 0) {
        id = static_cast<int>(m.positions.size());
        m.positions.push_back(pos[tri[t][k]]);
      }
      out[k] = id;
    }
    if (flip[chosen]) std::swap(out[1], out[2]);
    m.triangles.push_back(out);
  }
  // The dual model assumes a simple polyhedron; crossings within the contact tolerance (never
  // below the input's rounding, core/precision.h) are contact.
  const Tolerances asked{.weld = options.weld}, used = effectiveTolerances(asked, diag, raw.precision);
  requireNoSelfIntersection(m, source, used.on_plane * diag, roundingHint(asked, used, raw.precision));
  return result;
}

LoadedMesh loadMesh(const std::string& path, const LoadOptions& options) {
  return prepareMesh(importMesh(path), path, options);
}

void writeBinaryStl(const TriangleMesh& m, const std::string& path, const std::string& header) {
  const std::string part = path + ".part";
  {
    std::ofstream out(part, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path, "cannot open for writing");
    char head[80] = {};
    std::snprintf(head, sizeof head, "%s", header.c_str());
    out.write(head, 80);
    const std::uint32_t count = std::uint32_t(m.triangles.size());
    out.write(reinterpret_cast<const char*>(&count), 4);
    std::vector<char> buf;
    buf.reserve(std::size_t(50) * m.triangles.size());
    auto put = [&](const Vec3& v) {
      const float f[3] = {float(v.x()), float(v.y()), float(v.z())};
      buf.insert(buf.end(), reinterpret_cast<const char*>(f), reinterpret_cast<const char*>(f) + 12);
    };
    for (const auto& t : m.triangles) {
      const Vec3 &a = m.positions[size_t(t[0])], &b = m.positions[size_t(t[1])], &c = m.positions[size_t(t[2])];
      put((b - a).cross(c - a).normalized());
      put(a);
      put(b);
      put(c);
      buf.push_back(0);
      buf.push_back(0);
    }
    out.write(buf.data(), std::streamsize(buf.size()));
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(part, ec);
      throw Error(path, "write failed");
    }
  }
  std::error_code ec;
  std::filesystem::rename(part, path, ec);
  if (ec) {
    std::filesystem::remove(part, ec);
    throw Error(path, "cannot write: " + ec.message());
  }
}

}  // namespace dg
