// Fuzzes reading a recording: the MCAP reader (records, chunks, zstd, CRCs) and the CDR
// decoder of every message it hands on, against each cinemesh message type. Whatever
// the bytes, reading stops with a reason or succeeds; nothing crashes or leaks.

#include "cinemesh/common/topics.hpp"
#include "cinemesh/recorder/cdr.hpp"
#include "cinemesh/recorder/mcap.hpp"

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace cinemesh;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    mcap::parse(bytes, [](const mcap::Schema&, const mcap::Channel& channel, const mcap::Message& m) {
      // The channel's own type, and one other: a sample must never decode into memory it does not own.
      for (const char* topic : {channel.topic.c_str(), dds::topic::kPlan}) {
        const dds_topic_descriptor_t* type = recorder::topic_descriptor(topic);
        if (type == nullptr) continue;
        recorder::DecodedSample sample(type);
        std::string why;
        (void)sample.decode(m.data, why);
      }
    });
  } catch (const std::runtime_error&) {  // no MCAP magic: refused at once
  }
  return 0;
}
