// The Bebop 2's video path end to end: the bench's rendered frames encoded as an emulated
// Bebop 2 does (libx264), cut into RTP, put back together and decoded as onboard
// (libavcodec); what a real link does to it (loss, reordering, duplicates, truncated and
// garbage datagrams, a new resolution, a viewer joining late); the emulator streaming
// over loopback on VideoEnable and stopping on VideoEnable(0); and the receiver taking a
// stream that Debian's ffmpeg sends, not our emulator.

#include "cinemesh/common/scenario.hpp"
#include "cinemesh/hil/bebop_emulator.hpp"
#include "cinemesh/hil/camera_renderer.hpp"
#include "cinemesh/hil/h264_encoder.hpp"
#include "cinemesh/onboard/person_detector.hpp"
#include "cinemesh/onboard/bebop_autopilot.hpp"
#include "cinemesh/onboard/camera_feed.hpp"
#include "cinemesh/onboard/h264_decoder.hpp"
#include "cinemesh/onboard/rtp_h264.hpp"
#include "cinemesh/onboard/video_receiver.hpp"

#include "command_runner.hpp"

#include <gtest/gtest.h>
#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <random>
#include <future>
#include <thread>

namespace cinemesh {
namespace {

using namespace std::chrono_literals;
using Datagrams = std::vector<std::vector<std::uint8_t>>;

/// Frames of the suburban scenario from a camera circling the actor at 8 m, 3 m up (and,
/// into @p her_boxes when given, her box in each).
std::vector<cv::Mat> suburban_frames(int count, CameraModel model = {}, std::vector<cv::Rect2d>* her_boxes = nullptr) {
  const Scenario scenario = load_scenario(CINEMESH_SCENARIO_DIR "/suburban.yaml");
  const hil::CameraRenderer renderer(model, scenario.obstacles);
  hil::DynamicScene scene;
  scene.actor.feet = Vec3(scenario.actor.start.x(), scenario.actor.start.y(), 0.0);
  std::vector<cv::Mat> frames(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    const double bearing = 0.02 * k;  // about 2.4 m/s of camera motion at 15 fps
    const Vec3 middle = scene.actor.feet + Vec3(0, 0, 0.9);
    const CameraPose pose = aimed_at(middle + Vec3(8 * std::cos(bearing), 8 * std::sin(bearing), 3.0), middle);
    renderer.render(pose, scene, frames[static_cast<std::size_t>(k)]);
    if (her_boxes) her_boxes->push_back(hil::person_box(model, CameraFrame(pose), scene.actor).value_or(cv::Rect2d()));
  }
  return frames;
}

double psnr(const cv::Mat& a, const cv::Mat& b) { return cv::PSNR(a, b); }

/// Encodes @p frames and packetizes each at 1/15 s steps, from @p first_timestamp on.
std::vector<Datagrams> stream_of(const std::vector<cv::Mat>& frames, hil::H264EncoderConfig config,
                                 rtp::H264Packetizer& packetizer, std::uint32_t first_timestamp = 0) {
  hil::H264Encoder encoder(config);
  std::vector<Datagrams> per_frame;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const std::vector<std::uint8_t> unit = encoder.encode(frames[k], k == 0);
    per_frame.push_back(
        packetizer.packetize(rtp::split_annex_b(unit), first_timestamp + static_cast<std::uint32_t>(k * 6000)));
  }
  return per_frame;
}

std::vector<Datagrams> stream_of(const std::vector<cv::Mat>& frames) {
  rtp::H264Packetizer packetizer(0x1234, 100);
  return stream_of(frames, {}, packetizer);
}

TEST(H264, RenderedFramesComeBackAt856x480WithTheActorWhereSheWas) {
  std::vector<cv::Rect2d> her;
  const std::vector<cv::Mat> frames = suburban_frames(30, {}, &her);
  const std::vector<Datagrams> stream = stream_of(frames);
  rtp::H264Depacketizer depacketizer;
  H264Decoder decoder;
  // She is 100-120 px tall from 8 m: the detector looks for that much, on every third frame.
  const std::unique_ptr<PersonDetector> detector = make_person_detector(DetectorSpec{});
  const HeightRange her_size{80.0, 160.0, 1.2};
  std::size_t decoded = 0, seen = 0;
  for (std::size_t k = 0; k < stream.size(); ++k) {
    for (const auto& datagram : stream[k]) {
      EXPECT_LE(datagram.size(), rtp::kHeaderBytes + rtp::kMaxPayloadBytes);
      depacketizer.add(datagram);
    }
    const std::vector<rtp::AccessUnit> units = depacketizer.take_access_units();
    ASSERT_EQ(units.size(), 1U) << "one access unit per frame, at once (no B-frames, no lookahead)";
    EXPECT_TRUE(units[0].complete);
    EXPECT_EQ(units[0].keyframe, k % 15 == 0) << k;
    const std::optional<cv::Mat> picture = decoder.decode(units[0].annex_b);
    ASSERT_TRUE(picture) << "frame " << k;
    ASSERT_EQ(picture->cols, 856);
    ASSERT_EQ(picture->rows, 480);
    EXPECT_GT(psnr(*picture, frames[k]), 30.0) << k;
    ++decoded;
    if (k % 3 != 0) continue;
    const std::vector<PersonBox> sent = detector->detect(frames[k], her_size), received = detector->detect(*picture, her_size);
    const auto on_her = [&](const std::vector<PersonBox>& found) {
      return std::any_of(found.begin(), found.end(), [&](const PersonBox& b) { return iou(b.box, her[k]) >= 0.5; });
    };
    if (!on_her(sent)) continue;  // a house hides her from part of the circle
    EXPECT_TRUE(on_her(received)) << "found in the frame sent, and in the picture received too: " << k;
    ++seen;
  }
  EXPECT_EQ(decoded, 30U);
  EXPECT_GE(seen, 4U);
  EXPECT_EQ(depacketizer.statistics().lost, 0U);
}

TEST(H264, LossReorderingDuplicatesAndGarbageCostOnlyTheirFramesAndRecoverAtTheNextKeyframe) {
  const std::vector<cv::Mat> frames = suburban_frames(45);
  std::vector<Datagrams> stream = stream_of(frames);
  std::mt19937 random(7);
  Datagrams wire;
  for (std::size_t k = 0; k < stream.size(); ++k) {
    Datagrams& packets = stream[k];
    if (k >= 2 && k < 27) {  // a bad stretch: then a clean keyframe interval
      std::uniform_real_distribution<double> u(0.0, 1.0);
      Datagrams hit;
      for (auto& p : packets) {
        const double r = u(random);
        if (r < 0.10) continue;                                   // lost
        if (r < 0.15) hit.push_back(p);                           // duplicated
        if (r < 0.18) hit.emplace_back(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(p.size() / 3));  // truncated
        hit.push_back(std::move(p));
      }
      if (hit.size() > 2) std::swap(hit[0], hit[1]);              // reordered
      hit.emplace_back(std::vector<std::uint8_t>(200, 0xA5));     // garbage on the port
      packets = std::move(hit);
    }
    for (auto& p : packets) wire.push_back(std::move(p));
  }
  rtp::H264Depacketizer depacketizer;
  H264Decoder decoder;
  std::vector<double> quality(frames.size(), 0.0);
  std::size_t pictures = 0;
  for (const auto& datagram : wire) {
    depacketizer.add(datagram);
    for (const rtp::AccessUnit& unit : depacketizer.take_access_units()) {
      const std::optional<cv::Mat> picture = decoder.decode(unit.annex_b);
      if (!picture) continue;
      ++pictures;
      const std::size_t k = unit.timestamp / 6000;
      ASSERT_LT(k, frames.size());
      ASSERT_EQ(picture->size(), frames[k].size());
      quality[k] = psnr(*picture, frames[k]);
    }
  }
  const rtp::DepacketizerStatistics& s = depacketizer.statistics();
  EXPECT_GT(s.lost, 0U);
  EXPECT_GT(s.duplicates, 0U);
  EXPECT_GT(s.malformed, 0U);
  EXPECT_GT(s.frames_incomplete, 0U);
  EXPECT_GT(pictures, 35U) << "a lost packet costs a slice, not the stream";
  // After the bad stretch, the keyframe at 30 and everything after it is clean again.
  for (std::size_t k = 30; k < frames.size(); ++k) EXPECT_GT(quality[k], 30.0) << k;
}

TEST(H264, ANewResolutionMidStreamIsFollowedWithoutARestart) {
  const std::vector<cv::Mat> large = suburban_frames(5);
  CameraModel small_model;
  small_model.width = 640;
  small_model.height = 360;
  const std::vector<cv::Mat> small = suburban_frames(5, small_model);
  hil::H264EncoderConfig config;
  rtp::H264Packetizer packetizer(0x1234, 100);
  std::vector<Datagrams> first = stream_of(large, config, packetizer);
  config.width = 640;
  config.height = 360;
  // A new SPS on the same stream: same SSRC, the sequence and the clock going on.
  std::vector<Datagrams> second = stream_of(small, config, packetizer, 5 * 6000);
  rtp::H264Depacketizer depacketizer;
  H264Decoder decoder;
  std::vector<cv::Size> sizes;
  for (auto* part : {&first, &second}) {
    for (const Datagrams& frame : *part) {
      for (const auto& d : frame) depacketizer.add(d);
      for (const rtp::AccessUnit& unit : depacketizer.take_access_units()) {
        if (const auto picture = decoder.decode(unit.annex_b)) sizes.push_back(picture->size());
      }
    }
  }
  ASSERT_EQ(sizes.size(), 10U);
  EXPECT_EQ(sizes.front(), cv::Size(856, 480));
  EXPECT_EQ(sizes.back(), cv::Size(640, 360));
  EXPECT_EQ(decoder.statistics().size_changes, 1U);
}

TEST(H264, AViewerJoiningMidStreamSeesPicturesFromTheNextKeyframe) {
  const std::vector<Datagrams> stream = stream_of(suburban_frames(20));
  rtp::H264Depacketizer depacketizer;
  CameraFeed feed;
  std::optional<std::size_t> first_picture;
  for (std::size_t k = 5; k < stream.size(); ++k) {
    for (const auto& d : stream[k]) depacketizer.add(d);
    const std::vector<rtp::AccessUnit> units = depacketizer.take_access_units();
    if (feed.take(units, nullptr) && !first_picture) first_picture = k;
  }
  ASSERT_TRUE(first_picture);
  EXPECT_EQ(*first_picture, 15U) << "frames 5..14 refer to a keyframe this viewer never had";
  EXPECT_GT(feed.decoder_statistics().errors + feed.statistics().damaged_pictures, 0U);
}

TEST(H264, GarbageAccessUnitsAreRefusedAndTheNextKeyframeDecodes) {
  H264Decoder decoder;
  std::mt19937 random(3);
  for (int i = 0; i < 50; ++i) {
    std::vector<std::uint8_t> junk(1 + random() % 3000);
    for (auto& b : junk) b = static_cast<std::uint8_t>(random());
    if (i % 2 == 0) junk.insert(junk.begin(), {0, 0, 0, 1, 0x65});  // looks like an IDR slice
    EXPECT_NO_THROW(decoder.decode(junk));
  }
  const std::vector<cv::Mat> frames = suburban_frames(1);
  hil::H264Encoder encoder({});
  const auto picture = decoder.decode(encoder.encode(frames[0], true));
  ASSERT_TRUE(picture);
  EXPECT_GT(psnr(*picture, frames[0]), 30.0);
}

TEST(BebopVideo, TheEmulatorStreamsOnVideoEnableAndStopsOnVideoEnableOff) {
  const std::vector<cv::Mat> frames = suburban_frames(1);
  hil::BebopEmulator drone(hil::BebopModel{}, Vec3::Zero(), 0.0, GeoOrigin{});
  BebopConfig config;
  config.drone = net::Endpoint{"127.0.0.1", drone.discovery_port()};
  BebopAutopilot autopilot(config);
  autopilot.connect();
  ASSERT_TRUE(autopilot.video_ports());
  CameraFeed feed;
  const auto sender_clock = [&](std::uint32_t ts) { return autopilot.video_sender_wall_seconds(ts); };
  // Frames every 10 ms for up to 2 s, until @p enough pictures came.
  const auto stream_for = [&](std::size_t enough) {
    for (int i = 0; i < 200 && feed.statistics().pictures < enough; ++i) {
      drone.step(0.01 * i, 0.01);
      drone.camera_frame(frames[0]);
      std::this_thread::sleep_for(10ms);
      feed.take(autopilot.take_video(), sender_clock);
    }
  };
  stream_for(1);
  EXPECT_EQ(feed.statistics().pictures, 0U) << "no stream before VideoEnable";
  EXPECT_EQ(drone.statistics().video_frames_sent, 0U);
  // The ack may come back before the emulator has acted on the command: the stream starts soon after.
  ASSERT_EQ(autopilot.enable_video(true).get(), CommandOutcome::Acknowledged);
  stream_for(5);
  ASSERT_GE(feed.statistics().pictures, 5U);
  EXPECT_EQ(autopilot.video_statistics().stream.lost, 0U) << "loopback loses nothing";
  EXPECT_EQ(feed.statistics().damaged_pictures, 0U);
  ASSERT_FALSE(feed.statistics().latency_ms.empty()) << "the sender reports date every picture";
  EXPECT_GE(feed.statistics().latency_ms.front(), 0.0);
  EXPECT_LT(feed.statistics().latency_ms.front(), 1000.0);
  EXPECT_EQ(autopilot.video_statistics().sender_reports, drone.statistics().sender_reports_sent);

  ASSERT_EQ(autopilot.enable_video(false).get(), CommandOutcome::Acknowledged);
  std::this_thread::sleep_for(50ms);
  const std::uint64_t sent = drone.statistics().video_frames_sent;
  for (int i = 0; i < 10; ++i) drone.camera_frame(frames[0]);
  EXPECT_EQ(drone.statistics().video_frames_sent, sent) << "VideoEnable(0) stops the stream";

  // Turned on again, the stream starts on an IDR picture: a decoder that joins now
  // (a fresh one) has a picture from the first frame or two, not a second later.
  ASSERT_EQ(autopilot.enable_video(true).get(), CommandOutcome::Acknowledged);
  CameraFeed fresh;
  int frames_until_picture = 0;
  for (int i = 0; i < 100 && fresh.statistics().pictures == 0; ++i) {
    drone.camera_frame(frames[0]);
    std::this_thread::sleep_for(10ms);
    fresh.take(autopilot.take_video(), sender_clock);
    if (drone.statistics().video_frames_sent > sent) ++frames_until_picture;
  }
  EXPECT_GE(fresh.statistics().pictures, 1U);
  EXPECT_LE(frames_until_picture, 2);
}

TEST(BebopVideo, ALossyStreamIsCountedAndLockStepWaitsForNoDroppedPacket) {
  const std::vector<cv::Mat> frames = suburban_frames(30);
  hil::BebopEmulator drone(hil::BebopModel{}, Vec3::Zero(), 0.0, GeoOrigin{});
  drone.set_video_filter(hil::BebopLinkServer::drop_fraction(0.2, 11));
  BebopConfig config;
  config.drone = net::Endpoint{"127.0.0.1", drone.discovery_port()};
  BebopAutopilot autopilot(config);
  autopilot.connect();
  ASSERT_EQ(autopilot.enable_video(true).get(), CommandOutcome::Acknowledged);
  std::this_thread::sleep_for(50ms);  // the emulator's link thread has taken the command in
  CameraFeed feed;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    drone.step(k / 15.0, 1 / 15.0);
    drone.camera_frame(frames[k]);
    // Lock-step: every datagram the drone says it sent arrives (none it dropped is waited for).
    const auto deadline = std::chrono::steady_clock::now() + 2s;
    while (autopilot.drone_datagrams_received() < drone.datagrams_sent() && std::chrono::steady_clock::now() < deadline) {
      autopilot.drain();
      std::this_thread::sleep_for(1ms);
    }
    ASSERT_EQ(autopilot.drone_datagrams_received(), drone.datagrams_sent()) << "frame " << k;
    feed.take(autopilot.take_video(), nullptr);
  }
  const hil::BebopEmulatorStatistics sent = drone.statistics();
  const VideoStatistics received = autopilot.video_statistics();
  EXPECT_GT(sent.video_packets_dropped, 0U);
  EXPECT_EQ(received.stream.packets, sent.video_packets_sent);
  EXPECT_GT(received.stream.frames_incomplete, 0U);
  EXPECT_GT(feed.statistics().pictures, 5U) << "frames whose packets all came are decoded";
}

