// Hostile input to the command line: every case of the hardening issue as a regression test.
// Each refusal: the exit status, exactly one stderr line naming the file, no output file left,
// and nothing outside the input's folder touched — a FIFO planted there as a sentinel would
// block whoever opened it, so a run that returns promptly never opened it.
#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

using namespace dg::test;
namespace fs = std::filesystem;

namespace {

const std::string kCube = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n"
                          "f 1 3 4\nf 1 4 2\nf 5 6 8\nf 5 8 7\nf 1 2 6\nf 1 6 5\n"
                          "f 3 7 8\nf 3 8 4\nf 1 5 7\nf 1 7 3\nf 2 4 8\nf 2 8 6\n";

std::string gripperJson(const std::string& max_opening = "85") {
  return R"({"max_opening": )" + max_opening + R"(, "min_opening": 0, "finger_length": 40, "finger_width": 20,
    "finger_thickness": 8, "palm_depth": 30, "palm_width": 60, "pad_length": 20})";
}

int lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

bool isFifo(const fs::path& p) {
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0 && S_ISFIFO(st.st_mode);
}
bool isCharDevice(const char* p) {
  struct stat st {};
  return ::stat(p, &st) == 0 && S_ISCHR(st.st_mode);
}

// One refusal: status 1, one stderr line that contains `name` (and `hint`), nothing written.
void expectRefused(const RunResult& r, const std::string& name, const std::string& hint, const fs::path& out = {}) {
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("dualgrasp: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
  if (!hint.empty()) EXPECT_NE(r.err.find(hint), std::string::npos) << r.err;
  if (!out.empty()) EXPECT_FALSE(fs::exists(fs::symlink_status(out))) << out;
}

// A folder `in/` for the input beside a sentinel FIFO outside it.
struct Sandbox {
  TempDir dir;
  fs::path in = dir.path / "in", sentinel = dir.path / "sentinel";
  Sandbox() {
    fs::create_directories(in);
    EXPECT_EQ(::mkfifo(sentinel.c_str(), 0600), 0);
  }
  std::string file(const std::string& name, const std::string& content) const {
    std::ofstream(in / name, std::ios::binary) << content;
    return (in / name).string();
  }
  fs::path out() const { return dir.path / "out.json"; }
};

std::string gltfWithBuffer(const std::string& uri) {
  return R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "buffers": [{"byteLength": 36, "uri": ")" + uri + R"("}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [1,1,0]}]})";
}

}  // namespace

// ---- crashes in the importer ----

TEST(Hardening, DeepGltfNodeHierarchyIsRefused) {
  Sandbox s;
  std::string nodes;
  const int depth = 20000;
  for (int i = 0; i < depth; ++i) nodes += R"({"children": [)" + std::to_string(i + 1) + "]},";
  nodes += R"({"mesh": 0})";
  const std::string file = s.file("deep.gltf", R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [)" +
                                                   nodes + R"(], "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}]})");
  expectRefused(runDualgrasp("model " + file + " --json " + s.out().string(), 30), file, "node hierarchy deeper than",
                s.out());
}

TEST(Hardening, DeepGltfJsonIsRefused) {
  Sandbox s;
  const std::string file = s.file("nested.gltf", R"({"asset": {"version": "2.0"}, "extras": )" + std::string(200000, '[') +
                                                     std::string(200000, ']') + "}");
  expectRefused(runDualgrasp("model " + file + " --json " + s.out().string(), 30), file, "nested deeper than", s.out());
  const std::string glb_json = R"({"asset": {"version": "2.0"}, "extras": )" + std::string(100000, '{') + "}";
  std::string glb = "glTF";
  auto u32 = [&](std::uint32_t v) { glb.append(reinterpret_cast<const char*>(&v), 4); };
  u32(2);
  u32(std::uint32_t(20 + glb_json.size()));
  u32(std::uint32_t(glb_json.size()));
  glb += "JSON" + glb_json;
  const std::string gfile = s.file("nested.glb", glb);
  expectRefused(runDualgrasp("model " + gfile, 30), gfile, "nested deeper than");
}

// Depends on nothing else: refused by the pre-checks now and by the PLY reader once it replaces assimp.
TEST(Hardening, PlyFaceWithoutVerticesIsRefused) {
  Sandbox s;
  std::string ply = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 5\nproperty list uchar int vertex_indices\nend_header\n"
                    "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n0\n";
  const std::string file = s.file("zero.ply", ply);
  expectRefused(runDualgrasp("model " + file + " --json " + s.out().string()), file, "", s.out());
  const std::string off = s.file("zero.off", "OFF\n4 5 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n0\n");
  expectRefused(runDualgrasp("model " + off), off, "");
}

