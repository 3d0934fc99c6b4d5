#pragma once
// Jobs files of `snapshot --jobs`: JSON Lines, one snapshot a line, each line an object whose
// keys are the snapshot options (README, "Snapshot batches"). A line that cannot be read is
// reported with its number and the others go on.
#include <cstdint>
#include <string>
#include <vector>

#include "app/snapshot_job.h"

namespace dg::app {

inline constexpr std::uintmax_t kMaxJobsFileBytes = 64u << 20;  // 64 MiB: ~300 000 typical lines
inline constexpr std::size_t kMaxJobLineBytes = 64u << 10;      // one line: 64 KiB

struct JobLine {
  int line = 0;       // 1-based line number in the file
  SnapshotArgs args;  // mesh and output set
};
struct JobLineError {
  int line = 0;
  std::string message;  // one line, without the file and line ("unknown key 'sise'")
};
struct JobsFile {
  std::vector<JobLine> jobs;
  std::vector<JobLineError> errors;
};

// Parses one line's JSON object into snapshot arguments. Throws dg::Error for malformed JSON,
// a value that is not an object, an unknown key, a value of the wrong type, or no "mesh" or
// "output".
SnapshotArgs parseJobLine(const std::string& text);

// Reads `path` (a regular file of at most kMaxJobsFileBytes: a FIFO or device is refused
// unread) and parses every line; blank lines and lines starting with '#' are skipped. Throws
// dg::Error(path, problem) when the file cannot be read or holds no job line at all.
JobsFile readJobsFile(const std::string& path);

}  // namespace dg::app
