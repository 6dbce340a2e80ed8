#pragma once
/// @file
/// An emulated Parrot Bebop 2: the ARSDK3 link (BebopLinkServer) in front of a
/// flight model the onboard stack cannot tell from the aircraft at its interface.
/// Flying-state machine (landed, taking off, hovering, flying, landing,
/// emergency); PCMD percentages -> commanded tilt, vertical speed and yaw rate under
/// the configured limits; first-order attitude and climb response; linear drag;
/// an active brake to a hover when roll/pitch are not used or PCMD stops; the
/// gimbal within its range; telemetry at the Bebop's rates; the camera as H.264 over RTP
/// (stream v2, as a Bebop 2 sends it). Time is the caller's:
/// step() advances it, so the bench runs lock-step or real time.

#include "cinemesh/common/geodesy.hpp"
#include "cinemesh/common/geometry.hpp"
#include "cinemesh/common/scenario.hpp"
#include "cinemesh/hil/airframe.hpp"
#include "cinemesh/hil/bebop_link_server.hpp"
#include "cinemesh/hil/h264_encoder.hpp"
#include "cinemesh/onboard/arsdk_codec.hpp"
#include "cinemesh/onboard/rtp_h264.hpp"

#include <memory>
#include <mutex>

namespace cinemesh::hil {

/// The flight model's parameters (Bebop 2 defaults; the scenario may override them).
struct BebopModel {
  double max_tilt = deg_to_rad(20.0);              ///< PCMD roll/pitch 100 % [rad] (settable 5-30 deg).
  double max_vertical_speed = 1.5;                 ///< PCMD gaz 100 % [m/s] (settable 0.5-2.5).
  double max_rotation_speed = deg_to_rad(100.0);   ///< PCMD yaw 100 % [rad/s] (settable 10-200 deg/s).
  double attitude_time_constant = 0.15;            ///< Tilt follows its command with this lag [s].
  double vertical_time_constant = 0.25;            ///< Climb rate follows its command with this lag [s].
  double drag = 0.35;                              ///< Linear drag [1/s]: top speed g tan(max tilt) / drag.
  double brake_gain = 1.5;                         ///< Hover brake: velocity [m/s] -> acceleration [m/s^2].
  double takeoff_height = 1.0;                     ///< Where a take-off ends in a hover [m].
  double takeoff_speed = 0.8;                      ///< Climb rate during take-off [m/s].
  double landing_speed = 0.6;                      ///< Descent rate during landing [m/s].
  double pcmd_timeout = 0.5;                       ///< No PCMD for this long: brake to a hover [s].
  double gimbal_rate = deg_to_rad(180.0);          ///< Gimbal slew rate [rad/s].
  double flight_time = 1500.0;                     ///< A full battery's hover time [s] (about 25 min).
  double attitude_rate = 5.0;                      ///< AttitudeChanged, SpeedChanged, AltitudeChanged [Hz].
  double position_rate = 1.0;                      ///< PositionChanged (GPS) [Hz].
};

/// The flight model of a scenario's drones (its dynamics; Bebop 2 defaults elsewhere).
BebopModel bebop_model_for(const DroneDynamicsSpec& dynamics);

/// The flight model alone (no link, no clock): deterministic, stepped by its owner.
class BebopFlightModel {
 public:
  BebopFlightModel(BebopModel model, Vec3 start, double yaw);

  /// Landed -> taking off; false (ignored) in any other state or with an empty battery.
  bool take_off();
  /// Airborne -> landing; false (ignored) on the ground.
  bool land();
  /// Motors off: it falls, then lies landed.
  void emergency();
  /// The latest piloting command; it expires after model.pcmd_timeout.
  void set_pcmd(const arsdk::Pcmd& pcmd);
  /// Gimbal target [degrees], clamped to tilt [-83, 17] and pan [-35, 35].
  void set_camera(double tilt_deg, double pan_deg);
  void step(double dt);
  /// The battery's charge now [%, 0..100] (a preflight fault: a drone brought half charged).
  void set_battery(double percent);
  const BebopState& state() const { return state_; }
  const BebopModel& model() const { return model_; }

