// Exact gripper/object interference (criterion 3b, PoseChecker::interferes: palm and both
// fingers, containment included) against FCL collision queries (the three part boxes vs the
// object's mesh in an OBBRSS tree, surface contact only), on the same random poses, single
// thread, the two alternating in batches of poses. Corpus meshes of 1k–20k triangles and a
// generated closed terrain block of about one million triangles.
// Usage: bench_interference [poses per model, default 20000] [--corpus-only] [NAME...]
// (NAME: only the corpus files whose path contains it).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <unordered_map>

#include <fcl/fcl.h>

#include "core/dual_model.h"
#include "core/validity.h"

using namespace dg;
using Clock = std::chrono::steady_clock;

namespace {

// Closed block: a wavy top surface over an n × n grid, a flat bottom, side walls.
TriangleMesh terrain(int n) {
  TriangleMesh m;
  const double L = 100.0;
  auto id = [n](int i, int j, int layer) { return layer * (n + 1) * (n + 1) + i * (n + 1) + j; };
  for (int layer = 0; layer < 2; ++layer)
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) {
        const double x = L * i / n, z = L * j / n;
        const double y = layer == 0 ? 0.0 : 20.0 + 4.0 * std::sin(x / 7.0) * std::cos(z / 5.0) + 2.0 * std::sin((x + z) / 3.0);
        m.positions.emplace_back(x, y, z);
      }
  std::unordered_map<long long, std::array<int, 2>> boundary;  // undirected key → directed
  auto note = [&](int u, int v) {
    const long long key = static_cast<long long>(std::min(u, v)) * (1ll << 32) + std::max(u, v);
    auto it = boundary.find(key);
    if (it == boundary.end()) boundary.emplace(key, std::array<int, 2>{u, v});
    else boundary.erase(it);
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int a = id(i, j, 1), b = id(i + 1, j, 1), c = id(i + 1, j + 1, 1), d = id(i, j + 1, 1);
      m.triangles.push_back({a, d, c});  // +y up
      m.triangles.push_back({a, c, b});
      note(a, d); note(d, c); note(c, a); note(a, c); note(c, b); note(b, a);
      const int A = id(i, j, 0), B = id(i + 1, j, 0), C = id(i + 1, j + 1, 0), D = id(i, j + 1, 0);
      m.triangles.push_back({A, C, D});
      m.triangles.push_back({A, B, C});
    }
  const int layer = (n + 1) * (n + 1);
  for (const auto& [key, e] : boundary) {
    const int u = e[0], v = e[1];  // as the top triangles traverse it
    m.triangles.push_back({v, u, u - layer});
    m.triangles.push_back({v, u - layer, v - layer});
  }
  return m;
}

struct Row {
  std::string name;
  int triangles;
  double build_mine, build_fcl, mine_rate, fcl_rate;
  long mine_hits, fcl_hits, inside_only;
  double best_ratio;
};

// Poses per batch of the alternation, and how often each batch runs per check: a batch takes a
// few milliseconds, long enough to hold a mix of poses and far above the clock's resolution,
// short enough that one of its rounds usually runs unpreempted.
constexpr int kBatch = 100;
constexpr int kRounds = 3;

