// Warnings about bad input, at most one per key per period, with the count of those held back: a sensor
// that sends garbage at 40 Hz must not drown the log, and must not go unnoticed either.
#pragma once

#include <spdlog/spdlog.h>

#include <chrono>
#include <map>
#include <mutex>
#include <string>

namespace dtrrt::runtime {

class ThrottledLog {
 public:
  explicit ThrottledLog(std::chrono::milliseconds period = std::chrono::milliseconds(2000))
      : period_(period) {}

  void warn(const std::string& key, const std::string& message) {
    std::lock_guard<std::mutex> lock(mutex_);
    Entry& e = entries_[key];
    const auto now = std::chrono::steady_clock::now();
    if (e.logged && now - e.last < period_) {
      ++e.held_back;
      return;
    }
    if (e.held_back > 0) {
      spdlog::warn("{} (and {} more like it)", message, e.held_back);
    } else {
      spdlog::warn("{}", message);
    }
    e = Entry{now, 0, true};
  }

 private:
  struct Entry {
    std::chrono::steady_clock::time_point last;
    long held_back = 0;
    bool logged = false;
  };
  std::chrono::milliseconds period_;
  std::mutex mutex_;
  std::map<std::string, Entry> entries_;
};

}  // namespace dtrrt::runtime