 private:
  BebopModel model_;
  BebopState state_;
  arsdk::Pcmd pcmd_;
  double pcmd_age_ = 1e9;  ///< Seconds since the last PCMD.
  double camera_tilt_target_ = 0.0;
  double camera_pan_target_ = 0.0;
  double vertical_speed_ = 0.0;
};

/// Counters of what the emulator was asked to do.
struct BebopEmulatorStatistics {
  std::uint64_t pcmd_received = 0;
  std::uint64_t commands_received = 0;   ///< Every command frame, PCMD included.
  std::uint64_t unknown_commands = 0;    ///< Not an ardrone3/common command the emulator models.
  std::uint64_t malformed_commands = 0;  ///< A known command with bad arguments.
  std::uint64_t video_frames_sent = 0;      ///< Camera frames encoded and streamed (H.264 over RTP).
  std::uint64_t video_packets_sent = 0;     ///< RTP packets put on the wire.
  std::uint64_t video_packets_dropped = 0;  ///< RTP packets the video filter dropped (video-loss faults).
  std::uint64_t video_bytes_sent = 0;       ///< Their datagrams' bytes.
  std::uint64_t sender_reports_sent = 0;    ///< RTCP sender reports, one after each frame.
  std::uint64_t video_frames_unsent = 0;    ///< Frames while streaming was asked for but the controller named no port.
};

/// The flight model behind a Bebop's ARSDK3 link, with telemetry at the Bebop's rates.
class BebopEmulator final : public Airframe {
 public:
  /// A landed drone at @p start facing @p yaw; its link listens at once. @p video sets the
  /// stream's encoder (its size follows the frames given to camera_frame).
  BebopEmulator(BebopModel model, Vec3 start, double yaw, GeoOrigin origin, BebopLinkConfig link = {},
                H264EncoderConfig video = {});

  std::uint16_t discovery_port() const { return link_.discovery_port(); }
  /// Advances the flight by @p dt seconds to @p time (the bench's clock) and sends the telemetry due.
  void step(double time, double dt) override;
  BebopState state() const override;
  BebopEmulatorStatistics statistics() const;
  BebopLinkServer& link() { return link_; }
  /// The timestamp (low 24 bits, ms) of the last PCMD received; nothing before the first.
  std::optional<std::uint32_t> last_pcmd_stamp() const;

  /// Stops (or restarts) telemetry, as a frozen sensor link would (fault injection).
  void freeze_telemetry(bool frozen);
  bool telemetry_frozen() const;
  /// The battery's charge now [%] (fault injection: a low battery at the preflight).
  void set_battery(double percent);
  /// Without a fix the Bebop reports its GPS position unknown (500, 500, 500), as indoors.
  void set_gps_fix(bool fix);
  /// A crash: motors cut (the bench calls this on a collision).
  void crash() override;
  /// Streams @p bgr as a Bebop 2 does, once the controller asked (MediaStreaming.VideoEnable)
  /// and while it is heard from: H.264 (an IDR picture first, and on every new size) in RTP
  /// packets to its arstream2_client_stream_port, then an RTCP sender report dating the
  /// frame to its control port. Called by one thread (the bench's).
  void camera_frame(const cv::Mat& bgr) override;
  /// Returns false to drop an RTP packet (the video-loss fault; seeded: repeatable).
  void set_video_filter(BebopLinkServer::OutgoingFilter filter);
  /// Datagrams of the drone's own sent so far (events on the link, video packets and
  /// reports put on the wire): what a lock-step controller waits to have.
  std::uint64_t datagrams_sent() const;

 private:
  void on_command(const arsdk::Frame& frame);
  void report_flying_state();
  void send_telemetry(double time);

  GeoOrigin origin_;
  mutable std::mutex mutex_;  // guards everything below but link_
  BebopFlightModel flight_;
  std::optional<arsdk::FlyingState> reported_state_;
  std::optional<std::uint32_t> last_pcmd_stamp_;
  double next_attitude_report_ = 0.0;
  double next_position_report_ = 0.0;
  int reported_battery_ = -1;
  bool telemetry_frozen_ = false;
  bool gps_fix_ = true;
  bool all_states_requested_ = false;
  bool video_enabled_ = false;
  bool video_restarted_ = false;  ///< VideoEnable(1) after none or (0): the next frame is an IDR picture.
  double time_ = 0.0;  ///< The bench's clock at the last step: the frames' RTP time.
  BebopLinkServer::OutgoingFilter video_filter_;
  BebopEmulatorStatistics statistics_;
  // The video stream: touched by camera_frame's thread only.
  H264EncoderConfig video_config_;
  std::unique_ptr<H264Encoder> encoder_;
  rtp::H264Packetizer packetizer_;
  std::uint64_t streamed_handshake_ = 0;  ///< The handshake whose controller the stream goes to.
  net::UdpSocket video_socket_;   ///< RTP leaves from here,
  net::UdpSocket report_socket_;  ///< RTCP from here.
  BebopLinkServer link_;  // last: its threads call on_command and must stop first
};

}  // namespace cinemesh::hil
