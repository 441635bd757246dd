#include "output.hpp"

#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>

namespace dtrrt::launch {
namespace {

// "%*" in the pattern: nothing for info, "warning: " etc. otherwise, so routine lines stay short.
class LevelWord : public spdlog::custom_flag_formatter {
 public:
  void format(const spdlog::details::log_msg& msg, const std::tm&, spdlog::memory_buf_t& dest) override {
    std::string_view word;
    switch (msg.level) {
      case spdlog::level::warn:
        word = "warning: ";
        break;
      case spdlog::level::err:
        word = "error: ";
        break;
      case spdlog::level::critical:
        word = "fatal: ";
        break;
      case spdlog::level::debug:
        word = "debug: ";
        break;
      default:
        break;
    }
    dest.append(word.data(), word.data() + word.size());
  }
  std::unique_ptr<custom_flag_formatter> clone() const override { return std::make_unique<LevelWord>(); }
};

}  // namespace

void LineSplitter::feed(std::string_view bytes, const std::function<void(std::string_view)>& on_line) {
  while (!bytes.empty()) {
    const auto newline = bytes.find('\n');
    const auto take = newline == std::string_view::npos ? bytes.size() : newline;
    pending_.append(bytes.substr(0, take));
    if (newline == std::string_view::npos) {
      if (pending_.size() >= max_line_) {
        on_line(pending_);
        pending_.clear();
      }
      return;
    }
    std::string_view line = pending_;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    on_line(line);
    pending_.clear();
    bytes.remove_prefix(newline + 1);
  }
}

void LineSplitter::finish(const std::function<void(std::string_view)>& on_line) {
  if (!pending_.empty()) on_line(pending_);
  pending_.clear();
}

void writePrefixed(int fd, const std::string& prefix, std::string_view line) {
  std::string text;
  text.reserve(prefix.size() + line.size() + 2);
  text.append(prefix).append(" ").append(line).append("\n");
  std::string_view rest = text;
  while (!rest.empty()) {
    const ssize_t n = ::write(fd, rest.data(), rest.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // a closed terminal or pipe: drop the output, keep supervising
    rest.remove_prefix(static_cast<std::size_t>(n));
  }
}

std::string makePrefix(const std::string& name, std::size_t width) {
  std::string prefix = "[" + name;
  prefix.append(width > name.size() ? width - name.size() : 0, ' ');
  return prefix + "]";
}

std::string displayCommand(const std::vector<std::string>& argv) {
  std::string line;
  for (const auto& arg : argv) {
    if (!line.empty()) line += ' ';
    const bool plain = !arg.empty() && arg.find_first_not_of(
                                           "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                           "0123456789_./=:,@%+-") == std::string::npos;
    if (plain) {
      line += arg;
      continue;
    }
    line += '\'';
    for (char c : arg) {
      if (c == '\'')
        line += "'\\''";
      else if (c == '\n')
        line += "\\n";
      else
        line += c;
    }
    line += '\'';
  }
  return line;
}

std::size_t prefixWidth(const std::vector<std::string>& names) {
  std::size_t width = std::string_view("launch").size();
  for (const auto& name : names) width = std::max(width, name.size());
  return width;
}

void setupLauncherLog(std::size_t width) {
  auto logger = std::make_shared<spdlog::logger>("launch", std::make_shared<spdlog::sinks::stderr_sink_mt>());
  auto formatter = std::make_unique<spdlog::pattern_formatter>();
  formatter->add_flag<LevelWord>('*').set_pattern(makePrefix("launch", width) + " %*%v");
  logger->set_formatter(std::move(formatter));
  logger->flush_on(spdlog::level::trace);
  spdlog::set_default_logger(std::move(logger));
}

}  // namespace dtrrt::launch
