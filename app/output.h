#pragma once
// Writing results: whole files or nothing, all of a command's files together (core/output_file.h
// states the policy: regular files only, symlinks refused), and "-" for standard output.
#include <string>
#include <vector>

#include "core/output_file.h"

namespace dg::app {

// Refuses now a path writeOutputs would refuse later (see checkOutputTarget); "" is accepted
// (no output asked for).
void checkOutputPath(const std::string& path);

// Writes content to path atomically; "-" writes to stdout. Throws dg::Error naming the path.
void writeOutput(const std::string& path, const std::string& content);

// All files or none; entries with an empty path are skipped.
void writeOutputs(std::vector<OutputFile> files);

}  // namespace dg::app
