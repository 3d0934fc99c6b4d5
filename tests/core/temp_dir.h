#pragma once
// A fresh directory under the system's temporary directory for one test, removed with
// everything in it when the TempDir goes out of scope (tests write only inside their own).
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <system_error>

namespace dg::test {

class TempDir {
public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() / ("dg_test_" + std::to_string(rd()) + "_" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  // The path of `name` inside (nothing written).
  std::filesystem::path file(const std::string& name) const { return path_ / name; }
  // Writes `contents` to `name` inside (binary) and returns its path.
  std::string file(const std::string& name, const std::string& contents) const {
    const std::filesystem::path p = path_ / name;
    std::ofstream(p, std::ios::binary) << contents;
    return p.string();
  }

private:
  std::filesystem::path path_;
};

}  // namespace dg::test
