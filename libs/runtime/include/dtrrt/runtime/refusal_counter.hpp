// Every sample a node refuses, counted per input and kind of reason, and logged one line per kind and period.
// A kind is the reason with its numbers left out, so that "resolution nan" and "resolution 0" are two kinds
// but a thousand NaN poses are one. The counts go into the node's status message (RefusalCount).
#pragma once

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "dtrrt/runtime/throttled_log.hpp"
#include "dtrrt/transport/messages.hpp"

namespace dtrrt::runtime {

class RefusalCounter {
 public:
  // At most this many kinds are kept apart; the rest are counted in one "(other reasons)" entry, so that
  // counts() fits the status messages' bound of 32.
  explicit RefusalCounter(std::size_t maxKinds = 31) : maxKinds_(maxKinds) {}

  // Thread-safe. `what` is what the node does about it ("refused", "ignored"). `detail` is logged but not
  // part of the kind (a writer's GUID: every rogue writer is the same kind of refusal).
  void note(const std::string& input, const std::string& reason, const char* what = "refused",
            const std::string& detail = "");

  std::uint64_t total() const;
  std::string last() const;  // "input: reason" of the latest, "" when none
  std::vector<msgs::dtrrt_msgs::RefusalCount> counts() const;

  // The reason with its numbers left out, at most 191 characters (the IDL bound).
  static std::string kindOf(const std::string& reason);

 private:
  mutable std::mutex mutex_;
  std::size_t maxKinds_;
  std::vector<msgs::dtrrt_msgs::RefusalCount> counts_;  // in the order first seen
  msgs::dtrrt_msgs::RefusalCount overflow_;
  std::uint64_t total_ = 0;
  std::string last_;
  ThrottledLog log_;
};

}  // namespace dtrrt::runtime
