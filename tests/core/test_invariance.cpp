// The same part anywhere in its file gives the same model and the same grasps: every corpus mesh
// and every asset, moved by random rigid motions and uniform scales up to 1 000 of its diagonals
// from the file's origin and written as a 17-digit OBJ or as a float32 binary STL, builds the
// model of the unmoved part — the same faces with the same loops, holes, signs and hull flags,
// the same vertices and edges — and plans the same grasps, their file-frame poses moved by
// exactly the motion. For float32 files the structure must hold wherever the part's features
// exceed 100 × the quantization; below that the model must say that the file is too coarse.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include "temp_dir.h"
#include "core/dual_model.h"
#include "core/error.h"
#include "core/planner.h"
#include "core/precision.h"

using namespace dg;
namespace fs = std::filesystem;

using dg::test::TempDir;

namespace {

const fs::path kCorpus = DUALGRASP_CORPUS_DIR;
const fs::path kAssets = fs::path(DUALGRASP_SOURCE_DIR) / "assets";


// x' = s R x + t.
struct Motion {
  Mat3 R = Mat3::Identity();
  double s = 1;
  Vec3 t = Vec3::Zero();
  Vec3 apply(const Vec3& x) const { return s * (R * x) + t; }
};

Motion randomMotion(std::mt19937& rng, double diagonal, double distance_in_diagonals, bool rotate, bool scale) {
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Motion m;
  if (rotate) m.R = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
  if (scale) m.s = std::exp(std::log(0.2) + u(rng) * std::log(50.0));  // 0.2 … 10
  Vec3 dir(g(rng), g(rng), g(rng));
  m.t = dir.normalized() * distance_in_diagonals * diagonal * m.s;
  return m;
}

void writeObj17(const fs::path& p, const TriangleMesh& m, const Motion& mo) {
  std::ofstream o(p);
  o.precision(17);
  for (const Vec3& x : m.positions) {
    const Vec3 y = mo.apply(x);
    o << "v " << y.x() << " " << y.y() << " " << y.z() << "\n";
  }
  for (const auto& t : m.triangles) o << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
}

TriangleMesh moved(const TriangleMesh& m, const Motion& mo) {
  TriangleMesh out = m;
  for (Vec3& x : out.positions) x = mo.apply(x);
  return out;
}

// Every closed mesh of the corpus that builds a model, and every asset.
std::vector<fs::path> meshes() {
  std::vector<fs::path> out;
  for (const char* a : {"cube.obj", "convex-polyhedron.obj", "fig1-centred-notch.obj", "fig1-offcentre-notch.obj",
                        "fig12-comb.obj", "l-block.obj", "through-hole-block.obj"})
    out.push_back(kAssets / a);
  std::ifstream in(kCorpus / "MANIFEST.tsv");
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string file;
    std::getline(ss, file, '\t');
    if (!file.empty()) out.push_back(kCorpus / file);
  }
  return out;
}

// The model's structure, with vertices named by the nearest vertex of the reference model
// (positions brought back through the motion), so ids that follow a file's vertex order compare.
struct Structure {
  std::vector<std::vector<std::vector<int>>> loops;  // per face, per loop, cyclic from the lowest id
  std::vector<int> signs, on_hull;
  std::vector<std::vector<int>> vertex_faces;  // per reference vertex: faces, cyclic from the lowest
  std::set<std::array<int, 4>> edges;          // (v0, v1, f0, f1), v0 < v1
  int rest_face = -1;
};

std::vector<int> cyclicFromLowest(std::vector<int> v) {
  if (!v.empty()) std::rotate(v.begin(), std::min_element(v.begin(), v.end()), v.end());
  return v;
}

// Maps the vertices of `m` to those of `ref` (−1 where none lies within `tol` after the inverse
// motion); positions in each model's own file frame.
std::vector<int> vertexMap(const DualModel& ref, const DualModel& m, const Motion& mo, double tol) {
  std::vector<Vec3> ref_file(ref.vertices.size());
  for (size_t v = 0; v < ref.vertices.size(); ++v) ref_file[v] = ref.frame.toFile(ref.vertices[v].position);
  std::vector<int> map(m.vertices.size(), -1);
  const Mat3 Rinv = mo.R.transpose();
  for (size_t v = 0; v < m.vertices.size(); ++v) {
    const Vec3 back = Rinv * (m.frame.toFile(m.vertices[v].position) - mo.t) / mo.s;
    double best = tol;
    for (size_t r = 0; r < ref_file.size(); ++r) {
      const double d = (ref_file[r] - back).norm();
      if (d <= best) {
        best = d;
        map[v] = int(r);
      }
    }
  }
  return map;
}