TEST(Hardening, HugeDeclaredCountsAreRefusedBeforeAllocation) {
  Sandbox s;
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  for (const char* count : {"1000000000", "4000000000"}) {
    SCOPED_TRACE(count);
    const std::string ply = s.file("huge.ply", std::string("ply\nformat ascii 1.0\nelement vertex ") + count +
                                                   "\nproperty float x\nproperty float y\nproperty float z\n"
                                                   "element face 4\nproperty list uchar int vertex_indices\nend_header\n" +
                                                   body);
    RunResult r = runDualgrasp("model " + ply + " --json " + s.out().string(), 30);
    expectRefused(r, ply, "", s.out());
    EXPECT_EQ(r.err.find("bad_alloc"), std::string::npos) << r.err;
    const std::string off = s.file("huge.off", std::string("OFF\n") + count + " 4 0\n" + body);
    r = runDualgrasp("model " + off, 30);
    expectRefused(r, off, "");
    EXPECT_EQ(r.err.find("bad_alloc"), std::string::npos) << r.err;
  }
  // Binary PLY: the same count with 12-byte vertices.
  std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex 3000000000\nproperty float x\nproperty float y\n"
                    "property float z\nend_header\n" + std::string(48, '\0');
  const std::string bfile = s.file("huge-bin.ply", bin);
  expectRefused(runDualgrasp("model " + bfile, 30), bfile, "");
}

TEST(Hardening, FileOverTheSizeLimitIsRefusedUnread) {
  Sandbox s;
  const fs::path big = s.in / "big.stl";
  { std::ofstream(big) << "solid x\n"; }
  fs::resize_file(big, (std::uintmax_t(1) << 30) + 1);  // sparse: no disk used
  expectRefused(runDualgrasp("model " + big.string(), 30), big.string(), "limit 1 GiB");
}

// ---- hangs and runaway memory ----

TEST(Hardening, GripperThatIsNotARegularFileIsRefusedAtOnce) {
  Sandbox s;
  const fs::path zero = s.in / "zero.json", fifo = s.in / "fifo.json";
  fs::create_symlink("/dev/zero", zero);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const fs::path& g : {zero, fifo}) {
    SCOPED_TRACE(g);
    const auto t0 = std::chrono::steady_clock::now();
    RunResult r = runDualgrasp("plan " + kAssets + "cube.obj --gripper " + g.string() + " --json " + s.out().string(), 20);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(15));
    expectRefused(r, g.string(), "not a regular file", s.out());
  }
  EXPECT_TRUE(isFifo(fifo));
  EXPECT_TRUE(isCharDevice("/dev/zero"));
  // Too large (a sparse file of 1 MiB).
  const fs::path big = s.in / "big.json";
  { std::ofstream(big) << gripperJson(); }
  fs::resize_file(big, 1 << 20);
  expectRefused(runDualgrasp("plan " + kAssets + "cube.obj --gripper " + big.string()), big.string(), "too large");
}

TEST(Hardening, OptionRangesAreChecked) {
  TempDir dir;
  const fs::path out = dir.path / "p.json";
  const std::string cube = kAssets + "cube.obj";
  for (const std::string& args : {"--rolls 1000000000", "--rolls 3601", "--points-per-pair 1000000000",
                                  "--points-per-pair 1001", "--threads 100000", "--rest -5", "--body -2",
                                  "--rolls 99999999999999999999"}) {
    SCOPED_TRACE(args);
    const auto t0 = std::chrono::steady_clock::now();
    RunResult r = runDualgrasp("plan " + cube + " " + args + " --json " + out.string(), 20);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));
    expectRefused(r, args.substr(0, args.find(' ')), "", out);
  }
  RunResult r = runDualgrasp("model " + cube + " --rest -5");
  expectRefused(r, "--rest", "must lie in 0..");
  r = runDualgrasp("snapshot " + cube + " -o " + (dir.path / "s.png").string() + " --rest -5");
  expectRefused(r, "--rest", "", dir.path / "s.png");
  // The largest accepted values still run.
  EXPECT_EQ(runDualgrasp("plan " + cube + " --rolls 3600 --points-per-pair 1").status, 0);
}

// ---- files it should not touch ----