TEST(VideoReceiverTest, TakesOnlyThePortsTheDroneNamed) {
  // One address, many drones (loopback, or a shared interface): a datagram from another
  // port than the drone's arstream2_server ports is another stream's, and is dropped.
  VideoReceiver receiver("127.0.0.1", 0, 0, "127.0.0.1");
  const net::UdpSocket drone_stream = net::UdpSocket::bind("127.0.0.1", 0);
  const net::UdpSocket drone_control = net::UdpSocket::bind("127.0.0.1", 0);
  const net::UdpSocket other = net::UdpSocket::bind("127.0.0.1", 0);
  receiver.expect_sender_ports(drone_stream.local_port(), drone_control.local_port());
  const std::vector<std::uint8_t> junk{0x80, 0x60, 0x00, 0x01};  // an RTP header, cut short
  other.send_to(junk, {"127.0.0.1", receiver.stream_port()});
  other.send_to(junk, {"127.0.0.1", receiver.control_port()});
  drone_stream.send_to(junk, {"127.0.0.1", receiver.stream_port()});
  drone_control.send_to(junk, {"127.0.0.1", receiver.control_port()});
  VideoStatistics s;
  for (int k = 0; k < 100 && receiver.datagrams() + s.foreign_datagrams < 4; ++k) {
    receiver.drain();
    s = receiver.statistics();
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_EQ(s.foreign_datagrams, 2U) << "the other port's, on both ports";
  EXPECT_EQ(receiver.datagrams(), 2U) << "the drone's own";
  EXPECT_EQ(s.stream.malformed, 1U) << "the drone's junk is judged (and refused) as its stream";
  EXPECT_EQ(s.malformed_reports, 1U);
}

TEST(Interop, TheOnboardReceiverDecodesAStreamDebiansFfmpegSends) {
  if (testing::run_command("command -v ffmpeg").exit_code != 0) GTEST_SKIP() << "no ffmpeg (scripts/install-deps installs it)";
  VideoReceiver receiver("127.0.0.1", 0, 0);
  // libx264 as ffmpeg's RTP muxer packs it: parameter sets and slices as single NAL units,
  // the larger slices in FU-A fragments (its packets are at most 1472 bytes).
  const std::string command = fmt::format(
      "ffmpeg -v error -re -f lavfi -i testsrc=size=856x480:rate=30 -t 3 -c:v libx264 -preset ultrafast -bf 0 -g 30 "
      "-f rtp rtp://127.0.0.1:{}",
      receiver.stream_port());
  auto sender = std::async(std::launch::async, [&] { return testing::run_command(command); });
  CameraFeed feed;
  std::optional<cv::Size> size;
  const auto give_up = std::chrono::steady_clock::now() + 30s;
  while (sender.wait_for(10ms) != std::future_status::ready && std::chrono::steady_clock::now() < give_up) {
    if (const auto picture = feed.take(receiver.take_access_units(), nullptr)) size = picture->size();
  }
  if (const auto picture = feed.take(receiver.take_access_units(), nullptr)) size = picture->size();
  const testing::CommandResult sent = sender.get();
  ASSERT_EQ(sent.exit_code, 0) << sent.err;
  const VideoStatistics s = receiver.statistics();
  ASSERT_TRUE(size);
  EXPECT_EQ(*size, cv::Size(856, 480));
  EXPECT_GE(feed.statistics().pictures, 80U) << "3 s at 30 fps";
  EXPECT_EQ(s.stream.lost, 0U);
  EXPECT_EQ(s.stream.malformed, 0U);
  EXPECT_EQ(feed.statistics().damaged_pictures, 0U);
}

}  // namespace
}  // namespace cinemesh
