// The viewer script takes a face or vertex by its name as well as by its id: `hover face G`.
#include <gtest/gtest.h>

#include "viewer/script.h"
#include "core/dual_model.h"
#include "core/error.h"
#include "core/feature_names.h"

using namespace dg;

TEST(ScriptNames, HoverTakesNamesAndIds) {
  const DualModel m = loadDualModel(std::string(DUALGRASP_SOURCE_DIR) + "/assets/fig12-comb.obj");
  const auto cmds = viewer::parseScript("hover face G\nhover face 3\nhover vertex v(2)\nhover face Q\n", "t.txt");
  ASSERT_EQ(cmds.size(), 4u);
  EXPECT_EQ(viewer::scriptFeature(cmds[0], "face", 1, m), findFace(m, "G"));
  EXPECT_EQ(m.faces[size_t(viewer::scriptFeature(cmds[0], "face", 1, m))].name, "G");
  EXPECT_EQ(viewer::scriptFeature(cmds[1], "face", 1, m), 3);
  EXPECT_EQ(m.vertices[size_t(viewer::scriptFeature(cmds[2], "vertex", 1, m))].name, "v(2)");
  EXPECT_THROW(viewer::scriptFeature(cmds[3], "face", 1, m), Error);
}
