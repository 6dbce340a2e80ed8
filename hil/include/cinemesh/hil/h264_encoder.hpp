#pragma once
/// @file
/// What an emulated Bebop 2's encoder does to its camera's frames: BGR images to H.264
/// access units with FFmpeg's libavcodec (libx264), in low-latency settings: no
/// B-frames and no lookahead (one access unit out per frame in), one thread, slices of
/// at most one RTP packet (a lost packet costs a slice, not a picture), an IDR picture
/// with its parameter sets every keyframe interval and whenever asked (a new viewer).

#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <vector>

namespace cinemesh::hil {

/// The encoder's settings.
struct H264EncoderConfig {
  int width = 856;              ///< The Bebop 2's stream.
  int height = 480;
  double frame_rate = 15.0;     ///< Frames per second (the RTP clock advances by 90000 / rate).
  double keyframe_period = 1.0; ///< Seconds from one IDR picture to the next (in frames: rounded, at least 1).
  int max_slice_bytes = 1200;   ///< A slice fits one RTP packet with room for its headers.
  int crf = 23;                 ///< libx264's constant rate factor (lower: better, larger).
};

/// One stream's encoder. Not thread-safe.
class H264Encoder {
 public:
  /// @throws std::runtime_error when libavcodec has no libx264 or refuses the settings.
  explicit H264Encoder(H264EncoderConfig config);
  ~H264Encoder();
  H264Encoder(const H264Encoder&) = delete;
  H264Encoder& operator=(const H264Encoder&) = delete;

  /// Encodes @p bgr (resized first if it is not the configured size); its access unit as
  /// Annex-B bytes. @p keyframe forces an IDR picture.
  std::vector<std::uint8_t> encode(const cv::Mat& bgr, bool keyframe = false);
  const H264EncoderConfig& config() const { return config_; }
  /// Frames from one IDR picture to the next.
  int keyframe_interval() const;

 private:
  struct Codec;
  H264EncoderConfig config_;
  std::unique_ptr<Codec> codec_;
  std::int64_t frames_ = 0;
};

}  // namespace cinemesh::hil
