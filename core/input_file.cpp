#include "core/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core/error.h"

namespace dg {

std::string describeBytes(std::uintmax_t bytes) {
  char buf[48];
  if (bytes >= (std::uintmax_t(1) << 30) && bytes % (std::uintmax_t(1) << 30) == 0)
    std::snprintf(buf, sizeof buf, "%ju GiB", bytes >> 30);
  else if (bytes >= (std::uintmax_t(1) << 20) && bytes % (std::uintmax_t(1) << 20) == 0)
    std::snprintf(buf, sizeof buf, "%ju MiB", bytes >> 20);
  else if (bytes >= 1024 && bytes % 1024 == 0)
    std::snprintf(buf, sizeof buf, "%ju KiB", bytes >> 10);
  else
    std::snprintf(buf, sizeof buf, "%ju bytes", bytes);
  return buf;
}

std::string readRegularFile(const std::string& path, std::uintmax_t max_bytes, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT || errno == ENOTDIR) throw Error(path, what + " not found");
    throw Error(path, "cannot open the " + what + ": " + std::strerror(errno));
  }
  if (S_ISDIR(st.st_mode)) throw Error(path, "is a directory, not a " + what);
  if (!S_ISREG(st.st_mode)) throw Error(path, "not a regular file (a device, FIFO or socket), refused as " + what);
  // O_NONBLOCK: should the path have been swapped for a FIFO since stat, open must not wait.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw Error(path, "cannot open the " + what + ": " + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode))
    throw Error(path, "not a regular file (a device, FIFO or socket), refused as " + what);
  const std::uintmax_t size = std::uintmax_t(st.st_size);
  if (size > max_bytes)
    throw Error(path, what + " too large: " + describeBytes(size) + " (limit " + describeBytes(max_bytes) + ")");
  std::string text(size, '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw Error(path, "cannot read the " + what + ": " + std::strerror(errno));
    if (n == 0) break;  // shrank while reading: take what is there
    got += std::size_t(n);
  }
  text.resize(got);
  return text;
}

}  // namespace dg
