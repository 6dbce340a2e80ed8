// The video receive path on any datagram sequence: the input is cut into datagrams (a
// 2-byte big-endian length before each), fed to the RTP/H.264 depacketizer, and every
// access unit it gives out goes through libavcodec's decoder, as onboard. Nothing may
// crash, hang or read out of bounds; the depacketizer's counts must hold together.

#include "cinemesh/onboard/h264_decoder.hpp"
#include "cinemesh/onboard/rtp_h264.hpp"

#include <algorithm>
#include <cstdlib>
#include <span>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> input(data, size);
  cinemesh::rtp::H264Depacketizer depacketizer;
  cinemesh::H264Decoder decoder;
  std::size_t datagrams = 0, units = 0;
  for (std::size_t at = 0; at + 2 <= input.size();) {
    const std::size_t length = (static_cast<std::size_t>(input[at]) << 8U) | input[at + 1];
    at += 2;
    const std::size_t n = std::min(length, input.size() - at);
    depacketizer.add(input.subspan(at, n));
    ++datagrams;
    at += n;
    for (const cinemesh::rtp::AccessUnit& unit : depacketizer.take_access_units()) {
      if (unit.annex_b.empty()) std::abort();  // an empty unit is never handed on
      ++units;
      if (const auto picture = decoder.decode(unit.annex_b); picture && picture->empty()) std::abort();
    }
  }
  const cinemesh::rtp::DepacketizerStatistics& s = depacketizer.statistics();
  // Every unit handed on came of at least one packet, every packet of one datagram.
  if (s.packets > datagrams || units > s.packets || units > s.frames_complete + s.frames_incomplete) std::abort();
  return 0;
}