TEST(Hardening, OutputsAreOnlyRegularFiles) {
  Sandbox s;
  const std::string cube = kAssets + "cube.obj";
  const fs::path fifo = s.dir.path / "out.fifo", link = s.dir.path / "link.json", target = s.dir.path / "target.json",
                 devlink = s.dir.path / "full.json", folder = s.dir.path / "folder";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  { std::ofstream(target) << "keep"; }
  fs::create_symlink(target, link);
  fs::create_symlink("/dev/full", devlink);
  fs::create_directories(folder);
  for (const fs::path& p : {fifo, link, devlink, folder}) {
    SCOPED_TRACE(p);
    expectRefused(runDualgrasp("model " + cube + " --json " + p.string(), 20), p.string(), "");
    expectRefused(runDualgrasp("plan " + cube + " --csv " + p.string(), 20), p.string(), "");
  }
  EXPECT_TRUE(isFifo(fifo));
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(readFile(target), "keep");
  EXPECT_TRUE(fs::is_symlink(devlink));
  EXPECT_TRUE(isCharDevice("/dev/full"));
  EXPECT_TRUE(fs::is_directory(folder));
  // No temporary left beside any of them.
  for (const auto& e : fs::directory_iterator(s.dir.path))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(Hardening, AllOutputsOfACommandOrNone) {
  TempDir dir;
  const fs::path json = dir.path / "ok.json", csv = dir.path / "missing-dir" / "x.csv";
  RunResult r = runDualgrasp("plan " + kAssets + "cube.obj --json " + json.string() + " --csv " + csv.string());
  expectRefused(r, csv.string(), "does not exist", json);
  EXPECT_FALSE(fs::exists(csv));
  // A FIFO as the second output: the first is not written either.
  const fs::path fifo = dir.path / "x.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  r = runDualgrasp("plan " + kAssets + "cube.obj --json " + json.string() + " --csv " + fifo.string(), 20);
  expectRefused(r, fifo.string(), "", json);
  EXPECT_TRUE(isFifo(fifo));
  // The same path twice.
  r = runDualgrasp("plan " + kAssets + "cube.obj --json " + json.string() + " --csv " + json.string());
  expectRefused(r, json.string(), "", json);
  // Both written when both can be.
  r = runDualgrasp("plan " + kAssets + "cube.obj --json " + json.string() + " --csv " + (dir.path / "x.csv").string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(json));
  EXPECT_TRUE(fs::exists(dir.path / "x.csv"));
}

TEST(Hardening, GltfReferencesOutsideTheFolderAreRefusedUnopened) {
  Sandbox s;
  fs::create_symlink(s.sentinel, s.in / "inner.bin");
  struct Case {
    std::string uri, hint;
  };
  const std::vector<Case> cases = {
      {"../sentinel", "'..'"},
      {"../../../../etc/passwd", "'..'"},
      {"..%2Fsentinel", "'..'"},
      {s.sentinel.string(), "absolute"},
      {"file://" + s.sentinel.string(), "scheme"},
      {"inner.bin", "outside the file's folder"},  // a symlink inside the folder leading out
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.uri);
    const std::string file = s.file("ref.gltf", gltfWithBuffer(c.uri));
    const auto t0 = std::chrono::steady_clock::now();
    RunResult r = runDualgrasp("model " + file + " --json " + s.out().string(), 20);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(15));  // the sentinel would block
    expectRefused(r, file, c.hint, s.out());
  }
  EXPECT_TRUE(isFifo(s.sentinel));
}

// Refused by the pre-check now; with an OBJ reader that reads no materials, the mtllib line is
// ignored and the cube loads. Either way the sentinel is never opened and the answer is clean.
TEST(Hardening, ObjMaterialLibraryOutsideTheFolderIsNeverOpened) {
  Sandbox s;
  for (const std::string& lib : {std::string("../sentinel"), s.sentinel.string()}) {
    SCOPED_TRACE(lib);
    const std::string file = s.file("m.obj", "mtllib " + lib + "\n" + kCube);
    const auto t0 = std::chrono::steady_clock::now();
    RunResult r = runDualgrasp("model " + file, 20);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(15));
    if (r.status != 0) expectRefused(r, file, "mtllib");
  }
  EXPECT_TRUE(isFifo(s.sentinel));
}

// ---- messages ----

