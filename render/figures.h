#pragma once
// The analogues of the thesis figures for the bundled models (assets/), each one image of
// captioned panels (render/figure_layout.h). Same build, same machine -> same pixels. The list
// is figureList(); screenshots/README.md shows them. `dualgrasp figures` writes them as PNGs.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/dual_model.h"
#include "core/gripper.h"
#include "core/planner.h"
#include "render/image.h"
#include "render/renderer.h"

namespace dg::render {

// What the figures share: the renderer, and each bundled model (with the default gripper scaled
// to it, and its plan with every rejected pose) loaded once on first use.
class FigureInputs {
public:
  struct Loaded {
    DualModel model;
    GripperParams gripper;
    std::optional<PlanResult> plan;  // with every rejected pose; made on first use
  };
  // `assets`: file name (e.g. "fig12-comb.obj") → path of each bundled model.
  FigureInputs(Renderer& renderer, std::map<std::string, std::string> assets)
      : renderer(renderer), assets_(std::move(assets)) {}
  Renderer& renderer;
  // The model `name`; throws dg::Error when no bundled model has that file name.
  const Loaded& load(const std::string& name);
  const PlanResult& plan(const std::string& name);

private:
  std::map<std::string, std::string> assets_;
  std::map<std::string, std::unique_ptr<Loaded>> models_;
};

struct FigureSpec {
  const char* file;  // the PNG's file name
  const char* what;  // which thesis figure, on which model
  Image (*make)(FigureInputs&);
};
// Every figure, in file-name order.
const std::vector<FigureSpec>& figureList();

}  // namespace dg::render
