#include "socket_buffers.hpp"

#include <spdlog/spdlog.h>

#include <fstream>
#include <mutex>

namespace dtrrt::transport::detail {

std::size_t kernelLimit(const char* name) {
  std::ifstream in(std::string("/proc/sys/net/core/") + name);
  std::size_t value = 0;
  return in >> value ? value : 0;
}

std::string socketBufferAdvice(std::size_t rmemMax, std::size_t wmemMax) {
  std::string advice;
  for (const auto& [name, have] : {std::pair{"rmem_max", rmemMax}, std::pair{"wmem_max", wmemMax}}) {
    if (have >= kSocketBufferBytes) continue;
    advice += (advice.empty() ? "" : " && ") + std::string("sudo sysctl -w net.core.") + name + "=" +
              std::to_string(kSocketBufferBytes) + " (now " + std::to_string(have) + ")";
  }
  return advice;
}

std::string socketBufferAdvice() {
  return socketBufferAdvice(kernelLimit("rmem_max"), kernelLimit("wmem_max"));
}

void warnAboutSocketBuffersOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    const std::string advice = socketBufferAdvice();
    if (advice.empty()) return;
    spdlog::warn(
        "transport: the kernel caps socket buffers below the 4 MiB that large samples (maps) need, so their "
        "fragments can be lost and repaired late. To allow it: {}",
        advice);
  });
}

}  // namespace dtrrt::transport::detail
