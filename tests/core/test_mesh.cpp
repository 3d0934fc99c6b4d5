// Mesh import and preparation: the real corpus against its manifest, refusals with their counts,
// hostile input, and invariances (rigid motion, vertex order, sub-tolerance noise).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "temp_dir.h"
#include "core/error.h"
#include "core/mesh.h"

namespace fs = std::filesystem;
using dg::LoadedMesh;
using dg::LoadOptions;
using dg::TriangleMesh;
using dg::Vec3;

using dg::test::TempDir;

namespace {

const fs::path kCorpus = DUALGRASP_CORPUS_DIR;

#define REQUIRE_CORPUS()                                                                   \
  do {                                                                                     \
    if (!fs::exists(kCorpus / "MANIFEST.tsv"))                                             \
      GTEST_SKIP() << "corpus not found at " << kCorpus << " (DUALGRASP_CORPUS_DIR)";      \
  } while (0)

std::string corpus(const std::string& rel) { return (kCorpus / rel).string(); }

struct ManifestRow {
  std::string file;
  int V = 0, T = 0, components = 0;
  bool closed = false;
};

std::vector<ManifestRow> readManifest() {
  std::ifstream in(kCorpus / "MANIFEST.tsv");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, '\t');) header.push_back(c);
  }
  auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t cFile = col("file"), cV = col("V"), cT = col("T"), cClosed = col("closed"),
                    cComp = col("components");
  std::vector<ManifestRow> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, '\t');) f.push_back(c);
    if (f.size() <= std::max({cFile, cV, cT, cClosed, cComp})) continue;
    ManifestRow r;
    r.file = f[cFile];
    r.V = std::stoi(f[cV]);
    r.T = std::stoi(f[cT]);
    r.closed = f[cClosed] == "True";
    r.components = std::stoi(f[cComp]);
    rows.push_back(r);
  }
  return rows;
}

// Independent closedness check: every directed edge once, and its reverse once.
void expectClosedOriented(const TriangleMesh& m, const std::string& what) {
  std::vector<std::pair<int, int>> directed;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) directed.emplace_back(t[k], t[(k + 1) % 3]);
  std::sort(directed.begin(), directed.end());
  int bad = 0;
  for (std::size_t i = 0; i < directed.size(); ++i) {
    const auto [u, v] = directed[i];
    const bool repeated = i + 1 < directed.size() && directed[i + 1] == directed[i];
    const auto r = std::equal_range(directed.begin(), directed.end(), std::make_pair(v, u));
    if (repeated || r.second - r.first != 1) ++bad;
  }
  EXPECT_EQ(bad, 0) << what;
}


// The loader must throw dg::Error naming the file, with `fragment` in its message.
void expectRefused(const std::string& path, const std::string& fragment) {
  try {
    dg::loadMesh(path);
    ADD_FAILURE() << path << " loaded but should be refused";
  } catch (const dg::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(fragment), std::string::npos) << "wanted '" << fragment << "' in: " << msg;
  }
}

std::string refusal(const std::string& path) {
  try {
    dg::loadMesh(path);
  } catch (const dg::Error& e) {
    return e.what();
  }
  return {};
}

// A unit cube as a triangle soup (36 separate corners), outward CCW.
TriangleMesh cubeSoup(double side = 1.0) {
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  auto corner = [&](int i) { return Vec3((i & 1) ? side : 0, (i & 2) ? side : 0, (i & 4) ? side : 0); };
  TriangleMesh m;
  for (const auto& q : quads)
    for (const auto& tri : {std::array<int, 3>{q[0], q[1], q[2]}, std::array<int, 3>{q[0], q[2], q[3]}}) {
      const int base = static_cast<int>(m.positions.size());
      for (int c : tri) m.positions.push_back(corner(c));
      m.triangles.push_back({base, base + 1, base + 2});
    }
  return m;
}

TriangleMesh transformed(const TriangleMesh& m, const Eigen::Isometry3d& x) {
  TriangleMesh out = m;
  for (Vec3& p : out.positions) p = x * p;
  return out;
}

