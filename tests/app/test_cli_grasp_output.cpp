// What a robot takes from `dualgrasp plan`: one frame per document (CSV and JSON give the same
// poses; the file and model frames are related by the model's `frame`), quaternions that are
// the matrices' rotations, the flange and pre-grasp poses, the no-grasp hints for a part drawn
// in inches, `grippers --json PATH`, and help texts that agree with the README.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>

#include "cli_runner.h"

using namespace dg::test;
using nlohmann::json;

namespace {

using Mat4 = Eigen::Matrix4d;
using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

Mat4 mat4(const json& m) {
  Mat4 T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = m[r][c].get<double>();
  return T;
}
Vec3 vec3(const json& v) { return Vec3(v[0].get<double>(), v[1].get<double>(), v[2].get<double>()); }

// model → file from the model block's `frame`: x_model = R (x_file − o), so x_file = Rᵀ x_model + o.
Mat4 modelToFile(const json& frame) {
  Mat3 R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = frame["rotation_file_to_model"][r][c].get<double>();
  Mat4 T = Mat4::Identity();
  T.topLeftCorner<3, 3>() = R.transpose();
  T.topRightCorner<3, 1>() = vec3(frame["origin_in_file"]);
  return T;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : line) {
    if (ch == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  out.push_back(cur);
  return out;
}

// CSV rows as maps column → text.
std::vector<std::map<std::string, std::string>> readCsv(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  const auto head = split(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const auto cells = split(line);
    EXPECT_EQ(cells.size(), head.size());
    std::map<std::string, std::string> row;
    for (size_t k = 0; k < head.size() && k < cells.size(); ++k) row[head[k]] = cells[k];
    rows.push_back(row);
  }
  return rows;
}

// Fig. 1's object turned and moved away from its file origin, so that the file and model frames
// differ by a real rotation and translation.
std::string movedFig1(const TempDir& dir) {
  const Mat3 R = Eigen::AngleAxisd(0.7, Vec3(0.3, -1, 0.6).normalized()).toRotationMatrix();
  const Vec3 t(120, -40, 75);
  std::istringstream in(readFile(kAssets + "fig1-offcentre-notch.obj"));
  std::ostringstream out;
  out.precision(17);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) == 0) {
      std::istringstream v(line.substr(2));
      Vec3 p;
      v >> p.x() >> p.y() >> p.z();
      const Vec3 q = R * p + t;
      out << "v " << q.x() << " " << q.y() << " " << q.z() << "\n";
    } else {
      out << line << "\n";
    }
  }
  return dir.file("moved.obj", out.str());
}

}  // namespace

