#include "app/gripper_io.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/input_file.h"

namespace dg::app {

namespace {


bool isPreset(const std::string& name) {
  for (const auto& p : gripperPresets())
    if (p.name == name) return true;
  return false;
}

}  // namespace

void addGripperOptions(CLI::App& cmd, GripperChoice& choice) {
  std::string presets;
  for (const auto& p : gripperPresets()) presets += (presets.empty() ? "" : ", ") + p.name;
  cmd.add_option("--gripper", choice.gripper,
                 "gripper preset (" + presets + ") or JSON file; default: scaled to the object");
  cmd.add_option("--unit", choice.unit, "length unit of the mesh: mm, cm, m or in")
      ->check(CLI::IsMember({"mm", "cm", "m", "in"}))
      ->capture_default_str();
}

GripperParams parseGripperJson(const std::string& text, const std::string& source,
                               const std::string& mesh_unit) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // out_of_range (a number like 1e400) as well as parse_error; without the library's tag.
    std::string what = e.what();
    if (const auto p = what.find("] "); what.rfind("[json.exception", 0) == 0 && p != std::string::npos)
      what = what.substr(p + 2);
    throw Error(source, "not valid JSON: " + what);
  }
  if (!j.is_object()) throw Error(source, "a gripper file must hold one JSON object");
  GripperParams g;
  g.name = std::filesystem::path(source).stem().string();
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    bool known = k == "name" || k == "unit" || k == "flange_to_pad";
    for (const auto& key : gripperLengths()) known = known || k == key.key;
    if (!known) throw Error(source, "unknown gripper key '" + k + "'");
  }
  for (const auto& key : gripperLengths()) {
    if (!j.contains(key.key)) throw Error(source, std::string("missing gripper key '") + key.key + "'");
    const auto& v = j.at(key.key);
    if (!v.is_number())
      throw Error(source, std::string("gripper key '") + key.key + "' must be a number");
    g.*(key.member) = v.get<double>();
    if (!std::isfinite(g.*(key.member)))
      throw Error(source, std::string("gripper key '") + key.key + "' must be a finite number");
  }
  if (j.contains("flange_to_pad")) {  // optional: 0 or absent means the palm's back face
    if (!j["flange_to_pad"].is_number()) throw Error(source, "gripper key 'flange_to_pad' must be a number");
    g.flange_to_pad = j["flange_to_pad"].get<double>();
  }
  if (j.contains("name")) {
    if (!j["name"].is_string()) throw Error(source, "gripper key 'name' must be a string");
    g.name = j["name"].get<std::string>();
  }
  if (j.contains("unit")) {
    if (!j["unit"].is_string()) throw Error(source, "gripper key 'unit' must be a string");
    const std::string unit = j["unit"].get<std::string>();
    double file_mm, mesh_mm;
    try {
      file_mm = millimetresPerUnit(unit);
      mesh_mm = millimetresPerUnit(mesh_unit);
    } catch (const Error& e) {
      throw Error(source, e.what());
    }
    g = scaledGripper(g, file_mm / mesh_mm);
  }
  validateGripper(g, source);
  return g;
}

GripperParams readGripperFile(const std::string& path, const std::string& mesh_unit) {
  // A regular file of bounded size: a FIFO or /dev/zero behind the name is refused unread.
  return parseGripperJson(readRegularFile(path, kMaxGripperFileBytes, "gripper file"), path, mesh_unit);
}

GripperParams resolveGripper(const GripperChoice& choice, double diagonal, std::string* note) {
  if (choice.gripper.empty()) {
    GripperParams g = defaultGripper(diagonal);
    if (note) *note = "no --gripper given; using defaults scaled to the object: " + describeGripper(g);
    return g;
  }
  if (isPreset(choice.gripper)) return presetGripper(choice.gripper, choice.unit);
  std::error_code ec;
  if (std::filesystem::exists(choice.gripper, ec)) return readGripperFile(choice.gripper, choice.unit);
  std::string known;
  for (const auto& p : gripperPresets()) known += (known.empty() ? "" : ", ") + p.name;
  throw Error(choice.gripper, "neither a gripper preset (" + known + ") nor an existing file");
}

nlohmann::json gripperToJson(const GripperParams& g, const std::string& unit) {
  nlohmann::json j;
  j["name"] = g.name;
  for (const auto& key : gripperLengths()) j[key.key] = g.*(key.member);
  j["flange_to_pad"] = flangeToPad(g);
  if (!unit.empty()) j["unit"] = unit;
  return j;
}

}  // namespace dg::app
