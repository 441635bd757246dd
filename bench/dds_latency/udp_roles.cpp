// The raw UDP loopback baseline: the same ping-pong with plain sockets, no middleware. Messages above one
// datagram are chunked; a lost chunk makes that round trip time out (counted as lost).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <vector>

#include "roles.hpp"

namespace dtrrt::bench {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::size_t kChunk = 60000;

struct ChunkHeader {
  uint32_t seq;
  uint32_t total;
  uint32_t offset;
};

int openSocket(uint16_t port) {
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return -1;
  int buf = 4 * 1024 * 1024;
  setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &buf, sizeof buf);
  setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &buf, sizeof buf);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

uint16_t localPort(int fd) {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  return ntohs(a.sin_port);
}

void sendMessage(int fd, const sockaddr_in& to, uint32_t seq, const std::vector<char>& payload,
                 std::vector<char>& dgram) {
  const auto total = static_cast<uint32_t>(payload.size());
  uint32_t off = 0;
  do {
    const std::size_t n = std::min<std::size_t>(kChunk, total - off);
    const ChunkHeader h{seq, total, off};
    std::memcpy(dgram.data(), &h, sizeof h);
    std::memcpy(dgram.data() + sizeof h, payload.data() + off, n);
    sendto(fd, dgram.data(), sizeof h + n, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
    off += static_cast<uint32_t>(n);
  } while (off < total);
}

// Receives datagrams until message `seq` (or any message, when seq == 0) is complete; false on timeout.
bool receiveMessage(int fd, uint32_t seq, std::vector<char>& payload, std::vector<char>& dgram,
                    sockaddr_in* from, int timeout_ms, uint32_t* got_seq) {
  uint32_t have = 0;
  uint32_t current = 0;
  for (;;) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, timeout_ms) <= 0) return false;
    socklen_t len = sizeof(sockaddr_in);
    const ssize_t n = recvfrom(fd, dgram.data(), dgram.size(), 0, reinterpret_cast<sockaddr*>(from), &len);
    if (n < static_cast<ssize_t>(sizeof(ChunkHeader))) continue;
    ChunkHeader h;
    std::memcpy(&h, dgram.data(), sizeof h);
    if (seq != 0 && h.seq != seq) continue;  // a straggler of a timed-out round trip
    if (h.seq != current) {
      current = h.seq;
      have = 0;
      payload.resize(h.total);
    }
    const std::size_t body = static_cast<std::size_t>(n) - sizeof h;
    if (h.offset + body > payload.size()) continue;
    std::memcpy(payload.data() + h.offset, dgram.data() + sizeof h, body);
    have += static_cast<uint32_t>(body);
    if (have >= h.total) {
      *got_seq = h.seq;
      return true;
    }
  }
}

}  // namespace

int runUdpPong() {
  const int fd = openSocket(0);
  if (fd < 0) return std::printf("FAIL cannot bind a UDP socket on 127.0.0.1\n"), 1;
  std::printf("READY %u\n", localPort(fd));
  std::fflush(stdout);
  std::vector<char> payload, dgram(kChunk + sizeof(ChunkHeader));
  for (;;) {
    sockaddr_in from{};
    uint32_t seq = 0;
    if (receiveMessage(fd, 0, payload, dgram, &from, 1000, &seq)) sendMessage(fd, from, seq, payload, dgram);
  }
}

int runUdpPing(int port, const PingConfig& config) {
  const int fd = openSocket(0);
  if (fd < 0) return std::printf("FAIL cannot bind a UDP socket on 127.0.0.1\n"), 1;
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<uint16_t>(port));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::vector<char> payload, reply, dgram(kChunk + sizeof(ChunkHeader));
  uint32_t seq = 0;
  sockaddr_in from{};
  uint32_t got = 0;
  for (const std::size_t size : config.sizes) {
    payload.assign(size, 42);
    for (int i = 0; i < config.warmup; ++i) {
      sendMessage(fd, to, ++seq, payload, dgram);
      (void)receiveMessage(fd, seq, reply, dgram, &from, 1000, &got);
    }
    SizeResult r;
    r.size_bytes = size;
    const int n = iterationsFor(config, size);
    const auto start = Clock::now();
    for (int i = 0; i < n; ++i) {
      const auto t0 = Clock::now();
      sendMessage(fd, to, ++seq, payload, dgram);
      if (!receiveMessage(fd, seq, reply, dgram, &from, 1000, &got)) {
        ++r.lost;
        continue;
      }
      r.one_way_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / 2);
    }
    r.elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
    printResult(r);
  }
  std::printf("DONE\n");
  std::fflush(stdout);
  close(fd);
  return 0;
}

}  // namespace dtrrt::bench
