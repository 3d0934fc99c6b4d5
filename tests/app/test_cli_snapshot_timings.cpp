// `dualgrasp snapshot --timings`: one stderr line with every phase in milliseconds; each
// thread's phases are non-negative and add up to at most the command's total, which is at most
// the wall time of the whole process.
#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <regex>
#include <sstream>

#include "app/cli_runner.h"

namespace dg::test {
namespace {

struct Timings {
  std::map<std::string, double> main, loader;
  double total = -1;
};

// Parses "timings ms: a 1.0 b 2.0 | loader: c 3.0 | total 6.0"; fails the test on any other shape.
Timings parseTimings(const std::string& err) {
  Timings t;
  std::smatch m;
  static const std::regex line_re(R"(timings ms: ([^|\n]*)\| loader: ([^|\n]*)\| total ([0-9.]+)\n)");
  EXPECT_TRUE(std::regex_search(err, m, line_re)) << err;
  if (m.empty()) return t;
  auto pairs = [](const std::string& text, std::map<std::string, double>& out) {
    std::stringstream in(text);
    std::string name, value;
    while (in >> name >> value) out[name] = std::stod(value);
  };
  pairs(m[1], t.main);
  pairs(m[2], t.loader);
  t.total = std::stod(m[3]);
  return t;
}

void expectConsistent(const Timings& t, double wall_ms) {
  const std::vector<std::string> main_phases = {"context", "shaders", "warm-up", "wait", "frame", "readback", "png"};
  const std::vector<std::string> loader_phases = {"import", "model", "plan", "scenes"};
  auto check = [&](const std::map<std::string, double>& got, const std::vector<std::string>& names) {
    EXPECT_EQ(got.size(), names.size());
    double sum = 0;
    for (const std::string& n : names) {
      ASSERT_TRUE(got.count(n)) << "phase " << n << " missing";
      EXPECT_GE(got.at(n), 0) << n;
      sum += got.at(n);
    }
    // Rounded to 0.1 ms each in the line.
    EXPECT_LE(sum, t.total + 0.05 * double(names.size()) + 0.05);
  };
  check(t.main, main_phases);
  check(t.loader, loader_phases);
  EXPECT_GT(t.total, 0);
  EXPECT_LE(t.total, wall_ms);
}

TEST(SnapshotTimings, PhasesAreNonNegativeAndFitInTheWallTime) {
  TempDir dir;
  for (const std::string view : {"real", "both"}) {
    const auto start = std::chrono::steady_clock::now();
    const RunResult r = runDualgrasp("snapshot " + kAssets + "fig1-offcentre-notch.obj -o " +
                                     (dir.path / (view + ".png")).string() + " --size 320x160 --view " + view +
                                     " --timings");
    const double wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(std::filesystem::exists(dir.path / (view + ".png")));
    SCOPED_TRACE(view);
    expectConsistent(parseTimings(r.err), wall_ms);
  }
}

TEST(SnapshotTimings, WithAPairThePhasesStillFit) {
  TempDir dir;
  const auto start = std::chrono::steady_clock::now();
  const RunResult r = runDualgrasp("snapshot " + kAssets + "fig1-offcentre-notch.obj -o " +
                                   (dir.path / "p.png").string() + " --size 320x160 --pair 0 --timings");
  const double wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(r.status, 0) << r.err;
  const Timings t = parseTimings(r.err);
  expectConsistent(t, wall_ms);
}

TEST(SnapshotTimings, NoLineWithoutTheOption) {
  TempDir dir;
  const RunResult r = runDualgrasp("snapshot " + kAssets + "fig1-offcentre-notch.obj -o " +
                                   (dir.path / "n.png").string() + " --size 320x160");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("timings ms:"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace dg::test