Structure structure(const DualModel& m, const std::vector<int>& vmap) {
  Structure s;
  for (const Face& f : m.faces) {
    std::vector<std::vector<int>> loops;
    for (const auto& l : f.loops) {
      std::vector<int> mapped;
      for (int v : l) mapped.push_back(vmap[size_t(v)]);
      loops.push_back(cyclicFromLowest(mapped));
    }
    std::sort(loops.begin() + (loops.empty() ? 0 : 1), loops.end());  // holes in any order
    s.loops.push_back(loops);
    s.signs.push_back(f.sign);
    s.on_hull.push_back(f.on_hull);
  }
  s.vertex_faces.resize(m.vertices.size());
  for (size_t v = 0; v < m.vertices.size(); ++v) {
    const int r = vmap[v];
    if (r >= 0 && size_t(r) < s.vertex_faces.size()) s.vertex_faces[size_t(r)] = cyclicFromLowest(m.vertices[v].faces);
  }
  for (const Edge& e : m.edges) {
    int a = vmap[size_t(e.vertices[0])], b = vmap[size_t(e.vertices[1])];
    int fa = e.faces[0], fb = e.faces[1];
    if (a > b) {
      std::swap(a, b);
      std::swap(fa, fb);
    }
    s.edges.insert({a, b, fa, fb});
  }
  s.rest_face = m.rest_face;
  return s;
}

// Expects `m` (the part moved by `mo`) to have the structure of `ref`; `what` names the variant.
void expectSameModel(const DualModel& ref, const DualModel& m, const Motion& mo, const std::string& what) {
  ASSERT_EQ(m.faces.size(), ref.faces.size()) << what;
  ASSERT_EQ(m.vertices.size(), ref.vertices.size()) << what;
  ASSERT_EQ(m.edges.size(), ref.edges.size()) << what;
  const double tol = 1e-3 * ref.diagonal;  // only to name vertices: they are far apart
  std::vector<int> identity(ref.vertices.size());
  for (size_t v = 0; v < identity.size(); ++v) identity[v] = int(v);
  const std::vector<int> vmap = vertexMap(ref, m, mo, tol);
  for (size_t v = 0; v < vmap.size(); ++v) ASSERT_GE(vmap[v], 0) << what << ": vertex " << v << " has no counterpart";
  const Structure a = structure(ref, identity), b = structure(m, vmap);
  EXPECT_EQ(a.loops, b.loops) << what;
  EXPECT_EQ(a.signs, b.signs) << what;
  EXPECT_EQ(a.on_hull, b.on_hull) << what;
  EXPECT_EQ(a.vertex_faces, b.vertex_faces) << what;
  EXPECT_EQ(a.edges, b.edges) << what;
  EXPECT_EQ(a.rest_face, b.rest_face) << what;
  EXPECT_EQ(m.convex, ref.convex) << what;
}