Row run(const std::string& name, const DualModel& M, int poses) {
  Row r{name, static_cast<int>(M.mesh.triangles.size()), 0, 0, 0, 0, 0, 0, 0, 0};
  const GripperParams g = scaledGripper(defaultGripper(M.diagonal), 0.3);
  auto t0 = Clock::now();
  const PoseChecker checker(M, g);
  r.build_mine = std::chrono::duration<double>(Clock::now() - t0).count();
  t0 = Clock::now();
  auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  {
    std::vector<fcl::Vector3d> pts(M.mesh.positions.begin(), M.mesh.positions.end());
    std::vector<fcl::Triangle> tris;
    for (const auto& t : M.mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
    bvh->beginModel();
    bvh->addSubModel(pts, tris);
    bvh->endModel();
  }
  fcl::CollisionObjectd mesh_obj(bvh, fcl::Transform3d::Identity());
  r.build_fcl = std::chrono::duration<double>(Clock::now() - t0).count();

  Vec3 lo = M.mesh.positions[0], hi = lo;
  for (const auto& p : M.mesh.positions) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<GraspPose> ps(poses);
  for (auto& p : ps) {
    const Vec3 q(U(rng), U(rng), U(rng));
    p.center = lo + (q * 1.2 - Vec3::Constant(0.1)).cwiseProduct(hi - lo);
    p.axis = Vec3(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5).normalized();
    p.roll = 2 * std::numbers::pi * U(rng);
    p.width = g.min_opening + U(rng) * (g.max_opening - g.min_opening);
  }
  // FCL: three box shapes and objects built once; per pose only sides and transforms change
  // (the fastest use of FCL for this query).
  std::array<std::shared_ptr<fcl::Boxd>, 3> shapes;
  std::array<std::unique_ptr<fcl::CollisionObjectd>, 3> objs;
  for (int p = 0; p < 3; ++p) {
    shapes[p] = std::make_shared<fcl::Boxd>(1, 1, 1);
    objs[p] = std::make_unique<fcl::CollisionObjectd>(shapes[p], fcl::Transform3d::Identity());
  }
  const fcl::CollisionRequestd req;
  auto fclInterferes = [&](const GraspPose& pose) {
    const Mat3 R = gripperRotation(pose);
    const auto parts = checker.partBoxes(pose.width);
    for (int p = 0; p < 3; ++p) {
      shapes[p]->side = parts[p].hi - parts[p].lo;
      shapes[p]->computeLocalAABB();
      fcl::Transform3d T = fcl::Transform3d::Identity();
      T.linear() = R;
      T.translation() = R * parts[p].center() + pose.center;
      objs[p]->setTransform(T);
      objs[p]->computeAABB();
      fcl::CollisionResultd res;
      fcl::collide(&mesh_obj, objs[p].get(), req, res);
      if (res.isCollision()) return true;
    }
    return false;
  };

  // The two checks alternate on small batches of the same poses (which goes first flips every
  // round), so both see the same machine state; each batch runs kRounds times per check and
  // keeps its fastest time (a batch preempted on a loaded machine is then measured again). The
  // ratio is the sum over batches of FCL's fastest times over the sum of the exact check's.
  std::vector<char> mine(poses), fcl_hit(poses);
  double t_mine = 0, t_fcl = 0, best_mine = 0, best_fcl = 0;
  for (int b0 = 0, round = 0; b0 < poses; b0 += kBatch) {
    const int b1 = std::min(poses, b0 + kBatch);
    double best[2] = {INFINITY, INFINITY};
    for (int rep = 0; rep < kRounds; ++rep, ++round)
      for (int pass = 0; pass < 2; ++pass) {
        const bool exact = (pass == 0) == (round % 2 == 0);
        const auto s0 = Clock::now();
        if (exact)
          for (int k = b0; k < b1; ++k) mine[k] = checker.interferes(ps[k]);
        else
          for (int k = b0; k < b1; ++k) fcl_hit[k] = fclInterferes(ps[k]);
        const double dt = std::chrono::duration<double>(Clock::now() - s0).count();
        (exact ? t_mine : t_fcl) += dt;
        best[exact ? 0 : 1] = std::min(best[exact ? 0 : 1], dt);
      }
    best_mine += best[0];
    best_fcl += best[1];
  }
  t_mine /= kRounds;
  t_fcl /= kRounds;
  r.best_ratio = best_mine > 0 ? best_fcl / best_mine : 0;
  for (int k = 0; k < poses; ++k) {
    r.mine_hits += mine[k];
    r.fcl_hits += fcl_hit[k];
    r.inside_only += mine[k] && !fcl_hit[k];
  }
  r.mine_rate = poses / t_mine;
  r.fcl_rate = poses / t_fcl;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const int poses = argc > 1 ? std::max(100, std::atoi(argv[1])) : 20000;
  // Further arguments: --corpus-only leaves out the generated block; any other picks the corpus
  // files whose name contains it.
  bool terrain_block = true;
  std::vector<std::string> picks;
  for (int i = 2; i < argc; ++i) {
    if (std::string(argv[i]) == "--corpus-only") terrain_block = false;
    else picks.emplace_back(argv[i]);
  }
  const std::filesystem::path corpus = DUALGRASP_CORPUS_DIR;
  const char* files[] = {"trimesh/idler_riser.STL", "trimesh/octagonal_pocket.stl",
                         "trimesh/featuretype.STL", "trimesh/ADIS16480.STL", "trimesh/box.STL",
                         "libigl-tutorial-data/fandisk.off", "common-3d-test-models/rocker-arm.obj"};
  std::vector<Row> rows;
  for (const char* f : files) {
    if (!picks.empty() && std::none_of(picks.begin(), picks.end(), [&](const std::string& p) {
          return std::string(f).find(p) != std::string::npos;
        }))
      continue;
    if (!std::filesystem::exists(corpus / f)) {
      std::printf("skipping %s: corpus not found at %s\n", f, corpus.c_str());
      continue;
    }
    rows.push_back(run(f, loadDualModel((corpus / f).string()), poses));
  }
  if (terrain_block) {
    // The generated block: a hand-filled model (mesh only; the interference test needs no
    // faces), centred on its centroid like a built model.
    DualModel M;
    M.source = "terrain";
    M.mesh = terrain(500);
    Vec3 c = Vec3::Zero();
    for (const auto& p : M.mesh.positions) c += p;
    c /= M.mesh.positions.size();
    for (auto& p : M.mesh.positions) p -= c;
    M.diagonal = boundingDiagonal(M.mesh.positions);
    rows.push_back(run("generated terrain block", M, poses));
  }
  std::printf("%d random poses per model (3 boxes each), one thread\n", poses);
  std::printf("%-40s %9s %9s %9s %12s %12s %7s %7s %7s %7s %6s\n", "model", "triangles", "build_s",
              "fcl_bld_s", "exact pose/s", "fcl pose/s", "ratio", "best", "hits", "fcl", "inside");
  for (const Row& r : rows)
    std::printf("%-40s %9d %9.3f %9.3f %12.0f %12.0f %7.2f %7.2f %7ld %7ld %6ld\n", r.name.c_str(),
                r.triangles, r.build_mine, r.build_fcl, r.mine_rate, r.fcl_rate,
                r.mine_rate / r.fcl_rate, r.best_ratio, r.mine_hits, r.fcl_hits, r.inside_only);
  std::printf("ratio: exact poses/s over FCL's, all rounds; best: FCL's time over the exact check's, each "
              "summed over batches of %d poses of the fastest of %d alternating rounds\n", kBatch, kRounds);
  std::printf("hits: poses with interference (exact); fcl: FCL surface contact; inside: exact hits "
              "FCL misses (a part inside the object or the object inside a part)\n");
  return 0;
}
