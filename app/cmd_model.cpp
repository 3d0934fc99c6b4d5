// `dualgrasp model FILE [--json PATH|-] [--no-vertex-lists] [--rest K] [--body K]`: build the
// object model and its signed dual, print a summary, optionally write the dualgrasp.model/1
// document (streamed, so a million-face model is never held as a JSON tree).
#include <iostream>
#include <memory>
#include <optional>

#include "app/commands.h"
#include "app/limits.h"
#include "app/model_json.h"
#include "app/output.h"
#include "app/plan_json.h"
#include "app/progress.h"
#include "core/dual_model.h"

namespace dg::app {

void addModelCommand(CLI::App& root) {
  struct Args {
    std::string file, json, unit = "mm";
    std::optional<int> rest, body;
    bool no_vertex_lists = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = root.add_subcommand("model", "Build the object model and its signed dual model");
  cmd->add_option("FILE", args->file, "Mesh file (OBJ, STL, PLY, OFF, glTF/glb)")->required();
  cmd->add_option("--json", args->json, "Write the dualgrasp.model/1 document to PATH (- for stdout)");
  cmd->add_flag("--no-vertex-lists", args->no_vertex_lists,
                "Leave the per-vertex lists (\"vertices\", \"edges\") out of the JSON");
  cmd->add_option("--rest", args->rest, "Face id the object rests on (default: the stable hull facet with the lowest centroid)");
  cmd->add_option("--body", args->body, "Which closed body of the file to use (default: the largest)");
  cmd->add_option("--unit", args->unit, "Length unit of the mesh, for the printed size: mm, cm, m or in")
      ->check(CLI::IsMember({"mm", "cm", "m", "in"}))
      ->capture_default_str();
  cmd->footer("Example: dualgrasp model part.stl --json part.model.json");
  cmd->callback([args] {
    ModelOptions opt;
    opt.rest_face = idOption("--rest", args->rest);
    opt.body = idOption("--body", args->body);
    checkOutputPath(args->json);
    StageProgress progress(args->file);
    progress.stage("reading and building the model");
    DualModel m = loadDualModel(args->file, opt);
    printPrecisionWarning(m);
    if (!args->json.empty()) requireFiniteModel(m);  // validated before anything is printed
    ModelJsonOptions jo;
    jo.vertex_lists = !args->no_vertex_lists;
    progress.stage("writing the JSON");
    if (!args->json.empty())
      writeOutputs({{args->json, {}, [&](std::ostream& out) { writeModelJson(out, m, jo); }}});
    progress.finish();
    if (args->json != "-") std::cout << modelSummary(m) << "  size:      " << sizeLine(m, args->unit) << "\n";
  });
}

}  // namespace dg::app
