// `dualgrasp bench model`: the table and the dualgrasp.bench.model/1 document carry every
// field with finite positive numbers (not timing values), the generated meshes have the counts
// their construction gives, and the generated files are removed afterwards.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

using namespace dg::test;
using nlohmann::json;

namespace {

void expectPositiveRow(const json& row) {
  for (const char* k : {"triangles", "vertices", "faces", "model_vertices", "import_s", "prepare_s", "build_s",
                        "time_ratio", "json_s", "command_ratio", "base_mib", "peak_import_mib", "peak_total_mib",
                        "memory_ratio"}) {
    ASSERT_TRUE(row.contains(k)) << k;
    ASSERT_TRUE(row[k].is_number()) << k;
    const double v = row[k].get<double>();
    EXPECT_TRUE(std::isfinite(v) && v > 0) << k << " = " << v;
  }
  for (const char* k : {"meets_time_target", "meets_memory_target"}) EXPECT_TRUE(row[k].is_boolean()) << k;
  // The ratios are what the columns say they are.
  EXPECT_NEAR(row["time_ratio"].get<double>(),
              (row["prepare_s"].get<double>() + row["build_s"].get<double>()) / row["import_s"].get<double>(), 1e-9);
  EXPECT_NEAR(row["command_ratio"].get<double>(),
              (row["import_s"].get<double>() + row["prepare_s"].get<double>() + row["build_s"].get<double>() +
               row["json_s"].get<double>()) /
                  row["import_s"].get<double>(),
              1e-9);
  EXPECT_NEAR(row["memory_ratio"].get<double>(),
              row["peak_total_mib"].get<double>() / row["peak_import_mib"].get<double>(), 1e-9);
  // Both peaks include the process the child started as.
  EXPECT_GE(row["peak_import_mib"].get<double>(), row["base_mib"].get<double>() * 0.5);
}

}  // namespace

TEST(Bench, ModelOnOneAssetTableAndJson) {
  TempDir dir;
  const std::string out = (dir.path / "bench.json").string();
  RunResult r = runDualgrasp("bench model " + kAssets + "l-block.obj --repeat 1 --json " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* col : {"file", "triangles", "faces", "import s", "prepare s", "build s", "ratio",
                          "peak import MiB", "peak total MiB", "targets"})
    EXPECT_NE(r.out.find(col), std::string::npos) << col << "\n" << r.out;
  EXPECT_NE(r.out.find("l-block.obj"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("inf"), std::string::npos) << r.out;

  const json j = json::parse(readFile(out));
  EXPECT_EQ(j["schema"], "dualgrasp.bench.model/1");
  EXPECT_EQ(j["repeat"], 1);
  ASSERT_EQ(j["rows"].size(), 1u);
  const json& row = j["rows"][0];
  EXPECT_EQ(row["name"], "l-block.obj");
  expectPositiveRow(row);
  // The L-block: 8 faces; its OBJ triangulates into 20 triangles over 12 vertices.
  EXPECT_EQ(row["faces"], 8);
  EXPECT_EQ(row["triangles"], 20);
  EXPECT_EQ(row["model_vertices"], 12);

  // --json - writes the document alone.
  RunResult s = runDualgrasp("bench model " + kAssets + "cube.obj --repeat 1 --json -");
  ASSERT_EQ(s.status, 0) << s.err;
  const json k = json::parse(s.out);
  EXPECT_EQ(k["rows"][0]["faces"], 6);
}

TEST(Bench, GeneratedMeshesSmallAndCleanedUp) {
  TempDir dir;
  // The generated STL files go under TMPDIR; none may be left behind.
  const char* old = std::getenv("TMPDIR");
  const std::string saved = old ? old : "";
  setenv("TMPDIR", dir.path.c_str(), 1);
  RunResult r = runDualgrasp("bench model --generated --gear-triangles 640 --curved-triangles 400 --sphere-triangles 400 --repeat 1 --json -");
  if (old) setenv("TMPDIR", saved.c_str(), 1); else unsetenv("TMPDIR");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  // No FILES: the corpus rows come first when the corpus is found, then the three generated.
  ASSERT_GE(j["rows"].size(), 3u);
  const json& gear = j["rows"][j["rows"].size() - 3];
  const json& curved = j["rows"][j["rows"].size() - 2];
  const json& sphere = j["rows"][j["rows"].size() - 1];
  EXPECT_EQ(gear["name"], "generated gear plate");
  EXPECT_EQ(curved["name"], "generated curved part");
  expectPositiveRow(gear);
  expectPositiveRow(curved);
  // 40 teeth of 4 outline vertices: 16 triangles a tooth, 2 caps + one face per side quad.
  EXPECT_EQ(gear["triangles"], 640);
  EXPECT_EQ(gear["faces"], 2 + 4 * 40);
  // 10 rings of 20 points and two poles: 4·10² triangles, every triangle its own plane.
  EXPECT_EQ(curved["triangles"], 400);
  EXPECT_EQ(curved["model_vertices"], 202);
  EXPECT_EQ(curved["faces"], 400);
  // 10 rings: 9 latitude circles of 20 points and two poles; 40 polar triangles and 8 bands of
  // 20 planar quads (two triangles each, one face).
  EXPECT_EQ(sphere["name"], "generated UV sphere");
  expectPositiveRow(sphere);
  EXPECT_EQ(sphere["triangles"], 360);
  EXPECT_EQ(sphere["model_vertices"], 182);
  EXPECT_EQ(sphere["faces"], 40 + 8 * 20);
  std::size_t left = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path)) left += e.path().filename().string().rfind("dualgrasp-bench-", 0) == 0;
  EXPECT_EQ(left, 0u);
}

TEST(Bench, BadInput) {
  RunResult r = runDualgrasp("bench model /no/such/file.stl --repeat 1");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("/no/such/file.stl"), std::string::npos) << r.err;
  EXPECT_NE(runDualgrasp("bench model " + kAssets + "cube.obj --repeat 0").status, 0);
  EXPECT_NE(runDualgrasp("bench").status, 0);  // a benchmark is required
}
