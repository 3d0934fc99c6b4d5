// dualgrasp: parallel-jaw grasp synthesis in the dual space of a polyhedral object.
#include <cstdio>
#include <exception>
#include <new>

#include "app/commands.h"
#include "core/error.h"

int main(int argc, char** argv) {
  CLI::App root{"DualGrasp: parallel-jaw grasps on polyhedra from their signed dual models"};
  root.set_version_flag("--version", std::string("dualgrasp ") + DUALGRASP_VERSION);
  root.require_subcommand(1);
  dg::app::addModelCommand(root);
  dg::app::addPlanCommand(root);
  dg::app::addGrippersCommand(root);
  dg::app::addSnapshotCommand(root);
  dg::app::addBenchCommand(root);
  dg::app::addViewCommand(root);
  dg::app::addFiguresCommand(root);
  dg::app::addAnimateCommand(root);
  try {
    root.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return root.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return root.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return root.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, like every other refusal (CLI11 would add a second pointing at --help).
    std::fprintf(stderr, "dualgrasp: %s (see --help)\n", dg::oneLine(e.what()).c_str());
    return 1;
  } catch (const dg::Error& e) {
    std::fprintf(stderr, "dualgrasp: %s\n", dg::oneLine(e.what()).c_str());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "dualgrasp: out of memory\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dualgrasp: internal error: %s\n", dg::oneLine(e.what()).c_str());
    return 2;
  }
  return 0;
}
