// Progress on a terminal: a one-line bar on stderr while a stage runs; silent when stderr
// is not a terminal (logs and CI stay clean) or with --quiet.
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <string_view>

namespace rsc::tool {

class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled && ::isatty(2) != 0) {}
  ~Progress() { finish(); }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Reports `done` of `total` units of `stage`; redraws at most every 50 ms.
  void update(std::string_view stage, std::size_t done, std::size_t total) {
    if (!enabled_) return;
    auto now = std::chrono::steady_clock::now();
    if (stage == stage_ && done < total && now - last_ < std::chrono::milliseconds(50)) return;
    if (stage != stage_ && active_) std::fputc('\n', stderr);
    stage_ = std::string(stage);
    last_ = now;
    active_ = true;
    constexpr int width = 30;
    int filled = total == 0 ? width : static_cast<int>(width * static_cast<double>(done) / static_cast<double>(total));
    if (filled > width) filled = width;
    std::fprintf(stderr, "\r  %-12s [%s%s] %zu/%zu", stage_.c_str(), std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(width - filled), '.').c_str(), done, total);
    std::fflush(stderr);
  }
  void finish() {
    if (enabled_ && active_) std::fputc('\n', stderr);
    active_ = false;
    stage_.clear();
  }

 private:
  bool enabled_;
  bool active_ = false;
  std::string stage_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace rsc::tool