Eigen::Isometry3d randomRigid(std::mt19937& rng, double shift) {
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.linear() = q.toRotationMatrix();
  x.translation() = Vec3(g(rng), g(rng), g(rng)) * shift;
  return x;
}

// Torus grid of n×m quads (2nm triangles), outward.
TriangleMesh torus(int n, int m) {
  TriangleMesh t;
  t.positions.reserve(static_cast<std::size_t>(n) * m);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * std::numbers::pi * i / n, v = 2 * std::numbers::pi * j / m;
      t.positions.emplace_back((30 + 10 * std::cos(v)) * std::cos(u),
                               (30 + 10 * std::cos(v)) * std::sin(u), 10 * std::sin(v));
    }
  auto id = [&](int i, int j) { return (i % n) * m + (j % m); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      t.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return t;
}

}  // namespace

// ---------------- the corpus ----------------

TEST(MeshCorpus, EveryClosedMeshMatchesManifest) {
  REQUIRE_CORPUS();
  int checked = 0;
  for (const ManifestRow& r : readManifest()) {
    if (!r.closed) continue;
    SCOPED_TRACE(r.file);
    const LoadedMesh m = dg::loadMesh(corpus(r.file));
    int V = 0, T = 0;
    for (const auto& b : m.bodies) {
      V += b.vertices;
      T += b.triangles;
      EXPECT_GT(b.volume, 0);
    }
    EXPECT_EQ(static_cast<int>(m.bodies.size()), r.components);
    // The manifest welded at 1e-9·diag too; allow a little for triangulation differences.
    EXPECT_NEAR(V, r.V, 0.01 * r.V + 1);
    EXPECT_NEAR(T, r.T, 0.01 * r.T + 1);
    EXPECT_EQ(m.body, 0);
    EXPECT_EQ(static_cast<int>(m.mesh.triangles.size()), m.bodies[0].triangles);
    EXPECT_EQ(static_cast<int>(m.mesh.positions.size()), m.bodies[0].vertices);
    EXPECT_NEAR(dg::signedVolume(m.mesh), m.bodies[0].volume, 1e-9 * m.bodies[0].volume);
    for (std::size_t i = 1; i < m.bodies.size(); ++i)
      EXPECT_GE(m.bodies[i - 1].volume, m.bodies[i].volume);
    EXPECT_GE(m.raw_vertices, static_cast<int>(m.mesh.positions.size()));
    expectClosedOriented(m.mesh, r.file);
    ++checked;
  }
  EXPECT_GE(checked, 20);
}

TEST(MeshCorpus, CadStlsNeedTheRelativeWeld) {
  REQUIRE_CORPUS();
  // Exact welding leaves these CAD files open (README: -2.7e-16 beside 0).
  LoadOptions exact;
  exact.weld = 0;
  int openWithExact = 0;
  for (const char* f : {"trimesh/featuretype.STL", "trimesh/angle_block.STL",
                        "trimesh/idler_riser.STL", "trimesh/octagonal_pocket.stl"}) {
    SCOPED_TRACE(f);
    EXPECT_NO_THROW(dg::loadMesh(corpus(f)));
    try {
      dg::loadMesh(corpus(f), exact);
    } catch (const dg::Error& e) {
      ++openWithExact;
      EXPECT_NE(std::string(e.what()).find("open edges"), std::string::npos) << e.what();
    }
  }
  // The weld never falls below two roundings of the input (core/precision.h): the float32
  // STLs' −2.7e-16 beside 0 lie far inside that, so even a requested weld of 0 closes them.
  EXPECT_EQ(openWithExact, 0);
}