TEST(Hardening, GripperNumberOutOfRangeNamesTheFile) {
  TempDir dir;
  const std::string g = dir.file("huge.json", gripperJson("1e400"));
  RunResult r = runDualgrasp("plan " + kAssets + "cube.obj --gripper " + g + " --json " + (dir.path / "p.json").string());
  expectRefused(r, g, "", dir.path / "p.json");
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("json.exception"), std::string::npos) << r.err;
  const std::string nested = dir.file("nested.json", std::string(100000, '[') + std::string(100000, ']'));
  expectRefused(runDualgrasp("plan " + kAssets + "cube.obj --gripper " + nested), nested, "");
}

TEST(Hardening, UnknownUnitIsOneLine) {
  RunResult r = runDualgrasp("plan " + kAssets + "cube.obj --unit furlong --gripper robotiq-2f-85");
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("furlong"), std::string::npos) << r.err;
}

TEST(Hardening, FileNameWithNewlineStaysOneLine) {
  TempDir dir;
  const std::string file = dir.file("bad\nname.obj", "not a mesh\n");
  RunResult r = runDualgrasp("model '" + file + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("bad\\nname.obj"), std::string::npos) << r.err;
}

TEST(Hardening, SelfIntersectingSolidsAreRefused) {
  TempDir dir;
  // A cube's corner (1,1,1) pushed through the face z = 0.
  std::string pushed = kCube;
  pushed.replace(pushed.find("v 1 1 1"), 7, "v 0.4 0.4 -0.5");
  const std::string a = dir.file("pushed.obj", pushed);
  expectRefused(runDualgrasp("model " + a + " --json " + (dir.path / "o.json").string()), a, "intersects itself",
                dir.path / "o.json");
  // One shell through itself: a prism over a pentagram, caps fanned from a corner.
  std::string star;
  for (int z = 0; z < 2; ++z)
    for (int i = 0; i < 5; ++i)
      star += "v " + std::to_string(std::cos(4 * std::numbers::pi * i / 5)) + " " + std::to_string(std::sin(4 * std::numbers::pi * i / 5)) + " " +
              std::to_string(z) + "\n";
  for (int i = 1; i < 4; ++i) star += "f 1 " + std::to_string(i + 2) + " " + std::to_string(i + 1) + "\n";
  for (int i = 1; i < 4; ++i) star += "f 6 " + std::to_string(i + 6) + " " + std::to_string(i + 7) + "\n";
  for (int i = 0; i < 5; ++i) {
    const int j = (i + 1) % 5;
    star += "f " + std::to_string(i + 1) + " " + std::to_string(j + 1) + " " + std::to_string(j + 6) + "\n";
    star += "f " + std::to_string(i + 1) + " " + std::to_string(j + 6) + " " + std::to_string(i + 6) + "\n";
  }
  const std::string b = dir.file("star.obj", star);
  expectRefused(runDualgrasp("model " + b), b, "intersects itself");
}

// Depends on a double-precision OBJ reader (assimp reads floats: the corners coincide). Enable
// once the OBJ import reads doubles.
// A unit cube at x = 1e15, where doubles are 0.125 apart: no tolerance can be honoured there,
// so it is refused as too coarse (it used to say "all vertices coincide").
TEST(Hardening, UnitCubeFarFromTheOriginIsTooCoarse) {
  TempDir dir;
  std::string far;
  for (int i = 0; i < 8; ++i)
    far += std::string("v ") + (i & 1 ? "1000000000000001" : "1000000000000000") + " " + std::to_string((i >> 1) & 1) + " " +
           std::to_string((i >> 2) & 1) + "\n";
  far += kCube.substr(kCube.find('f'));
  const std::string file = dir.file("far.obj", far);
  RunResult r = runDualgrasp("model " + file);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(file + ": too coarse for the part's size"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

// Every input the fuzzers found a fault with (tests/data/fuzz/, README of that folder): refused
// promptly with one line, nothing written.
TEST(Hardening, FuzzFindingsAreRefusedCleanly) {
  TempDir dir;
  const fs::path findings = fs::path(DUALGRASP_SOURCE_DIR) / "tests" / "data" / "fuzz";
  int n = 0;
  for (const auto& e : fs::directory_iterator(findings)) {
    if (e.path().extension() == ".md") continue;
    SCOPED_TRACE(e.path());
    ++n;
    const auto t0 = std::chrono::steady_clock::now();
    RunResult r = runDualgrasp("model " + e.path().string() + " --json " + (dir.path / "o.json").string(), 30);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20));
    expectRefused(r, e.path().string(), "", dir.path / "o.json");
  }
  EXPECT_GE(n, 2);
}
