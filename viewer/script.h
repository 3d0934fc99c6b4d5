#pragma once
// `dualgrasp view --script FILE`: one command per line, run in the real window (tests, demos).
//   open PATH | pair K | next-pair | prev-pair | point K | next-point | roll DEG | next-roll |
//   hover face|vertex|edge K (a face or vertex also by name: hover face G) | hover none | toggle NAME [on|off] | run-planner | cancel-planner |
//   wait-frames N | screenshot PATH | screenshot-ids PATH | camera AZ EL | fit |
//   expect-error TEXT | expect-no-error | expect-faces N | expect-valid | quit |
//   start-planner | wait-planner | bench-frames N orbit|hover|pick|ui|origin [profile] | msaa auto|1|2|4|8 |
//   open-async PATH | wait-load | cancel-load | expect-loading | orbit DX DY |
//   rotation-mode turntable|arcball | expect-rotation-mode turntable|arcball |
//   filter valid|set ch|d|s|face F|none (F a face name or id; each adds to the filter, none clears) |
//   print-step (prints one `step pair=K fi= fj= point= roll= verdict=` line on stdout; verdict:
//   valid or the first failing reason) | expect-title TEXT |
//   tap right|left|up|down|n|[|]|pagedown|pageup|shift+right|shift+left (a key press and
//   release before the next frame) |
//   origin X Y Z | origin centroid (the dualization origin, §3.2: file frame and units) |
//   drag-origin DX DY [axis] [hold] (a drag of the origin's handle by DX, DY pixels; axis: as
//   with Shift held; hold: the button stays down, the next drag-origin goes on from the same
//   press) | wait-origin (until the origin worker is idle and its last outcome shown) |
//   expect-sign FACE +|- |
//   print-origin (one `origin x= y= z= shift= plus= minus= ch= d= s=` line on stdout) |
//   print-layout (`layout window W H`, `layout card X Y W H` and one `layout legend V X0 Y0 X1 Y1`
//   per view whose legend panel shows; window coordinates) |
//   presenter on|off | palette standard|high-contrast | zoom real|dual FACTOR (> 1 closer; 1 fits) |
//   lesson FILE | lesson-next | lesson-prev | lesson-step K | expect-lesson-step K | close-lesson |
//   mode 2d|3d (the 2-D mode of a polygon file, or the 3-D view of its prism) |
//   hover-at X Y | hover-at none (the cursor put at window coordinates X, Y: picked as the mouse
//   would be) | print-hover (one `hover kind=face|vertex|edge|none id=K name=N` line on stdout) |
//   print-lesson (one `lesson step=K/N window=W,H caption_box=X,Y,W,H caption_text=X,Y,W,H` line:
//   window coordinates of the caption as laid out in the last frame)
// The lesson commands wait (frames drawn) until the step they ask for has run and its
// transition has ended, as does every command after them.
// `open` waits for the file to load (frames are drawn meanwhile) and fails when it does not;
// `open-async` goes on at once, `wait-load` waits and prints one `load NAME status= seconds=
// frames= faces=` line on stdout
// (frames: drawn while it loaded; faces: of the model shown after it).
// A line starting with "!" expects its command to fail (e.g. "! open missing.obj"). Blank lines
// and lines starting with "#" are skipped.
#include <cstdint>
#include <string>
#include <vector>

namespace dg {
struct DualModel;
}

namespace dg::viewer {

struct ScriptCommand {
  int line = 0;             // 1-based line in the script
  bool expect_fail = false; // the line began with "!"
  std::string verb;
  std::vector<std::string> args;  // the rest split on blanks; `open`, `screenshot*` and
                                  // `expect-error` keep the rest of the line as one argument
  std::string text;         // the line as written (messages)
};

// Parses a whole script. Throws dg::Error(source, "line N: ...") for an unknown command or a
// wrong number of arguments, so a bad script fails before the window opens.
std::vector<ScriptCommand> parseScript(const std::string& text, const std::string& source);

inline constexpr std::uintmax_t kMaxScriptBytes = 1 << 20;

// Reads and parses a script file: a regular file of at most kMaxScriptBytes (dg::Error naming
// the file when missing, not regular, too large or unreadable).
std::vector<ScriptCommand> readScript(const std::string& path);

// Parses an integer / a finite number argument; throws dg::Error("line N", ...) otherwise.
int scriptInt(const ScriptCommand& c, size_t arg);
// A face or vertex (`kind` "face" / "vertex") by name (B, v(3)), an edge by its faces' names
// ("F/G" either way round, core/feature_names.h edgeLabel), or any of them by id.
int scriptFeature(const ScriptCommand& c, const std::string& kind, size_t arg, const DualModel& model);
double scriptNumber(const ScriptCommand& c, size_t arg);

}  // namespace dg::viewer
