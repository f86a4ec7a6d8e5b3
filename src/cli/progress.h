// A progress bar on stderr for the long subcommands (synth, track).
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>

namespace hotrack_cli {

// Progress on stderr: a bar redrawn in place when stderr is a terminal, else a plain line every
// 10 % (so that logs stay readable).
class Progress {
 public:
  Progress(std::string prefix, std::int64_t total)
      : prefix_(std::move(prefix)),
        total_(total > 0 ? total : 1),
        terminal_(::isatty(::fileno(stderr)) != 0) {}

  void update(const std::string& stage, std::int64_t done_in_stage, std::int64_t stage_total) {
    const std::int64_t done = offset_ + done_in_stage;
    const int percent = static_cast<int>(100 * done / total_);
    if (terminal_) {
      if (percent == last_percent_ && done_in_stage != stage_total && stage == last_stage_) return;
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(kWidth * done / total_);
      std::string bar(filled, '#');
      bar.resize(kWidth, '-');
      std::fprintf(stderr, "\r[%s] %3d%%  %s %lld/%lld   ", bar.c_str(), percent, stage.c_str(),
                   static_cast<long long>(done_in_stage), static_cast<long long>(stage_total));
      std::fflush(stderr);
    } else if (percent / 10 != last_percent_ / 10 || done == total_) {
      std::fprintf(stderr, "%s: %3d%% (%s %lld/%lld)\n", prefix_.c_str(), percent, stage.c_str(),
                   static_cast<long long>(done_in_stage), static_cast<long long>(stage_total));
    }
    last_percent_ = percent;
    last_stage_ = stage;
  }
  /// The current stage is complete: the next one's frames come after it.
  void finishStage(std::int64_t stage_total) { offset_ += stage_total; }
  void finish() {
    if (terminal_) std::fprintf(stderr, "\n");
  }

 private:
  std::string prefix_;
  std::int64_t total_;
  bool terminal_;
  std::int64_t offset_ = 0;
  int last_percent_ = -1;
  std::string last_stage_;
};

}  // namespace hotrack_cli
