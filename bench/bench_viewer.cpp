// bench_viewer: steady-state frame times of `dualgrasp view` in its real window (not a timed
// test). Run it under X, e.g. `xvfb-run -a -s "-screen 0 1920x1080x24" build/bin/bench_viewer`.
//
// For each model the viewer runs a script with `bench-frames N MODE` (viewer/script.h):
//   orbit  the camera turns every frame: both views rendered again (ID pass included)
//   hover  a different face is hovered every frame: highlight recoloured in place, views redrawn
//   pick   the cursor sweeps the real view: a one-pixel ID pass, and a redraw when the hover changes
//   ui     only the panels change: the last views are presented under new panels
//   origin the dualization origin's handle is dragged round a 24-pixel circle, a step a frame:
//          the model re-dualized (§3.2, no rebuild), on a worker with its scenes for large models
// and prints one `bench ...` line per run (median and p95 of the frame's work time, up to the
// finished swap). Models: the bundled fig1-offcentre-notch.obj, the corpus' ADIS16480.STL
// (robotiq-2f-85, --unit m) and rocker-arm.obj, and a generated UV sphere of ~1 M triangles
// (binary STL in a temp dir). Then the planner runs on a generated ~200 k sphere (start-planner) while the ui,
// orbit and pick frames are timed: the UI must stay interactive.
//
// The origin runs (the Fig. 1 object and a generated ~100 k-face sphere) come first;
// `--origin` runs only them.
//
//   bench_viewer [--frames N] [--size WxH] [--keep] [--origin] [--binary PATH] [--only NAME]
//
// --binary runs another build's dualgrasp (A/B comparisons in one run: alternate the two);
// --only runs the models whose name contains NAME (fig1, ADIS, rocker, sphere 1M, 200k, 100k).
#include <numbers>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/mesh.h"

namespace fs = std::filesystem;
using dg::TriangleMesh;
using dg::writeBinaryStl;

namespace {

// A UV sphere of radius 50 (mm) with nu × nv cells, each quad split in two; a small ripple
// (`wobble`, relative) makes every triangle its own planar face (no coplanar merging), the worst
// case for both views; without it the quads are planar faces with parallel opposites.
void writeSphereStl(const std::string& path, int nu, int nv, double wobble = 0.002) {
  auto point = [&](int i, int j) {
    const double th = std::numbers::pi * j / nv, ph = 2 * std::numbers::pi * i / nu;
    const double r = 50.0 * (1 + wobble * std::sin(7 * ph) * std::sin(5 * th));
    return std::array<double, 3>{r * std::sin(th) * std::cos(ph), r * std::cos(th), r * std::sin(th) * std::sin(ph)};
  };
  std::vector<std::array<std::array<double, 3>, 3>> tris;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const auto a = point(i, j), b = point(i + 1, j), c = point(i + 1, j + 1), d = point(i, j + 1);
      // Outward (counter-clockwise seen from outside); the poles' degenerate halves are skipped.
      if (j > 0) tris.push_back({a, c, b});
      if (j < nv - 1) tris.push_back({a, d, c});
    }
  TriangleMesh mesh;
  for (const auto& t : tris) {
    const int first = int(mesh.positions.size());
    for (const auto& p : t) mesh.positions.emplace_back(p[0], p[1], p[2]);
    mesh.triangles.push_back({first, first + 1, first + 2});
  }
  writeBinaryStl(mesh, path, "bench_viewer UV sphere");
}

struct Row {
  std::string model, mode, note;
  std::map<std::string, std::string> kv;
};

// Runs the viewer on a script; returns the parsed `bench` lines (empty on failure, with the
// output printed).
std::string binary = DUALGRASP_BINARY;  // --binary
std::string only;                       // --only