// The plan of the moved part against the unmoved one: the same counts at every stage and the
// same valid grasps, pose_file moved by the motion to `tol` (a fraction of the diagonal).
void expectSamePlan(const DualModel& ref, const DualModel& m, const Motion& mo, double tol, const std::string& what) {
  PlannerOptions po;
  po.rolls = 12;
  po.points_per_pair = 4;
  po.threads = 1;
  const PlanResult a = plan(ref, defaultGripper(ref.diagonal), po);
  const PlanResult b = plan(m, defaultGripper(m.diagonal), po);
  EXPECT_EQ(a.counts.suitable_pairs, b.counts.suitable_pairs) << what;
  EXPECT_EQ(a.counts.suitable_ch, b.counts.suitable_ch) << what;
  EXPECT_EQ(a.counts.suitable_d, b.counts.suitable_d) << what;
  EXPECT_EQ(a.counts.suitable_s, b.counts.suitable_s) << what;
  EXPECT_EQ(a.counts.pairs_with_overlap, b.counts.pairs_with_overlap) << what;
  EXPECT_EQ(a.counts.points, b.counts.points) << what;
  if (a.counts.points != b.counts.points && a.pairs.size() == b.pairs.size())
    for (size_t k = 0; k < a.pairs.size(); ++k)
      if (a.pairs[k].points.size() != b.pairs[k].points.size()) {
        std::ostringstream o;
        o << what << ": pair " << a.pairs[k].fi << "-" << a.pairs[k].fj << " has " << a.pairs[k].points.size()
          << " points unmoved, " << b.pairs[k].points.size() << " moved; overlap pieces "
          << a.pairs[k].overlap.pieces.size() << " / " << b.pairs[k].overlap.pieces.size() << ", area "
          << a.pairs[k].overlap.area << " / " << b.pairs[k].overlap.area / (mo.s * mo.s);
        for (const auto& piece : b.pairs[k].overlap.pieces) o << " [moved piece of " << piece.loops[0].size() << " corners]";
        ADD_FAILURE() << o.str();
        break;
      }
  EXPECT_EQ(a.counts.poses, b.counts.poses) << what;
  EXPECT_EQ(a.counts.valid, b.counts.valid) << what;
  EXPECT_EQ(a.counts.rejected, b.counts.rejected) << what;
  ASSERT_EQ(a.grasps.size(), b.grasps.size()) << what;
  Mat4 M = Mat4::Identity();
  M.topLeftCorner<3, 3>() = mo.s * mo.R;
  M.topRightCorner<3, 1>() = mo.t;
  for (size_t g = 0; g < a.grasps.size(); ++g) {
    const PairResult &pa = a.pairs[size_t(a.grasps[g].pair)], &pb = b.pairs[size_t(b.grasps[g].pair)];
    ASSERT_EQ(std::make_pair(pa.fi, pa.fj), std::make_pair(pb.fi, pb.fj)) << what << ": grasp " << g;
    ASSERT_EQ(a.grasps[g].point, b.grasps[g].point) << what << ": grasp " << g;
    ASSERT_EQ(a.grasps[g].roll_index, b.grasps[g].roll_index) << what << ": grasp " << g;
    const Mat4 expect = M * a.grasps[g].pose_file;
    const Mat4& got = b.grasps[g].pose_file;
    EXPECT_LE((expect.topRightCorner<3, 1>() - got.topRightCorner<3, 1>()).norm(), tol * m.diagonal)
        << what << ": grasp " << g << " position";
    EXPECT_LE((expect.topLeftCorner<3, 3>() / mo.s - got.topLeftCorner<3, 3>()).norm(), 1e3 * tol)
        << what << ": grasp " << g << " orientation";
  }
}

// The unmoved part: as its file gives it, and written as a 17-digit OBJ at the origin (the
// same coordinates with the finest precision a file can claim; a 6-digit file's own model is
// built with the allowance its rounding needs, which a finer file must not share).
struct Reference {
  LoadedMesh loaded;
  DualModel model;  // from the file itself
  DualModel exact;  // from the 17-digit rewrite, unmoved
};

std::optional<Reference> reference(const fs::path& file, const TempDir& dir) {
  try {
    Reference r{loadMesh(file.string()), {}, {}};
    r.model = buildDualModel(r.loaded);
    const fs::path p = dir.file("unmoved.obj");
    writeObj17(p, r.loaded.mesh, Motion{});
    r.exact = loadDualModel(p.string());
    return r;
  } catch (const Error&) {
    return std::nullopt;  // open or refused meshes have no model to compare (test_mesh covers them)
  }
}

// The options that build the unmoved part's model again: its resting face (the file's own
// "down" picks among equally low facets, by design) and the tolerances in force for it (the
// unmoved file's precision may have raised them; a finer moved file cannot know that).
ModelOptions sameAs(const DualModel& ref) {
  ModelOptions o;
  o.rest_face = ref.rest_face;
  o.tolerances = ref.tolerances;
  return o;
}

bool corpusPresent() { return fs::exists(kCorpus / "MANIFEST.tsv"); }

}  // namespace