TEST(MeshCorpus, BoxStlHasTenBodiesAndEachCanBeChosen) {
  REQUIRE_CORPUS();
  const std::string path = corpus("trimesh/box.STL");
  const LoadedMesh all = dg::loadMesh(path);
  ASSERT_EQ(all.bodies.size(), 10u);
  const TriangleMesh raw = dg::importMesh(path);
  const double fileDiag = dg::boundingDiagonal(raw.positions);
  for (int k = 0; k < 10; ++k) {
    SCOPED_TRACE(k);
    LoadOptions o;
    o.body = k;
    const LoadedMesh m = dg::prepareMesh(raw, path, o);
    EXPECT_EQ(m.body, k);
    EXPECT_EQ(static_cast<int>(m.mesh.triangles.size()), all.bodies[k].triangles);
    EXPECT_EQ(static_cast<int>(m.mesh.positions.size()), all.bodies[k].vertices);
    EXPECT_NEAR(dg::signedVolume(m.mesh), all.bodies[k].volume, 1e-9 * all.bodies[k].volume);
    EXPECT_LE(dg::boundingDiagonal(m.mesh.positions), fileDiag * (1 + 1e-12));
    for (const Vec3& p : m.mesh.positions) {
      EXPECT_TRUE((p.array() >= all.bodies[k].bbox_min.array() - 1e-12).all());
      EXPECT_TRUE((p.array() <= all.bodies[k].bbox_max.array() + 1e-12).all());
    }
    expectClosedOriented(m.mesh, "body " + std::to_string(k));
  }
  LoadOptions bad;
  bad.body = 10;
  try {
    dg::prepareMesh(raw, path, bad);
    ADD_FAILURE() << "body 10 accepted";
  } catch (const dg::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("10 closed bodies"), std::string::npos) << msg;
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
  }
  bad.body = -2;
  EXPECT_THROW(dg::prepareMesh(raw, path, bad), dg::Error);
}

TEST(MeshCorpus, HartPolyhedraLoadOutward) {
  REQUIRE_CORPUS();
  for (const char* name : {"cuboctahedron", "pentagonal_icositetrahedron", "snub_cuboctahedron",
                           "tetrakishexahedron", "truncated_octahedron"}) {
    SCOPED_TRACE(name);
    const LoadedMesh m = dg::loadMesh(corpus(std::string("hart-polyhedra/") + name + ".off"));
    EXPECT_EQ(m.flipped_bodies, 1);  // clockwise in the file
    EXPECT_GT(dg::signedVolume(m.mesh), 0);
    // Convex and centred on the origin: every triangle's normal points away from it.
    for (const auto& t : m.mesh.triangles) {
      const Vec3 &a = m.mesh.positions[t[0]], &b = m.mesh.positions[t[1]],
                 &c = m.mesh.positions[t[2]];
      EXPECT_GT((b - a).cross(c - a).dot((a + b + c) / 3), 0);
    }
  }
  // Closed form: the cuboctahedron with vertices (±1, 0, ±1)… has edge √2, volume 5√2/3·a³.
  const LoadedMesh c = dg::loadMesh(corpus("hart-polyhedra/cuboctahedron.off"));
  EXPECT_NEAR(c.bodies[0].volume, 5.0 * std::sqrt(2.0) / 3.0 * std::pow(std::sqrt(2.0), 3), 1e-9);
}

TEST(MeshCorpus, GltfSamplesInTheirNodeFrames) {
  REQUIRE_CORPUS();
  // rgb_cube: accessor box [-1, 1]³ under an identity node: volume 8.
  const LoadedMesh rgb = dg::loadMesh(corpus("trimesh/rgb_cube_with_primitives.gltf"));
  EXPECT_NEAR(rgb.bodies[0].volume, 8.0, 1e-6);
  // BoxInterleaved: accessor box [-0.5, 0.5]³ under a node matrix that swaps y and z (a rotation).
  const LoadedMesh box = dg::loadMesh(corpus("trimesh/BoxInterleaved.glb"));
  EXPECT_NEAR(box.bodies[0].volume, 1.0, 1e-6);
  EXPECT_NEAR(box.bodies[0].bbox_max.y(), 0.5, 1e-6);
}

