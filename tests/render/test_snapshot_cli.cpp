// `dualgrasp snapshot` as a user runs it: determinism of the PNG bytes, and clear errors with
// exit ≠ 0 and no PNG (partial or otherwise) for bad input.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "core/error.h"
#include "render/image.h"

namespace fs = std::filesystem;

namespace {

struct CliRun {
  int status = -1;
  std::string output;  // stdout and stderr
};

CliRun run(const std::string& args, const std::string& env = "") {
  std::string cmd = env + " '" DUALGRASP_BINARY "' " + args + " 2>&1";
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

class SnapshotCli : public ::testing::Test {
protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("dg_snapshot_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    model = std::string(DUALGRASP_SOURCE_DIR) + "/assets/fig1-offcentre-notch.obj";
    if (!fs::exists(DUALGRASP_BINARY)) GTEST_SKIP() << "dualgrasp not built";
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir, fs::perms::owner_all, ec);
    fs::remove_all(dir, ec);
  }
  // Nothing at all was left in the folder (no PNG, no temporary).
  void expectEmpty(const fs::path& d) {
    for (const auto& e : fs::directory_iterator(d)) ADD_FAILURE() << "left behind: " << e.path();
  }
  fs::path dir;
  std::string model;
};

}  // namespace

TEST_F(SnapshotCli, SameCommandTwiceGivesIdenticalBytes) {
  const std::string a = (dir / "a.png").string(), b = (dir / "b.png").string();
  CliRun r1 = run("snapshot '" + model + "' -o '" + a + "' --size 320x160 --hull");
  CliRun r2 = run("snapshot '" + model + "' -o '" + b + "' --size 320x160 --hull");
  ASSERT_EQ(r1.status, 0) << r1.output;
  ASSERT_EQ(r2.status, 0) << r2.output;
  const std::string pa = bytes(a), pb = bytes(b);
  ASSERT_GT(pa.size(), 1000u);
  EXPECT_EQ(pa.substr(1, 3), "PNG");
  EXPECT_TRUE(pa == pb) << "PNG bytes differ between two identical runs";
  // --ui (now --info-box) draws its box into the picture: a different image of the same size.
  const std::string c = (dir / "c.png").string();
  CliRun r3 = run("snapshot '" + model + "' -o '" + c + "' --size 320x160 --hull --ui");
  ASSERT_EQ(r3.status, 0) << r3.output;
  EXPECT_NE(bytes(c), pa);
}

TEST_F(SnapshotCli, BadModelFile) {
  std::ofstream(dir / "broken.obj") << "v 0 0 0\nv 1 0 0\nf 1 2 3\n";
  fs::create_directories(dir / "out");
  CliRun r = run("snapshot '" + (dir / "broken.obj").string() + "' -o '" + (dir / "out/x.png").string() + "'");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("broken.obj"), std::string::npos) << r.output;
  expectEmpty(dir / "out");
  CliRun missing = run("snapshot '" + (dir / "nope.obj").string() + "' -o '" + (dir / "out/x.png").string() + "'");
  EXPECT_NE(missing.status, 0);
  EXPECT_NE(missing.output.find("nope.obj"), std::string::npos) << missing.output;
  expectEmpty(dir / "out");
}

TEST_F(SnapshotCli, BadSizes) {
  for (std::string size : {"0x100", "100x0", "100000x100000", "12x12", "axb", "100"}) {
    CliRun r = run("snapshot '" + model + "' -o '" + (dir / "x.png").string() + "' --size " + size);
    EXPECT_NE(r.status, 0) << size;
    EXPECT_NE(r.output.find("size"), std::string::npos) << size << ": " << r.output;
  }
  expectEmpty(dir);
}

TEST_F(SnapshotCli, UnknownHighlightAndCamera) {
  CliRun r = run("snapshot '" + model + "' -o '" + (dir / "x.png").string() + "' --highlight f999");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("f999"), std::string::npos) << r.output;
  CliRun c = run("snapshot '" + model + "' -o '" + (dir / "x.png").string() + "' --camera 10");
  EXPECT_NE(c.status, 0);
  EXPECT_NE(c.output.find("--camera"), std::string::npos) << c.output;
  expectEmpty(dir);
}

TEST_F(SnapshotCli, UnwritableOutput) {
  CliRun r = run("snapshot '" + model + "' -o '" + (dir / "no/such/dir/x.png").string() + "'");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;
  CliRun d = run("snapshot '" + model + "' -o '" + dir.string() + "'");
  EXPECT_NE(d.status, 0);
  expectEmpty(dir);
}

