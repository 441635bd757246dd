// The localization process in the shape of every node (create, then run): live from ground truth, recording
// or not, or a replay of a recorded log.
#pragma once

#include <memory>

#include "dtrrt/expected.hpp"
#include "dtrrt/transport/transport.hpp"
#include "live_localization.hpp"
#include "localization_params.hpp"

namespace dtrrt::localization {

class LocalizationNode {
 public:
  static Expected<std::unique_ptr<LocalizationNode>> create(const LocalizationParams& params,
                                                            const transport::TransportOptions& transport);
  /// Until a stop is requested (live) or the log is played (replay); the exit code.
  int run();

 private:
  LocalizationNode(LocalizationParams params, std::unique_ptr<transport::Participant> participant)
      : params_(std::move(params)), participant_(std::move(participant)) {}

  LocalizationParams params_;
  std::unique_ptr<transport::Participant> participant_;  // replay
  std::unique_ptr<LiveLocalization> live_;
};

}  // namespace dtrrt::localization
