// `dualgrasp`, `dualgrasp model`: help and version, the model document, and bad input — a
// one-line error naming the file, a non-zero exit, and no output file left behind.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

#include "cli_runner.h"
#include "core/mesh.h"

using namespace dg::test;
using nlohmann::json;

TEST(Cli, HelpAndVersion) {
  RunResult r = runDualgrasp("--help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("model"), std::string::npos);
  r = runDualgrasp("--version");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("dualgrasp " DUALGRASP_VERSION), std::string::npos);
  r = runDualgrasp("model --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("--json"), std::string::npos);
  EXPECT_NE(runDualgrasp("").status, 0);             // a subcommand is required
  EXPECT_NE(runDualgrasp("no-such-command").status, 0);
}

TEST(Cli, ModelJsonOfDefaultModel) {
  TempDir dir;
  const std::string out = (dir.path / "m.json").string();
  RunResult r = runDualgrasp("model " + kAssets + "fig1-offcentre-notch.obj --json " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("faces:     10"), std::string::npos) << r.out;
  json j = json::parse(readFile(out));
  EXPECT_EQ(j["schema"], "dualgrasp.model/1");
  for (const char* k : {"source", "bodies", "body", "tolerances", "frame", "rest_face", "convex", "faces", "vertices",
                        "edges", "hull"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["faces"].size(), 10u);
  EXPECT_EQ(j["vertices"].size(), 16u);
  EXPECT_EQ(j["edges"].size(), 24u);
  EXPECT_FALSE(j["convex"].get<bool>());
  int negative = 0;
  for (const auto& f : j["faces"]) {
    for (const char* k : {"id", "dual", "sign", "normal", "offset", "area", "loops", "on_hull"}) EXPECT_TRUE(f.contains(k));
    negative += f["sign"] == -1;
    // The dual point is n / d.
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(f["dual"][c].get<double>(), f["normal"][c].get<double>() / f["offset"].get<double>(), 1e-12);
  }
  EXPECT_EQ(negative, 2);  // E and F (the off-centre notch: G is +)
  for (const char* k : {"origin_in_file", "rotation_file_to_model", "origin_shift"}) EXPECT_TRUE(j["frame"].contains(k));
  EXPECT_TRUE(j["hull"].contains("faces"));
  // The rest face's dual point lies on the −v axis.
  const auto& rest = j["faces"][j["rest_face"].get<int>()];
  EXPECT_LT(rest["dual"][1].get<double>(), 0);
  EXPECT_NEAR(rest["dual"][0].get<double>(), 0, 1e-12);
  EXPECT_NEAR(rest["dual"][2].get<double>(), 0, 1e-12);
  // --json - writes the document alone to stdout, byte-identical across runs.
  RunResult a = runDualgrasp("model " + kAssets + "fig1-offcentre-notch.obj --json -");
  RunResult b = runDualgrasp("model " + kAssets + "fig1-offcentre-notch.obj --json -");
  ASSERT_EQ(a.status, 0);
  EXPECT_EQ(a.out, b.out);
  EXPECT_EQ(json::parse(a.out)["faces"].size(), 10u);
}

TEST(Cli, EveryAssetBuilds) {
  for (const char* f : {"cube.obj", "l-block.obj", "through-hole-block.obj", "convex-polyhedron.obj", "fig12-comb.obj",
                        "fig1-centred-notch.obj"}) {
    RunResult r = runDualgrasp(std::string("model ") + kAssets + f);
    EXPECT_EQ(r.status, 0) << f << ": " << r.err;
  }
}

// Each bad input: exit ≠ 0, one line on stderr naming the file, no partial JSON written.
TEST(Cli, BadInputIsRefusedCleanly) {
  TempDir dir;
  std::string garbage(3u << 20, '\0');
  for (size_t i = 0; i < garbage.size(); ++i) garbage[i] = char((i * 2654435761u) >> 13);
  const std::string truncated_stl = std::string(80, 'x') + std::string("\x10\x27\x00\x00", 4) + std::string(100, '\1');
  const std::vector<std::pair<std::string, std::string>> cases = {
      {dir.file("empty.stl", ""), "empty"},
      {dir.file("trunc.stl", truncated_stl), ""},
      {dir.file("nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\nf 1 4 2\nf 2 4 3\n"), "finite"},
      {dir.file("inf.obj", "v inf 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\nf 1 4 2\nf 2 4 3\n"), "finite"},
      {dir.file("model.xyz", "hello"), "extension"},
      {dir.path.string(), ""},
      {(dir.path / "missing.obj").string(), ""},
      {dir.file("garbage.stl", garbage), ""},
  };
  for (const auto& [file, hint] : cases) {
    SCOPED_TRACE(file);
    const std::string out = (dir.path / "out.json").string();
    RunResult r = runDualgrasp("model '" + file + "' --json " + out);
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    if (!hint.empty()) {
      EXPECT_NE(r.err.find(hint), std::string::npos) << r.err;
    }
    EXPECT_FALSE(std::filesystem::exists(out));
  }
  // An unwritable output path: error, non-zero.
  RunResult r = runDualgrasp("model " + kAssets + "cube.obj --json /nonexistent-dir/x.json");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("/nonexistent-dir/x.json"), std::string::npos);
  // A real open mesh from the corpus, last: the test skips here when the corpus is absent.
  const std::string soup = std::string(DUALGRASP_CORPUS_DIR) + "/trimesh/soup.stl";
  if (!std::filesystem::exists(soup)) GTEST_SKIP() << "corpus not found at " << DUALGRASP_CORPUS_DIR << " (the soup.stl case)";
  const std::string out = (dir.path / "out.json").string();
  RunResult s = runDualgrasp("model '" + soup + "' --json " + out);
  EXPECT_NE(s.status, 0);
  EXPECT_NE(s.err.find(soup), std::string::npos) << s.err;
  EXPECT_EQ(std::count(s.err.begin(), s.err.end(), '\n'), 1) << s.err;
  EXPECT_NE(s.err.find("open edges"), std::string::npos) << s.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// A part 1 000 diagonals from its file origin in float32: the model and plan documents carry the
// input's precision and the raised tolerances, and both commands say so in one stderr line.
TEST(Cli, FarPartReportsItsPrecision) {
  TempDir dir;
  // The L-block asset moved to x = 64 000 mm (its diagonal is 64 mm), written as float32 STL.
  dg::LoadedMesh l = dg::loadMesh(kAssets + "l-block.obj");
  for (dg::Vec3& p : l.mesh.positions) p += dg::Vec3(64000, -3000, 1000);
  const std::string stl = (dir.path / "far.stl").string();
  dg::writeBinaryStl(l.mesh, stl);
  const std::string json = (dir.path / "far.json").string();
  const RunResult r = runDualgrasp("model " + stl + " --json " + json);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("note: " + stl + ": the part sits ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(" diagonals from its file origin and its float32 coordinates resolve"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("precision: float32 coordinates"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(readFile(json));
  const auto& ip = j.at("input_precision");
  EXPECT_EQ(ip.at("encoding"), "float32");
  // float32 at |x| ≈ 64 000 (in [2^15, 2^16)): values 2^-8 apart, half a unit 2^-9.
  EXPECT_DOUBLE_EQ(ip.at("quantization").get<double>(), std::ldexp(1.0, -9));
  EXPECT_TRUE(ip.at("tolerances_raised").get<bool>());
  EXPECT_DOUBLE_EQ(ip.at("requested_tolerances").at("coplanar_offset").get<double>(), 1e-6);
  const double diag = j.at("diagonal").get<double>();
  const double e = std::sqrt(3.0) * std::ldexp(1.0, -9);
  EXPECT_NEAR(j.at("tolerances").at("coplanar_offset").get<double>(), 8 * e / diag, 1e-12);
  EXPECT_EQ(j.at("faces").size(), 8u);  // the L-block's 8 faces, unsplit

  const std::string plan_json = (dir.path / "plan.json").string();
  const RunResult p = runDualgrasp("plan " + stl + " --json " + plan_json);
  ASSERT_EQ(p.status, 0) << p.err;
  EXPECT_NE(p.err.find("note: " + stl + ": the part sits"), std::string::npos) << p.err;
  const auto pj = nlohmann::json::parse(readFile(plan_json));
  EXPECT_EQ(pj.at("options").at("input_precision").at("encoding"), "float32");

  // The same part at its origin as written by hand: exact decimals, nothing raised, no note.
  const RunResult n = runDualgrasp("model " + kAssets + "l-block.obj --json -");
  ASSERT_EQ(n.status, 0) << n.err;
  EXPECT_EQ(n.err, "");
  const auto nj = nlohmann::json::parse(n.out);
  EXPECT_EQ(nj.at("input_precision").at("encoding"), "decimal");
  EXPECT_FALSE(nj.at("input_precision").at("tolerances_raised").get<bool>());
  EXPECT_TRUE(nj.at("input_precision").at("note").is_null());
}