TEST(MeshCorpus, BadMeshesRefusedWithCounts) {
  REQUIRE_CORPUS();
  // README: bunny.ply is open and has 150 non-manifold edges.
  const std::string bunny = refusal(corpus("trimesh/bunny.ply"));
  EXPECT_NE(bunny.find("not a closed 2-manifold solid"), std::string::npos) << bunny;
  EXPECT_NE(bunny.find("150 non-manifold edges"), std::string::npos) << bunny;
  EXPECT_EQ(bunny.find(" 0 open edges"), std::string::npos) << bunny;
  EXPECT_NE(bunny.find("one at ("), std::string::npos) << bunny;
  // 100 loose triangles: 300 open edges, none shared.
  const std::string soup = refusal(corpus("trimesh/soup.stl"));
  EXPECT_NE(soup.find("0 non-manifold edges, 300 open edges"), std::string::npos) << soup;
  // An open wall: its polygons share every edge, but vertices on other polygons' edges
  // (T-junctions) leave open edges once they are triangulated (how many depends on the
  // triangulation: 21 by ear clipping), and collinear corners give degenerate triangles.
  const std::string wall = refusal(corpus("trimesh/wallhole.obj"));
  EXPECT_NE(wall.find("0 non-manifold edges, 21 open edges"), std::string::npos) << wall;
  EXPECT_NE(wall.find("degenerate triangles skipped"), std::string::npos) << wall;
  for (const std::string* s : {&bunny, &soup, &wall}) EXPECT_NE(s->find(kCorpus.string()), std::string::npos);
}

TEST(MeshCorpus, RigidMotionAndVertexOrderChangeNothing) {
  REQUIRE_CORPUS();
  std::mt19937 rng(7);
  for (const char* f : {"trimesh/box.STL", "trimesh/featuretype.STL", "hart-polyhedra/snub_cuboctahedron.off",
                        "common-3d-test-models/spot.obj"}) {
    SCOPED_TRACE(f);
    const TriangleMesh raw = dg::importMesh(corpus(f));
    const LoadedMesh ref = dg::prepareMesh(raw, f);
    const double diag = dg::boundingDiagonal(raw.positions);
    for (int trial = 0; trial < 3; ++trial) {
      TriangleMesh moved = transformed(raw, randomRigid(rng, diag));
      // Shuffle the vertex array too: the result must not depend on the vertices' order.
      std::vector<int> perm(moved.positions.size());
      std::iota(perm.begin(), perm.end(), 0);
      std::shuffle(perm.begin(), perm.end(), rng);
      TriangleMesh shuffled;
      shuffled.positions.resize(perm.size());
      for (std::size_t i = 0; i < perm.size(); ++i) shuffled.positions[perm[i]] = moved.positions[i];
      for (const auto& t : moved.triangles) shuffled.triangles.push_back({perm[t[0]], perm[t[1]], perm[t[2]]});
      for (const TriangleMesh* variant : {&moved, &shuffled}) {
        const LoadedMesh m = dg::prepareMesh(*variant, f);
        ASSERT_EQ(m.bodies.size(), ref.bodies.size());
        for (std::size_t b = 0; b < ref.bodies.size(); ++b) {
          EXPECT_EQ(m.bodies[b].vertices, ref.bodies[b].vertices);
          EXPECT_EQ(m.bodies[b].triangles, ref.bodies[b].triangles);
          EXPECT_NEAR(m.bodies[b].volume, ref.bodies[b].volume, 1e-6 * ref.bodies[0].volume);
        }
        EXPECT_EQ(m.degenerate_triangles, ref.degenerate_triangles);
        EXPECT_NEAR(dg::signedVolume(m.mesh), dg::signedVolume(ref.mesh), 1e-6 * ref.bodies[0].volume);
      }
    }
  }
}

// ---------------- hostile and malformed input ----------------

