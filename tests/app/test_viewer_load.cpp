// Opening a file in the viewer does not block the window: the import and the model build run in
// the background while frames keep coming and the previous model stays drawn; the new model is
// swapped in when done; cancel and a newer open discard a pending load; a bad file keeps the
// previous model; a plan never outlives the model it was made for; quitting mid-load exits.
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "core/mesh.h"
#include "viewer_window.h"

namespace dg::test {
namespace {

const std::string kModel = kAssets + "fig1-offcentre-notch.obj";  // 10 faces
const std::string kCube = kAssets + "cube.obj";                   // 6 faces

// A UV sphere of radius 50 with nu × nv cells as binary STL; a small ripple keeps most
// triangles their own face, so building the model takes a while (seconds for ~10⁵ triangles).
void writeSphereStl(const std::string& path, int nu, int nv) {
  auto point = [&](int i, int j) {
    const double th = std::numbers::pi * j / nv, ph = 2 * std::numbers::pi * i / nu;
    const double r = 50.0 * (1 + 0.002 * std::sin(7 * ph) * std::sin(5 * th));
    return std::array<float, 3>{float(r * std::sin(th) * std::cos(ph)), float(r * std::cos(th)), float(r * std::sin(th) * std::sin(ph))};
  };
  std::vector<std::array<std::array<float, 3>, 3>> tris;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const auto a = point(i, j), b = point(i + 1, j), c = point(i + 1, j + 1), d = point(i, j + 1);
      if (j > 0) tris.push_back({a, c, b});
      if (j < nv - 1) tris.push_back({a, d, c});
    }
  TriangleMesh mesh;
  for (const auto& t : tris) {
    const int first = int(mesh.positions.size());
    for (const auto& p : t) mesh.positions.emplace_back(p[0], p[1], p[2]);
    mesh.triangles.push_back({first, first + 1, first + 2});
  }
  ASSERT_NO_THROW(writeBinaryStl(mesh, path, "test_viewer_load UV sphere"));
}

// The `load NAME status= seconds= frames= faces=` lines of wait-load, in order.
std::vector<std::map<std::string, std::string>> loadLines(const std::string& out) {
  std::vector<std::map<std::string, std::string>> lines;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("load ", 0) != 0) continue;
    std::istringstream w(line.substr(5));
    std::map<std::string, std::string> kv;
    w >> kv["name"];
    std::string x;
    while (w >> x)
      if (const size_t eq = x.find('='); eq != std::string::npos) kv[x.substr(0, eq)] = x.substr(eq + 1);
    lines.push_back(kv);
  }
  return lines;
}

long facePixels(const Ids& ids, bool below_ten) {
  long n = 0;
  for (std::uint32_t id : ids.ids)
    if (render::idKind(id) == IdKind::Face && (render::idIndex(id) < 10) == below_ten) ++n;
  return n;
}

TEST_F(ViewerWindow, OpenLoadsInTheBackgroundWhileFramesKeepComing) {
  const std::string big = p("sphere.stl");
  writeSphereStl(big, 400, 200);  // 159 600 triangles
  const RunResult r = view("open " + kModel + "\nexpect-faces 10\nopen-async " + big + "\nexpect-loading\nexpect-faces 10\n"
                           "screenshot-ids " + p("during") + "\nexpect-loading\nwait-load\nexpect-no-error\n"
                           "screenshot-ids " + p("after") + "\nquit\n");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto lines = loadLines(r.out);
  ASSERT_EQ(lines.size(), 1u) << r.out;
  const auto& l = lines[0];
  EXPECT_EQ(l.at("name"), "sphere.stl");
  EXPECT_EQ(l.at("status"), "ok");
  // Frames were drawn while it loaded (the screenshot alone needs three); no timing threshold.
  EXPECT_GE(std::stol(l.at("frames")), 5) << r.out;
  EXPECT_GT(std::stod(l.at("seconds")), 0);
  EXPECT_GT(std::stol(l.at("faces")), 10000);
  // During the load the previous model (faces 0..9) is drawn; after it, the sphere's faces.
  const Ids during = readIds(p("during")), after = readIds(p("after"));
  ASSERT_EQ(during.w, kW);
  ASSERT_EQ(after.w, kW);
  EXPECT_GT(facePixels(during, true), 1000);
  EXPECT_EQ(facePixels(during, false), 0);
  EXPECT_GT(facePixels(after, false), 1000);
  EXPECT_NE(readFile(dir.path / "settings.ini").find("recent=" + fs::weakly_canonical(big).string()), std::string::npos);
}

TEST_F(ViewerWindow, CancelSupersedeBadFilePlannerAndQuitWhileLoading) {
  const std::string big = p("sphere.stl");
  writeSphereStl(big, 400, 200);
  const std::string bad = dir.file("broken.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n");
  const RunResult r = view("open " + kModel + "\n"
                           // Cancel: the result is discarded, the previous model stays.
                           "open-async " + big + "\ncancel-load\n! wait-load\nexpect-faces 10\n! cancel-load\n"
                           // A newer open supersedes the pending one, which never replaces it.
                           "open-async " + big + "\nopen-async " + kCube + "\nwait-load\nexpect-faces 6\n"
                           "wait-frames 30\nexpect-faces 6\n"
                           // A bad file: its error shows, the model stays.
                           "open-async " + bad + "\n! wait-load\nexpect-error broken.obj\nexpect-faces 6\n"
                           "! open " + bad + "\nexpect-faces 6\n"
                           // A plan is dropped with the model it was made for, running or done.
                           "run-planner\npair 0\nstart-planner\nopen " + kModel + "\nexpect-faces 10\n! pair 0\n"
                           "wait-planner\n! pair 0\nexpect-no-error\n"
                           // Quitting while a load is in flight exits cleanly.
                           "open-async " + big + "\nexpect-loading\nquit\n");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto lines = loadLines(r.out);
  ASSERT_EQ(lines.size(), 3u) << r.out;
  EXPECT_EQ(lines[0].at("status"), "error");  // cancelled
  EXPECT_EQ(lines[0].at("faces"), "10");
  EXPECT_EQ(lines[1].at("name"), "cube.obj");
  EXPECT_EQ(lines[1].at("status"), "ok");
  EXPECT_EQ(lines[2].at("name"), "broken.obj");
  EXPECT_EQ(lines[2].at("status"), "error");
  EXPECT_NE(r.err.find("cancelled"), std::string::npos) << r.err;
  // The superseded sphere never became the model, so it is not in the recent files.
  EXPECT_EQ(readFile(dir.path / "settings.ini").find("sphere.stl"), std::string::npos);
}

}  // namespace
}  // namespace dg::test
