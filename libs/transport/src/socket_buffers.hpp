#pragma once
// The kernel's socket buffer limits that large samples need. The transport asks for 4 MiB buffers (a 16 MiB
// map arrives as a burst of 64 KB datagrams); the kernel silently clamps a request to net.core.rmem_max and
// wmem_max. The product never changes them: it checks and names the command.
#include <cstddef>
#include <string>

namespace dtrrt::transport::detail {

inline constexpr std::size_t kSocketBufferBytes = 4 * 1024 * 1024;

/// The value of /proc/sys/net/core/<name>, or 0 when it cannot be read.
std::size_t kernelLimit(const char* name);
/// Empty when both limits allow kSocketBufferBytes; else the exact sysctl command(s) that would.
std::string socketBufferAdvice(std::size_t rmemMax, std::size_t wmemMax);
/// The same for this machine's limits.
std::string socketBufferAdvice();
/// Logs that advice once per process (a warning: small buffers mean lost fragments and slow maps).
void warnAboutSocketBuffersOnce();

}  // namespace dtrrt::transport::detail
