// `dualgrasp figures [--out DIR] [--only TEXT]`: regenerates the analogues of the thesis figures
// for the bundled models (assets/) as PNGs, headless (EGL), each written whole or not at all.
// Same build, same machine -> same bytes. The figures themselves are render/figures.h.
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "core/error.h"
#include "render/context.h"
#include "render/figures.h"
#include "render/image.h"
#include "viewer/viewer.h"

namespace dg::app {

namespace {

namespace fs = std::filesystem;
// The output folder exists (created if missing) and takes files; dg::Error otherwise.
void prepareOutput(const std::string& out) {
  const fs::path dir(out);
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw Error(out, "exists and is not a folder");
  fs::create_directories(dir, ec);
  if (ec) throw Error(out, "cannot create the output folder: " + ec.message());
  if (::access(dir.c_str(), W_OK) != 0) throw Error(out, "the output folder is not writable");
}

}  // namespace

void addFiguresCommand(CLI::App& root) {
  struct Args {
    std::string out = "screenshots", only;
    std::vector<std::string> backends{"egl"};
    bool list = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = root.add_subcommand(
      "figures", "Regenerate the thesis figures for the bundled models as PNGs (headless, EGL)");
  cmd->add_option("--out", a->out, "Folder to write the PNGs to (created if missing)")->capture_default_str();
  cmd->add_option("--only", a->only, "Only the figures whose file name contains this text");
  cmd->add_option("--backend", a->backends, "Context backends to try in order (egl, glfw)")->delimiter(',');
  cmd->add_flag("--list", a->list, "Print the figure files and what each shows, render nothing");
  cmd->footer("Example: dualgrasp figures --out screenshots --only fig1");
  cmd->callback([a] {
    const auto& list = render::figureList();
    if (a->list) {
      for (const render::FigureSpec& f : list) std::cout << f.file << "  " << f.what << "\n";
      return;
    }
    std::vector<const render::FigureSpec*> chosen;
    for (const render::FigureSpec& f : list)
      if (a->only.empty() || std::string(f.file).find(a->only) != std::string::npos) chosen.push_back(&f);
    if (chosen.empty()) throw Error("--only", "'" + a->only + "' matches no figure (see --list)");
    prepareOutput(a->out);
    render::ContextOptions co;
    co.backends = a->backends;
    co.visible = false;
    auto context = render::createContext(co);
    render::Renderer renderer;
    std::map<std::string, std::string> assets;  // file name → path
    for (const std::string& p : viewer::bundledModels()) assets[fs::path(p).filename().string()] = p;
    render::FigureInputs in(renderer, std::move(assets));
    for (const render::FigureSpec* f : chosen) {
      const render::Image img = f->make(in);
      const std::string path = (fs::path(a->out) / f->file).string();
      render::writePng(path, img);
      std::cout << "wrote " << path << "\n";
    }
  });
}

}  // namespace dg::app
