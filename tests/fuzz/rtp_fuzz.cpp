// The video receive path on any datagram sequence: the input is cut into datagrams (a
// 2-byte big-endian length before each), fed to the RTP/H.264 depacketizer, and every
// access unit it gives out goes through libavcodec's decoder, as onboard. Nothing may
// crash, hang or read out of bounds; the depacketizer's counts must add up.

#include "cinemesh/onboard/h264_decoder.hpp"
#include "cinemesh/onboard/rtp_h264.hpp"

#include <algorithm>
#include <cstdlib>
#include <span>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> input(data, size);
  cinemesh::rtp::H264Depacketizer depacketizer;
  cinemesh::H264Decoder decoder;
  std::size_t datagrams = 0;
  for (std::size_t at = 0; at + 2 <= input.size();) {
    const std::size_t length = (static_cast<std::size_t>(input[at]) << 8U) | input[at + 1];
    at += 2;
    const std::size_t n = std::min(length, input.size() - at);
    depacketizer.add(input.subspan(at, n));
    ++datagrams;
    at += n;
    for (const cinemesh::rtp::AccessUnit& unit : depacketizer.take_access_units()) {
      if (unit.annex_b.empty()) std::abort();  // an empty unit is never handed on
      if (const auto picture = decoder.decode(unit.annex_b); picture && picture->empty()) std::abort();
    }
  }
  const cinemesh::rtp::DepacketizerStatistics& s = depacketizer.statistics();
  if (s.packets + s.malformed != datagrams) std::abort();  // every datagram is one or the other
  return 0;
}