TEST(MeshImport, BadFilesThrowNamingTheFile) {
  TempDir dir;
  expectRefused(dir.file("empty.stl", ""), "empty file");
  expectRefused((dir.path() / "missing.obj").string(), "no such file");
  fs::create_directories(dir.path() / "folder.obj");
  expectRefused((dir.path() / "folder.obj").string(), "directory");
  expectRefused(dir.file("model.xyz", "v 0 0 0\n"), "unknown extension '.xyz' (supported: obj stl ply off gltf glb poly)");
  expectRefused(dir.file("noext", "v 0 0 0\n"), "unknown extension");
  expectRefused(dir.file("nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\n"),
                "line 1: non-finite coordinate");
  expectRefused(dir.file("inf.obj", "v 0 0 0\nv 1 0 0\nv 0 inf 0\nv 0 0 -inf\nf 1 2 3\nf 1 3 4\n"),
                "line 3: non-finite coordinate");
  expectRefused(dir.file("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n"), "");
  expectRefused(dir.file("badindex.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"), "");
  expectRefused(dir.file("text.stl", "this is not an stl file\n"), "");
  expectRefused(dir.file("text.ply", "this is not a ply file\n"), "");
  expectRefused(dir.file("text.glb", "this is not a glb file\n"), "");
}

TEST(MeshImport, TruncatedBinaryStl) {
  TempDir dir;
  // Header claims 1000 triangles, the file holds 10 (with and without an ascii-looking header).
  for (const std::string& header : {std::string("binary part"), std::string("solid part")}) {
    std::string data = header;
    data.resize(80, ' ');
    const std::uint32_t claimed = 1000;
    data.append(reinterpret_cast<const char*>(&claimed), 4);
    for (int i = 0; i < 10; ++i) {
      const float f[12] = {0, 0, 1, 0, 0, float(i), 1, 0, float(i), 0, 1, float(i)};
      data.append(reinterpret_cast<const char*>(f), sizeof f);
      data.append(2, '\0');
    }
    expectRefused(dir.file("truncated_" + header.substr(0, 5) + ".stl", data), "");
  }
}

TEST(MeshImport, RandomBytesNeitherHangNorCrash) {
  TempDir dir;
  std::mt19937_64 rng(12345);
  std::string data(20u << 20, '\0');
  for (std::size_t i = 0; i + 8 <= data.size(); i += 8) {
    const std::uint64_t r = rng();
    std::memcpy(&data[i], &r, 8);
  }
  for (const char* ext : {"stl", "obj", "ply", "off", "glb"}) {
    SCOPED_TRACE(ext);
    const auto t0 = std::chrono::steady_clock::now();
    expectRefused(dir.file(std::string("garbage.") + ext, data), "");
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 15.0);
  }
}

TEST(MeshImport, KeywordlessOffAndUppercaseExtension) {
  TempDir dir;
  // A tetrahedron, "V F E" header after a comment, faces clockwise seen from outside.
  const std::string tet =
      "# tetrahedron\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 3 1\n3 0 2 3\n3 1 3 2\n";
  for (const char* name : {"tet.off", "TET.OFF"}) {
    const LoadedMesh m = dg::loadMesh(dir.file(name, tet));
    EXPECT_EQ(m.mesh.positions.size(), 4u);
    EXPECT_EQ(m.mesh.triangles.size(), 4u);
    EXPECT_NEAR(dg::signedVolume(m.mesh), 1.0 / 6.0, 1e-12);
    EXPECT_EQ(m.flipped_bodies, 1);
  }
  const LoadedMesh k = dg::loadMesh(dir.file("keyword.off", "OFF\n" + tet));
  EXPECT_NEAR(dg::signedVolume(k.mesh), 1.0 / 6.0, 1e-12);
}