TEST(CliGraspOutput, FramesAgreeBetweenCsvJsonAndFrames) {
  TempDir dir;
  const std::string model = movedFig1(dir);
  const std::string base = "plan " + model + " --gripper robotiq-2f-85 --rolls 12 --rest 9";
  const std::string jf = (dir.path / "f.json").string(), cf = (dir.path / "f.csv").string();
  const std::string jm = (dir.path / "m.json").string(), cm = (dir.path / "m.csv").string();
  RunResult a = runDualgrasp(base + " --json " + jf + " --csv " + cf);
  ASSERT_EQ(a.status, 0) << a.err;
  RunResult b = runDualgrasp(base + " --frame model --json " + jm + " --csv " + cm);
  ASSERT_EQ(b.status, 0) << b.err;
  const json F = json::parse(readFile(jf)), M = json::parse(readFile(jm));
  EXPECT_EQ(F["frame"], "file");
  EXPECT_EQ(M["frame"], "model");
  const Mat4 T = modelToFile(F["model"]["frame"]);
  // The turn is real: the model frame is not the file frame.
  ASSERT_GT((T - Mat4::Identity()).cwiseAbs().maxCoeff(), 0.1);
  ASSERT_FALSE(F["grasps"].empty());
  ASSERT_EQ(F["grasps"].size(), M["grasps"].size());
  const auto rows_f = readCsv(readFile(cf)), rows_m = readCsv(readFile(cm));
  ASSERT_EQ(rows_f.size(), F["grasps"].size());
  ASSERT_EQ(rows_m.size(), M["grasps"].size());
  for (size_t k = 0; k < F["grasps"].size(); ++k) {
    SCOPED_TRACE(k);
    const json &gf = F["grasps"][k], &gm = M["grasps"][k];
    const Mat4 Pf = mat4(gf["pose"]["matrix"]), Pm = mat4(gm["pose"]["matrix"]);
    // File pose = (model → file) · model pose.
    EXPECT_LT((Pf - T * Pm).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((vec3(gf["center"]) - (T * vec3(gm["center"]).homogeneous()).head<3>()).norm(), 1e-9);
    EXPECT_LT((vec3(gf["contact_i"]) - (T * vec3(gm["contact_i"]).homogeneous()).head<3>()).norm(), 1e-9);
    EXPECT_LT((vec3(gf["axis"]) - T.topLeftCorner<3, 3>() * vec3(gm["axis"])).norm(), 1e-12);
    // The pose is a rigid motion, and its quaternion is its rotation.
    const Mat3 Rf = Pf.topLeftCorner<3, 3>();
    EXPECT_LT((Rf.transpose() * Rf - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(Rf.determinant(), 1, 1e-12);
    const json& q = gf["pose"]["quaternion_xyzw"];
    const Eigen::Quaterniond eq(q[3].get<double>(), q[0].get<double>(), q[1].get<double>(), q[2].get<double>());
    EXPECT_NEAR(eq.norm(), 1, 1e-12);
    EXPECT_LT((eq.toRotationMatrix() - Rf).cwiseAbs().maxCoeff(), 1e-12);
    // The CSV row k holds the same numbers as the JSON grasp k, in the same frame.
    for (const auto* pr : {&rows_f, &rows_m}) {
      const auto& row = (*pr)[k];
      const json& g = pr == &rows_f ? gf : gm;
      EXPECT_EQ(row.at("frame"), pr == &rows_f ? "file" : "model");
      EXPECT_EQ(row.at("unit"), "mm");
      EXPECT_EQ(std::stoi(row.at("rank")), g["rank"].get<int>());
      EXPECT_EQ(row.at("face_i_name"), g["names"][0].get<std::string>());
      const char* axes[] = {"_x", "_y", "_z"};
      for (const char* key : {"center", "contact_i", "contact_j", "axis", "approach"})
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(std::stod(row.at(std::string(key) + axes[c])), g[key][c].get<double>(), 1e-9) << key;
      const char* qs[] = {"qx", "qy", "qz", "qw"};
      for (int c = 0; c < 4; ++c) EXPECT_NEAR(std::stod(row.at(qs[c])), g["pose"]["quaternion_xyzw"][c].get<double>(), 1e-12);
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
          EXPECT_NEAR(std::stod(row.at("pose_" + std::to_string(r) + std::to_string(c))), g["pose"]["matrix"][r][c].get<double>(), 1e-9);
    }
  }
  // Pair geometry follows the document's frame too.
  ASSERT_EQ(F["pairs"].size(), M["pairs"].size());
  for (size_t p = 0; p < F["pairs"].size(); ++p)
    for (size_t k = 0; k < F["pairs"][p]["grasp_points"].size(); ++k) {
      const json &a1 = F["pairs"][p]["grasp_points"][k], &b1 = M["pairs"][p]["grasp_points"][k];
      EXPECT_LT((vec3(a1["contact_i"]) - (T * vec3(b1["contact_i"]).homogeneous()).head<3>()).norm(), 1e-9);
      EXPECT_EQ(a1["roll_intervals_deg"], b1["roll_intervals_deg"]);
    }
  // The bounding box in the file frame is the moved object's, in mm.
  const Vec3 size = vec3(F["model"]["bbox"]["size"]);
  EXPECT_GT(size.maxCoeff(), 60);  // the 60 × 30 × 40 block, turned: wider than 60 along some axis
}

TEST(CliGraspOutput, FlangeAndPregraspPoses) {
  TempDir dir;
  const std::string model = kAssets + "fig1-offcentre-notch.obj";
  const std::string base = "plan " + model + " --gripper franka-hand --rolls 12 --json - ";
  RunResult a = runDualgrasp(base);
  RunResult b = runDualgrasp(base + "--pose-of flange --pregrasp 10");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  const json A = json::parse(a.out), B = json::parse(b.out);
  EXPECT_EQ(B["pose_of"], "flange");
  // Franka Hand: flange → pad centre 94.4 mm (flange → TCP 103.4 less half the 18 mm pad).
  EXPECT_NEAR(B["gripper"]["flange_to_pad"].get<double>(), 94.4, 1e-12);
  Mat4 offset = Mat4::Identity();
  offset(2, 3) = -94.4;
  Mat4 stand_off = Mat4::Identity();
  stand_off(2, 3) = -10;
  ASSERT_FALSE(A["grasps"].empty());
  ASSERT_EQ(A["grasps"].size(), B["grasps"].size());
  for (size_t k = 0; k < A["grasps"].size(); ++k) {
    const Mat4 pads = mat4(A["grasps"][k]["pose"]["matrix"]), flange = mat4(B["grasps"][k]["pose"]["matrix"]);
    EXPECT_LT((flange - pads * offset).cwiseAbs().maxCoeff(), 1e-9);
    const Mat4 pre = mat4(B["grasps"][k]["pregrasp"]["matrix"]);
    EXPECT_LT((pre - flange * stand_off).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_FALSE(A["grasps"][k].contains("pregrasp"));
  }
}

TEST(CliGraspOutput, InchPartGetsAUnitHint) {
  TempDir dir;
  // A 3 × 1.5 × 1 inch block written in inches: read as mm it is smaller than one pad.
  const std::string block = dir.file("block.obj",
                                     "v 0 0 0\nv 3 0 0\nv 3 1.5 0\nv 0 1.5 0\nv 0 0 1\nv 3 0 1\nv 3 1.5 1\nv 0 1.5 1\n"
                                     "f 1 4 3\nf 1 3 2\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\n"
                                     "f 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n");
  RunResult r = runDualgrasp("plan " + block + " --gripper robotiq-2f-85 --rolls 12");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("no valid grasp"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("why: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("try --unit in"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("size: 3 x 1.5 x 1 mm"), std::string::npos) << r.out;
  // Read in inches, the same block is graspable and the hint is gone.
  RunResult in = runDualgrasp("plan " + block + " --gripper robotiq-2f-85 --rolls 12 --unit in --json -");
  ASSERT_EQ(in.status, 0) << in.err;
  const json j = json::parse(in.out);
  EXPECT_GT(j["counts"]["valid"].get<long>(), 0);
  EXPECT_TRUE(j["hints"].empty());
}

TEST(CliGraspOutput, PartReadInTooLargeAUnitGetsAUnitHint) {
  // The 40 mm cube read as inches is 1016 mm wide in every direction: wider than the opening.
  RunResult r = runDualgrasp("plan " + kAssets + "cube.obj --gripper robotiq-2f-85 --unit in --json -");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["counts"]["valid"], 0);
  ASSERT_FALSE(j["hints"].empty());
  const std::string first = j["hints"][0];
  EXPECT_NE(first.find("wider than the 3.346 in opening"), std::string::npos) << first;
  EXPECT_NE(first.find("try --unit mm"), std::string::npos) << first;
}

TEST(CliGraspOutput, CorpusPartInInchesGetsAUnitHint) {
  const std::string file = std::string(DUALGRASP_CORPUS_DIR) + "/trimesh/featuretype.STL";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "corpus not found at " << file;
  RunResult r = runDualgrasp("plan " + file + " --gripper robotiq-2f-85 --rolls 8 --points-per-pair 4", 300);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("no valid grasp"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("try --unit in"), std::string::npos) << r.out;
}

TEST(CliGraspOutput, GrippersJsonWritesThePath) {
  TempDir dir;
  const std::string out = (dir.path / "presets.json").string();
  RunResult r = runDualgrasp("grippers --unit in --json " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(readFile(out));
  ASSERT_TRUE(j.is_array());
  ASSERT_GE(j.size(), 3u);
  for (const auto& g : j) {
    EXPECT_EQ(g["unit"], "in");
    EXPECT_TRUE(g.contains("flange_to_pad"));
    EXPECT_TRUE(g.contains("source"));
  }
  EXPECT_NEAR(j[0]["max_opening"].get<double>(), 85.0 / 25.4, 1e-12);
  RunResult s = runDualgrasp("grippers --json -");
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_EQ(json::parse(s.out).size(), j.size());
}

TEST(CliGraspOutput, HelpAgreesWithReadme) {
  const std::string readme = readFile(std::string(DUALGRASP_SOURCE_DIR) + "/README.md");
  // Each row of the command table: | `dualgrasp CMD ARGS` | what it does |
  const std::regex row(R"(\| `dualgrasp ([a-z]+)((?: [^`]*)?)` \|)");
  const std::regex opt(R"((?:^|[\s\[|])(--[a-z][a-z-]*|-o)\b)");
  int commands = 0;
  for (auto it = std::sregex_iterator(readme.begin(), readme.end(), row); it != std::sregex_iterator(); ++it) {
    const std::string cmd = (*it)[1], args = (*it)[2];
    SCOPED_TRACE(cmd);
    std::set<std::string> in_readme, in_help;
    for (auto o = std::sregex_iterator(args.begin(), args.end(), opt); o != std::sregex_iterator(); ++o)
      in_readme.insert((*o)[1] == "-o" ? std::string("--output") : std::string((*o)[1]));
    const std::string sub = cmd == "bench" ? "bench model" : cmd;
    RunResult h = runDualgrasp(sub + " --help");
    ASSERT_EQ(h.status, 0) << h.err;
    std::istringstream lines(h.out);
    std::string line;
    bool in_options = false;
    while (std::getline(lines, line)) {
      if (line.find("Options:") != std::string::npos) in_options = true;
      if (!in_options) continue;
      std::smatch m;
      static const std::regex first(R"(^\s+(?:-[a-z],)?(--[a-z][a-z-]*|-o))");
      if (std::regex_search(line, m, first) && m[1] != "--help") in_help.insert(m[1]);
    }
    in_help.erase("--help");
    EXPECT_EQ(in_readme, in_help);
    EXPECT_NE(h.out.find("Example: dualgrasp " + cmd), std::string::npos) << h.out;
    ++commands;
  }
  EXPECT_GE(commands, 7);
  // The defaults a user asks about are shown.
  RunResult p = runDualgrasp("plan --help");
  for (const char* d : {"--rolls INT=36", "--points-per-pair INT=16", "--pad-fraction FLOAT=0.1", "--frame TEXT:{file,model}=file"})
    EXPECT_NE(p.out.find(d), std::string::npos) << d << "\n" << p.out;
}

TEST(CliGraspOutput, ModelPrintsItsSize) {
  RunResult r = runDualgrasp("model " + kAssets + "fig1-offcentre-notch.obj");
  ASSERT_EQ(r.status, 0) << r.err;
  // The Fig. 1 prism: x ∈ [−30, 30], y ∈ [−15, 15], z ∈ [−20, 20] (assets/README.md).
  EXPECT_NE(r.out.find("size:      60 x 30 x 40 mm, from (-30, -15, -20) to (30, 15, 20)"), std::string::npos) << r.out;
  RunResult in = runDualgrasp("model " + kAssets + "cube.obj --unit in");
  ASSERT_EQ(in.status, 0) << in.err;
  EXPECT_NE(in.out.find("40 x 40 x 40 in"), std::string::npos) << in.out;
}

TEST(CliGraspOutput, RankByQualityReordersTheSameGrasps) {
  const std::string base = "plan " + kAssets + "fig1-offcentre-notch.obj --gripper robotiq-2f-85 --rolls 12 --json -";
  RunResult t = runDualgrasp(base);
  RunResult q = runDualgrasp(base + " --rank quality");
  ASSERT_EQ(t.status, 0) << t.err;
  ASSERT_EQ(q.status, 0) << q.err;
  const json T = json::parse(t.out), Q = json::parse(q.out);
  ASSERT_EQ(T["grasps"].size(), Q["grasps"].size());
  ASSERT_GT(T["grasps"].size(), 2u);
  std::vector<int> seen(T["grasps"].size(), 0);
  double last = 2;
  for (size_t k = 0; k < Q["grasps"].size(); ++k) {
    const json& g = Q["grasps"][k];
    EXPECT_EQ(g["rank"].get<size_t>(), k);
    const int thesis = g["thesis_rank"].get<int>();
    ++seen[size_t(thesis)];
    // The same grasp as the thesis order's entry, quality included.
    EXPECT_EQ(g["pose"], T["grasps"][size_t(thesis)]["pose"]);
    const double s = g["quality"]["score"].get<double>();
    EXPECT_LE(s, last + 1e-12);
    EXPECT_GE(s, 0.0);
    EXPECT_LE(s, 1.0);
    last = s;
  }
  for (int n : seen) EXPECT_EQ(n, 1);
  for (size_t k = 0; k < T["grasps"].size(); ++k) EXPECT_EQ(T["grasps"][k]["thesis_rank"].get<size_t>(), k);
}
