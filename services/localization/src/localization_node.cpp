#include "localization_node.hpp"

#include <spdlog/spdlog.h>

namespace dtrrt::localization {

Expected<std::unique_ptr<LocalizationNode>> LocalizationNode::create(
    const LocalizationParams& params, const transport::TransportOptions& transport) {
  using R = Expected<std::unique_ptr<LocalizationNode>>;
  auto participant = transport::Participant::create(transport);
  if (!participant) return R::failure("cannot start DDS: " + participant.error());
  std::unique_ptr<LocalizationNode> node(new LocalizationNode(params, nullptr));
  if (!params.replay_file.empty()) {
    node->participant_ = std::move(participant.value());
    return node;
  }
  node->live_ = std::make_unique<LiveLocalization>(params, std::move(participant.value()));
  if (auto started = node->live_->start(); !started) return R::failure(started.error());
  return node;
}

int LocalizationNode::run() {
  if (live_ == nullptr) return runReplay(params_, *participant_);
  live_->run();
  return 0;
}

}  // namespace dtrrt::localization