// 17-digit OBJ: the structure, the plan and the poses (to 1e-9 of the diagonal) at 10, 100 and
// 1 000 diagonals, with a rotation and a scale, and near the origin.
TEST(Invariance, DoubleFilesAnywhereGiveTheSameModelAndPlan) {
  if (!corpusPresent()) std::cout << "corpus not found at " << kCorpus << ": assets only\n";
  TempDir dir;
  int checked = 0;
  for (const fs::path& file : meshes()) {
    if (!fs::exists(file)) continue;
    const auto ref = reference(file, dir);
    if (!ref) continue;
    std::mt19937 rng(std::hash<std::string>{}(file.filename().string()));
    int variant = 0;
    for (double distance : {0.5, 10.0, 100.0, 1000.0}) {
      const Motion mo = randomMotion(rng, ref->model.diagonal, distance, true, true);
      const fs::path p = dir.file("moved" + std::to_string(variant++) + ".obj");
      writeObj17(p, ref->loaded.mesh, mo);
      const DualModel m = loadDualModel(p.string(), sameAs(ref->exact));
      const std::string what = file.filename().string() + " at " + std::to_string(int(distance)) + " diagonals";
      expectSameModel(ref->exact, m, mo, what);
      // Plans on the big curved meshes take long; their structure above is the part that moves.
      if (ref->exact.faces.size() <= 3000 && (distance == 1000.0 || ref->exact.faces.size() <= 300))
        expectSamePlan(ref->exact, m, mo, 1e-9, what);
    }
    ++checked;
  }
  EXPECT_GE(checked, 7);
}

// float32 binary STL: wherever the features exceed 100 × the quantization the structure holds
// (and the plan's counts); below that the model says the file is too coarse for the part.
TEST(Invariance, Float32FilesKeepTheStructureOrSayTheyAreTooCoarse) {
  TempDir dir;
  int same = 0, coarse = 0;
  for (const fs::path& file : meshes()) {
    if (!fs::exists(file)) continue;
    const auto ref = reference(file, dir);
    if (!ref) continue;
    std::mt19937 rng(std::hash<std::string>{}(file.filename().string()) + 1);
    int variant = 0;
    for (double distance : {10.0, 100.0, 1000.0}) {
      const Motion mo = randomMotion(rng, ref->model.diagonal, distance, true, true);
      const fs::path p = dir.file("moved" + std::to_string(variant++) + ".stl");
      writeBinaryStl(moved(ref->loaded.mesh, mo), p.string());
      const ModelOptions opt = sameAs(ref->model);
      const std::string what = file.filename().string() + " as float32 at " + std::to_string(int(distance)) + " diagonals";
      // The reference's features and decision margins against the moved file's rounding (the
      // reader's float32 quantization at the moved coordinates).
      const double q = float32Quantization(maxAbsCoordinate(moved(ref->loaded.mesh, mo).positions));
      const double e = std::sqrt(3.0) * q;
      const bool fine = ref->model.feature_size * mo.s > 100 * q && ref->model.decision_margin * mo.s > 4 * e;
      DualModel m;
      try {
        m = loadDualModel(p.string(), opt);
      } catch (const Error& err) {
        // Too coarse a file may be refused outright (too coarse, or the rounding made the
        // surface cross itself or moved the resting face off the hull), in one line naming it;
        // a fine one never.
        EXPECT_FALSE(fine) << what << ": " << err.what();
        EXPECT_EQ(std::string(err.what()).rfind(p.string() + ": ", 0), 0u) << what << ": " << err.what();
        EXPECT_EQ(std::string(err.what()).find('\n'), std::string::npos) << what;
        ++coarse;
        continue;
      }
      EXPECT_EQ(m.precision.encoding, "float32") << what;
      EXPECT_EQ(m.precision.quantization, q) << what;
      const bool says_coarse = precisionWarning(m).find("too coarse") != std::string::npos;
      if (fine) {
        expectSameModel(ref->model, m, mo, what);
        ++same;
      } else if (!says_coarse) {
        // Near the limit the moved file may measure itself fine: then it must be right.
        expectSameModel(ref->model, m, mo, what + " (near the coarse limit, no message)");
      } else {
        ++coarse;
      }
    }
  }
  std::cout << same << " float32 variants kept the structure, " << coarse << " were too coarse\n";
  // Only corpus parts are fine enough in float32 this far out to count (the assets' variants
  // were checked above as near the limit).
  if (same == 0 && !corpusPresent())
    GTEST_SKIP() << "corpus not found at " << kCorpus << ": no fine float32 variant to count";
  EXPECT_GT(same, 0);
}