TEST(MeshImport, GltfNodeTransformIsApplied) {
  TempDir dir;
  // One tetrahedron mesh placed twice by nodes: scaled ×2 and translated by (10, 0, 0).
  const float pos[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::uint16_t idx[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  std::string bin(reinterpret_cast<const char*>(pos), sizeof pos);
  bin.append(reinterpret_cast<const char*>(idx), sizeof idx);
  static const char* b64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string enc;
  for (std::size_t i = 0; i < bin.size(); i += 3) {
    std::uint32_t v = static_cast<unsigned char>(bin[i]) << 16;
    if (i + 1 < bin.size()) v |= static_cast<unsigned char>(bin[i + 1]) << 8;
    if (i + 2 < bin.size()) v |= static_cast<unsigned char>(bin[i + 2]);
    enc += b64[(v >> 18) & 63];
    enc += b64[(v >> 12) & 63];
    enc += i + 1 < bin.size() ? b64[(v >> 6) & 63] : '=';
    enc += i + 2 < bin.size() ? b64[v & 63] : '=';
  }
  const std::string gltf = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0,1]}],
 "nodes":[{"mesh":0,"scale":[2,2,2]},{"mesh":0,"translation":[10,0,0]}],
 "meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],
 "buffers":[{"byteLength":72,"uri":"data:application/octet-stream;base64,)" + enc + R"("}],
 "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48},{"buffer":0,"byteOffset":48,"byteLength":24}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,1,1]},
              {"bufferView":1,"componentType":5123,"count":12,"type":"SCALAR"}]})";
  const std::string path = dir.file("two.gltf", gltf);
  const LoadedMesh m = dg::loadMesh(path);
  ASSERT_EQ(m.bodies.size(), 2u);
  EXPECT_NEAR(m.bodies[0].volume, 8.0 / 6.0, 1e-6);  // the scaled instance
  EXPECT_NEAR(m.bodies[1].volume, 1.0 / 6.0, 1e-6);
  EXPECT_NEAR(m.bodies[1].bbox_min.x(), 10.0, 1e-6);
  EXPECT_NEAR(m.bodies[0].bbox_max.x(), 2.0, 1e-6);
}

// ---------------- preparation on constructed meshes ----------------

TEST(MeshPrepare, CubeWithSubToleranceNoiseWeldsToEight) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  TriangleMesh m = cubeSoup(40.0);
  const double diag = 40.0 * std::sqrt(3.0);
  for (Vec3& p : m.positions) p += Vec3(u(rng), u(rng), u(rng)) * 0.2e-9 * diag;  // < 1e-9·diag
  const LoadedMesh l = dg::prepareMesh(m, "noisy-cube");
  EXPECT_EQ(l.raw_vertices, 36);
  EXPECT_EQ(l.mesh.positions.size(), 8u);
  EXPECT_EQ(l.mesh.triangles.size(), 12u);
  EXPECT_EQ(l.flipped_bodies, 0);
  EXPECT_NEAR(l.bodies[0].volume, 64000.0, 1e-3);
  // The same noise above the tolerance is not welded: the cube stays open.
  TriangleMesh coarse = cubeSoup(40.0);
  for (Vec3& p : coarse.positions) p += Vec3(u(rng), u(rng), u(rng)) * 1e-5 * diag;
  try {
    dg::prepareMesh(coarse, "coarse-cube");
    ADD_FAILURE() << "coarse noise welded";
  } catch (const dg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("open edges"), std::string::npos) << e.what();
  }
}

TEST(MeshPrepare, InwardCubeIsFlipped) {
  TriangleMesh m = cubeSoup();
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  EXPECT_NEAR(dg::signedVolume(m), -1.0, 1e-12);
  const LoadedMesh l = dg::prepareMesh(m, "inward");
  EXPECT_EQ(l.flipped_bodies, 1);
  EXPECT_NEAR(dg::signedVolume(l.mesh), 1.0, 1e-12);
  expectClosedOriented(l.mesh, "inward cube");
}

TEST(MeshPrepare, DegenerateTrianglesAreSkippedAndCounted) {
  TriangleMesh m = cubeSoup();
  m.positions.push_back(Vec3(0, 0, 0));
  m.positions.push_back(Vec3(1, 0, 0));
  const int n = static_cast<int>(m.positions.size());
  m.triangles.push_back({n - 2, n - 1, n - 2});  // repeated vertex
  m.triangles.push_back({0, 0, 0});
  const LoadedMesh l = dg::prepareMesh(m, "cube+degenerate");
  EXPECT_EQ(l.degenerate_triangles, 2);
  EXPECT_EQ(l.mesh.triangles.size(), 12u);
}

