#pragma once
/// @file
/// H.264 access units to BGR images, with FFmpeg's libavcodec (one thread, low delay:
/// a picture out per access unit in) and libswscale. A stream joined mid-way yields
/// nothing until its next keyframe with parameter sets; a damaged access unit is
/// decoded anyway (libavcodec conceals what is missing, and later pictures refer to
/// it), and a new SPS (another resolution) is followed without a restart.

#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

namespace cinemesh {

/// What the decoder did.
struct DecoderStatistics {
  std::uint64_t access_units = 0;  ///< Given to decode().
  std::uint64_t pictures = 0;      ///< Pictures that came out.
  std::uint64_t errors = 0;        ///< Access units libavcodec refused (before a keyframe, or garbage).
  std::uint64_t size_changes = 0;  ///< Pictures of another size than the one before.
};

/// One H.264 stream's decoder. Not thread-safe.
class H264Decoder {
 public:
  /// @throws std::runtime_error when libavcodec has no H.264 decoder.
  H264Decoder();
  ~H264Decoder();
  H264Decoder(const H264Decoder&) = delete;
  H264Decoder& operator=(const H264Decoder&) = delete;

  /// Decodes one access unit (Annex-B NAL units); the picture it completed, as BGR, if any.
  std::optional<cv::Mat> decode(std::span<const std::uint8_t> annex_b);
  const DecoderStatistics& statistics() const { return statistics_; }
  /// libavcodec's words for the last refused access unit.
  const std::string& last_error() const { return last_error_; }

 private:
  struct Codec;
  std::unique_ptr<Codec> codec_;
  DecoderStatistics statistics_;
  std::string last_error_;
};

}  // namespace cinemesh
