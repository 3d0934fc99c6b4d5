#include "core/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <streambuf>

#include "core/error.h"

namespace dg {
namespace {

namespace fs = std::filesystem;

std::string folderOf(const std::string& path) {
  const fs::path dir = fs::path(path).parent_path();
  return dir.empty() ? std::string(".") : dir.string();
}

// Removes the temporaries it holds unless released (after the renames).
struct Temporaries {
  std::vector<std::string> paths;
  ~Temporaries() {
    for (const std::string& p : paths) ::unlink(p.c_str());
  }
};

void writeAll(int fd, const std::string& content, const std::string& path) {
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw Error(path, std::string("write failed: ") + std::strerror(n < 0 ? errno : ENOSPC));
    done += std::size_t(n);
  }
}

// An ostream's buffer over a file descriptor; write errors surface as an Error on flush.
class FdBuf : public std::streambuf {
public:
  FdBuf(int fd, const std::string& path) : fd_(fd), path_(path) { setp(buf_, buf_ + sizeof buf_); }
  void finish() {
    flushBuffer();
  }

protected:
  int_type overflow(int_type c) override {
    flushBuffer();
    if (c != traits_type::eof()) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override {
    flushBuffer();
    return 0;
  }

private:
  void flushBuffer() {
    writeAll(fd_, std::string(pbase(), std::size_t(pptr() - pbase())), path_);
    setp(buf_, buf_ + sizeof buf_);
  }
  int fd_;
  std::string path_;
  char buf_[1 << 16];
};

}  // namespace

void checkOutputTarget(const std::string& path) {
  if (path == "-") return;
  if (path.empty()) throw Error("output path", "empty");
  if (fs::path(path).filename().empty() || path.back() == '/') throw Error(path, "names a folder, not a file");
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0) {
    if (S_ISLNK(st.st_mode))
      throw Error(path, "is a symbolic link; outputs are not written through links (name the target file)");
    if (S_ISDIR(st.st_mode)) throw Error(path, "is a directory");
    if (!S_ISREG(st.st_mode)) throw Error(path, "is not a regular file (a device, FIFO or socket); refused as output");
  } else if (errno != ENOENT) {
    throw Error(path, std::string("cannot write: ") + std::strerror(errno));
  }
  const std::string dir = folderOf(path);
  struct stat ds {};
  if (::stat(dir.c_str(), &ds) != 0 || !S_ISDIR(ds.st_mode)) throw Error(path, "folder " + dir + " does not exist");
  if (::access(dir.c_str(), W_OK) != 0) throw Error(path, "folder " + dir + " is not writable");
}

void writeFilesTogether(const std::vector<OutputFile>& files) {
  std::set<std::string> seen;
  for (const OutputFile& f : files) {
    checkOutputTarget(f.path);
    if (f.path != "-" && !seen.insert(fs::absolute(f.path).lexically_normal().string()).second)
      throw Error(f.path, "given for two outputs");
  }
  Temporaries temps;
  std::vector<std::pair<std::string, std::string>> renames;  // temporary -> target
  for (const OutputFile& f : files) {
    if (f.path == "-") continue;
    const fs::path target(f.path);
    const std::string base = folderOf(f.path) + "/." + target.filename().string() + ".tmp" + std::to_string(::getpid());
    int fd = -1;
    std::string tmp;
    // O_EXCL | O_NOFOLLOW: a name planted beforehand (a link, a FIFO) is never written through.
    for (int k = 0; k < 100 && fd < 0; ++k) {
      tmp = base + (k ? "." + std::to_string(k) : std::string());
      fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
      if (fd < 0 && errno != EEXIST) throw Error(f.path, std::string("cannot write: ") + std::strerror(errno));
    }
    if (fd < 0) throw Error(f.path, "cannot create a temporary beside it");
    temps.paths.push_back(tmp);
    try {
      if (f.produce) {
        auto buf = std::make_unique<FdBuf>(fd, f.path);
        std::ostream out(buf.get());
        out.exceptions(std::ios::badbit);
        f.produce(out);
        buf->finish();
      } else {
        writeAll(fd, f.content, f.path);
      }
    } catch (...) {
      ::close(fd);
      throw;
    }
    if (::close(fd) != 0) throw Error(f.path, std::string("write failed: ") + std::strerror(errno));
    renames.emplace_back(tmp, f.path);
  }
  // Every file is complete: check the targets once more (one may have become a FIFO meanwhile).
  for (const auto& r : renames) checkOutputTarget(r.second);
  for (std::size_t i = 0; i < renames.size(); ++i) {
    if (std::rename(renames[i].first.c_str(), renames[i].second.c_str()) != 0)
      throw Error(renames[i].second, std::string("cannot rename the temporary onto it: ") + std::strerror(errno));
    temps.paths[i].clear();
  }
  temps.paths.clear();
  for (const OutputFile& f : files) {
    if (f.path != "-") continue;
    if (f.produce) {
      f.produce(std::cout);
      std::cout.flush();
    } else {
      std::cout.write(f.content.data(), std::streamsize(f.content.size()));
      std::cout.flush();
    }
  }
}

}  // namespace dg
