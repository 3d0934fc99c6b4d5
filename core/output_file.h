#pragma once
// Writing output files so that nothing but the regular files asked for is touched: every file
// goes to a new temporary beside its target, and only when all of a command's files are complete
// are they renamed onto their targets; on any failure every temporary is removed and no target
// changes. A target that exists must be a regular file: devices, FIFOs, sockets and directories
// are refused, and so is a symbolic link (it is neither followed nor replaced; name the file it
// points to instead).
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace dg {

struct OutputFile {
  std::string path;     // "-" for standard output (written after every file is in place)
  std::string content;
  // When set, produces the content instead (streamed to the temporary, never held whole);
  // an exception it throws fails the whole set.
  std::function<void(std::ostream&)> produce;
};

// Throws dg::Error(path, problem) when `path` cannot be an output: an existing symlink,
// directory or non-regular file, a folder that does not exist or is not writable, or an empty
// name. Call it before the work so that a bad path fails at once; writeFilesTogether checks again.
void checkOutputTarget(const std::string& path);

// Writes every file, all or none (see above). Two entries naming the same path are refused.
// Throws dg::Error naming the path that failed.
void writeFilesTogether(const std::vector<OutputFile>& files);

}  // namespace dg
