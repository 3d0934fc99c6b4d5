// The thesis objects carry the thesis's names (core/feature_names.h): Fig. 1's faces A–J and
// vertices v(1)–v(16) as its printed vertex list gives them, Fig. 12's horizontal faces A–F with
// the signs of §6.1; names and ids are accepted alike; bad declarations are refused by file.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>

#include "core/dual_model.h"
#include "core/error.h"
#include "core/feature_names.h"

using namespace dg;
namespace fs = std::filesystem;

namespace {
const std::string kAssets = std::string(DUALGRASP_SOURCE_DIR) + "/assets/";

std::set<std::string> faceNames(const DualModel& m, const Vertex& v) {
  std::set<std::string> s;
  for (int f : v.faces) s.insert(m.faces[size_t(f)].name);
  return s;
}
}  // namespace

TEST(FeatureNames, Fig1VerticesAreTheThesisVertexList) {
  // §3.1.1, Fig. 1 "VERTEX LIST": the faces meeting at v(1) … v(16).
  const std::map<std::string, std::set<std::string>> thesis = {
      {"v(1)", {"A", "I", "H"}},  {"v(2)", {"A", "H", "B"}},  {"v(3)", {"A", "B", "E"}},
      {"v(4)", {"A", "E", "F"}},  {"v(5)", {"A", "F", "G"}},  {"v(6)", {"A", "G", "C"}},
      {"v(7)", {"A", "C", "D"}},  {"v(8)", {"A", "D", "I"}},  {"v(9)", {"J", "I", "H"}},
      {"v(10)", {"J", "H", "B"}}, {"v(11)", {"J", "B", "E"}}, {"v(12)", {"J", "E", "F"}},
      {"v(13)", {"J", "F", "G"}}, {"v(14)", {"J", "G", "C"}}, {"v(15)", {"J", "C", "D"}},
      {"v(16)", {"J", "D", "I"}}};
  for (const char* file : {"fig1-offcentre-notch.obj", "fig1-centred-notch.obj"}) {
    SCOPED_TRACE(file);
    const DualModel m = loadDualModel(kAssets + file);
    ASSERT_EQ(m.vertices.size(), 16u);
    std::set<std::string> seen;
    for (const Vertex& v : m.vertices) {
      ASSERT_TRUE(thesis.count(v.name)) << "vertex named '" << v.name << "'";
      EXPECT_EQ(faceNames(m, v), thesis.at(v.name)) << v.name;
      seen.insert(v.name);
      EXPECT_EQ(findVertex(m, v.name), &v - m.vertices.data());
    }
    EXPECT_EQ(seen.size(), 16u);
    // B and C: distinct faces of one plane (§3.1.1 note), both +.
    const int b = findFace(m, "B"), c = findFace(m, "C");
    ASSERT_GE(b, 0);
    ASSERT_GE(c, 0);
    EXPECT_NE(b, c);
    EXPECT_LT((m.faces[size_t(b)].dual - m.faces[size_t(c)].dual).norm(), 1e-12 * m.faces[size_t(b)].dual.norm());
  }
}

TEST(FeatureNames, CombHorizontalFacesAreFig12sAToF) {
  // Fig. 12 / §6.1: A top … F bottom, signs A+ B- C+ D+ E- F+ (the asset's z = 25 … -25).
  const DualModel m = loadDualModel(kAssets + "fig12-comb.obj");
  const std::map<std::string, std::pair<double, int>> thesis = {
      {"A", {25, +1}}, {"B", {15, -1}}, {"C", {5, +1}}, {"D", {-5, +1}}, {"E", {-15, -1}}, {"F", {-25, +1}}};
  for (const auto& [name, zs] : thesis) {
    const int f = findFace(m, name);
    ASSERT_GE(f, 0) << name;
    const Face& F = m.faces[size_t(f)];
    // The face's plane z = const in the file frame: its normal is ±z there.
    const Vec3 n_file = m.frame.directionToFile(F.normal);
    EXPECT_NEAR(std::abs(n_file.z()), 1.0, 1e-12) << name;
    const Vec3 p_file = m.frame.toFile(m.vertices[size_t(F.loops[0][0])].position);
    EXPECT_NEAR(p_file.z(), zs.first, 1e-9) << name;
    EXPECT_EQ(F.sign, zs.second) << name;
  }
  // Every face has a distinct name; every vertex v(1)..v(24).
  std::set<std::string> names;
  for (const Face& f : m.faces) names.insert(f.name);
  EXPECT_EQ(names.size(), m.faces.size());
  for (const Vertex& v : m.vertices) EXPECT_EQ(v.name.rfind("v(", 0), 0u) << v.name;
}