// A rotation about the file's origin alone changes no face: the coplanar merge decides on
// quantities that do not depend on the frame (the corpus's curved parts sit near the angle).
TEST(Invariance, OrientationAloneChangesNoFace) {
  TempDir dir;
  int checked = 0;
  for (const fs::path& file : meshes()) {
    if (!fs::exists(file)) continue;
    const auto ref = reference(file, dir);
    if (!ref) continue;
    std::mt19937 rng(std::hash<std::string>{}(file.filename().string()) + 2);
    for (int k = 0; k < 3; ++k) {
      Motion mo = randomMotion(rng, ref->model.diagonal, 0, true, false);
      // About the file's origin: the part's own offset from it turns too.
      const fs::path p = dir.file("rotated" + std::to_string(k) + ".obj");
      writeObj17(p, ref->loaded.mesh, mo);
      const DualModel m = buildDualModel(loadMesh(p.string()));
      const std::string what = file.filename().string() + " rotated (" + std::to_string(k) + ")";
      ASSERT_EQ(m.faces.size(), ref->exact.faces.size()) << what;
      EXPECT_EQ(m.triangle_face, ref->exact.triangle_face) << what;
    }
    ++checked;
  }
  EXPECT_GE(checked, 7);
}

// A cube whose faces are 12 × 12 grids (1 728 triangles), moved by random motions near its
// origin, keeps its 6 faces: each face's plane is refitted as it grows, so a small seed's
// rounding does not split it.
TEST(Invariance, GridMeshedCubeKeepsSixFaces) {
  TriangleMesh cube;
  const int n = 12;
  auto id = [&](int face, int i, int j) { return face * (n + 1) * (n + 1) + i * (n + 1) + j; };
  for (int face = 0; face < 6; ++face) {
    const int axis = face / 2;
    const double side = face % 2 ? 1.0 : 0.0;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) {
        Vec3 p;
        p[axis] = side;
        p[(axis + 1) % 3] = double(i) / n;
        p[(axis + 2) % 3] = double(j) / n;
        cube.positions.push_back(p);
      }
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const int a = id(face, i, j), b = id(face, i + 1, j), c = id(face, i + 1, j + 1), d = id(face, i, j + 1);
        if (face % 2) {
          cube.triangles.push_back({a, b, c});
          cube.triangles.push_back({a, c, d});
        } else {
          cube.triangles.push_back({a, c, b});
          cube.triangles.push_back({a, d, c});
        }
      }
  }
  std::mt19937 rng(7);
  TempDir dir;
  for (int k = 0; k < 7; ++k) {
    const Motion mo = randomMotion(rng, std::sqrt(3.0), 5.0 * (k + 1) / 7.0, true, true);
    const fs::path p = dir.file("cube" + std::to_string(k) + ".stl");
    writeBinaryStl(moved(cube, mo), p.string());
    const DualModel m = loadDualModel(p.string());
    EXPECT_EQ(m.faces.size(), 6u) << "motion " << k;
    EXPECT_EQ(m.vertices.size(), 8u) << "motion " << k;
  }
}

