#pragma once
/// @file
/// The Parrot Bebop 2 as an Autopilot, over its ARSDK3 network protocol: a TCP
/// discovery handshake (JSON with our UDP port; the drone answers with status
/// and its own port), then UDP frames. One I/O thread resends PCMD every 50 ms,
/// resends unacknowledged commands, answers pings and decodes telemetry.

#include "cinemesh/common/geodesy.hpp"
#include "cinemesh/common/net.hpp"
#include "cinemesh/onboard/arsdk_session.hpp"
#include "cinemesh/onboard/autopilot.hpp"

#include <atomic>
#include <map>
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
  /// The newest whole camera frame (the stream's bytes: JPEG from the HIL bench) that
  /// came since the last call; nothing if none did.
  std::optional<std::vector<std::uint8_t>> take_video_frame();
  /// Datagrams of the drone's own (events and video, resends included) received so far:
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
  arsdk::VideoAssembler video_;
  std::optional<std::vector<std::uint8_t>> video_frame_;  ///< Newest whole frame, not yet taken.
  std::uint64_t malformed_video_ = 0;
  std::uint64_t drone_datagrams_ = 0;
  std::uint64_t datagrams_sent_ = 0;
  std::string last_error_;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace cinemesh
