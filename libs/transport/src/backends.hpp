// Factories of the two vendor backends; each lives in its own library with its own generated code.
#pragma once

#include <memory>

#include "dtrrt/transport/participant.hpp"

namespace dtrrt::transport::detail {

Expected<std::shared_ptr<Backend>> makeFastDdsBackend(const TransportOptions& options);
Expected<std::shared_ptr<Backend>> makeCycloneDdsBackend(const TransportOptions& options);

}  // namespace dtrrt::transport::detail
