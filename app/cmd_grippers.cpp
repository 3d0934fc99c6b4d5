// `dualgrasp grippers [--unit U] [--json PATH|-]`: the built-in gripper presets with their
// dimensions and where each number comes from.
#include <cstdio>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "app/gripper_io.h"
#include "app/output.h"

namespace dg::app {

void addGrippersCommand(CLI::App& root) {
  struct Options {
    std::string json;
    std::string unit = "mm";
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = root.add_subcommand("grippers", "List the gripper presets (--gripper NAME) and their sources");
  cmd->add_option("--json", opt->json, "Write the presets as a JSON array to PATH (- for stdout)");
  cmd->add_option("--unit", opt->unit, "Unit to give the lengths in: mm, cm, m or in")
      ->check(CLI::IsMember({"mm", "cm", "m", "in"}))
      ->capture_default_str();
  cmd->footer("Example: dualgrasp grippers --unit in --json presets.json");
  cmd->callback([opt] {
    if (!opt->json.empty()) {
      nlohmann::json all = nlohmann::json::array();
      for (const auto& p : gripperPresets()) {
        nlohmann::json j = gripperToJson(presetGripper(p.name, opt->unit), opt->unit);
        j["source"] = p.source;
        all.push_back(j);
      }
      writeOutput(opt->json, all.dump(2) + "\n");
      if (opt->json == "-") return;
    }
    std::printf("%-16s %8s %8s %8s %8s %8s %8s %8s %8s %8s  (%s)\n", "preset", "max_open", "min_open", "f_len",
                "f_width", "f_thick", "palm_d", "palm_w", "pad_len", "flange", opt->unit.c_str());
    for (const auto& p : gripperPresets()) {
      const GripperParams g = presetGripper(p.name, opt->unit);
      std::printf("%-16s %8.4g %8.4g %8.4g %8.4g %8.4g %8.4g %8.4g %8.4g %8.4g\n", p.name.c_str(), g.max_opening,
                  g.min_opening, g.finger_length, g.finger_width, g.finger_thickness, g.palm_depth, g.palm_width,
                  g.pad_length, flangeToPad(g));
      std::printf("  source: %s\n", p.source.c_str());
    }
    std::printf("flange: distance from the flange (mounting face) to the pad centre, along the approach\n");
  });
}

}  // namespace dg::app
