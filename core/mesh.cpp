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
#include "core/half_edges.h"
#include "core/mesh_steps.h"
#include "core/import_guard.h"
#include "core/mesh_readers.h"
#include "core/polygon.h"
#include "core/self_intersection.h"

namespace dg {

using namespace mesh_steps;

namespace {

namespace fs = std::filesystem;

constexpr const char* kExtensions[] = {"obj", "stl", "ply", "off", "gltf", "glb", "poly"};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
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

  if (bare == "poly") return polygonPrism(readPolygon(path));  // a polygon as its prism (core/polygon.h)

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

namespace mesh_steps {

UncheckedBody prepareBody(const TriangleMesh& raw, const std::string& source, const LoadOptions& options,
                          bool keep_twins) {
  UncheckedBody body;
  LoadedMesh& result = body.loaded;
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
  TriangleList tri = weldedTriangles(raw.triangles, weldMap, pos, minArea2, &result.degenerate_triangles);
  const std::string skipped =
      result.degenerate_triangles > 0
          ? " (" + std::to_string(result.degenerate_triangles) + " degenerate triangles skipped)"
          : std::string{};
  if (tri.empty()) throw Error(source, "no non-degenerate triangles" + skipped);

  // 3. Match each half-edge with its opposite (core/half_edges.h); refuse what is not a
  // closed oriented 2-manifold.
  const HalfEdges he = matchHalfEdges(tri, int(pos.size()));
  if (he.defects.count() > 0) throw Error(source, manifoldDefects(he.defects, tri, pos) + skipped);

  // 4. Split pinched vertices, one vertex per fan.
  result.split_vertices = splitPinchedVertices(tri, pos, he);

  // 5. Bodies: triangles connected across edges.
  const Bodies bodies = connectedBodies(tri, he.twin);
  const int nb = bodies.count;

  // 6. Per-body volume, bounding box and counts; flip inward bodies.
  const std::vector<BodyMeasure> acc = measureBodies(tri, pos, bodies);
  for (int b = 0; b < nb; ++b) result.flipped_bodies += acc[b].v6 < 0;

  // 7. Largest volume first; ties keep the file's order.
  const std::vector<int> order = bodiesByVolume(acc);
  result.bodies.reserve(nb);
  for (int b : order) result.bodies.push_back(acc[b].info());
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
  extractBody(tri, pos, bodies, chosen, acc[chosen].v6 < 0, result.mesh);
  // The dual model assumes a simple polyhedron; crossings within the contact tolerance (never
  // below the input's rounding, core/precision.h) are contact.
  const Tolerances asked{.weld = options.weld}, used = effectiveTolerances(asked, diag, raw.precision);
  body.contact = used.on_plane * diag;
  body.hint = roundingHint(asked, used, raw.precision);
  if (keep_twins) body.twin = bodyTwins(he.twin, bodies, chosen, acc[chosen].v6 < 0);
  return body;
}

}  // namespace mesh_steps

LoadedMesh prepareMesh(const TriangleMesh& raw, const std::string& source, const LoadOptions& options) {
  UncheckedBody body = prepareBody(raw, source, options);
  body.loaded.self_intersection_checked =
      requireNoSelfIntersection(body.loaded.mesh, source, body.contact, body.hint);
  return std::move(body.loaded);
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