TEST(MeshPrepare, InconsistentAndNonManifoldEdgesAreCounted) {
  TriangleMesh flippedOne = cubeSoup();
  std::swap(flippedOne.triangles[0][1], flippedOne.triangles[0][2]);
  try {
    dg::prepareMesh(flippedOne, "one-flipped");
    ADD_FAILURE();
  } catch (const dg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("0 non-manifold edges, 0 open edges, 3 inconsistently oriented edges"),
              std::string::npos)
        << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("one-flipped: ", 0), 0u) << e.what();
  }
  // Three tetrahedra-like fins on one edge: edge (0,1) used by four triangles.
  TriangleMesh fins;
  fins.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 1, 0), Vec3(0.5, -1, 0.1)};
  fins.triangles = {{0, 1, 2}, {1, 0, 2}, {0, 1, 3}, {1, 0, 3}};
  try {
    dg::prepareMesh(fins, "fins");
    ADD_FAILURE();
  } catch (const dg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("1 non-manifold edges, 0 open edges (one at (0.5, 0, 0))"),
              std::string::npos)
        << e.what();
  }
}

TEST(MeshPrepare, PinchedVertexIsSplit) {
  // Two cubes touching at one corner: two bodies, one shared vertex split in two.
  TriangleMesh a = cubeSoup(), b = transformed(cubeSoup(2.0), Eigen::Isometry3d(Eigen::Translation3d(1, 1, 1)));
  const int base = static_cast<int>(a.positions.size());
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  for (auto t : b.triangles) a.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  const LoadedMesh l = dg::prepareMesh(a, "kissing-cubes");
  EXPECT_EQ(l.split_vertices, 1);
  ASSERT_EQ(l.bodies.size(), 2u);
  EXPECT_NEAR(l.bodies[0].volume, 8.0, 1e-12);
  EXPECT_NEAR(l.bodies[1].volume, 1.0, 1e-12);
  EXPECT_EQ(l.bodies[0].vertices + l.bodies[1].vertices, 16);
}

TEST(MeshPrepare, FlatClosedSheetHasNoVolume) {
  TriangleMesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  m.triangles = {{0, 1, 2}, {0, 2, 1}};
  EXPECT_THROW(dg::prepareMesh(m, "sheet"), dg::Error);
}

TEST(MeshPrepare, BadIndicesAndEmptyInput) {
  TriangleMesh m = cubeSoup();
  m.triangles.push_back({0, 1, 99});
  EXPECT_THROW(dg::prepareMesh(m, "bad-index"), dg::Error);
  EXPECT_THROW(dg::prepareMesh(TriangleMesh{}, "empty"), dg::Error);
  TriangleMesh n = cubeSoup();
  n.positions[5].x() = std::nan("");
  EXPECT_THROW(dg::prepareMesh(n, "nan"), dg::Error);
}

TEST(MeshPrepare, VolumeAndDiagonalHelpers) {
  EXPECT_EQ(dg::boundingDiagonal({}), 0.0);
  EXPECT_NEAR(dg::boundingDiagonal({Vec3(1, 2, 3), Vec3(4, 6, 3)}), 5.0, 1e-15);
  EXPECT_EQ(dg::signedVolume(TriangleMesh{}), 0.0);
  // Volume is translation invariant even far from the origin.
  const TriangleMesh far = transformed(cubeSoup(), Eigen::Isometry3d(Eigen::Translation3d(1e6, -1e6, 1e6)));
  EXPECT_NEAR(dg::signedVolume(far), 1.0, 1e-6);
}

// A large mesh prepares correctly (its speed is measured by `dualgrasp bench`, not here).
TEST(MeshPrepare, LargeMeshPrepares) {
  constexpr int kTorusN = 250, kTorusM = 200;
  const TriangleMesh t = torus(kTorusN, kTorusM);
  const std::size_t triangles = 2u * kTorusN * kTorusM;
  const LoadedMesh l = dg::prepareMesh(t, "torus");
  EXPECT_EQ(l.mesh.triangles.size(), triangles);
  EXPECT_EQ(l.mesh.positions.size(), triangles / 2);  // a torus: V = F/2 (Euler characteristic 0)
  // Polyhedral torus volume approaches 2π²·R·r².
  EXPECT_NEAR(l.bodies[0].volume, 2 * std::numbers::pi * std::numbers::pi * 30 * 100, 0.01 * 2 * std::numbers::pi * std::numbers::pi * 3000);
}
