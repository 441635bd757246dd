#include "dtrrt/runtime/refusal_counter.hpp"

#include <cctype>

namespace dtrrt::runtime {

std::string RefusalCounter::kindOf(const std::string& reason) {
  std::string kind;
  bool inNumber = false;
  for (std::size_t i = 0; i < reason.size() && kind.size() < 191; ++i) {
    const char c = reason[i];
    const bool digit = std::isdigit(static_cast<unsigned char>(c)) != 0;
    const bool partOfNumber = digit || ((c == '.' || c == '-' || c == 'e' || c == '+') && inNumber);
    if (partOfNumber) {
      if (!inNumber) kind += '#';  // one mark per number, so "x = 3.2" and "x = 17" are one kind
      inNumber = true;
      continue;
    }
    inNumber = false;
    kind += c;
  }
  return kind;
}

void RefusalCounter::note(const std::string& input, const std::string& reason, const char* what,
                          const std::string& detail) {
  const std::string kind = kindOf(reason);
  std::lock_guard<std::mutex> lock(mutex_);
  ++total_;
  const std::string full = detail.empty() ? reason : reason + " (" + detail + ")";
  last_ = input + ": " + full;
  msgs::dtrrt_msgs::RefusalCount* entry = nullptr;
  for (auto& c : counts_) {
    if (c.input == input && c.reason == kind) entry = &c;
  }
  if (!entry && counts_.size() < maxKinds_) {
    msgs::dtrrt_msgs::RefusalCount c;
    c.input = input.substr(0, 63);
    c.reason = kind;
    counts_.push_back(c);
    entry = &counts_.back();
  }
  if (!entry) {  // one overflow entry for every kind beyond the first maxKinds
    if (overflow_.count == 0) {
      overflow_.input = "(any)";
      overflow_.reason = "(other reasons)";
    }
    entry = &overflow_;
  }
  ++entry->count;
  log_.warn(input + ": " + kind, input + " " + what + ": " + full);
}

std::uint64_t RefusalCounter::total() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return total_;
}

std::string RefusalCounter::last() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_;
}

std::vector<msgs::dtrrt_msgs::RefusalCount> RefusalCounter::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto out = counts_;
  if (overflow_.count > 0) out.push_back(overflow_);
  return out;
}

}  // namespace dtrrt::runtime
