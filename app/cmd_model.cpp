// `dualgrasp model FILE [--json PATH|-] [--rest K] [--body K]`: build the object model and its
// signed dual, print a summary, optionally write the dualgrasp.model/1 document.
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "app/model_json.h"
#include "app/output.h"
#include "app/plan_json.h"
#include "core/dual_model.h"

namespace dg::app {

void addModelCommand(CLI::App& root) {
  struct Args {
    std::string file, json, unit = "mm";
    int rest = -1, body = -1;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = root.add_subcommand("model", "Build the object model and its signed dual model");
  cmd->add_option("FILE", args->file, "Mesh file (OBJ, STL, PLY, OFF, glTF/glb)")->required();
  cmd->add_option("--json", args->json, "Write the dualgrasp.model/1 document to PATH (- for stdout)");
  cmd->add_option("--rest", args->rest, "Face id the object rests on (default: the stable hull facet with the lowest centroid)");
  cmd->add_option("--body", args->body, "Which closed body of the file to use (default: the largest)");
  cmd->add_option("--unit", args->unit, "Length unit of the mesh, for the printed size: mm, cm, m or in")
      ->check(CLI::IsMember({"mm", "cm", "m", "in"}))
      ->capture_default_str();
  cmd->footer("Example: dualgrasp model part.stl --json part.model.json");
  cmd->callback([args] {
    ModelOptions opt;
    opt.rest_face = args->rest;
    opt.body = args->body;
    DualModel m = loadDualModel(args->file, opt);
    printPrecisionWarning(m);
    Json j;
    if (!args->json.empty()) j = modelJson(m);  // validated before anything is printed
    if (args->json != "-") std::cout << modelSummary(m) << "  size:      " << sizeLine(m, args->unit) << "\n";
    if (!args->json.empty()) writeOutput(args->json, j.dump(1) + "\n");
  });
}

}  // namespace dg::app
