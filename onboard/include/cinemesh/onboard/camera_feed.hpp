#pragma once
/// @file
/// A drone's camera as perception takes it: the access units that came since the last
/// look, every one decoded (later pictures refer to damaged ones too), and the newest
/// picture from a whole access unit handed on. Counts what a field day needs to judge
/// the link: pictures decoded, damaged, overtaken, decode time and the latency from
/// the drone's hand-over of the frame (its RTCP sender reports) to the decoded picture.

#include "cinemesh/onboard/h264_decoder.hpp"
#include "cinemesh/onboard/rtp_h264.hpp"

#include <functional>
#include <optional>
#include <span>
#include <vector>

namespace cinemesh {

/// What the feed did.
struct CameraFeedStatistics {
  std::uint64_t access_units = 0;      ///< Taken in.
  std::uint64_t pictures = 0;          ///< Decoded from whole access units.
  std::uint64_t damaged_pictures = 0;  ///< Decoded from access units with packets missing: not looked at.
  std::uint64_t late_pictures = 0;     ///< Whole, but overtaken by a newer one before perception looked.
  std::vector<double> decode_ms;       ///< Per access unit that gave a picture.
  std::vector<double> latency_ms;      ///< Sender's hand-over to decoded, per picture with a sender report.
  std::optional<std::uint32_t> first_timestamp, last_timestamp;  ///< RTP time span of the stream taken in.
};

/// One drone's decoded camera. Not thread-safe.
class CameraFeed {
 public:
  /// The sender's wall clock [s since the epoch] at an RTP timestamp, when known.
  using SenderClock = std::function<std::optional<double>(std::uint32_t rtp_timestamp)>;

  /// Decodes @p units in order; the newest picture of a whole one, if any.
  std::optional<cv::Mat> take(std::span<const rtp::AccessUnit> units, const SenderClock& sender_clock);
  const CameraFeedStatistics& statistics() const { return statistics_; }
  const DecoderStatistics& decoder_statistics() const { return decoder_.statistics(); }
  /// Seconds of stream taken in (RTP time from the first access unit to the last).
  double stream_seconds() const;

 private:
  H264Decoder decoder_;
  CameraFeedStatistics statistics_;
};

}  // namespace cinemesh
