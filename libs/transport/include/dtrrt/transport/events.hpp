// DDS status events handed to the application. Callbacks run on a DDS thread: keep them short, do not block,
// and do not destroy the endpoint from inside its own callback.
#pragma once

#include <functional>

namespace dtrrt::transport {

struct MatchedStatus {
  int current_count = 0;         // endpoints matched now
  int current_count_change = 0;  // since the last event
  int total_count = 0;
};

struct DeadlineMissedStatus {
  int total_count = 0;
  int total_count_change = 0;
};

// On a reader. A writer that dies (kill -9) or stops asserting liveliness shows as alive_count_change < 0.
struct LivelinessChangedStatus {
  int alive_count = 0;
  int not_alive_count = 0;
  int alive_count_change = 0;
  int not_alive_count_change = 0;
};

struct WriterEvents {
  std::function<void(const MatchedStatus&)> on_matched;                 // publication matched
  std::function<void(const DeadlineMissedStatus&)> on_deadline_missed;  // offered deadline missed
  std::function<void(int total_count)> on_liveliness_lost;              // this writer failed its lease
};

struct ReaderEvents {
  std::function<void(const MatchedStatus&)> on_matched;                 // subscription matched
  std::function<void(const DeadlineMissedStatus&)> on_deadline_missed;  // requested deadline missed
  std::function<void(const LivelinessChangedStatus&)> on_liveliness_changed;
};

}  // namespace dtrrt::transport
