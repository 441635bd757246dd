#pragma once
// A one-line progress bar on stderr (redrawn with '\r'; a plain line per 10 % when stderr is not a terminal).
#include <unistd.h>

#include <cstdio>
#include <string>

namespace dtrrt::bench {

class ProgressBar {
 public:
  ProgressBar(std::string label, int total, bool enabled)
      : label_(std::move(label)), total_(total), enabled_(enabled), tty_(isatty(STDERR_FILENO) != 0) {}

  void update(int done, int solved) {
    if (!enabled_ || total_ <= 0) return;
    const int width = 30;
    const int filled = done * width / total_;
    if (!tty_ && done * 10 / total_ == lastTenth_ && done != total_) return;
    lastTenth_ = done * 10 / total_;
    std::fprintf(stderr, "%s%-28s [%s%s] %d/%d (%d solved)%s", tty_ ? "\r" : "", label_.c_str(),
                 std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done, total_,
                 solved, tty_ ? "" : "\n");
    if (tty_ && done == total_) std::fputc('\n', stderr);
    std::fflush(stderr);
  }

 private:
  std::string label_;
  int total_;
  bool enabled_;
  bool tty_;
  int lastTenth_ = -1;
};

}  // namespace dtrrt::bench
