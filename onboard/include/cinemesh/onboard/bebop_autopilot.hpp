#pragma once
/// @file
/// The Parrot Bebop 2 as an Autopilot, over its ARSDK3 network protocol: a TCP
/// discovery handshake (JSON with our UDP ports; the drone answers with status
/// and its own port), then UDP frames. One I/O thread resends PCMD every 50 ms,
/// resends unacknowledged commands, answers pings and decodes telemetry. The camera
/// comes as a Bebop 2 sends it: H.264 over RTP to the ports named in the handshake
/// (VideoReceiver), once asked for with VideoEnable.

#include "cinemesh/common/geodesy.hpp"
#include "cinemesh/common/net.hpp"
#include "cinemesh/onboard/arsdk_session.hpp"
#include "cinemesh/onboard/autopilot.hpp"
#include "cinemesh/onboard/video_receiver.hpp"

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

namespace cinemesh {

/// How to reach a Bebop and how the link behaves.
struct BebopConfig {
  net::Endpoint drone{"192.168.42.1", 44444};           ///< The drone's discovery (TCP) endpoint.
  std::string controller_name = "cinemesh";
  /// Our UDP port for the drone's frames, told to it in the handshake; 0 (default):
  /// any free port, so that several controllers share a host (ARSDK's apps use 43210).
  std::uint16_t d2c_port = 0;
  /// Our RTP (H.264) and RTCP ports for the drone's video, told to it in the handshake
  /// (arstream2_client_stream_port / _control_port; ARSDK's apps use 55004 and 55005);
  /// 0 (default): any free port.
  std::uint16_t video_stream_port = 0;
  std::uint16_t video_control_port = 0;
  /// False: the ports above (both set) are named in the handshake but another program
  /// listens on them (a player reading Parrot's SDP); take_video() stays empty.
  bool receive_video = true;
  std::chrono::milliseconds connect_timeout{3000};      ///< For the TCP handshake.
  std::chrono::milliseconds pcmd_period{50};            ///< PCMD resend period (the Bebop expects 50 ms).
  std::chrono::milliseconds ping_period{1000};          ///< Our pings, for the round trip.
  std::chrono::milliseconds camera_resend_period{500};  ///< Camera orientation is unacknowledged: resend it.
  arsdk::SessionConfig session;                         ///< Ack timeout and retries.
  GeoOrigin origin;                                     ///< ENU origin for the GPS positions.
};

/// Reads a BebopConfig's link fields from @p address ("192.168.42.1[:44444]").
BebopConfig bebop_config_for(const std::string& address);

class BebopAutopilot final : public Autopilot {
 public:
  explicit BebopAutopilot(BebopConfig config);
  ~BebopAutopilot() override;
  BebopAutopilot(const BebopAutopilot&) = delete;
  BebopAutopilot& operator=(const BebopAutopilot&) = delete;

  void connect() override;
  void disconnect() override;
  std::future<CommandOutcome> take_off() override;
  std::future<CommandOutcome> land() override;
  std::future<CommandOutcome> emergency() override;
  void set_piloting(const PilotingCommand& command) override;
  void set_camera_orientation(double tilt_deg, double pan_deg) override;
  Telemetry telemetry() const override;
  LinkStatus link_status() const override;

  /// Lock-step (HIL): sets the piloting command and sends it at once, stamped with
  /// @p stamp_ms (the bench's tick) instead of the wall clock; the 50 ms resends keep it.
  void send_piloting_now(const PilotingCommand& command, std::uint32_t stamp_ms);
  /// Processes every datagram already queued from the drone before returning
  /// (lock-step: the telemetry of the last tick is in before the next is computed).
  void drain();

  /// Asks the drone to stream its camera (ardrone3 MediaStreaming.VideoEnable).
  std::future<CommandOutcome> enable_video(bool on);
  /// The camera's access units (H.264) that came whole or damaged since the last call,
  /// oldest first; nothing before connect().
  std::vector<rtp::AccessUnit> take_video();
  /// The drone's wall clock when it sent the picture of @p rtp_timestamp (RTCP sender reports).
  std::optional<double> video_sender_wall_seconds(std::uint32_t rtp_timestamp) const;
  /// What came in on the video ports.
  VideoStatistics video_statistics() const;
  /// The video ports we listen on (known once connected).
  std::optional<std::pair<std::uint16_t, std::uint16_t>> video_ports() const;
  /// Datagrams of the drone's own (events, video and its reports, resends included) received so far:
  /// lock-step waits until it has every one the bench says the drone sent.
  std::uint64_t drone_datagrams_received() const;
  /// Datagrams sent to the drone so far (commands, resends, acks, pings): lock-step's
  /// answer to a tick says how many, and the bench takes them all in before it steps.
  std::uint64_t datagrams_sent() const;

  /// The gimbal orientation last commanded (as sent: whole degrees within the range).
  std::optional<arsdk::CameraOrientation> camera_orientation() const;

  /// The UDP port the drone sends to (known once connected).
  std::uint16_t d2c_port() const;

 private:
  using Clock = arsdk::Session::Clock;

  void run();
  void process_queued();  // with receive_mutex_ held
  void send_pcmd(Clock::time_point now);
  std::future<CommandOutcome> send_acknowledged(std::uint8_t buffer, std::vector<std::uint8_t> payload);
  void handle(const arsdk::Frame& frame, Clock::time_point now);
  void send_periodic(Clock::time_point now);
  void flush(Clock::time_point now);
  void fail_pending();

  BebopConfig config_;
  mutable std::mutex mutex_;  // guards everything below except running_ and thread_
  arsdk::Session session_;
  std::optional<net::UdpSocket> socket_;
  net::Endpoint c2d_;
  std::map<std::uint64_t, std::promise<CommandOutcome>> pending_;
  PilotingCommand piloting_;
  std::uint8_t pcmd_sequence_ = 0;
  std::optional<std::uint32_t> pcmd_stamp_ms_;  ///< Lock-step: the bench's tick instead of the wall clock.
  std::mutex receive_mutex_;  // one thread takes and processes datagrams at a time (I/O thread or drain)
  std::optional<arsdk::CameraOrientation> camera_;
  bool camera_dirty_ = false;
  Clock::time_point started_{};
  Clock::time_point next_pcmd_{};
  Clock::time_point next_ping_{};
  Clock::time_point next_camera_{};
  Telemetry telemetry_;
  std::uint64_t unknown_commands_ = 0;
  std::uint64_t malformed_commands_ = 0;
  std::uint64_t foreign_datagrams_ = 0;
  std::uint64_t pcmd_sent_ = 0;
  std::unique_ptr<VideoReceiver> video_;  ///< Made at connect() (unless another program takes the video).
  std::uint64_t drone_datagrams_ = 0;
  std::uint64_t datagrams_sent_ = 0;
  std::string last_error_;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace cinemesh
