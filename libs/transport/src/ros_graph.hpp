#pragma once

#include <memory>

#include "dtrrt/transport/options.hpp"
#include "dtrrt/transport/participant.hpp"

namespace dtrrt::transport::detail {

// The participant's entry in the ROS 2 graph, or null when options.ros_graph is off or the writer cannot be
// made (a warning says so).
std::shared_ptr<Graph> makeRosGraph(const std::shared_ptr<Backend>& backend, const TransportOptions& options);

}  // namespace dtrrt::transport::detail
