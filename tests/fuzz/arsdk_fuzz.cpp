// libFuzzer target: the ARSDK3 codec on arbitrary datagrams. Decoding never reads
// outside the bytes; every frame it returns encodes back to the same bytes; the
// payload decoders accept or refuse any payload.

#include "cinemesh/onboard/arsdk_codec.hpp"

#include <algorithm>
#include <cstdlib>
#include <span>
#include <vector>

using namespace cinemesh::arsdk;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  const Decoded decoded = decode(bytes);
  std::size_t consumed = 0;
  for (const Frame& frame : decoded.frames) {
    const std::vector<std::uint8_t> again = encode(frame);
    if (consumed + again.size() > size || !std::equal(again.begin(), again.end(), data + consumed)) std::abort();
    consumed += again.size();
    const std::span<const std::uint8_t> payload(frame.payload);
    (void)command_of(payload);
    (void)decode_pcmd(payload);
    (void)decode_camera_orientation(payload);
    (void)decode_flying_state(payload);
    (void)decode_position(payload);
    (void)decode_altitude(payload);
  }
  if (decoded.error.empty() && consumed != size) std::abort();  // no error: every byte was a frame
  return 0;
}