TEST(FeatureNames, IdsAndNamesBothFindAFeature) {
  const DualModel m = loadDualModel(kAssets + "fig12-comb.obj");
  const int g = findFace(m, "G");
  ASSERT_GE(g, 0);
  EXPECT_EQ(findFace(m, std::to_string(g)), g);
  EXPECT_EQ(findFace(m, "f" + std::to_string(g)), g);
  EXPECT_EQ(findFace(m, "Q"), -1);
  EXPECT_EQ(findFace(m, "f999"), -1);
  EXPECT_EQ(findVertex(m, "v3"), 3);
  EXPECT_GE(findVertex(m, "v(3)"), 0);
  EXPECT_EQ(findVertex(m, "v(99)"), -1);
  // A model without declared names keeps A, B, … by id and unnamed vertices.
  const DualModel cube = loadDualModel(kAssets + "cube.obj");
  EXPECT_EQ(cube.faces[0].name, "A");
  EXPECT_TRUE(cube.vertices[0].name.empty());
  EXPECT_EQ(vertexLabel(cube, 2), "v2");
}

TEST(FeatureNames, BadDeclarationsAreRefusedNamingTheFile) {
  std::random_device rd;
  const fs::path dir = fs::temp_directory_path() / ("dg_names_" + std::to_string(rd()));
  fs::create_directories(dir);
  const std::string tet = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
  auto write = [&](const std::string& name, const std::string& text) {
    const fs::path p = dir / name;
    std::ofstream(p) << text;
    return p.string();
  };
  const std::string dup = write("dup.obj", "#@face-names groups\n" + tet +
                                               "g A\nf 1 3 2\ng B\nf 1 2 4\ng A\nf 1 4 3\ng C\nf 2 3 4\n");
  const std::string sign = write("sign.obj", "#@vertex-names p q+ r s\n" + tet + "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  const std::string many = write("many.obj", "#@vertex-names a b c d e\n" + tet + "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  const std::string good = write("good.obj", "#@face-names groups\n#@vertex-names p q r s\n" + tet +
                                                 "g Base\nf 1 3 2\ng Front\nf 1 2 4\ng Side\nf 1 4 3\ng Slope\nf 2 3 4\n");
  for (const std::string& bad : {dup, sign, many}) {
    try {
      readFeatureNames(bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  const DualModel m = loadDualModel(good);
  std::set<std::string> names;
  for (const Face& f : m.faces) names.insert(f.name);
  EXPECT_EQ(names, (std::set<std::string>{"Base", "Front", "Side", "Slope"}));
  // The slope x + y + z = 1 carries the name of the group that holds it.
  const int slope = findFace(m, "Slope");
  ASSERT_GE(slope, 0);
  const Vec3 n = m.frame.directionToFile(m.faces[size_t(slope)].normal);
  EXPECT_NEAR(n.x(), 1 / std::sqrt(3.0), 1e-9);
  const int p = findVertex(m, "p");
  ASSERT_GE(p, 0);
  EXPECT_LT(m.frame.toFile(m.vertices[size_t(p)].position).norm(), 1e-12);
  std::error_code ec;
  fs::remove_all(dir, ec);
}