std::vector<Row> runViewer(const std::string& model_name, const std::string& args, const std::string& script,
                           const fs::path& dir, const std::string& size, const std::string& note = "") {
  if (!only.empty() && (model_name + " " + note).find(only) == std::string::npos) return {};
  static int n = 0;
  const fs::path s = dir / ("script" + std::to_string(n++) + ".txt");
  std::ofstream(s) << script;
  const std::string cmd = "'" + binary + "' view --no-settings --size " + size + " " + args +
                          " --script '" + s.string() + "' 2>&1";
  std::vector<Row> rows;
  std::string all;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return rows;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) {
    all += buf;
    std::string line(buf);
    if (line.rfind("bench ", 0) != 0) continue;
    std::istringstream in(line.substr(6));
    Row r;
    r.model = model_name;
    r.note = note;
    in >> r.mode;
    std::string kv;
    while (in >> kv)
      if (const size_t eq = kv.find('='); eq != std::string::npos) r.kv[kv.substr(0, eq)] = kv.substr(eq + 1);
    rows.push_back(r);
    std::fprintf(stderr, "  %s: %s", model_name.c_str(), line.c_str());
  }
  const int status = pclose(p);
  if (status != 0) std::fprintf(stderr, "viewer exited with %d for %s:\n%s\n", status, model_name.c_str(), all.c_str());
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 60;
  std::string size = "1600x900";
  bool keep = false, origin_only = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--frames" && i + 1 < argc) frames = std::max(5, std::atoi(argv[++i]));
    else if (a == "--size" && i + 1 < argc) size = argv[++i];
    else if (a == "--keep") keep = true;
    else if (a == "--origin") origin_only = true;
    else if (a == "--binary" && i + 1 < argc) binary = argv[++i];
    else if (a == "--only" && i + 1 < argc) only = argv[++i];
    else {
      std::fprintf(stderr, "usage: bench_viewer [--frames N] [--size WxH] [--keep] [--origin] [--binary PATH] [--only NAME]\n");
      return 2;
    }
  }
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display) {
    std::fprintf(stderr, "bench_viewer: DISPLAY is not set; run it under `xvfb-run -a -s \"-screen 0 1920x1080x24\"`\n");
    return 2;
  }
  const fs::path dir = fs::temp_directory_path() / ("dg_bench_viewer_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string corpus = DUALGRASP_CORPUS_DIR;
  const std::string fig1 = std::string(DUALGRASP_SOURCE_DIR) + "/assets/fig1-offcentre-notch.obj";
  const std::string adis = corpus + "/trimesh/ADIS16480.STL";
  const std::string rocker = corpus + "/common-3d-test-models/rocker-arm.obj";
  const std::string f = std::to_string(frames);
  std::vector<Row> rows;
  auto add = [&](std::vector<Row> r) { rows.insert(rows.end(), r.begin(), r.end()); };

  // Dragging the dualization origin: the frame's work while the handle moves, how many
  // re-dualizations reached the screen and what each took (on the worker for the sphere). The
  // sphere's ripple makes each of its ~100 000 triangles its own face.
  const std::string origin_part = (dir / "sphere-100k.stl").string();
  writeSphereStl(origin_part, 320, 160);
  // The handle is pressed first and the worker left to get ready (a user's hover and press take
  // longer than that), then dragged: `drag-origin 0 0 hold` / `wait-origin`.
  const std::string press = "drag-origin 0 0 hold\nwait-origin\n";
  add(runViewer("fig1-offcentre-notch.obj", "",
                "open " + fig1 + "\nwait-frames 5\n" + press + "bench-frames " + f + " origin\nbench-frames " + f + " orbit\nquit\n",
                dir, size));
  add(runViewer("sphere 100k faces (generated)", "",
                "open " + origin_part + "\nwait-frames 5\n" + press + "bench-frames " + f + " origin\nbench-frames " + f +
                    " orbit\nquit\n",
                dir, size));
  std::printf("\n| model | faces | frames | median ms | p95 ms | max ms | view renders | origin updates shown | re-dualize ms each | of which dual scene, FPO counts |\n");
  std::printf("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Row& r : rows) {
    auto g = [&](const char* k) {
      auto it = r.kv.find(k);
      return it == r.kv.end() ? std::string("?") : it->second;
    };
    std::printf("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s, %s |\n", r.model.c_str(), g("faces").c_str(), r.mode.c_str(),
                g("median_ms").c_str(), g("p95_ms").c_str(), g("max_ms").c_str(), g("view_renders").c_str(),
                g("origin_updates").c_str(), g("origin_ms").c_str(), g("origin_scene_ms").c_str(), g("origin_counts_ms").c_str());
  }
  if (origin_only) {
    if (!keep) fs::remove_all(dir);
    return rows.empty() ? 1 : 0;
  }
  rows.clear();

  const std::string sphere = (dir / "sphere-1M.stl").string();
  std::fprintf(stderr, "writing %s ...\n", sphere.c_str());
  writeSphereStl(sphere, 1000, 500);

  const std::string modes = "bench-frames " + f + " orbit\nbench-frames " + f + " hover\nbench-frames " + f + " pick\nbench-frames " +
                            f + " ui\n";
  add(runViewer("fig1-offcentre-notch.obj", "", "open " + fig1 + "\nwait-frames 5\n" + modes +
                "msaa 4\nbench-frames " + f + " orbit\nquit\n", dir, size));
  for (const auto& [name, path, args] : std::vector<std::array<std::string, 3>>{
           {"ADIS16480.STL", adis, "--gripper robotiq-2f-85 --unit m"}, {"rocker-arm.obj", rocker, ""}}) {
    if (!fs::exists(path)) {
      std::fprintf(stderr, "skipped %s: %s is absent (the corpus is not checked out)\n", name.c_str(), path.c_str());
      continue;
    }
    add(runViewer(name, args, "open " + path + "\nwait-frames 5\n" + modes + "msaa 4\nbench-frames " + f + " orbit\nquit\n", dir, size));
  }
  add(runViewer("sphere 1M triangles (generated)", "", "open " + sphere + "\nwait-frames 5\n" + modes + "quit\n", dir, size));
  // The UI while the planner runs on a large model: panels every frame, then orbiting. A
  // generated sphere of ~200 000 triangles: ~50 000 antiparallel face pairs, each with its
  // overlap, grasp points and rolls, keep the planner busy for the whole measurement (corpus
  // parts plan in well under a second).
  const std::string busy = (dir / "sphere-200k.stl").string();
  writeSphereStl(busy, 450, 225, 0);  // no wobble: opposite faces are parallel
  add(runViewer("sphere 200k triangles (generated)", "",
                "open " + busy + "\nwait-frames 5\nstart-planner\nbench-frames " + f + " ui\nbench-frames " + f +
                    " orbit\nbench-frames " + f + " pick\ncancel-planner\nquit\n",
                dir, size, "while planning"));

  std::printf("\n| model | triangles | faces | frames | MSAA | planner | median ms | p95 ms | view renders | picks (ms each) |\n");
  std::printf("|---|---:|---:|---|---:|---|---:|---:|---:|---:|\n");
  for (const Row& r : rows) {
    auto g = [&](const char* k) {
      auto it = r.kv.find(k);
      return it == r.kv.end() ? std::string("?") : it->second;
    };
    const std::string picks = g("picks") == "0" ? "0" : g("picks") + " (" + g("pick_ms") + ")";
    const std::string model = r.note.empty() ? r.model : r.model + ", " + r.note;
    std::printf("| %s | %s | %s | %s | %sx | %s | %s | %s | %s | %s |\n", model.c_str(), g("triangles").c_str(), g("faces").c_str(),
                r.mode.c_str(), g("samples").c_str(), g("planner").c_str(), g("median_ms").c_str(), g("p95_ms").c_str(),
                g("view_renders").c_str(), picks.c_str());
  }
  if (!keep) fs::remove_all(dir);
  return rows.empty() ? 1 : 0;
}
