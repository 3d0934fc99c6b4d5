#pragma once
// Each subcommand lives in its own app/cmd_*.cpp and registers itself on the root CLI11 app.
// A registered callback throws dg::Error for a user-facing failure; main prints it as one line.
#include <CLI/CLI.hpp>

namespace dg::app {

void addModelCommand(CLI::App& root);
void addPlanCommand(CLI::App& root);
void addGrippersCommand(CLI::App& root);  // dualgrasp grippers: list the presets
void addSnapshotCommand(CLI::App& root);
void addBenchCommand(CLI::App& root);     // dualgrasp bench model: import vs build time, memory
void addViewCommand(CLI::App& root);  // dualgrasp view: the interactive viewer
void addFiguresCommand(CLI::App& root);  // dualgrasp figures: the thesis figures as PNGs
void addAnimateCommand(CLI::App& root);  // dualgrasp animate: a PNG sequence and an animated WebP

}  // namespace dg::app
