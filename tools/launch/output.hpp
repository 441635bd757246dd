#pragma once
// Everything the launcher prints: node lines as "[name  ] text", its own as "[launch] text", one write each.
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace dtrrt::launch {

// Cuts a byte stream into lines; a line longer than max_line is passed on in pieces rather than held.
class LineSplitter {
 public:
  explicit LineSplitter(std::size_t max_line = 16384) : max_line_(max_line) {}
  void feed(std::string_view bytes, const std::function<void(std::string_view)>& on_line);
  // At end of stream: passes on what is left as a last line.
  void finish(const std::function<void(std::string_view)>& on_line);

 private:
  std::size_t max_line_;
  std::string pending_;
};

// Writes "[name] line\n" to fd in one write(), so that no two lines ever mix.
void writePrefixed(int fd, const std::string& prefix, std::string_view line);

// "[name   ]" padded to width.
std::string makePrefix(const std::string& name, std::size_t width);

// Routes spdlog's default logger to stderr as "[launch  ] text" ("warning: " / "error: " before the text).
void setupLauncherLog(std::size_t width);

// argv as one line a shell would split back the same way (newlines shown as \n), for the log.
std::string displayCommand(const std::vector<std::string>& argv);

std::size_t prefixWidth(const std::vector<std::string>& names);

}  // namespace dtrrt::launch
