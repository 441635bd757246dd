// libFuzzer target: raw CDR bytes through Cyclone DDS's receive path for a final type (the encapsulation
// check, dds_stream_normalize_data, then dds_stream_read into idlc's C struct, as serdata_default does), the
// transport's conversion to the app type (libs/transport's fromC), and every node's checks
// (dds_consumers.cpp). The input's first byte picks the message type.
#include <dds/ddsi/ddsi_cdrstream.h>

#include <cstdlib>
#include <cstring>
#include <memory>

#include "cyclonedds/convert.hpp"  // libs/transport/src: the conversion the Cyclone backend applies
#include "dds_consumers.hpp"
#include "quiet_protobuf.hpp"

namespace {

struct CycloneDds {
  template <class A>
  static bool decode(const std::uint8_t* bytes, std::size_t size, A& out) {
    using Traits = dtrrt::transport::cyclone::CType<A>;
    const dds_topic_descriptor_t* desc = Traits::descriptor();
    if (size < 4) return false;
    // Encapsulation: plain CDR (XCDR1) or plain CDR2 (XCDR2), either byte order; the low bits of the options
    // count the padding at the end. Anything else is refused before the stream is looked at.
    const unsigned id = (unsigned{bytes[0]} << 8) | bytes[1];
    const std::uint32_t xcdr = id <= 1 ? 1 : (id == 6 || id == 7) ? 2 : 0;
    if (xcdr == 0) return false;
    const std::uint32_t pad = bytes[3] & 3u;
    const auto body = static_cast<std::uint32_t>(size - 4);
    if (body < pad) return false;
    // Normalization byte-swaps in place, and the stream wants the alignment of a received buffer.
    std::unique_ptr<char, decltype(&std::free)> buf(static_cast<char*>(std::malloc(body + 1)), &std::free);
    std::memcpy(buf.get(), bytes + 4, body);
    const bool bswap = (id & 1) == 0;  // big-endian data on a little-endian host
    std::uint32_t used = 0;
    if (dds_stream_normalize_data(buf.get(), &used, body - pad, bswap, xcdr, desc->m_ops) == nullptr) {
      return false;
    }
    // Cyclone 0.10.2 checks room for 4 bytes, not 8, per 64-bit value in XCDR2 (fixed upstream in
    // eclipse-cyclonedds PR 1559): it accepts a sample short of up to half its doubles, says it used more
    // bytes than it was given, and dds_stream_read then reads past the received data. Refused here as a
    // fixed Cyclone would, so that the fuzzer goes on; the nodes on Debian's Cyclone are exposed.
    if (used > body - pad) return false;
    dds_istream_t is;
    dds_istream_init(&is, used, buf.get(), xcdr);
    void* sample = std::calloc(1, desc->m_size);
    dds_stream_read(&is, static_cast<char*>(sample), desc->m_ops);
    dtrrt::transport::cyclone::fromC(*static_cast<const typename Traits::type*>(sample), out);
    dds_sample_free(sample, desc, DDS_FREE_ALL);
    return true;
  }
};

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  dtrrt::fuzz::quietProtobuf();  // the bridge's Foxglove encoders
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dtrrt::fuzz::dispatch<CycloneDds>(data, size);
  return 0;
}
