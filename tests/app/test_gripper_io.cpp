// Gripper files and presets from the command line: every bad input is a clear dg::Error
// naming the file and the problem; units convert; defaults are announced.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "app/gripper_io.h"
#include "core/error.h"

using namespace dg;

namespace {
const char* kGood = R"({"name": "g1", "max_opening": 80, "min_opening": 5, "finger_length": 40,
  "finger_width": 20, "finger_thickness": 8, "palm_depth": 50, "palm_width": 30, "pad_length": 15})";

std::string errorOf(const std::string& text) {
  try {
    app::parseGripperJson(text, "grip.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}
std::string replaced(std::string s, const std::string& from, const std::string& to) {
  return s.replace(s.find(from), from.size(), to);
}
}  // namespace

TEST(GripperIo, ParsesAGoodFile) {
  const GripperParams g = app::parseGripperJson(kGood, "grip.json");
  EXPECT_EQ(g.name, "g1");
  EXPECT_EQ(g.max_opening, 80);
  EXPECT_EQ(g.palm_width, 30);
  // "unit": "mm" with a mesh in metres converts.
  const GripperParams m = app::parseGripperJson(replaced(kGood, "\"name\"", "\"unit\": \"mm\", \"name\""), "grip.json", "m");
  EXPECT_NEAR(m.max_opening, 0.08, 1e-15);
  EXPECT_NEAR(m.pad_length, 0.015, 1e-15);
  // Round trip through JSON.
  const GripperParams r = app::parseGripperJson(app::gripperToJson(g).dump(), "x.json");
  EXPECT_EQ(r.finger_thickness, g.finger_thickness);
  EXPECT_EQ(flangeToPad(r), flangeToPad(g));
  // flange_to_pad: optional, converted with "unit" like every length.
  const GripperParams f = app::parseGripperJson(replaced(kGood, "\"name\"", "\"flange_to_pad\": 120, \"unit\": \"mm\", \"name\""), "grip.json", "cm");
  EXPECT_NEAR(f.flange_to_pad, 12.0, 1e-12);
  EXPECT_NEAR(flangeToPad(f), 12.0, 1e-12);
}

TEST(GripperIo, BadFilesAreClearErrors) {
  EXPECT_NE(errorOf(replaced(kGood, "\"palm_depth\": 50,", "")).find("grip.json: missing gripper key 'palm_depth'"), std::string::npos);
  EXPECT_NE(errorOf(replaced(kGood, "\"finger_width\": 20", "\"finger_width\": -20")).find("finger_width is negative"), std::string::npos);
  EXPECT_NE(errorOf(replaced(kGood, "\"max_opening\": 80", "\"max_opening\": 4")).find("max_opening (4) is smaller than min_opening (5)"), std::string::npos);
  EXPECT_NE(errorOf(replaced(kGood, "\"pad_length\": 15", "\"pad_length\": \"15\"")).find("must be a number"), std::string::npos);
  EXPECT_NE(errorOf(replaced(kGood, "\"name\"", "\"colour\": 1, \"name\"")).find("unknown gripper key 'colour'"), std::string::npos);
  EXPECT_NE(errorOf(replaced(kGood, "\"name\"", "\"unit\": \"yd\", \"name\"")).find("unknown length unit 'yd'"), std::string::npos);
  EXPECT_NE(errorOf("{\"max_opening\": ").find("not valid JSON"), std::string::npos);
  EXPECT_NE(errorOf("[1, 2]").find("one JSON object"), std::string::npos);
  EXPECT_THROW(app::readGripperFile("/nonexistent/grip.json"), Error);
  EXPECT_NE(errorOf(replaced(kGood, "\"name\"", "\"flange_to_pad\": \"x\", \"name\"")).find("flange_to_pad"), std::string::npos);
  EXPECT_NE(errorOf(replaced(kGood, "\"name\"", "\"flange_to_pad\": 1, \"name\"")).find("in front of the palm face"), std::string::npos);
}

TEST(GripperIo, ResolvesPresetsFilesAndDefaults) {
  app::GripperChoice c;
  std::string note;
  const GripperParams d = app::resolveGripper(c, 10.0, &note);
  EXPECT_EQ(d.name, "default");
  EXPECT_NE(note.find("defaults scaled to the object"), std::string::npos);
  c.gripper = "robotiq-2f-85";
  c.unit = "m";
  EXPECT_NEAR(app::resolveGripper(c, 10.0).max_opening, 0.085, 1e-15);
  c.gripper = "robotiq-9f-999";
  try {
    app::resolveGripper(c, 10.0);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("neither a gripper preset"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("franka-hand"), std::string::npos);
  }
  const auto path = std::filesystem::temp_directory_path() / "dg_test_gripper_io.json";
  { std::ofstream(path) << kGood; }
  c.gripper = path.string();
  c.unit = "mm";
  EXPECT_EQ(app::resolveGripper(c, 10.0).finger_length, 40);
  std::filesystem::remove(path);
}
