#include "cinemesh/hil/bebop_emulator.hpp"

#include <chrono>

#include <algorithm>
#include <cmath>
#include <utility>

namespace cinemesh::hil {
namespace {

constexpr double kGravity = 9.81;
// A Bebop stops streaming to a controller it has not heard from for this long.
constexpr auto kControllerGone = std::chrono::seconds(5);

BebopLinkConfig with_video_ports(BebopLinkConfig link, const net::UdpSocket& stream, const net::UdpSocket& reports) {
  link.video_server_stream_port = stream.local_port();
  link.video_server_control_port = reports.local_port();
  return link;
}

// First-order lag of @p value towards @p target over @p dt with time constant @p tau.
double lag(double value, double target, double dt, double tau) {
  return value + (target - value) * (1.0 - std::exp(-dt / std::max(tau, 1e-6)));
}

bool airborne(arsdk::FlyingState state) {
  using arsdk::FlyingState;
  return state == FlyingState::TakingOff || state == FlyingState::Hovering || state == FlyingState::Flying ||
         state == FlyingState::Landing;
}

}  // namespace

BebopModel bebop_model_for(const DroneDynamicsSpec& dynamics) {
  BebopModel model;
  model.max_tilt = dynamics.max_tilt;
  model.max_vertical_speed = dynamics.max_vertical_speed;
  model.max_rotation_speed = dynamics.max_rotation_speed;
  model.drag = dynamics.drag;
  model.attitude_time_constant = dynamics.attitude_time_constant;
  model.vertical_time_constant = dynamics.vertical_time_constant;
  return model;
}

BebopFlightModel::BebopFlightModel(BebopModel model, Vec3 start, double yaw) : model_(model) {
  state_.position = Vec3(start.x(), start.y(), 0.0);
  state_.yaw = yaw;
}

bool BebopFlightModel::take_off() {
  if (state_.flying_state != arsdk::FlyingState::Landed || state_.battery <= 0.0) return false;
  state_.flying_state = arsdk::FlyingState::TakingOff;
  return true;
}

bool BebopFlightModel::land() {
  if (!airborne(state_.flying_state)) return false;
  state_.flying_state = arsdk::FlyingState::Landing;
  return true;
}

void BebopFlightModel::emergency() {
  if (state_.flying_state != arsdk::FlyingState::Landed) state_.flying_state = arsdk::FlyingState::Emergency;
}

void BebopFlightModel::set_pcmd(const arsdk::Pcmd& pcmd) {
  pcmd_ = pcmd;
  pcmd_age_ = 0.0;
}

void BebopFlightModel::set_camera(double tilt_deg, double pan_deg) {
  camera_tilt_target_ = deg_to_rad(std::clamp(tilt_deg, -83.0, 17.0));
  camera_pan_target_ = deg_to_rad(std::clamp(pan_deg, -35.0, 35.0));
}

void BebopFlightModel::step(double dt) {
  using arsdk::FlyingState;
  pcmd_age_ += dt;
  BebopState& s = state_;
  const Vec3 forward(std::cos(s.yaw), std::sin(s.yaw), 0.0);
  const Vec3 right(std::sin(s.yaw), -std::cos(s.yaw), 0.0);
  const bool piloted = arsdk::piloted(s.flying_state);
  const bool pcmd_fresh = piloted && pcmd_age_ < model_.pcmd_timeout;

  // Tilt: PCMD's roll/pitch when used, otherwise the autopilot brakes to a hover.
  double forward_target = 0.0;
  double right_target = 0.0;
  if (pcmd_fresh && pcmd_.flag == 1) {
    forward_target = pcmd_.pitch / 100.0 * model_.max_tilt;
    right_target = pcmd_.roll / 100.0 * model_.max_tilt;
  } else if (s.flying_state != FlyingState::Emergency) {
    const Vec3 brake = -model_.brake_gain * Vec3(s.velocity.x(), s.velocity.y(), 0.0);
    forward_target = std::clamp(std::atan(brake.dot(forward) / kGravity), -model_.max_tilt, model_.max_tilt);
    right_target = std::clamp(std::atan(brake.dot(right) / kGravity), -model_.max_tilt, model_.max_tilt);
  }
  s.forward_tilt = lag(s.forward_tilt, forward_target, dt, model_.attitude_time_constant);
  s.right_tilt = lag(s.right_tilt, right_target, dt, model_.attitude_time_constant);

  // Vertical speed by flying state.
  double climb_target = 0.0;
  if (s.flying_state == FlyingState::TakingOff) {
    // Slows down near the take-off height, as the Bebop does, instead of overshooting it.
    climb_target = std::min(model_.takeoff_speed, 1.5 * (model_.takeoff_height - s.position.z()) + 0.05);
  }
  if (s.flying_state == FlyingState::Landing) climb_target = -model_.landing_speed;
  if (pcmd_fresh) climb_target = pcmd_.gaz / 100.0 * model_.max_vertical_speed;
  if (s.flying_state == FlyingState::Emergency) {
    vertical_speed_ -= kGravity * dt;  // motors off: it falls
  } else {
    vertical_speed_ = lag(vertical_speed_, climb_target, dt, model_.vertical_time_constant);
  }

  if (airborne(s.flying_state) || s.flying_state == FlyingState::Emergency) {
    const double yaw_rate = pcmd_fresh ? -pcmd_.yaw / 100.0 * model_.max_rotation_speed : 0.0;  // PCMD yaw: clockwise
    s.yaw = wrap_angle(s.yaw + yaw_rate * dt);
    Vec3 acceleration = kGravity * std::tan(s.forward_tilt) * forward + kGravity * std::tan(s.right_tilt) * right;
    acceleration -= model_.drag * Vec3(s.velocity.x(), s.velocity.y(), 0.0);
    s.velocity.head<2>() += acceleration.head<2>() * dt;
    s.velocity.z() = vertical_speed_;
    s.position += s.velocity * dt;
  }

  const bool descending = s.flying_state == FlyingState::Landing || s.flying_state == FlyingState::Emergency;
  if (s.position.z() <= 0.0 && (descending || s.flying_state == FlyingState::Landed)) {
    s.position.z() = 0.0;
    s.velocity.setZero();
    vertical_speed_ = 0.0;
    s.forward_tilt = s.right_tilt = 0.0;
    s.flying_state = FlyingState::Landed;
  } else if (s.position.z() < 0.0) {
    s.position.z() = 0.0;  // the ground holds a flying drone that descends onto it
    vertical_speed_ = std::max(vertical_speed_, 0.0);
    s.velocity.z() = vertical_speed_;
  }
  if (s.flying_state == FlyingState::TakingOff && s.position.z() >= model_.takeoff_height) {
    s.flying_state = FlyingState::Hovering;
  } else if (piloted) {
    const bool moving = pcmd_fresh && (pcmd_.flag == 1 || pcmd_.yaw != 0 || pcmd_.gaz != 0);
    s.flying_state = moving ? FlyingState::Flying : FlyingState::Hovering;
  }

  // Gimbal slews to its target.
  const double slew = model_.gimbal_rate * dt;
  s.camera_tilt += std::clamp(camera_tilt_target_ - s.camera_tilt, -slew, slew);
  s.camera_pan += std::clamp(camera_pan_target_ - s.camera_pan, -slew, slew);

  if (airborne(s.flying_state)) {
    s.battery = std::max(0.0, s.battery - 100.0 * dt / model_.flight_time);
    if (s.battery <= 0.0) land();  // an empty battery lands the drone
  }
}

BebopEmulator::BebopEmulator(BebopModel model, Vec3 start, double yaw, GeoOrigin origin, BebopLinkConfig link,
                             H264EncoderConfig video)
    : origin_(origin),
      flight_(model, std::move(start), yaw),
      video_config_(video),
      // The stream's SSRC and first sequence number from its place on the bench: every run alike.
      packetizer_(0x42450000U | link.discovery_port, static_cast<std::uint16_t>(link.discovery_port * 7U)),
      video_socket_(net::UdpSocket::bind(link.address, 0)),
      report_socket_(net::UdpSocket::bind(link.address, 0)),
      link_(with_video_ports(std::move(link), video_socket_, report_socket_),
            [this](const arsdk::Frame& frame, BebopLinkServer::Clock::time_point) { on_command(frame); }) {}

BebopState BebopEmulator::state() const {
  std::lock_guard lock(mutex_);
  return flight_.state();
}

BebopEmulatorStatistics BebopEmulator::statistics() const {
  std::lock_guard lock(mutex_);
  return statistics_;
}

std::optional<std::uint32_t> BebopEmulator::last_pcmd_stamp() const {
  std::lock_guard lock(mutex_);
  return last_pcmd_stamp_;
}

void BebopFlightModel::set_battery(double percent) { state_.battery = std::clamp(percent, 0.0, 100.0); }

void BebopEmulator::set_battery(double percent) {
  const std::lock_guard lock(mutex_);
  flight_.set_battery(percent);
}

void BebopEmulator::set_gps_fix(bool fix) {
  const std::lock_guard lock(mutex_);
  gps_fix_ = fix;
}

void BebopEmulator::freeze_telemetry(bool frozen) {
  std::lock_guard lock(mutex_);
  telemetry_frozen_ = frozen;
}

bool BebopEmulator::telemetry_frozen() const {
  std::lock_guard lock(mutex_);
  return telemetry_frozen_;
}

void BebopEmulator::crash() {
  std::lock_guard lock(mutex_);
  flight_.emergency();
  report_flying_state();
}

void BebopEmulator::report_flying_state() {
  const arsdk::FlyingState state = flight_.state().flying_state;
  if (telemetry_frozen_ || reported_state_ == state) return;
  reported_state_ = state;
  link_.send_event(arsdk::encode_flying_state(state), true);
}

void BebopEmulator::on_command(const arsdk::Frame& frame) {
  namespace command = arsdk::command;
  std::lock_guard lock(mutex_);
  ++statistics_.commands_received;
  const std::optional<arsdk::CommandId> id = arsdk::command_of(frame.payload);
  const bool bare = frame.payload.size() == 4;  // the commands without arguments
  const auto is = [&](arsdk::CommandId expected) { return id && *id == expected; };
  if (is(command::kPcmd)) {
    if (const auto pcmd = arsdk::decode_pcmd(frame.payload)) {
      flight_.set_pcmd(*pcmd);
      last_pcmd_stamp_ = pcmd->timestamp_and_sequence & 0xFFFFFFU;
      ++statistics_.pcmd_received;
    } else {
      ++statistics_.malformed_commands;
    }
  } else if (is(command::kCameraOrientation)) {
    if (const auto camera = arsdk::decode_camera_orientation(frame.payload)) flight_.set_camera(camera->tilt, camera->pan);
    else ++statistics_.malformed_commands;
  } else if (is(command::kVideoEnable)) {
    if (const auto enable = arsdk::decode_video_enable(frame.payload)) {
      video_restarted_ = video_restarted_ || (*enable && !video_enabled_);  // a new viewer starts on an IDR picture
      video_enabled_ = *enable;
    } else {
      ++statistics_.malformed_commands;
    }
  } else if (is(command::kTakeOff) || is(command::kLanding) || is(command::kEmergency) || is(command::kFlatTrim) ||
             is(command::kAllStates)) {
    if (!bare) {
      ++statistics_.malformed_commands;
      return;
    }
    if (is(command::kTakeOff)) flight_.take_off();
    if (is(command::kLanding)) flight_.land();
    if (is(command::kEmergency)) flight_.emergency();
    if (is(command::kAllStates)) all_states_requested_ = true;
    // FlatTrim calibrates a real drone's IMU: nothing to do here.
    report_flying_state();
  } else {
    ++statistics_.unknown_commands;
  }
}

void BebopEmulator::set_video_filter(BebopLinkServer::OutgoingFilter filter) {
  std::lock_guard lock(mutex_);
  video_filter_ = std::move(filter);
}

std::uint64_t BebopEmulator::datagrams_sent() const {
  std::lock_guard lock(mutex_);
  return link_.statistics().drone_datagrams_sent + statistics_.video_packets_sent + statistics_.sender_reports_sent;
}

void BebopEmulator::camera_frame(const cv::Mat& bgr) {
  // The frame's hand-over is its wall time in the sender report: latency counts from here.
  const double wall = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  double time = 0.0;
  bool keyframe = false;
  {
    std::lock_guard lock(mutex_);
    if (!video_enabled_ || bgr.empty()) return;
    if (const auto quiet = link_.since_controller_heard(); quiet && *quiet > kControllerGone) {
      video_enabled_ = false;  // the controller went away: so does the stream
      return;
    }
    time = time_;
    keyframe = std::exchange(video_restarted_, false);
  }
  const std::optional<BebopLinkServer::VideoClient> client = link_.video_client();
  const std::uint64_t handshake = link_.statistics().handshakes;
  if (!client) {
    std::lock_guard lock(mutex_);
    ++statistics_.video_frames_unsent;
    return;
  }
  // A new controller, the stream turned on again, or a new picture size (a new SPS) starts on an IDR picture.
  keyframe = keyframe || handshake != streamed_handshake_;
  streamed_handshake_ = handshake;
  if (!encoder_ || encoder_->config().width != bgr.cols || encoder_->config().height != bgr.rows) {
    H264EncoderConfig config = video_config_;
    config.width = bgr.cols;
    config.height = bgr.rows;
    encoder_ = std::make_unique<H264Encoder>(config);
    keyframe = true;
  }
  const std::vector<std::uint8_t> access_unit = encoder_->encode(bgr, keyframe);
  const auto timestamp = static_cast<std::uint32_t>(std::llround(time * rtp::kClockRate) & 0xFFFFFFFFLL);
  const std::vector<std::vector<std::uint8_t>> packets = packetizer_.packetize(rtp::split_annex_b(access_unit), timestamp);
  std::lock_guard lock(mutex_);
  for (const std::vector<std::uint8_t>& packet : packets) {
    if (video_filter_ && !video_filter_(packet)) {
      ++statistics_.video_packets_dropped;
      continue;
    }
    try {
      video_socket_.send_to(packet, client->stream);
      ++statistics_.video_packets_sent;
      statistics_.video_bytes_sent += packet.size();
    } catch (const net::NetError&) {
      ++statistics_.video_packets_dropped;  // the network went away: the stream goes on without it
    }
  }
  if (client->control) {
    const rtp::SenderReport report{packetizer_.ssrc(), wall, timestamp, packetizer_.packets_sent(), packetizer_.octets_sent()};
    try {
      report_socket_.send_to(rtp::encode_sender_report(report), *client->control);
      ++statistics_.sender_reports_sent;
    } catch (const net::NetError&) {
      // as above: a report lost costs one latency sample
    }
  }
  ++statistics_.video_frames_sent;
}

void BebopEmulator::step(double time, double dt) {
  std::lock_guard lock(mutex_);
  time_ = time;
  flight_.step(dt);
  report_flying_state();
  send_telemetry(time);
  link_.pump();
}

void BebopEmulator::send_telemetry(double time) {
  if (telemetry_frozen_) return;
  namespace command = arsdk::command;
  const BebopState& s = flight_.state();
  const BebopModel& model = flight_.model();
  const bool everything = std::exchange(all_states_requested_, false);
  if (everything) link_.send_event(arsdk::encode_flying_state(s.flying_state), true);
  const int battery = static_cast<int>(std::ceil(s.battery));
  if (everything || battery != reported_battery_) {
    link_.send_event(arsdk::encode_battery(static_cast<std::uint8_t>(battery)), true);
    reported_battery_ = battery;
  }
  if (everything || time >= next_attitude_report_) {
    // The Bebop reports NED: pitch nose-up positive, yaw from north clockwise.
    link_.send_event(arsdk::encode_vector3(command::kAttitudeChanged,
                                           {static_cast<float>(s.right_tilt), static_cast<float>(-s.forward_tilt),
                                            static_cast<float>(wrap_angle(std::numbers::pi / 2.0 - s.yaw))}),
                     false);
    link_.send_event(arsdk::encode_vector3(command::kSpeedChanged,
                                           {static_cast<float>(s.velocity.y()), static_cast<float>(s.velocity.x()),
                                            static_cast<float>(-s.velocity.z())}),
                     false);
    link_.send_event(arsdk::encode_altitude(s.position.z()), false);
    next_attitude_report_ = std::max(next_attitude_report_ + 1.0 / model.attitude_rate, time);
  }
  if (everything || time >= next_position_report_) {
    const Vec3 gps = gps_fix_ ? local_to_gps(origin_, s.position) : Vec3(500.0, 500.0, 500.0);  // 500: unknown
    link_.send_event(arsdk::encode_position({gps.x(), gps.y(), gps.z()}), false);
    next_position_report_ = std::max(next_position_report_ + 1.0 / model.position_rate, time);
  }
}

}  // namespace cinemesh::hil
