#pragma once

#include <cstdint>
#include <string>

#include "dtrrt/transport/options.hpp"

namespace dtrrt::testing {

struct PeerArgs {
  transport::TransportOptions transport;
  std::string scenario;
  std::string role;
  uint64_t seed = 1;
  double timeout_s = 20;
};

int runScenario(const PeerArgs& args);

}  // namespace dtrrt::testing

namespace dtrrt::transport {
class Participant;
}

namespace dtrrt::testing {

// ros2_scenarios.cpp
int ros2In(const PeerArgs& a, transport::Participant& p);
int ros2Out(const PeerArgs& a, transport::Participant& p);
// service_scenarios.cpp: role pub serves, role sub calls
int services(const PeerArgs& a, transport::Participant& p);
// graph_scenarios.cpp: role pub is a node with endpoints, role sub reads ros_discovery_info
int graph(const PeerArgs& a, transport::Participant& p);

}  // namespace dtrrt::testing