// The tolerances in force and the input's precision: raised only where the input needs it, and
// reported; a part the file cannot resolve is refused with a message naming the file.
TEST(Invariance, TolerancesFollowTheInputPrecision) {
  TempDir dir;
  const fs::path asset = kAssets / "l-block.obj";
  const DualModel near = loadDualModel(asset.string());
  EXPECT_EQ(near.precision.encoding, "decimal");
  EXPECT_FALSE(tolerancesRaised(near.requested_tolerances, near.tolerances));
  EXPECT_EQ(precisionWarning(near), "");

  std::mt19937 rng(3);
  const Motion far = randomMotion(rng, near.diagonal, 1000, true, false);
  const fs::path p = dir.file("far.stl");
  writeBinaryStl(moved(loadMesh(asset.string()).mesh, far), p.string());
  const DualModel m = loadDualModel(p.string());
  EXPECT_EQ(m.precision.encoding, "float32");
  // float32 at |x| ≈ 1000 diagonals: half a unit in the last place, 2^-24 × 2^⌈log2 |x|⌉.
  const double max_abs = m.precision.max_abs;
  EXPECT_GT(m.precision.quantization, std::ldexp(max_abs, -25));
  EXPECT_LE(m.precision.quantization, std::ldexp(max_abs, -24));
  EXPECT_TRUE(tolerancesRaised(m.requested_tolerances, m.tolerances));
  EXPECT_GE(m.tolerances.coplanar_offset * m.diagonal, 8 * m.precision.positionError() * (1 - 1e-12));
  EXPECT_NE(precisionWarning(m).find("diagonals from its file origin"), std::string::npos) << precisionWarning(m);

  // A unit cube at 1e15: doubles there are 0.125 apart, so nothing about it can be resolved.
  const fs::path c = dir.file("cube-far.obj");
  {
    std::ofstream o(c);
    o.precision(17);
    for (int k = 0; k < 8; ++k)
      o << "v " << 1e15 + (k & 1) << " " << 1e15 + ((k >> 1) & 1) << " " << 1e15 + ((k >> 2) & 1) << "\n";
    o << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  }
  try {
    loadDualModel(c.string());
    ADD_FAILURE() << "a unit cube at 1e15 was accepted";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(c.string(), 0), 0u) << msg;
    EXPECT_NE(msg.find("too coarse"), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

// Criteria 1 and 3a agree: a pair whose planes differ by 2.5e-5 rad (below the parallel
// tolerance, 1e-4) is suitable, and then no pose of it is refused because a pad misses its
// face's plane: the pads sit at each grasp point's own spacing.
TEST(Invariance, NearParallelPairsKeepTheirPadsOnTheFaces) {
  // A 40 × 30 × 20 box whose x = 40 face leans by 2.5e-5 rad about z (its y = 30 edge moved).
  const double lean = 2.5e-5, dx = 30 * std::tan(lean);
  TriangleMesh box;
  for (int k = 0; k < 8; ++k) {
    const double y = (k & 2) ? 30 : 0;
    const double x = (k & 1) ? 40 + (y > 0 ? dx : 0) : 0;
    box.positions.emplace_back(x, y, (k & 4) ? 20 : 0);
  }
  box.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                   {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  const DualModel m = buildDualModel(prepareMesh(box, "leaning box"));
  ASSERT_EQ(m.faces.size(), 6u);
  PlannerOptions po;
  po.rolls = 12;
  po.points_per_pair = 16;
  po.keep_rejected = true;
  GripperParams gripper = defaultGripper(m.diagonal);
  gripper.max_opening = m.diagonal;  // opens over the 40 of the leaning pair
  const PlanResult r = plan(m, gripper, po);
  int leaning = -1;
  for (size_t k = 0; k < r.pairs.size(); ++k) {
    const PairResult& p = r.pairs[k];
    if (std::abs(std::abs(m.faces[size_t(p.fi)].normal.dot(m.faces[size_t(p.fj)].normal)) - 1) > 1e-12) leaning = int(k);
  }
  ASSERT_GE(leaning, 0) << "the leaning pair was not suitable";
  const PairResult& p = r.pairs[size_t(leaning)];
  EXPECT_GT(p.verdict.angle, 0.5 * lean);
  EXPECT_GE(p.points.size(), 4u);
  EXPECT_GT(p.valid_poses, 0);
  for (const Rejection& x : r.rejected)
    if (x.pair == leaning) EXPECT_NE(x.verdict.reason, Reason::pad_off_face) << "point " << x.point << " roll " << x.roll_deg;
  // Off the origin's line the old placement missed face j by the lean times the distance: make
  // sure such points are among those tested.
  double farthest = 0;
  const Vec3 axis = -m.faces[size_t(p.fi)].normal;
  for (const Vec3& q : p.points) farthest = std::max(farthest, (q - q.dot(axis) * axis).norm());
  EXPECT_GT(farthest * lean, m.tolerances.coplanar_offset * m.diagonal);
}

// The resting face's dual point lies on the −v axis exactly, and is the table's (§5.5.2).
TEST(Invariance, RestingFaceDualPointIsOnTheVerticalAxis) {
  TempDir dir;
  int checked = 0;
  for (const fs::path& file : meshes()) {
    if (!fs::exists(file)) continue;
    const auto ref = reference(file, dir);
    if (!ref || ref->model.rest_face < 0) continue;
    const Face& rest = ref->model.faces[size_t(ref->model.rest_face)];
    EXPECT_EQ(rest.dual.x(), 0.0) << file;
    EXPECT_EQ(rest.dual.z(), 0.0) << file;
    EXPECT_LT(rest.dual.y(), 0.0) << file;
    EXPECT_EQ(ref->model.table_dual, rest.dual) << file;
    ++checked;
  }
  EXPECT_GE(checked, 7);
}
