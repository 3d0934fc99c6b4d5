// The object model on the real meshes of the corpus: every closed mesh builds, the
// Euler–Poincaré count holds for the merged faces, hull planes match qhull run independently
// (the qhull program on the raw vertices), and Hart's canonical polyhedra dualize onto their
// Catalan duals.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/dual_model.h"
#include "core/error.h"

using namespace dg;
namespace fs = std::filesystem;

namespace {

const fs::path kCorpus = DUALGRASP_CORPUS_DIR;

struct Entry {
  std::string file;
  bool closed;
  int components;
  std::string genus;
};

std::vector<Entry> manifest() {
  std::vector<Entry> out;
  std::ifstream in(kCorpus / "MANIFEST.tsv");
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, '\t')) c.push_back(cell);
    if (c.size() < 11) continue;
    out.push_back({c[0], c[8] == "True", std::stoi(c[9]), c[10]});
  }
  return out;
}

#define REQUIRE_CORPUS()                                                                     \
  if (!fs::exists(kCorpus / "MANIFEST.tsv")) GTEST_SKIP() << "corpus not found at " << kCorpus

// Runs the qhull program with `flags` on the points and returns its whitespace-separated output.
std::vector<double> runQhull(const std::vector<Vec3>& pts, const std::string& flags) {
  fs::path in = fs::temp_directory_path() / ("dg_qhull_in_" + std::to_string(::getpid()));
  {
    std::ofstream o(in);
    o.precision(17);
    o << "3\n" << pts.size() << "\n";
    for (const Vec3& p : pts) o << p.x() << " " << p.y() << " " << p.z() << "\n";
  }
  std::string cmd = "qhull " + flags + " < " + in.string() + " 2>/dev/null";
  FILE* f = popen(cmd.c_str(), "r");
  std::vector<double> out;
  double x;
  if (f) {
    while (fscanf(f, "%lf", &x) == 1) out.push_back(x);
    pclose(f);
  }
  fs::remove(in);
  return out;
}

}  // namespace

TEST(Corpus, EveryClosedMeshBuildsAndEulerPoincareHolds) {
  REQUIRE_CORPUS();
  int built = 0;
  for (const Entry& e : manifest()) {
    if (!e.closed) continue;
    SCOPED_TRACE(e.file);
    DualModel m = loadDualModel((kCorpus / e.file).string());
    ++built;
    int holes = 0;
    for (const Face& f : m.faces) holes += int(f.loops.size()) - 1;
    const long V = long(m.vertices.size()), E = long(m.edges.size()), F = long(m.faces.size());
    // Genus of the chosen body from its triangles (χ = V − E + T = 2 − 2G), cross-checked with
    // the manifest where the file holds one body.
    const long tv = long(m.mesh.positions.size()), tt = long(m.mesh.triangles.size());
    const long chi = tv - 3 * tt / 2 + tt;
    if (e.components == 1 && e.genus != "None") {
      EXPECT_EQ(chi, 2 - 2 * std::stol(e.genus));
    }
    EXPECT_EQ(V - E + F - holes, chi) << "V " << V << " E " << E << " F " << F << " R " << holes;
    for (const Face& f : m.faces) {
      ASSERT_TRUE(f.dual.allFinite());
      EXPECT_GE(std::abs(f.offset), m.tolerances.plane_clearance * m.diagonal * (1 - 1e-9));
    }
    for (const Vertex& v : m.vertices) EXPECT_GE(v.faces.size(), 2u);
    EXPECT_GE(m.rest_hull_facet, 0);
    EXPECT_LT(m.table_dual.y(), 0);
    EXPECT_NEAR(m.table_dual.x(), 0, 1e-9 * std::abs(m.table_dual.y()));
  }
  EXPECT_GE(built, 20);
}

