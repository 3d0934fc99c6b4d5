#pragma once
// Reading a whole input file without trusting what the path names: a device, a FIFO or a
// socket (directly or through a symlink) is refused before a byte is read, and so is a file
// larger than the caller's limit, so no input can block the process or grow its memory unbounded.
#include <cstdint>
#include <string>

namespace dg {

// Reads the regular file `path` whole. Throws dg::Error(path, problem) when it is missing, a
// directory, not a regular file (checked on the opened descriptor, so a FIFO is never waited
// on), larger than `max_bytes` (the message states the limit), or unreadable. `what` names the
// kind of file in messages ("gripper file", "script").
std::string readRegularFile(const std::string& path, std::uintmax_t max_bytes, const std::string& what);

// "1.5 MiB"-style size for messages.
std::string describeBytes(std::uintmax_t bytes);

}  // namespace dg
