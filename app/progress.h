#pragma once
// A progress line on stderr for work that takes more than a second, only when stderr is a
// terminal (never in logs, pipes or tests): "NAME: STAGE… 3 s", rewritten in place, erased at
// the end.
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>

namespace dg::app {

class StageProgress {
public:
  explicit StageProgress(std::string name) : name_(std::move(name)), on_(::isatty(2) == 1) {
    if (on_) thread_ = std::thread([this] { loop(); });
  }
  ~StageProgress() { finish(); }
  StageProgress(const StageProgress&) = delete;
  StageProgress& operator=(const StageProgress&) = delete;

  // What is being done now ("reading", "building the model", "writing the JSON").
  void stage(const std::string& what) {
    std::lock_guard<std::mutex> lock(mutex_);
    stage_ = what;
  }
  // Stops the line and erases it (before the command prints its own output).
  void finish() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }

private:
  void loop() {
    const auto t0 = std::chrono::steady_clock::now();
    std::unique_lock<std::mutex> lock(mutex_);
    bool shown = false;
    while (!wake_.wait_for(lock, std::chrono::milliseconds(250), [this] { return done_; })) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (s < 1) continue;
      std::fprintf(stderr, "\r\033[K%s: %s... %.0f s", name_.c_str(), stage_.c_str(), s);
      std::fflush(stderr);
      shown = true;
    }
    if (shown) std::fprintf(stderr, "\r\033[K");
  }

  std::string name_, stage_ = "working";
  bool on_ = false, done_ = false;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::thread thread_;
};

}  // namespace dg::app
