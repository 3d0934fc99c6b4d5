// `dualgrasp view [FILE] [--script FILE] [--lesson FILE] [--gripper G] [--unit U] [--size WxH] [--no-settings]`:
// the interactive viewer (viewer/viewer.h). With --script the commands run in the real window
// and the exit status says whether every one met its expectation.
#include <cstdlib>
#include <memory>
#include <regex>

#include "app/commands.h"
#include "app/gripper_io.h"
#include "app/plan_json.h"
#include "viewer/viewer.h"
#include "core/error.h"

namespace dg::app {

void addViewCommand(CLI::App& root) {
  struct Args {
    viewer::ViewerOptions o;
    std::string size, ui_scale;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = root.add_subcommand("view", "Interactive viewer: real and dual views, planner, step and validity panels");
  cmd->add_option("FILE", a->o.file, "Mesh file to open");
  cmd->add_option("--script", a->o.script, "Run the commands in FILE (one per line) in the window, then exit");
  cmd->add_option("--lesson", a->o.lesson, "Open the lesson FILE (docs/LESSONS.md) at its first step");
  cmd->add_flag("--presenter", a->o.presenter, "Presenter mode: full screen, panels hidden, caption, verdict and hovered feature in large type (F5)");
  cmd->add_option("--ui-scale", a->ui_scale, "Size of the type and controls, 1 to 3 (default: the settings file's ui_scale, else 1)");
  cmd->add_option("--palette", a->o.palette, "Scene colours: standard or high-contrast (default: the settings file's)");
  cmd->add_option("--gripper", a->o.gripper, "Gripper preset or JSON file (default: scaled to the object)");
  cmd->add_option("--unit", a->o.unit, "The mesh's length unit: mm, cm, m, in");
  cmd->add_option("--size", a->size, "Window size WxH (screen coordinates)");
  cmd->add_option("--settings", a->o.settings_file, "Settings file (default: $XDG_CONFIG_HOME/dualgrasp/settings.ini)");
  cmd->add_flag("--no-settings", a->o.no_settings, "Neither read nor write the settings file");
  cmd->footer("Example: dualgrasp view assets/fig1-offcentre-notch.obj --gripper robotiq-2f-85");
  cmd->callback([a] {
    if (!a->size.empty()) {
      std::smatch m;
      static const std::regex re(R"(^\s*(\d{2,5})\s*[xX]\s*(\d{2,5})\s*$)");
      if (!std::regex_match(a->size, m, re)) throw Error("--size", "expected WxH (e.g. 1600x900), got '" + a->size + "'");
      a->o.width = std::stoi(m[1]);
      a->o.height = std::stoi(m[2]);
    }
    if (!a->ui_scale.empty()) {
      const std::optional<float> s = viewer::parseUiScale(a->ui_scale);
      if (!s) throw Error("--ui-scale", "expected a number from 1 to 3, got '" + a->ui_scale + "'");
      a->o.ui_scale = *s;
    }
    if (!a->o.palette.empty() && !viewer::parsePalette(a->o.palette))
      throw Error("--palette", "expected standard or high-contrast, got '" + a->o.palette + "'");
    const char* display = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    if ((!display || !*display) && (!wayland || !*wayland))
      throw Error("view", "no display (DISPLAY is not set): run it on a desktop, or under `xvfb-run -a`");
    a->o.resolve_gripper = [](const std::string& gripper, const std::string& unit, double diagonal,
                              std::string* note) {
      return resolveGripper(GripperChoice{gripper, unit}, diagonal, note);
    };
    a->o.no_grasp_hints = noGraspHints;
    const int status = viewer::runViewer(a->o);
    if (status != 0) throw Error("view", "the script did not meet its expectations (see the lines above)");
  });
}

}  // namespace dg::app
