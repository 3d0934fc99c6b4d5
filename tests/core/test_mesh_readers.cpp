// The double-precision readers (OBJ, OFF, PLY, STL): every digit kept, the file's own precision
// measured, malformed files refused before anything large is allocated, and the same meshes as
// assimp (an independent reader) on every corpus file it reads too.
#include <gtest/gtest.h>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <numbers>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "temp_dir.h"
#include "core/error.h"
#include "core/mesh.h"
#include "core/mesh_readers.h"
#include "core/precision.h"

using namespace dg;
namespace fs = std::filesystem;

using dg::test::TempDir;

namespace {

const fs::path kCorpus = DUALGRASP_CORPUS_DIR;


std::string refusal(const std::string& path) {
  try {
    importMesh(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

const char* kTet = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";

}  // namespace

TEST(Readers, ObjKeepsSeventeenDigits) {
  TempDir dir;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1e4, 1e4);
  std::vector<Vec3> pts;
  std::string text;
  char buf[128];
  for (int k = 0; k < 4; ++k) {
    pts.emplace_back(u(rng) + 1e6, u(rng), u(rng) * 1e-3);
    std::snprintf(buf, sizeof buf, "v %.17g %.17g %.17g\n", pts.back().x(), pts.back().y(), pts.back().z());
    text += buf;
  }
  text += "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";
  const TriangleMesh m = importMesh(dir.file("digits.obj", text));
  ASSERT_EQ(m.positions.size(), 4u);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(m.positions[size_t(k)], pts[size_t(k)]) << "vertex " << k;  // bit for bit
  EXPECT_EQ(m.precision.encoding, "decimal");
  // 17 significant digits at ~1e6: half a unit of the 17th digit is 5e-11, below double's own.
  EXPECT_LE(m.precision.quantization, 1e-9);
}

TEST(Readers, ObjPolygonsNegativeIndicesAndManyCorners) {
  TempDir dir;
  // A prism over a 300-gon: far more corners than an 8-bit count holds.
  const int n = 300;
  std::string text;
  char buf[128];
  for (int z = 0; z < 2; ++z)
    for (int k = 0; k < n; ++k) {
      std::snprintf(buf, sizeof buf, "v %.17g %.17g %d\n", std::cos(2 * std::numbers::pi * k / n), std::sin(2 * std::numbers::pi * k / n), z);
      text += buf;
    }
  text += "f";
  for (int k = n; k >= 1; --k) text += " " + std::to_string(k) + "/1/1";  // bottom, seen from below
  text += "\nf";
  for (int k = 1; k <= n; ++k) text += " " + std::to_string(-n - 1 + k);  // top, relative indices
  text += "\n";
  for (int k = 0; k < n; ++k) {
    const int a = k + 1, b = (k + 1) % n + 1;
    text += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(b + n) + " " +
            std::to_string(a + n) + "\n";
  }
  text += "mtllib prism.mtl\nusemtl x\n";  // absent: materials are never read
  const LoadedMesh l = loadMesh(dir.file("prism.obj", text));
  EXPECT_EQ(l.mesh.triangles.size(), size_t(2 * (n - 2) + 2 * n));
  EXPECT_NEAR(l.bodies[0].volume, 0.5 * n * std::sin(2 * std::numbers::pi / n), 1e-12);  // area of the n-gon × 1
}

TEST(Readers, NonConvexPolygonIsEarClipped) {
  TempDir dir;
  // An L-shaped prism whose two caps are single non-convex hexagons: a fan from the first corner
  // would cover area outside the L and give the wrong volume.
  const std::string obj =
      "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\n"
      "v 0 0 1\nv 2 0 1\nv 2 1 1\nv 1 1 1\nv 1 2 1\nv 0 2 1\n"
      "f 6 5 4 3 2 1\nf 7 8 9 10 11 12\n"
      "f 1 2 8 7\nf 2 3 9 8\nf 3 4 10 9\nf 4 5 11 10\nf 5 6 12 11\nf 6 1 7 12\n";
  // Start the caps at the reflex corner (4) so a fan would fold over.
  std::string rotated = obj;
  rotated.replace(rotated.find("f 6 5 4 3 2 1"), 13, "f 4 3 2 1 6 5");
  rotated.replace(rotated.find("f 7 8 9 10 11 12"), 16, "f 10 11 12 7 8 9");
  const LoadedMesh l = loadMesh(dir.file("l.obj", rotated));
  EXPECT_NEAR(l.bodies[0].volume, 3.0, 1e-12);
}

TEST(Readers, OffPlyAndStlReadTheSameTetrahedron) {
  TempDir dir;
  const std::vector<std::string> files = {
      dir.file("a.off", "# comment\nOFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 2 0 3\n"),
      dir.file("b.off", "4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 2 0 3\n"),
      dir.file("c.ply",
               "ply\nformat ascii 1.0\ncomment x\nelement vertex 4\nproperty float x\nproperty float y\n"
               "property float z\nproperty uchar red\nelement face 4\nproperty list uchar int vertex_indices\n"
               "end_header\n0 0 0 9\n1 0 0 9\n0 1 0 9\n0 0 1 9\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 2 0 3\n"),
      dir.file("d.stl",
               "solid t\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 1 0 0\nendloop\nendfacet\n"
               "facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 0 1\nendloop\nendfacet\n"
               "facet normal 0 0 0\nouter loop\nvertex 1 0 0\nvertex 0 1 0\nvertex 0 0 1\nendloop\nendfacet\n"
               "facet normal 0 0 0\nouter loop\nvertex 0 1 0\nvertex 0 0 0\nvertex 0 0 1\nendloop\nendfacet\nendsolid t\n"),
  };
  // Binary PLY, both byte orders, double coordinates and int indices.
  for (bool big : {false, true}) {
    std::string data = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                       " 1.0\nelement vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
                       "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
    auto put = [&](const void* p, size_t n) {
      std::string b(static_cast<const char*>(p), n);
      if (big) std::reverse(b.begin(), b.end());
      data += b;
    };
    const double v[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (const auto& p : v)
      for (double c : p) put(&c, 8);
    const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
    for (const auto& t : f) {
      data += char(3);
      for (int i : t) put(&i, 4);
    }
    const std::string name = big ? "be.ply" : "le.ply";
    const LoadedMesh l = loadMesh(dir.file(name, data));
    EXPECT_NEAR(l.bodies[0].volume, 1.0 / 6, 1e-15) << name;
    EXPECT_EQ(l.mesh.precision.encoding, "double") << name;
  }
  for (const std::string& f : files) {
    const LoadedMesh l = loadMesh(f);
    EXPECT_EQ(l.mesh.triangles.size(), 4u) << f;
    EXPECT_NEAR(l.bodies[0].volume, 1.0 / 6, 1e-15) << f;
  }
}

TEST(Readers, MalformedFilesAreRefusedWithTheirProblem) {
  TempDir dir;
  struct Case {
    std::string name, content, expect;
  };
  const std::vector<Case> cases = {
      {"zero.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0\n",
       "face 0"},
      {"huge.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n"
       "property float z\nend_header\n",
       "declares"},
      {"huge.off", "OFF\n1000000000 1 0\n0 0 0\n", "declares 1000000000 vertices"},
      {"index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "refers to vertex 7"},
      {"short.off", "OFF\n3 1 0\n0 0 0\n1 0\n0 1 0 # colour\n3 0 1 2\n", "fewer than 3 coordinates"},
      {"nan.obj", "v 0 0 nan\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "non-finite coordinate"},
      {"inf.off", "OFF\n3 1 0\n0 0 1e999\n1 0 0\n0 1 0\n3 0 1 2\n", "non-finite coordinate"},
      {"word.off", "OFF\n3 1 0\n0 0 zero\n1 0 0\n0 1 0\n3 0 1 2\n", "'zero' is not a number"},
      {"ref.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "does not exist"},
      {"zeroref.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "does not exist"},
      {"edge.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", "has 2 vertices"},
      {"facet.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\nendsolid\n",
       "a facet with 2 vertices"},
      {"neither.stl", std::string(200, 'x'), "neither a binary STL"},
      {"noheader.ply", "ply\nformat ascii 1.0\n", "end_header"},
  };
  for (const Case& c : cases) {
    const std::string path = dir.file(c.name, c.content);
    const auto t0 = std::chrono::steady_clock::now();
    const std::string msg = refusal(path);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << c.name << ": " << msg;
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.name << ": " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << c.name;
    EXPECT_LT(s, 1.0) << c.name << " (refused before allocating)";
  }
}

TEST(Readers, PrecisionFollowsTheWriter) {
  TempDir dir;
  // Hand-made integers: exact, only double's own rounding at the largest coordinate (1).
  EXPECT_EQ(importMesh(dir.file("exact.obj", std::string(kTet) + "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n"))
                .precision.quantization,
            std::ldexp(1.0, -53));
  // %f with 6 decimals: half a unit of the 6th decimal.
  const std::string f6 = "v 0.000000 0.000000 10.000000\nv 1.250000 0.000000 0.000000\nv 0.000000 1.333333 0.000000\n"
                         "v 0.000000 0.000000 1.000000\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";
  EXPECT_DOUBLE_EQ(importMesh(dir.file("f6.obj", f6)).precision.quantization, 5e-7);
  // %g with 6 significant digits up to 15.3735: half a unit of the 4th decimal.
  const std::string g6 = "v 1.95635 14.161 0\nv 1.5841e-06 15.3735 -1.37664\nv 2.18641 16.6366 -0.514396\n"
                         "v 0.1 0.2 0.3\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";
  EXPECT_DOUBLE_EQ(importMesh(dir.file("g6.obj", g6)).precision.quantization, 5e-5);
  // Binary STL is float32: half the float spacing at the largest coordinate.
  TriangleMesh t;
  t.positions = {Vec3(0, 0, 0), Vec3(3000, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  t.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  writeBinaryStl(t, dir.file("f.stl").string());
  const TriangleMesh s = importMesh(dir.file("f.stl").string());
  EXPECT_EQ(s.precision.encoding, "float32");
  EXPECT_DOUBLE_EQ(s.precision.quantization, std::ldexp(1.0, -13));  // 3000 in [2^11, 2^12): 2^-12 apart
}

// The readers against assimp on every corpus file both read: the same bodies, triangles, welded
// vertices and volumes (assimp's single precision is the tolerance).
TEST(Readers, AgreeWithAssimpOnTheCorpus) {
  if (!fs::exists(kCorpus / "MANIFEST.tsv")) GTEST_SKIP() << "corpus not found at " << kCorpus;
  int compared = 0;
  for (const auto& entry : fs::recursive_directory_iterator(kCorpus)) {
    std::string ext = entry.path().extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".obj" && ext != ".off" && ext != ".ply" && ext != ".stl") continue;
    const std::string path = entry.path().string();
    TriangleMesh ours;
    try {
      ours = importMesh(path);
    } catch (const Error& e) {
      ADD_FAILURE() << e.what();
      continue;
    }
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                       aiProcess_DropNormals);
    if (!scene) continue;  // assimp refuses the keyword-less OFF files
    TriangleMesh theirs;
    for (unsigned i = 0; i < scene->mNumMeshes; ++i) {
      const aiMesh& m = *scene->mMeshes[i];
      const int base = int(theirs.positions.size());
      for (unsigned v = 0; v < m.mNumVertices; ++v)
        theirs.positions.emplace_back(m.mVertices[v].x, m.mVertices[v].y, m.mVertices[v].z);
      for (unsigned f = 0; f < m.mNumFaces; ++f)
        if (m.mFaces[f].mNumIndices == 3)
          theirs.triangles.push_back({base + int(m.mFaces[f].mIndices[0]), base + int(m.mFaces[f].mIndices[1]),
                                      base + int(m.mFaces[f].mIndices[2])});
    }
    theirs.precision.encoding = "float32";
    theirs.precision.max_abs = maxAbsCoordinate(theirs.positions);
    theirs.precision.quantization = float32Quantization(theirs.precision.max_abs);
    EXPECT_EQ(ours.triangles.size(), theirs.triangles.size()) << path;
    try {
      const LoadedMesh a = prepareMesh(ours, path), b = prepareMesh(theirs, path);
      EXPECT_EQ(a.bodies.size(), b.bodies.size()) << path;
      EXPECT_EQ(a.mesh.triangles.size(), b.mesh.triangles.size()) << path;
      EXPECT_EQ(a.mesh.positions.size(), b.mesh.positions.size()) << path;
      EXPECT_NEAR(a.bodies[0].volume, b.bodies[0].volume, 1e-5 * b.bodies[0].volume) << path;
    } catch (const Error& e) {
      // Open meshes are refused by both.
      EXPECT_THROW(prepareMesh(theirs, path), Error) << path << ": " << e.what();
    }
    ++compared;
  }
  EXPECT_GE(compared, 15);
}
