// `dualgrasp bench model [FILES...] [--generated] [--repeat N] [--json PATH]`: how long assimp's
// import takes against the rest of the model build (prepareMesh + buildDualModel), and the peak
// memory of each, on corpus meshes and on generated meshes of about a million triangles.
// Every measurement runs in its own forked child so that each peak is that step's alone.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>

#include "app/commands.h"
#include "app/model_json.h"
#include "app/output.h"
#include "core/dual_model.h"
#include "core/error.h"
#include "core/mesh.h"

namespace dg::app {
namespace {

namespace fs = std::filesystem;

// The targets: the build after import costs at most half the import time, and the whole
// build's peak memory stays under twice the import's.
constexpr double kTimeRatioTarget = 0.5;
constexpr double kMemoryRatioTarget = 2.0;

// ---- generated meshes -------------------------------------------------------------------

// A prism over a gear outline: `teeth` trapezoid teeth (4 outline vertices each), both caps fanned
// from their centre, each side quad two triangles: 16·teeth triangles, 2 + 4·teeth planar faces
// (two caps with 4·teeth triangles each, one face per side quad). Millimetres, z up.
TriangleMesh gearPlate(int teeth) {
  const double r_root = 90, r_tip = 100, height = 20;
  // Outline within one tooth pitch: root, rise to the tip, tip land, fall, root land.
  const double phase[4] = {0.0, 0.2, 0.5, 0.7};
  const double radius[4] = {r_root, r_tip, r_tip, r_root};
  const int n = 4 * teeth;
  TriangleMesh m;
  m.positions.reserve(2 * n + 2);
  for (int z = 0; z < 2; ++z)
    for (int i = 0; i < n; ++i) {
      const double a = 2 * std::numbers::pi * (i / 4 + phase[i % 4]) / teeth;
      const double r = radius[i % 4];
      m.positions.emplace_back(r * std::cos(a), r * std::sin(a), z * height);
    }
  const int cb = 2 * n, ct = 2 * n + 1;
  m.positions.emplace_back(0, 0, 0);
  m.positions.emplace_back(0, 0, height);
  m.triangles.reserve(4 * n);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    const int b0 = i, b1 = j, t0 = n + i, t1 = n + j;
    m.triangles.push_back({cb, b1, b0});  // bottom cap, facing −z
    m.triangles.push_back({ct, t0, t1});  // top cap, facing +z
    m.triangles.push_back({b0, b1, t1});  // side quad, facing outward (outline is CCW about +z)
    m.triangles.push_back({b0, t1, t0});
  }
  return m;
}

// A finely tessellated ellipsoid (semi-axes 60, 45, 30 mm): `rings` latitude rings of 2·rings
// points, every other ring turned by half a step so no two triangles share a plane; poles fanned.
// 4·rings² triangles.
TriangleMesh curvedPart(int rings) {
  const int per_ring = 2 * rings;
  const Vec3 axes(60, 45, 30);
  TriangleMesh m;
  m.positions.reserve(std::size_t(rings) * per_ring + 2);
  auto onEllipsoid = [&](double polar, double azimuth) {
    return Vec3(axes.x() * std::sin(polar) * std::cos(azimuth),
                axes.y() * std::sin(polar) * std::sin(azimuth), axes.z() * std::cos(polar));
  };
  m.positions.push_back(onEllipsoid(0, 0));
  for (int k = 0; k < rings; ++k) {
    const double polar = std::numbers::pi * (k + 1) / (rings + 1);
    for (int j = 0; j < per_ring; ++j)
      m.positions.push_back(onEllipsoid(polar, 2 * std::numbers::pi * (j + 0.5 * (k % 2)) / per_ring));
  }
  m.positions.push_back(onEllipsoid(std::numbers::pi, 0));
  const int north = 0, south = int(m.positions.size()) - 1;
  auto at = [&](int ring, int j) { return 1 + ring * per_ring + (j % per_ring); };
  auto add = [&](int a, int b, int c) {
    // The ellipsoid is convex around the origin: orient each triangle away from it.
    const Vec3 &pa = m.positions[a], &pb = m.positions[b], &pc = m.positions[c];
    if ((pb - pa).cross(pc - pa).dot(pa + pb + pc) < 0) std::swap(b, c);
    m.triangles.push_back({a, b, c});
  };
  m.triangles.reserve(std::size_t(2) * rings * per_ring);
  for (int j = 0; j < per_ring; ++j) add(north, at(0, j), at(0, j + 1));
  for (int k = 0; k + 1 < rings; ++k) {
    // Ring A has offset 0, ring B offset ½: B_j lies between A_j and A_{j+1}.
    const int a = k % 2 == 0 ? k : k + 1, b = k % 2 == 0 ? k + 1 : k;
    for (int j = 0; j < per_ring; ++j) {
      add(at(a, j), at(a, j + 1), at(b, j));
      add(at(b, j), at(a, j + 1), at(b, j + 1));
    }
  }
  for (int j = 0; j < per_ring; ++j) add(south, at(rings - 1, j + 1), at(rings - 1, j));
  return m;
}

// A UV sphere of radius 50 mm: `rings` latitude rings of 2·rings points, poles fanned;
// 4·rings·(rings − 1) triangles (the model JSON's worst case: a face per triangle, every vertex
// listed).
TriangleMesh uvSphere(int rings) {
  const int per_ring = 2 * rings;
  TriangleMesh m;
  m.positions.push_back(Vec3(0, 0, 50));
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < per_ring; ++s) {
      const double th = std::numbers::pi * r / rings, ph = 2 * std::numbers::pi * s / per_ring;
      m.positions.push_back(50 * Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)));
    }
  m.positions.push_back(Vec3(0, 0, -50));
  const int south = int(m.positions.size()) - 1;
  auto at = [&](int r, int s) { return 1 + (r - 1) * per_ring + (s % per_ring); };
  for (int s = 0; s < per_ring; ++s) m.triangles.push_back({0, at(1, s), at(1, s + 1)});
  for (int r = 1; r + 1 < rings; ++r)
    for (int s = 0; s < per_ring; ++s) {
      m.triangles.push_back({at(r, s), at(r + 1, s), at(r + 1, s + 1)});
      m.triangles.push_back({at(r, s), at(r + 1, s + 1), at(r, s + 1)});
    }
  for (int s = 0; s < per_ring; ++s) m.triangles.push_back({south, at(rings - 1, s + 1), at(rings - 1, s)});
  return m;
}