TEST_F(SnapshotCli, WritePngLeavesNothingWhenItCannotWrite) {
  // The library call itself, for a folder without write permission (skipped as root, where
  // permissions do not bind).
  if (::geteuid() == 0) GTEST_SKIP() << "running as root";
  fs::create_directories(dir / "ro");
  fs::permissions(dir / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  dg::render::Image im{20, 10, std::vector<std::uint8_t>(20 * 10 * 4, 128)};
  EXPECT_THROW(dg::render::writePng((dir / "ro/x.png").string(), im), dg::Error);
  fs::permissions(dir / "ro", fs::perms::owner_all);
  expectEmpty(dir / "ro");
}

TEST_F(SnapshotCli, WritePngReplacesWhole) {
  dg::render::Image im{20, 10, std::vector<std::uint8_t>(20 * 10 * 4, 200)};
  const fs::path p = dir / "y.png";
  std::ofstream(p) << "old";
  dg::render::writePng(p.string(), im);
  std::string b = bytes(p);
  EXPECT_EQ(b.substr(1, 3), "PNG");
  EXPECT_EQ(fs::directory_iterator(dir)->path(), p);  // no temporary beside it
}

TEST_F(SnapshotCli, NoEglDriverNamesTheFix) {
  // glvnd with no vendor library: what a machine without Mesa's or NVIDIA's EGL looks like.
  CliRun r = run("snapshot '" + model + "' -o '" + (dir / "x.png").string() + "'",
              "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/egl_vendor.json");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("no EGL device or driver"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("libegl-mesa0"), std::string::npos) << r.output;
  expectEmpty(dir);
}

// --pair K indexes PlanResult::pairs: an index past the end (or negative) is refused before any
// PNG is written, and the message says how many pairs there are.
TEST_F(SnapshotCli, UnknownPairIndexIsRefused) {
  fs::create_directories(dir / "out");
  for (std::string k : {"100000", "-2"}) {
    CliRun r = run("snapshot '" + model + "' -o '" + (dir / "out/x.png").string() + "' --size 64x32 --pair " + k);
    EXPECT_NE(r.status, 0) << k << ": " << r.output;
    EXPECT_NE(r.output.find("--pair"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("suitable pair"), std::string::npos) << r.output;
    expectEmpty(dir / "out");
  }
  CliRun point = run("snapshot '" + model + "' -o '" + (dir / "out/x.png").string() + "' --size 64x32 --pair 0 --point 9999");
  EXPECT_NE(point.status, 0) << point.output;
  EXPECT_NE(point.output.find("--point"), std::string::npos) << point.output;
  expectEmpty(dir / "out");
  CliRun ok = run("snapshot '" + model + "' -o '" + (dir / "out/x.png").string() + "' --size 64x32 --pair 0 --roll 30");
  EXPECT_EQ(ok.status, 0) << ok.output;
  EXPECT_NE(ok.output.find("pair 0"), std::string::npos) << ok.output;
  EXPECT_TRUE(fs::exists(dir / "out/x.png"));
}

TEST_F(SnapshotCli, FacesAndVerticesByNameOrId) {
  // The comb's faces by the names of Fig. 12 and by id, vertices by v(K) and v<K>.
  const std::string comb = std::string(DUALGRASP_SOURCE_DIR) + "/assets/fig12-comb.obj";
  const std::string png = (dir / "n.png").string();
  CliRun ok = run("snapshot '" + comb + "' -o '" + png + "' --size 320x160 --highlight 'G,v(3),v4,f2'");
  EXPECT_EQ(ok.status, 0) << ok.output;
  CliRun bad = run("snapshot '" + comb + "' -o '" + png + "' --size 320x160 --highlight 'v(99)'");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("v(99)"), std::string::npos) << bad.output;
  // --pair by the faces' names: Fig. 12's A'F' is a suitable pair, B'C' (slot walls) is not.
  CliRun af = run("snapshot '" + comb + "' -o '" + png + "' --size 320x160 --pair A,F");
  EXPECT_EQ(af.status, 0) << af.output;
  EXPECT_TRUE(af.output.find("(A, F;") != std::string::npos || af.output.find("(F, A;") != std::string::npos) << af.output;
  CliRun bc = run("snapshot '" + comb + "' -o '" + png + "' --size 320x160 --pair B,C");
  EXPECT_NE(bc.status, 0);
  EXPECT_NE(bc.output.find("not a suitable pair"), std::string::npos) << bc.output;
}

TEST_F(SnapshotCli, LegendAndOrthoOptions) {
  const std::string a = (dir / "a.png").string(), b = (dir / "b.png").string(), c = (dir / "c.png").string();
  CliRun plain = run("snapshot '" + model + "' -o '" + a + "' --size 320x160");
  CliRun none = run("snapshot '" + model + "' -o '" + b + "' --size 320x160 --legend none");
  CliRun ortho = run("snapshot '" + model + "' -o '" + c + "' --size 320x160 --ortho");
  ASSERT_EQ(plain.status, 0) << plain.output;
  ASSERT_EQ(none.status, 0) << none.output;
  ASSERT_EQ(ortho.status, 0) << ortho.output;
  EXPECT_NE(bytes(a), bytes(b));
  EXPECT_NE(bytes(a), bytes(c));
  CliRun bad = run("snapshot '" + model + "' -o '" + a + "' --legend left");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("--legend"), std::string::npos) << bad.output;
}
