// Rendering benchmarks (not timed tests).
//  * BM_Frame/T/S: steady-state frame time (both views, 1600×800, S× MSAA, ID pass, readback) of
//    a generated sphere of about T triangles; scenes and GPU buffers built once, one warm-up frame.
//  * BM_Process/T: whole-process wall time of `dualgrasp snapshot` at 1600×800 for the same
//    meshes written as OBJ, T = 0 being the floor: the same binary rendering an empty scene to
//    the same PNG size (target: ≤ 1.5× the floor at 100 000 triangles).
//  * BM_ProcessStl/T: the same spheres written as binary STL.
//  * BM_ProcessCorpus: the same for corpus meshes (skipped when the corpus is absent).
#include <benchmark/benchmark.h>
#include <numbers>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include "core/dual_model.h"
#include "core/mesh.h"
#include "render/context.h"
#include "render/snapshot.h"

namespace fs = std::filesystem;
using namespace dg;

namespace {

// A latitude-longitude sphere of radius 50 with about `triangles` triangles (closed, outward).
TriangleMesh sphere(int triangles) {
  const int rings = std::max(4, int(std::sqrt(triangles / 4.0)));
  const int segs = std::max(6, triangles / (2 * rings));
  TriangleMesh m;
  m.positions.push_back(Vec3(0, 50, 0));
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segs; ++s) {
      double th = std::numbers::pi * r / rings, ph = 2 * std::numbers::pi * s / segs;
      m.positions.push_back(50 * Vec3(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)));
    }
  m.positions.push_back(Vec3(0, -50, 0));
  const int south = int(m.positions.size()) - 1;
  auto at = [&](int r, int s) { return 1 + (r - 1) * segs + (s % segs); };
  for (int s = 0; s < segs; ++s) m.triangles.push_back({0, at(1, s + 1), at(1, s)});
  for (int r = 1; r + 1 < rings; ++r)
    for (int s = 0; s < segs; ++s) {
      m.triangles.push_back({at(r, s), at(r, s + 1), at(r + 1, s + 1)});
      m.triangles.push_back({at(r, s), at(r + 1, s + 1), at(r + 1, s)});
    }
  for (int s = 0; s < segs; ++s) m.triangles.push_back({south, at(rings - 1, s), at(rings - 1, s + 1)});
  return m;
}

const DualModel& sphereModel(int triangles) {
  static std::map<int, std::unique_ptr<DualModel>> cache;
  auto& m = cache[triangles];
  if (!m) m = std::make_unique<DualModel>(buildDualModel(prepareMesh(sphere(triangles), "sphere")));
  return *m;
}

// The sphere as OBJ text (6 significant digits) or binary STL (float32, as CAD tools export).
std::string sphereFile(int triangles, bool stl = false) {
  fs::path p = fs::temp_directory_path() /
               ("dg_bench_sphere_" + std::to_string(triangles) + (stl ? ".stl" : ".obj"));
  if (!fs::exists(p)) {
    const TriangleMesh m = sphere(triangles);
    if (stl) {
      writeBinaryStl(m, p.string(), "dualgrasp bench sphere");
    } else {
      const fs::path part = p.string() + ".part";
      {
        std::ofstream out(part);
        for (const Vec3& v : m.positions) out << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
        for (const auto& t : m.triangles) out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
      }
      fs::rename(part, p);
    }
  }
  return p.string();
}

struct Gl {
  std::unique_ptr<render::Context> context = render::createContext();
  render::Renderer renderer;
};
Gl& gl() {
  static Gl g;
  return g;
}