// ---- measurements in forked children ----------------------------------------------------

// What a child sends back through its pipe (plain bytes: both ends are this same binary).
struct ChildReport {
  int ok = 0;
  double import_s = 0, prepare_s = 0, build_s = 0, json_s = 0;
  double base_kib = 0, peak_kib = 0;  // resident set at the start, and its high-water mark
  long long triangles = 0, vertices = 0, faces = 0, model_vertices = 0;
  char error[1024] = {};
};

// Value in kB of one "Name:   123 kB" line of /proc/self/status, or -1.
double procStatusKib(const char* name) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::size_t len = std::strlen(name);
  while (std::getline(in, line))
    if (line.compare(0, len, name) == 0 && line.size() > len && line[len] == ':')
      return std::atof(line.c_str() + len + 1);
  return -1;
}

// Resets the resident-set high-water mark to the current resident set (Linux ≥ 4.0), so the
// peak the child reports is its own work's, not whatever the parent held when it forked.
void resetPeak() {
  std::ofstream clear("/proc/self/clear_refs");
  if (clear) clear << "5";
}

double peakKib() {
  const double hwm = procStatusKib("VmHWM");
  if (hwm >= 0) return hwm;
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_maxrss);  // kilobytes on Linux
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Runs work(report) in a forked child and returns what it reported; a dg::Error or any other
// exception there comes back here as a dg::Error with its message.
ChildReport inChild(const std::function<void(ChildReport&)>& work) {
  int fd[2];
  if (pipe(fd) != 0) throw Error("bench: cannot create a pipe: " + std::string(std::strerror(errno)));
  std::cout.flush();
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw Error("bench: cannot fork: " + std::string(std::strerror(errno)));
  if (pid == 0) {
    close(fd[0]);
    ChildReport r;
    try {
      resetPeak();
      r.base_kib = procStatusKib("VmRSS");
      work(r);
      r.peak_kib = peakKib();
      r.ok = 1;
    } catch (const std::exception& e) {
      std::snprintf(r.error, sizeof r.error, "%s", e.what());
    }
    const char* p = reinterpret_cast<const char*>(&r);
    std::size_t left = sizeof r;
    while (left > 0) {
      const ssize_t w = write(fd[1], p, left);
      if (w <= 0) break;
      p += w;
      left -= std::size_t(w);
    }
    _exit(r.ok ? 0 : 1);  // no destructors: freeing a million-face model is not what we time
  }
  close(fd[1]);
  ChildReport r;
  char* p = reinterpret_cast<char*>(&r);
  std::size_t got = 0;
  while (got < sizeof r) {
    const ssize_t n = read(fd[0], p + got, sizeof r - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    got += std::size_t(n);
  }
  close(fd[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (got != sizeof r) {
    if (WIFSIGNALED(status))
      throw Error("bench: the measuring process was killed by signal " + std::to_string(WTERMSIG(status)) +
                  (WTERMSIG(status) == SIGKILL ? " (out of memory?)" : ""));
    throw Error("bench: the measuring process exited without a report");
  }
  if (!r.ok) throw Error(std::string(r.error));
  return r;
}

struct Row {
  std::string name, source;
  long long triangles = 0, vertices = 0, faces = 0, model_vertices = 0;
  double import_s = 0, prepare_s = 0, build_s = 0, json_s = 0;
  double peak_import_mib = 0, peak_total_mib = 0, base_mib = 0;
  double timeRatio() const { return (prepare_s + build_s) / import_s; }
  // `model --json` against the import alone: (import + prepare + build + JSON) / import.
  double commandRatio() const { return (import_s + prepare_s + build_s + json_s) / import_s; }
  double memoryRatio() const { return peak_total_mib / peak_import_mib; }
};

// `json_path`: where child B writes the model document (removed after each run).
Row measure(const std::string& name, const std::string& path, int repeat, const std::string& json_path) {
  Row row;
  row.name = name;
  row.source = path;
  const double inf = std::numeric_limits<double>::infinity();
  row.import_s = row.prepare_s = row.build_s = row.json_s = inf;
  for (int i = 0; i < repeat; ++i) {
    // A: assimp's import alone.
    const ChildReport a = inChild([&](ChildReport& r) {
      const auto t0 = std::chrono::steady_clock::now();
      const TriangleMesh raw = importMesh(path);
      r.import_s = secondsSince(t0);
      r.triangles = (long long)raw.triangles.size();
      r.vertices = (long long)raw.positions.size();
    });
    // B: the whole build, each step timed.
    const ChildReport b = inChild([&](ChildReport& r) {
      auto t0 = std::chrono::steady_clock::now();
      const TriangleMesh raw = importMesh(path);
      r.import_s = secondsSince(t0);
      t0 = std::chrono::steady_clock::now();
      const LoadedMesh loaded = prepareMesh(raw, path);
      r.prepare_s = secondsSince(t0);
      t0 = std::chrono::steady_clock::now();
      const DualModel model = buildDualModel(loaded);
      r.build_s = secondsSince(t0);
      t0 = std::chrono::steady_clock::now();
      {
        std::ofstream out(json_path, std::ios::binary | std::ios::trunc);
        writeModelJson(out, model);
        out.flush();
        if (!out) throw Error(json_path, "write failed");
      }
      r.json_s = secondsSince(t0);
      std::error_code ec;
      fs::remove(json_path, ec);
      r.triangles = (long long)raw.triangles.size();
      r.vertices = (long long)raw.positions.size();
      r.faces = (long long)model.faces.size();
      r.model_vertices = (long long)model.vertices.size();
    });
    row.triangles = a.triangles;
    row.vertices = a.vertices;
    row.faces = b.faces;
    row.model_vertices = b.model_vertices;
    // Best of the runs: the least disturbed by the rest of the machine.
    row.import_s = std::min({row.import_s, a.import_s, b.import_s});
    row.prepare_s = std::min(row.prepare_s, b.prepare_s);
    row.build_s = std::min(row.build_s, b.build_s);
    row.json_s = std::min(row.json_s, b.json_s);
    // Peaks do not depend on timing; keep the largest seen.
    row.peak_import_mib = std::max(row.peak_import_mib, a.peak_kib / 1024);
    row.peak_total_mib = std::max(row.peak_total_mib, b.peak_kib / 1024);
    row.base_mib = std::max({row.base_mib, a.base_kib / 1024, b.base_kib / 1024});
  }
  // A clock too coarse for a tiny file must not make a ratio infinite.
  const double tick = 1e-9;
  row.import_s = std::max(row.import_s, tick);
  row.prepare_s = std::max(row.prepare_s, tick);
  row.build_s = std::max(row.build_s, tick);
  row.json_s = std::max(row.json_s, tick);
  row.peak_import_mib = std::max(row.peak_import_mib, 1.0 / 1024);
  return row;
}

// ---- inputs -----------------------------------------------------------------------------

// The corpus beside the source tree (DESIGN.md: <source>/../shared/corpus): the first
// `shared/corpus` found walking up from the executable's directory, unless given.
fs::path findCorpus() {
  if (const char* env = std::getenv("DUALGRASP_CORPUS_DIR"); env && *env) return env;
  std::error_code ec;
  fs::path dir = fs::read_symlink("/proc/self/exe", ec).parent_path();
  if (ec) return {};
  for (; !dir.empty(); dir = dir.parent_path()) {
    if (fs::is_directory(dir / "shared" / "corpus", ec)) return dir / "shared" / "corpus";
    if (dir == dir.root_path()) break;
  }
  return {};
}

// The closed CAD-like corpus meshes: trimesh/*.STL (the upper-case CAD exports), fandisk and
// the rocker arm.
std::vector<std::string> corpusFiles(const fs::path& corpus) {
  std::vector<std::string> out;
  std::error_code ec;
  if (corpus.empty() || !fs::is_directory(corpus, ec)) return out;
  for (const auto& e : fs::directory_iterator(corpus / "trimesh", ec))
    if (e.is_regular_file() && e.path().extension() == ".STL") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  for (const char* f : {"libigl-tutorial-data/fandisk.off", "common-3d-test-models/rocker-arm.obj"})
    if (fs::is_regular_file(corpus / f, ec)) out.push_back((corpus / f).string());
  return out;
}

// Removes the generated files however the command ends.
struct TempFolder {
  fs::path path;
  ~TempFolder() {
    std::error_code ec;
    if (!path.empty()) fs::remove_all(path, ec);
  }
};

// ---- output -----------------------------------------------------------------------------

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string pad(const std::string& s, std::size_t width, bool left = false) {
  if (s.size() >= width) return s;
  return left ? s + std::string(width - s.size(), ' ') : std::string(width - s.size(), ' ') + s;
}

std::string table(const std::vector<Row>& rows, int repeat) {
  const std::vector<std::string> head = {"file",    "triangles",  "faces",   "import s",
                                         "prepare s", "build s",  "ratio",   "json s", "cmd ratio", "peak import MiB",
                                         "peak total MiB", "ratio", "targets"};
  std::vector<std::vector<std::string>> cells = {head};
  for (const Row& r : rows) {
    std::string verdict;
    if (r.timeRatio() > kTimeRatioTarget) verdict += "time ";
    if (!(r.memoryRatio() < kMemoryRatioTarget)) verdict += "memory ";
    verdict = verdict.empty() ? "met" : "missed: " + verdict.substr(0, verdict.size() - 1);
    cells.push_back({r.name, std::to_string(r.triangles), std::to_string(r.faces), fixed(r.import_s, 4),
                     fixed(r.prepare_s, 4), fixed(r.build_s, 4), fixed(r.timeRatio(), 2), fixed(r.json_s, 4),
                     fixed(r.commandRatio(), 2),
                     fixed(r.peak_import_mib, 1), fixed(r.peak_total_mib, 1), fixed(r.memoryRatio(), 2),
                     verdict});
  }
  std::vector<std::size_t> width(head.size(), 0);
  for (const auto& row : cells)
    for (std::size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  std::ostringstream out;
  out << "model build benchmark: best of " << repeat << " run" << (repeat == 1 ? "" : "s")
      << "; ratio = (prepare + build) / import (target <= " << kTimeRatioTarget
      << "), peak total / peak import (target < " << kMemoryRatioTarget
      << "); json s: writeModelJson to a file; cmd ratio = (import + prepare + build + json) / import, "
         "what `model --json` costs against the import\n";
  for (const auto& row : cells) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      const bool left = c == 0 || c + 1 == row.size();
      out << (c ? "  " : "") << pad(row[c], c + 1 == row.size() ? 0 : width[c], left);
    }
    out << "\n";
  }
  out << "peaks are resident-set high-water marks of separate processes (each started at "
      << fixed(rows.empty() ? 0 : rows[0].base_mib, 1) << " MiB)\n";
  return out.str();
}

Json rowsJson(const std::vector<Row>& rows, int repeat) {
  Json j;
  j["schema"] = "dualgrasp.bench.model/1";
  j["repeat"] = repeat;
  j["targets"] = {{"time_ratio_max", kTimeRatioTarget}, {"memory_ratio_below", kMemoryRatioTarget}};
  Json list = Json::array();
  for (const Row& r : rows)
    list.push_back({{"name", r.name},
                    {"source", r.source},
                    {"triangles", r.triangles},
                    {"vertices", r.vertices},
                    {"faces", r.faces},
                    {"model_vertices", r.model_vertices},
                    {"import_s", r.import_s},
                    {"prepare_s", r.prepare_s},
                    {"build_s", r.build_s},
                    {"time_ratio", r.timeRatio()},
                    {"json_s", r.json_s},
                    {"command_ratio", r.commandRatio()},
                    {"base_mib", r.base_mib},
                    {"peak_import_mib", r.peak_import_mib},
                    {"peak_total_mib", r.peak_total_mib},
                    {"memory_ratio", r.memoryRatio()},
                    {"meets_time_target", r.timeRatio() <= kTimeRatioTarget},
                    {"meets_memory_target", r.memoryRatio() < kMemoryRatioTarget}});
  j["rows"] = std::move(list);
  requireFinite(j, "benchmark");
  return j;
}

}  // namespace

void addBenchCommand(CLI::App& root) {
  struct Args {
    std::vector<std::string> files;
    bool generated = false;
    int repeat = 3;
    long long gear_triangles = 1000000, curved_triangles = 1000000, sphere_triangles = 1000000;
    std::string json, corpus;
  };
  auto args = std::make_shared<Args>();
  CLI::App* bench = root.add_subcommand("bench", "Benchmarks");
  bench->require_subcommand(1);
  CLI::App* cmd = bench->add_subcommand(
      "model", "Time assimp's import against the rest of the model build, and their peak memory");
  cmd->add_option("FILES", args->files,
                  "Mesh files (default: the closed CAD-like corpus meshes, when the corpus is found)");
  cmd->add_flag("--generated", args->generated,
                "Also measure three generated meshes: a gear plate (many planar side faces, two huge "
                "caps), a curved part (a face per triangle) and a UV sphere");
  cmd->add_option("--gear-triangles", args->gear_triangles,
                  "Triangles of the generated gear plate (about; 0 leaves it out)")
      ->check(CLI::Range(0LL, 20000000LL));
  cmd->add_option("--curved-triangles", args->curved_triangles,
                  "Triangles of the generated curved part (about; 0 leaves it out)")
      ->check(CLI::Range(0LL, 20000000LL));
  cmd->add_option("--sphere-triangles", args->sphere_triangles,
                  "Triangles of the generated UV sphere (about; 0 leaves it out)")
      ->check(CLI::Range(0LL, 20000000LL));
  cmd->add_option("--repeat", args->repeat, "Runs per mesh; times are the best of them")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--json", args->json, "Also write the dualgrasp.bench.model/1 document to PATH (- for stdout)");
  cmd->add_option("--corpus", args->corpus,
                  "Corpus folder for the default files (default: $DUALGRASP_CORPUS_DIR, else the first "
                  "shared/corpus above the executable)");
  cmd->footer("Example: dualgrasp bench model --generated --repeat 1 --json bench.json");
  cmd->callback([args] {
    checkOutputPath(args->json);
    struct Input {
      std::string name, path, source;  // source: what the JSON names (generated files are removed)
    };
    std::vector<Input> inputs;
    if (args->files.empty()) {
      const fs::path corpus = args->corpus.empty() ? findCorpus() : fs::path(args->corpus);
      for (const std::string& f : corpusFiles(corpus))
        inputs.push_back({fs::relative(f, corpus).string(), f, f});
      if (inputs.empty() && !args->generated)
        throw Error("bench model: no files given and no corpus found" +
                    (corpus.empty() ? std::string() : " at " + corpus.string()) +
                    " (give FILES, --corpus DIR or --generated)");
    }
    for (const std::string& f : args->files) inputs.push_back({fs::path(f).filename().string(), f, f});

    TempFolder temp;
    temp.path = fs::temp_directory_path() / ("dualgrasp-bench-" + std::to_string(::getpid()));
    fs::create_directories(temp.path);
    if (args->generated) {
      const int teeth = args->gear_triangles > 0 ? int(std::max(4LL, args->gear_triangles / 16)) : 0;
      const int rings =
          args->curved_triangles > 0 ? int(std::max(3LL, std::llround(std::sqrt(args->curved_triangles / 4.0)))) : 0;
      const std::string gear = (temp.path / "gear-plate.stl").string();
      const std::string curved = (temp.path / "curved-part.stl").string();
      const int sphere_rings =
          args->sphere_triangles > 0 ? int(std::max(3LL, std::llround(std::sqrt(args->sphere_triangles / 4.0)))) : 0;
      const std::string sphere = (temp.path / "uv-sphere.stl").string();
      // Written by a child, so this process never holds the generated mesh.
      inChild([&](ChildReport&) {
        if (teeth > 0) writeBinaryStl(gearPlate(teeth), gear, "dualgrasp bench generated mesh");
        if (rings > 0) writeBinaryStl(curvedPart(rings), curved, "dualgrasp bench generated mesh");
        if (sphere_rings > 0) writeBinaryStl(uvSphere(sphere_rings), sphere, "dualgrasp bench generated mesh");
      });
      if (teeth > 0)
        inputs.push_back({"generated gear plate", gear, "generated: gear plate, " + std::to_string(teeth) + " teeth"});
      if (rings > 0)
        inputs.push_back({"generated curved part", curved, "generated: ellipsoid, " + std::to_string(rings) + " rings"});
      if (sphere_rings > 0)
        inputs.push_back({"generated UV sphere", sphere, "generated: UV sphere, " + std::to_string(sphere_rings) + " rings"});
    }

    std::vector<Row> rows;
    for (const Input& in : inputs) {
      rows.push_back(measure(in.name, in.path, args->repeat, (temp.path / "model.json").string()));
      rows.back().source = in.source;
    }
    Json j;
    if (!args->json.empty()) j = rowsJson(rows, args->repeat);
    if (args->json != "-") std::cout << table(rows, args->repeat) << std::flush;
    if (!args->json.empty()) writeOutput(args->json, j.dump(1) + "\n");
  });
}

}  // namespace dg::app
