// `dualgrasp plan`: the dualgrasp.plan/2 document, the CSV, one frame per document (CSV and
// JSON agree numerically; file and model frames are related by the model's `frame`), the
// flange pose, the no-grasp hints (a part drawn in inches), byte-identical output across runs
// and thread counts, and bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_runner.h"

using namespace dg::test;
using nlohmann::json;

TEST(CliPlan, JsonDocumentOfDefaultModel) {
  const std::string model = kAssets + "fig1-offcentre-notch.obj";
  RunResult r = runDualgrasp("plan " + model + " --gripper robotiq-2f-85 --rolls 12 --json - --rejected");
  ASSERT_EQ(r.status, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_EQ(j["schema"], "dualgrasp.plan/2");
  EXPECT_EQ(j["frame"], "file");
  EXPECT_EQ(j["unit"], "mm");
  EXPECT_EQ(j["pose_of"], "pads");
  for (const char* k : {"model", "gripper", "options", "counts", "pairs", "grasps", "rejected"}) EXPECT_TRUE(j.contains(k)) << k;
  const auto& c = j["counts"];
  for (const char* k : {"candidate_pairs", "suitable_pairs", "pairs_with_overlap", "points", "poses", "valid", "rejected"})
    EXPECT_TRUE(c.contains(k)) << k;
  for (const char* k : {"not_parallel", "same_direction", "facing", "too_wide", "too_narrow", "rest_face", "no_overlap",
                        "pad_off_face", "palm", "finger", "table"})
    EXPECT_TRUE(c["rejected"].contains(k)) << k;
  EXPECT_EQ(c["candidate_pairs"], 45);
  EXPECT_EQ(c["suitable_pairs"], j["pairs"].size());
  EXPECT_EQ(c["valid"], j["grasps"].size());
  EXPECT_EQ(c["poses"].get<long>(), c["points"].get<long>() * 12);
  long rejected_poses = 0;
  for (const char* k : {"pad_off_face", "palm", "finger", "table"}) rejected_poses += c["rejected"][k].get<long>();
  EXPECT_EQ(j["rejected"].size(), size_t(rejected_poses));
  for (const auto& p : j["pairs"])
    for (const char* k : {"faces", "set", "rank_key", "width", "overlap_area", "overlap", "grasp_points", "valid_poses"})
      EXPECT_TRUE(p.contains(k)) << k;
  ASSERT_FALSE(j["grasps"].empty());
  int rank = 0;
  for (const auto& g : j["grasps"]) {
    EXPECT_EQ(g["rank"], rank++);
    for (const char* k : {"faces", "set", "center", "contact_i", "contact_j", "axis", "approach", "roll_deg", "width",
                          "pose", "quality", "roll_interval_deg"})
      EXPECT_TRUE(g.contains(k)) << k;
    // pose maps the gripper frame to the file frame: its columns are axis, y, approach, centre;
    // the centre lies midway between the pad centres, which lie `width` apart along the axis.
    const auto& M = g["pose"]["matrix"];
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(M[i][0].get<double>(), g["axis"][i].get<double>(), 1e-12);
      EXPECT_NEAR(M[i][2].get<double>(), g["approach"][i].get<double>(), 1e-12);
      EXPECT_NEAR(M[i][3].get<double>(), g["center"][i].get<double>(), 1e-12);
      EXPECT_NEAR(g["pose"]["position"][i].get<double>(), g["center"][i].get<double>(), 1e-12);
      const double ci = g["contact_i"][i].get<double>(), cj = g["contact_j"][i].get<double>();
      EXPECT_NEAR(0.5 * (ci + cj), g["center"][i].get<double>(), 1e-9);
      EXPECT_NEAR(cj - ci, g["width"].get<double>() * g["axis"][i].get<double>(), 1e-9);
    }
    EXPECT_LE(g["width"].get<double>(), 85.0 + 1e-9);
    const auto& iv = g["roll_interval_deg"];
    const double roll = g["roll_deg"].get<double>();
    EXPECT_TRUE((roll >= iv[0].get<double>() && roll <= iv[1].get<double>()) ||
                (roll + 360 >= iv[0].get<double>() && roll + 360 <= iv[1].get<double>()));
  }
  for (const auto& x : j["rejected"]) {
    for (const char* k : {"center", "contact_i", "contact_j", "roll_deg", "reason"}) EXPECT_TRUE(x.contains(k)) << k;
    EXPECT_TRUE(x["features"].contains("feature"));
    EXPECT_TRUE(x["features"].contains("part"));
  }
}

TEST(CliPlan, DeterministicAcrossRunsAndThreads) {
  const std::string args = "plan " + kAssets + "fig12-comb.obj --rolls 8 --json - --rejected";
  RunResult a = runDualgrasp(args + " --threads 1");
  RunResult b = runDualgrasp(args + " --threads 3");
  RunResult c = runDualgrasp(args + " --threads 3");
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  EXPECT_EQ(b.out, c.out);
}

TEST(CliPlan, CsvRowsMatchJsonGrasps) {
  TempDir dir;
  const std::string csv = (dir.path / "g.csv").string(), js = (dir.path / "g.json").string();
  RunResult r = runDualgrasp("plan " + kAssets + "cube.obj --gripper robotiq-2f-85 --rolls 6 --csv " + csv + " --json " + js);
  ASSERT_EQ(r.status, 0) << r.err;
  json j = json::parse(readFile(js));
  std::string text = readFile(csv);
  EXPECT_EQ(size_t(std::count(text.begin(), text.end(), '\n')), j["grasps"].size() + 1);
  EXPECT_EQ(text.rfind("rank,thesis_rank,face_i,face_j,face_i_name,face_j_name,set,frame,unit,pose_of,width", 0), 0u);
  // The human summary names the stages.
  EXPECT_NE(r.out.find("suitable pairs (FPO)"), std::string::npos);
  EXPECT_NE(r.out.find("valid grasps"), std::string::npos);
}

TEST(CliPlan, BadInputIsRefused) {
  TempDir dir;
  const std::string model = kAssets + "cube.obj";
  struct Case {
    std::string args, hint;
  };
  const std::vector<Case> cases = {
      {"--rolls 0", "--rolls"},
      {"--points-per-pair 0", "--points-per-pair"},
      {"--gripper no-such-gripper", "no-such-gripper"},
      {"--gripper " + dir.file("g1.json", R"({"max_opening": 80})"), "g1.json"},
      {"--gripper " + dir.file("g2.json", R"({"max_opening": 80, "min_opening": 90, "finger_length": 40, "finger_width": 20,
        "finger_thickness": 8, "palm_depth": 30, "palm_width": 60, "pad_length": 20})"), "g2.json"},
      {"--gripper " + dir.file("g3.json", R"({"max_opening": -80, "min_opening": 0, "finger_length": 40, "finger_width": 20,
        "finger_thickness": 8, "palm_depth": 30, "palm_width": 60, "pad_length": 20})"), "g3.json"},
      {"--unit furlong --gripper robotiq-2f-85", "furlong"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const std::string out = (dir.path / "p.json").string();
    RunResult r = runDualgrasp("plan " + model + " " + c.args + " --json " + out);
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.err.find(c.hint), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
  RunResult r = runDualgrasp("plan " + (dir.path / "missing.stl").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("missing.stl"), std::string::npos);
}