// The qhull program, run on the raw vertices apart from the library, gives the extreme points
// (Fx) and the facet planes (n). Curved parts have many nearly coplanar hull facets that two
// merging policies split differently, so the comparison is by what a hull plane means: a face
// is on the hull exactly when no extreme point lies beyond its plane, and every qhull plane
// supports the hull we built.
TEST(Corpus, HullPlanesMatchQhullProgram) {
  REQUIRE_CORPUS();
  if (std::system("command -v qhull > /dev/null 2>&1") != 0) GTEST_SKIP() << "qhull program (qhull-bin) not installed";
  for (const Entry& e : manifest()) {
    if (!e.closed || e.components != 1) continue;
    SCOPED_TRACE(e.file);
    DualModel m = loadDualModel((kCorpus / e.file).string());
    std::vector<Vec3> file_pts;
    for (const Vec3& p : m.mesh.positions) file_pts.push_back(m.frame.toFile(p));
    // The file's precision may have raised the offset tolerance (core/precision.h): a face whose
    // plane the extreme points pass by less than the requested 1e-6 of the diagonal is on the
    // hull, one they pass by more than the tolerance in force is not, and between the two the
    // file's rounding decides.
    const double tol = 1e-6 * m.diagonal, tol_in_force = m.tolerances.coplanar_offset * m.diagonal;
    std::vector<double> fx = runQhull(file_pts, "Fx");
    ASSERT_FALSE(fx.empty());
    std::set<int> extreme;
    for (size_t k = 1; k < fx.size(); ++k) extreme.insert(int(fx[k]));
    std::set<int> ours;
    for (const HullFacet& h : m.hull) ours.insert(h.points.begin(), h.points.end());
    for (int p : extreme) EXPECT_TRUE(ours.count(p)) << "extreme point " << p << " missing from the hull";
    for (const Face& f : m.faces) {
      Vec3 n = m.frame.directionToFile(f.normal);
      double off = f.offset + n.dot(m.frame.origin_in_file);
      double beyond = -1e300;
      for (int p : extreme) beyond = std::max(beyond, n.dot(file_pts[p]) - off);
      if (beyond <= tol || beyond > tol_in_force)
        EXPECT_EQ(f.on_hull, beyond <= tol) << f.name << " area " << f.area << " beyond " << beyond / m.diagonal;
    }
    std::vector<double> pl = runQhull(file_pts, "n");
    ASSERT_GE(pl.size(), 2u);
    for (size_t k = 2; k + 3 < pl.size() + 0; k += 4) {
      Vec3 qn(pl[k], pl[k + 1], pl[k + 2]);
      double qo = pl[k + 3];
      double beyond = -1e300;
      for (int p : ours) beyond = std::max(beyond, qn.dot(file_pts[p]) + qo);
      EXPECT_LE(beyond, tol);
    }
  }
}

// Hart's canonical coordinates (midradius 1, centred): the polar about the unit sphere is the
// dual polyhedron, so the dual points n/d taken back to the file frame are its vertices.
TEST(Corpus, HartDualsAreTheCatalanSolids) {
  REQUIRE_CORPUS();
  const std::vector<std::pair<std::string, std::string>> pairs = {
      {"truncated_octahedron.off", "tetrakishexahedron.off"},
      {"snub_cuboctahedron.off", "pentagonal_icositetrahedron.off"}};
  for (auto& [solid, dual] : pairs) {
    SCOPED_TRACE(solid);
    DualModel m = loadDualModel((kCorpus / "hart-polyhedra" / solid).string());
    LoadedMesh d = loadMesh((kCorpus / "hart-polyhedra" / dual).string());
    ASSERT_EQ(m.faces.size(), d.mesh.positions.size());
    // Dual points relative to the file origin: P' = n / (n·x), x on the face in the file frame.
    for (const Face& f : m.faces) {
      Vec3 n = m.frame.directionToFile(f.normal);
      double off = f.offset + n.dot(m.frame.origin_in_file);
      Vec3 p = n / off;
      double best = 1e9;
      for (const Vec3& q : d.mesh.positions) best = std::min(best, (p - q).norm());
      EXPECT_LT(best, 1e-5) << f.name;
    }
  }
}
