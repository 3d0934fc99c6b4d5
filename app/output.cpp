#include "app/output.h"

namespace dg::app {

void checkOutputPath(const std::string& path) {
  if (!path.empty()) checkOutputTarget(path);
}

void writeOutput(const std::string& path, const std::string& content) {
  writeFilesTogether({OutputFile{path, content, {}}});
}

void writeOutputs(std::vector<OutputFile> files) {
  std::erase_if(files, [](const OutputFile& f) { return f.path.empty(); });
  writeFilesTogether(files);
}

}  // namespace dg::app
