// Oracle for the exact interference test (criterion 3b): on every closed corpus CAD part and
// polyhedron, for 10 000 random gripper poses each (three part boxes per pose),
// PoseChecker/InterferenceChecker
// must agree with FCL (mesh surface vs box, OBBRSS tree) plus an independent containment check
// (an object vertex inside the box; the box centre inside the object by ray parity over
// FCL-collected candidate triangles), with zero disagreements.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include <Eigen/Geometry>
#include <fcl/fcl.h>

#include "core/dual_model.h"
#include "core/validity.h"

using namespace dg;
namespace fs = std::filesystem;

namespace {

const fs::path kCorpus = DUALGRASP_CORPUS_DIR;

std::vector<std::string> closedCorpusFiles() {
  std::vector<std::string> out;
  std::ifstream in(kCorpus / "MANIFEST.tsv");
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, '\t')) c.push_back(cell);
    // CAD parts and polyhedra; the scanned/organic meshes (bunny, spot) are not CAD parts and
    // only slow the test down.
    const bool organic = c[0].find("bunny") != std::string::npos || c[0].find("spot") != std::string::npos;
    if (c.size() > 8 && c[8] == "True" && !organic) out.push_back(c[0]);
  }
  return out;
}

struct FclMesh {
  std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  explicit FclMesh(const TriangleMesh& m) {
    std::vector<fcl::Vector3d> pts(m.positions.begin(), m.positions.end());
    std::vector<fcl::Triangle> tris;
    for (const auto& t : m.triangles) tris.emplace_back(t[0], t[1], t[2]);
    bvh->beginModel();
    bvh->addSubModel(pts, tris);
    bvh->endModel();
  }
};

// Ray parity for "box inside object", independent of the checker's tree: FCL collects the
// candidate triangles (those meeting a thin box around the ray), then each candidate is
// intersected exactly. A ray that grazes an edge or vertex is re-cast in another direction.
bool rayInside(const FclMesh& mesh, const TriangleMesh& m, const Vec3& p, double length) {
  const Vec3 dirs[] = {Vec3(0.2718, 0.8281, 0.4905).normalized(), Vec3(-0.7071, 0.1234, 0.6962).normalized(),
                       Vec3(0.5, -0.6, -0.62).normalized()};
  bool result = false;
  for (const Vec3& d : dirs) {
    Mat3 B;
    B.col(0) = d;
    B.col(1) = d.unitOrthogonal();
    B.col(2) = d.cross(B.col(1));
    const double w = 1e-4 * length;
    auto shape = std::make_shared<fcl::Boxd>(length, w, w);
    fcl::Transform3d T = fcl::Transform3d::Identity();
    T.linear() = B;
    T.translation() = p + 0.5 * length * d;
    fcl::CollisionObjectd a(mesh.bvh, fcl::Transform3d::Identity()), b(shape, T);
    fcl::CollisionRequestd req(1000000, false);
    fcl::CollisionResultd res;
    fcl::collide(&a, &b, req, res);
    std::vector<int> cand;
    for (size_t k = 0; k < res.numContacts(); ++k) cand.push_back(res.getContact(k).b1);
    std::sort(cand.begin(), cand.end());
    cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
    int count = 0;
    bool degenerate = false;
    for (int id : cand) {
      const auto& t = m.triangles[id];
      const Vec3 &a0 = m.positions[t[0]], &b0 = m.positions[t[1]], &c0 = m.positions[t[2]];
      const Vec3 e1 = b0 - a0, e2 = c0 - a0, h = d.cross(e2);
      const double det = e1.dot(h);
      if (std::abs(det) < 1e-14 * e1.norm() * e2.norm()) continue;
      const Vec3 s = p - a0;
      const double u = s.dot(h) / det;
      const Vec3 q = s.cross(e1);
      const double v = d.dot(q) / det, tt = e2.dot(q) / det;
      if (tt <= 0 || u < -1e-9 || v < -1e-9 || u + v > 1 + 1e-9) continue;
      if (u < 1e-9 || v < 1e-9 || u + v > 1 - 1e-9) { degenerate = true; break; }
      ++count;
    }
    result = count % 2 == 1;
    if (!degenerate) return result;
  }
  return result;
}

