// `cinemesh bench video`: the Bebop 2's video path at its stream geometry (856 x 480):
// encode and decode time per frame, one core each (medians, p99), and the latency from a
// frame's hand-over to the emulated Bebop to its decoded picture at the receiver, over
// loopback UDP in real time, with the bytes per second it took. Baseline in the same run:
// the JPEG (quality 90) the emulator streamed before, encoded and decoded on the same frames.

#include "commands.hpp"
#include "cinemesh/common/statistics.hpp"

#include "cinemesh/hil/bebop_emulator.hpp"
#include "cinemesh/hil/camera_renderer.hpp"
#include "cinemesh/hil/h264_encoder.hpp"
#include "cinemesh/onboard/bebop_autopilot.hpp"
#include "cinemesh/onboard/camera_feed.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <iostream>
#include <thread>

namespace cinemesh::cli {
namespace {

/// @p count frames of suburban from a camera circling the actor at 8 m, 3 m up, 2.4 m/s.
std::vector<cv::Mat> orbit_frames(int count, double frame_rate) {
  const Scenario scenario = load_scenario(resolve_scenario("suburban"));
  const hil::CameraRenderer renderer(CameraModel{}, scenario.obstacles);
  hil::DynamicScene scene;
  scene.actor.feet = Vec3(scenario.actor.start.x(), scenario.actor.start.y(), 0.0);
  const Vec3 middle = scene.actor.feet + Vec3(0, 0, 0.9);
  std::vector<cv::Mat> frames(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    const double bearing = 0.3 * k / frame_rate;
    renderer.render(aimed_at(middle + Vec3(8 * std::cos(bearing), 8 * std::sin(bearing), 3.0), middle), scene,
                    frames[static_cast<std::size_t>(k)]);
  }
  return frames;
}

nlohmann::json summary(const std::vector<double>& samples) {
  if (samples.empty()) return nullptr;
  return {{"p50", percentile(samples, 0.5)}, {"p99", percentile(samples, 0.99)}, {"samples", samples.size()}};
}

}  // namespace

int run_video_bench(bool json, bool quick) {
  const double frame_rate = 15.0;
  const int count = quick ? 45 : 450;  // 3 s or 30 s of stream
  const std::vector<cv::Mat> frames = orbit_frames(count, frame_rate);

  // Encode and decode alone, one thread each: H.264 as the Bebop 2, JPEG as the old stream.
  std::vector<double> h264_encode, h264_decode, jpeg_encode, jpeg_decode;
  std::size_t h264_bytes = 0, jpeg_bytes = 0;
  hil::H264EncoderConfig config;
  config.frame_rate = frame_rate;
  {
    hil::H264Encoder encoder(config);
    H264Decoder decoder;
    std::vector<std::uint8_t> jpeg;
    for (const cv::Mat& frame : frames) {
      auto start = Clock::now();
      const std::vector<std::uint8_t> unit = encoder.encode(frame);
      h264_encode.push_back(milliseconds_since(start));
      h264_bytes += unit.size();
      start = Clock::now();
      if (!decoder.decode(unit)) throw std::runtime_error("bench video: a frame did not decode");
      h264_decode.push_back(milliseconds_since(start));
      start = Clock::now();
      cv::imencode(".jpg", frame, jpeg, {cv::IMWRITE_JPEG_QUALITY, 90});
      jpeg_encode.push_back(milliseconds_since(start));
      jpeg_bytes += jpeg.size();
      start = Clock::now();
      if (cv::imdecode(jpeg, cv::IMREAD_COLOR).empty()) throw std::runtime_error("bench video: a JPEG did not decode");
      jpeg_decode.push_back(milliseconds_since(start));
    }
  }

  // The stream in real time over loopback: an emulated Bebop 2 on one thread, the
  // onboard receiver and decoder polling every 2 ms on this one.
  hil::BebopEmulator drone(hil::BebopModel{}, Vec3::Zero(), 0.0, GeoOrigin{}, {}, config);
  BebopConfig link;
  link.drone = net::Endpoint{"127.0.0.1", drone.discovery_port()};
  BebopAutopilot autopilot(link);
  autopilot.connect();
  if (autopilot.enable_video(true).get() != CommandOutcome::Acknowledged) {
    throw std::runtime_error("bench video: the emulator did not acknowledge VideoEnable");
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // its link thread has acted on it
  CameraFeed feed;
  const auto sender_clock = [&autopilot](std::uint32_t ts) { return autopilot.video_sender_wall_seconds(ts); };
  std::atomic<bool> sending{true};
  const auto stream_start = Clock::now();
  std::thread bebop([&] {
    for (std::size_t k = 0; k < frames.size(); ++k) {
      std::this_thread::sleep_until(stream_start + std::chrono::duration<double>(k / frame_rate));
      drone.step(k / frame_rate, 1.0 / frame_rate);
      drone.camera_frame(frames[k]);
    }
    sending = false;
  });
  while (sending || feed.statistics().access_units < drone.statistics().video_frames_sent) {
    feed.take(autopilot.take_video(), sender_clock);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    if (!sending && milliseconds_since(stream_start) > 1000.0 * (count / frame_rate + 2.0)) break;
  }
  bebop.join();
  const VideoStatistics received = autopilot.video_statistics();
  const double seconds = count / frame_rate;
  const double interval_ms = 1000.0 / frame_rate;
  const nlohmann::json result{
      {"frames", count},
      {"frame_size", {CameraModel{}.width, CameraModel{}.height}},
      {"frame_rate", frame_rate},
      {"h264", {{"encode_ms", summary(h264_encode)}, {"decode_ms", summary(h264_decode)},
                {"bytes_per_frame", static_cast<double>(h264_bytes) / count}}},
      {"jpeg_q90_baseline", {{"encode_ms", summary(jpeg_encode)}, {"decode_ms", summary(jpeg_decode)},
                             {"bytes_per_frame", static_cast<double>(jpeg_bytes) / count}}},
      {"stream", {{"latency_ms", summary(feed.statistics().latency_ms)},
                  {"latency_frame_intervals_p99", percentile(feed.statistics().latency_ms, 0.99) / interval_ms},
                  {"bytes_per_s", static_cast<double>(received.stream.bytes) / seconds},
                  {"packets", received.stream.packets},
                  {"packets_lost", received.stream.lost},
                  {"pictures", feed.statistics().pictures}}}};
  if (json) {
    std::cout << result.dump(2) << std::endl;
    return 0;
  }
  std::cout << fmt::format("Video bench: {} frames of suburban at {} x {}, {} fps (one thread each)\n", count,
                           CameraModel{}.width, CameraModel{}.height, frame_rate);
  std::cout << fmt::format("{:>26} | {:>10} | {:>10} | {:>10} | {:>10} | {:>9}\n", "codec", "enc p50", "enc p99",
                           "dec p50", "dec p99", "kB/frame");
  const auto row = [&](const char* name, const std::vector<double>& enc, const std::vector<double>& dec, std::size_t bytes) {
    std::cout << fmt::format("{:>26} | {:>7.2f} ms | {:>7.2f} ms | {:>7.2f} ms | {:>7.2f} ms | {:>9.1f}\n", name,
                             percentile(enc, 0.5), percentile(enc, 0.99), percentile(dec, 0.5), percentile(dec, 0.99),
                             static_cast<double>(bytes) / count / 1000.0);
  };
  row("H.264 (libx264/libavcodec)", h264_encode, h264_decode, h264_bytes);
  row("JPEG q90 (the old stream)", jpeg_encode, jpeg_decode, jpeg_bytes);
  const auto& latency = feed.statistics().latency_ms;
  std::cout << fmt::format(
      "stream over loopback, real time: {} pictures, {} packets ({} lost), {:.0f} kB/s; hand-over to decoded "
      "p50 {:.2f} ms, p99 {:.2f} ms ({:.2f} frame intervals)\n",
      feed.statistics().pictures, received.stream.packets, received.stream.lost,
      static_cast<double>(received.stream.bytes) / seconds / 1000.0, percentile(latency, 0.5), percentile(latency, 0.99),
      percentile(latency, 0.99) / interval_ms);
  return 0;
}

}  // namespace cinemesh::cli