void BM_Frame(benchmark::State& state) {
  const DualModel& m = sphereModel(int(state.range(0)));
  render::SnapshotOptions o;
  Gl& g = gl();
  render::Scene real = render::buildRealScene(m, {}, o.real), dual = render::buildDualScene(m, {}, o.dual);
  render::GpuScene rg(real), dg_(dual);
  std::vector<render::ViewDraw> views = {
      {&real, &rg, render::fitCamera(o.rotation, real.radius, 1.0), {0, 0, 800, 800}},
      {&dual, &dg_, render::fitCamera(o.rotation, dual.radius, 1.0), {800, 0, 800, 800}}};
  render::FrameOptions fo;
  fo.width = 1600, fo.height = 800, fo.samples = int(state.range(1));
  // Steady state: the first frame JIT-compiles llvmpipe's shader variants.
  g.renderer.render(views, fo);
  for (auto _ : state) benchmark::DoNotOptimize(g.renderer.render(views, fo).color.rgba.data());
  state.counters["triangles"] = double(m.mesh.triangles.size());
  state.counters["faces"] = double(m.faces.size());
}
BENCHMARK(BM_Frame)
    ->ArgNames({"triangles", "samples"})
    ->ArgsProduct({{1000, 10000, 100000, 1000000}, {4, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

double runProcess(const std::string& args) {
  const std::string out = (fs::temp_directory_path() / ("dg_bench_" + std::to_string(::getpid()) + ".png")).string();
  const std::string cmd = "'" DUALGRASP_BINARY "' snapshot " + args + " -o '" + out + "' --size 1600x800 > /dev/null";
  auto t0 = std::chrono::steady_clock::now();
  int rc = std::system(cmd.c_str());
  double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fs::remove(out);
  return rc == 0 ? s : -1;
}

void BM_Process(benchmark::State& state) {
  const int t = int(state.range(0));
  const std::string args = t == 0 ? "--empty-scene" : "'" + sphereFile(t) + "'";
  for (auto _ : state) {
    double s = runProcess(args);
    if (s < 0) {
      state.SkipWithError("dualgrasp snapshot failed");
      break;
    }
    state.SetIterationTime(s);
  }
}
BENCHMARK(BM_Process)->Arg(0)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(3);

// The same spheres as binary STL: the import then costs a third (no text to parse).
void BM_ProcessStl(benchmark::State& state) {
  const std::string args = "'" + sphereFile(int(state.range(0)), true) + "'";
  for (auto _ : state) {
    double s = runProcess(args);
    if (s < 0) {
      state.SkipWithError("dualgrasp snapshot failed");
      break;
    }
    state.SetIterationTime(s);
  }
}
BENCHMARK(BM_ProcessStl)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(3);

void BM_ProcessCorpus(benchmark::State& state, const char* rel) {
  const std::string path = std::string(DUALGRASP_CORPUS_DIR) + "/" + rel;
  if (!fs::exists(path)) {
    state.SkipWithError("corpus file absent");
    return;
  }
  for (auto _ : state) {
    double s = runProcess("'" + path + "'");
    if (s < 0) {
      state.SkipWithError("dualgrasp snapshot failed");
      break;
    }
    state.SetIterationTime(s);
  }
}
BENCHMARK_CAPTURE(BM_ProcessCorpus, dodecahedron, "geomview/dodec.off")->UseManualTime()->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ProcessCorpus, fandisk, "libigl-tutorial-data/fandisk.off")->UseManualTime()->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ProcessCorpus, rocker_arm, "common-3d-test-models/rocker-arm.obj")->UseManualTime()->Iterations(3)->Unit(benchmark::kMillisecond);

// `bench_render --profile T [frames [samples]]`: per-pass wall times (glFinish after each pass) of the
// BM_Frame scene at about T triangles, the last of `frames` frames, summed over both views.
int profile(int triangles, int frames, int samples) {
  auto t0 = std::chrono::steady_clock::now();
  const DualModel& m = sphereModel(triangles);
  auto t1 = std::chrono::steady_clock::now();
  render::SnapshotOptions o;
  Gl& g = gl();
  render::Scene real = render::buildRealScene(m, {}, o.real), dual = render::buildDualScene(m, {}, o.dual);
  auto t2 = std::chrono::steady_clock::now();
  render::GpuScene rg(real), dg_(dual);
  std::vector<render::ViewDraw> views = {
      {&real, &rg, render::fitCamera(o.rotation, real.radius, 1.0), {0, 0, 800, 800}},
      {&dual, &dg_, render::fitCamera(o.rotation, dual.radius, 1.0), {800, 0, 800, 800}}};
  render::FrameOptions fo;
  fo.width = 1600, fo.height = 800, fo.samples = samples;
  auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
  std::printf("%s\n", g.context->description().c_str());
  std::printf("triangles %zu faces %zu vertices %zu edges %zu\n", m.mesh.triangles.size(),
              m.faces.size(), m.vertices.size(), m.edges.size());
  std::printf("scene: %zu opaque vertices, %zu translucent, %zu lines, %zu points (real); "
              "%zu translucent, %zu lines, %zu points (dual)\n",
              real.opaque.size(), real.translucent.size(), real.lines.size(), real.points.size(),
              dual.translucent.size(), dual.lines.size(), dual.points.size());
  std::printf("model build %.1f ms, scene build %.1f ms\n", ms(t0, t1), ms(t1, t2));
  for (int f = 0; f < frames; ++f) {
    auto a = std::chrono::steady_clock::now();
    g.renderer.render(views, fo);
    std::printf("frame %d (no profiling): %.1f ms\n", f, ms(a, std::chrono::steady_clock::now()));
  }
  fo.profile = true;
  render::Frame fr = g.renderer.render(views, fo);
  std::map<std::string, std::pair<double, double>> sum;
  std::vector<std::string> order;
  double wall = 0, cpu = 0;
  for (auto& t : fr.timings) {
    if (!sum.count(t.pass)) order.push_back(t.pass);
    sum[t.pass].first += t.wall_ms;
    sum[t.pass].second += t.cpu_ms;
    wall += t.wall_ms, cpu += t.cpu_ms;
  }
  std::printf("  %-28s %9s %9s\n", "pass (both views)", "wall ms", "cpu ms");
  for (auto& k : order) std::printf("  %-28s %9.2f %9.2f\n", k.c_str(), sum[k].first, sum[k].second);
  std::printf("  %-28s %9.2f %9.2f\n", "total (profiled)", wall, cpu);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 3 && std::string(argv[1]) == "--profile")
    return profile(std::atoi(argv[2]), argc >= 4 ? std::atoi(argv[3]) : 2,
                   argc >= 5 ? std::atoi(argv[4]) : 4);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