bool fclSurface(const FclMesh& mesh, const GripperBox& box, const Mat3& R, const Vec3& c) {
  const Vec3 size = box.hi - box.lo;
  auto shape = std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z());
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = R;
  T.translation() = R * box.center() + c;
  fcl::CollisionObjectd a(mesh.bvh, fcl::Transform3d::Identity()), b(shape, T);
  fcl::CollisionRequestd req;
  fcl::CollisionResultd res;
  fcl::collide(&a, &b, req, res);
  return res.isCollision();
}

bool oracle(const DualModel& M, const FclMesh& mesh, const GripperBox& box, const Mat3& R,
            const Vec3& c, Vec3 lo, Vec3 hi) {
  if (fclSurface(mesh, box, R, c)) return true;
  // No surface contact: the surface is connected, so one vertex decides "object inside box".
  const Vec3 l = R.transpose() * (M.mesh.positions[0] - c);
  if ((l - box.lo).minCoeff() > 0 && (box.hi - l).minCoeff() > 0) return true;
  // ... and the box centre decides "box inside object".
  const Vec3 bc = R * box.center() + c;
  if ((bc - lo).minCoeff() < 0 || (hi - bc).minCoeff() < 0) return false;
  return rayInside(mesh, M.mesh, bc, 2 * (hi - lo).norm());
}

}  // namespace

TEST(InterferenceOracle, AgreesWithFclPlusContainmentOnTheCorpus) {
  if (!fs::exists(kCorpus / "MANIFEST.tsv")) GTEST_SKIP() << "corpus not found at " << kCorpus;
  const auto files = closedCorpusFiles();
  ASSERT_GE(files.size(), 10u);
  int models = 0;
  for (const std::string& file : files) {
    const auto t0 = std::chrono::steady_clock::now();
    DualModel M;
    try {
      M = loadDualModel((kCorpus / file).string());
    } catch (const std::exception& e) {
      ADD_FAILURE() << file << ": " << e.what();
      continue;
    }
    ++models;
    const double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const FclMesh mesh(M.mesh);
    Vec3 lo = M.mesh.positions[0], hi = lo;
    for (const auto& p : M.mesh.positions) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
    std::mt19937 rng(1234);
    std::uniform_real_distribution<double> U(0, 1);
    long disagreements = 0, hits = 0, boxes = 0, inside_cases = 0, pose_disagreements = 0;
    // Two grippers: one scaled to the object, one small enough to enter holes and pockets.
    for (const double scale : {1.0, 0.15}) {
      const GripperParams g = scaledGripper(defaultGripper(M.diagonal), scale);
      ValidityOptions opt;
      const PoseChecker checker(M, g, opt);
      for (int k = 0; k < 5000; ++k) {
        GraspPose pose;
        const Vec3 r(U(rng), U(rng), U(rng));
        pose.center = lo + (r * 1.2 - Vec3::Constant(0.1)).cwiseProduct(hi - lo);
        pose.axis = Vec3(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5).normalized();
        pose.roll = 2 * std::numbers::pi * U(rng);
        pose.width = g.min_opening + U(rng) * (g.max_opening - g.min_opening);
        const Mat3 R = gripperRotation(pose);
        const auto parts = checker.partBoxes(pose.width);
        bool any = false;
        for (int p = 0; p < 3; ++p) {
          InterferenceHit hit;
          const bool mine = checker.tree().intersects(parts[p], R, pose.center, &hit);
          const bool ref = oracle(M, mesh, parts[p], R, pose.center, lo, hi);
          if (mine != ref) {
            ++disagreements;
            if (disagreements < 5)
              ADD_FAILURE() << file << " pose " << k << " part " << p << ": mine " << mine
                            << " (" << hitKindName(hit.kind) << ") oracle " << ref;
          }
          inside_cases += mine && hit.kind == HitKind::box_inside_object;
          hits += ref;
          any = any || ref;
          ++boxes;
        }
        // The pose-level test (with its §5.5.1 fast paths) agrees with the per-part oracle.
        pose_disagreements += checker.interferes(pose) != any;
      }
    }
    EXPECT_EQ(disagreements, 0) << file;
    EXPECT_EQ(pose_disagreements, 0) << file;
    EXPECT_GT(hits, 0) << file;
    EXPECT_LT(hits, boxes) << file;
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%-44s %6ld boxes, %6ld hit, %5ld box inside object, %ld disagreements, %.2f s (load %.2f s)\n",
                file.c_str(), boxes, hits, inside_cases, disagreements, secs, load_s);
  }
  EXPECT_GE(models, 10);
}
