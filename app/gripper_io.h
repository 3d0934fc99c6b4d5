#pragma once
// Gripper parameters from the command line (DESIGN.md, The gripper): a JSON file, a named
// preset of a real gripper, or defaults that scale with the object. JSON lives here, not in core.
#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "core/gripper.h"

namespace dg::app {

// What the user asked for: --gripper NAME|FILE and --unit mm|cm|m|in (the mesh's length unit).
struct GripperChoice {
  std::string gripper;      // a preset name or a JSON file; empty = defaults scaled to the object
  std::string unit = "mm";  // the mesh's length unit (used with presets and files with "unit")
};

// Adds --gripper and --unit to a subcommand.
void addGripperOptions(CLI::App& cmd, GripperChoice& choice);

// Parses a gripper JSON object. Keys: max_opening, min_opening, finger_length, finger_width,
// finger_thickness, palm_depth, palm_width, pad_length (numbers), optional flange_to_pad (the
// flange → pad-centre distance along the approach; absent or 0: the palm's back face), name and
// unit (mm|cm|m|in). Lengths are in the mesh's unit `mesh_unit` unless "unit" says otherwise, in
// which case they are converted. Throws dg::Error(source, problem) for bad JSON, a missing or
// non-numeric key, an unknown key or unit, and every check of validateGripper.
GripperParams parseGripperJson(const std::string& text, const std::string& source,
                               const std::string& mesh_unit = "mm");

// Gripper files are a few hundred bytes; anything above this is refused unread.
inline constexpr std::uintmax_t kMaxGripperFileBytes = 64 * 1024;

// Reads and parses a gripper file: a regular file (a device, FIFO or socket, also behind a
// symlink, is refused without being read) of at most kMaxGripperFileBytes. dg::Error naming the
// file when missing, not regular, too large or unreadable, and for every parseGripperJson error.
GripperParams readGripperFile(const std::string& path, const std::string& mesh_unit = "mm");

// The gripper for `choice`: a preset when the name is one, otherwise a file; with nothing
// given, defaultGripper(diagonal), and `note` (when not null) receives the line to print.
// Throws dg::Error for a name that is neither a preset nor an existing file.
GripperParams resolveGripper(const GripperChoice& choice, double diagonal,
                             std::string* note = nullptr);

// The parameters as JSON (every key parseGripperJson reads, flange_to_pad as flangeToPad(g), plus
// "unit" when given).
nlohmann::json gripperToJson(const GripperParams& g, const std::string& unit = "");

}  // namespace dg::app
