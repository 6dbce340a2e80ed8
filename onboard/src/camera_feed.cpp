#include "cinemesh/onboard/camera_feed.hpp"

#include <chrono>

namespace cinemesh {
namespace {

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

std::optional<cv::Mat> CameraFeed::take(std::span<const rtp::AccessUnit> units, const SenderClock& sender_clock) {
  std::optional<cv::Mat> newest;
  for (const rtp::AccessUnit& unit : units) {
    ++statistics_.access_units;
    if (!statistics_.first_timestamp) statistics_.first_timestamp = unit.timestamp;
    statistics_.last_timestamp = unit.timestamp;
    const auto begin = std::chrono::steady_clock::now();
    std::optional<cv::Mat> picture = decoder_.decode(unit.annex_b);
    if (!picture) continue;
    statistics_.decode_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin).count());
    if (sender_clock) {
      if (const std::optional<double> sent = sender_clock(unit.timestamp)) {
        statistics_.latency_ms.push_back(1000.0 * (wall_seconds() - *sent));
      }
    }
    if (!unit.complete) {
      ++statistics_.damaged_pictures;
      continue;
    }
    ++statistics_.pictures;
    if (newest) ++statistics_.late_pictures;
    newest = std::move(picture);
  }
  return newest;
}

double CameraFeed::stream_seconds() const {
  if (!statistics_.first_timestamp) return 0.0;
  return static_cast<double>(*statistics_.last_timestamp - *statistics_.first_timestamp) / rtp::kClockRate;
}

}  // namespace cinemesh
