#include "cinemesh/onboard/bebop_autopilot.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <utility>
#include <cmath>

namespace cinemesh {
namespace {

constexpr std::chrono::milliseconds kMaxPollWait{20};

std::future<CommandOutcome> ready(CommandOutcome outcome) {
  std::promise<CommandOutcome> promise;
  promise.set_value(outcome);
  return promise.get_future();
}

std::int8_t clamped_degrees(double value, double low, double high) {
  return static_cast<std::int8_t>(std::lround(std::clamp(value, low, high)));
}

// A three-float event whose values are all finite (NaN telemetry must never reach the tracker).
std::optional<Vec3> finite_vector3(arsdk::CommandId id, std::span<const std::uint8_t> payload) {
  const auto value = arsdk::decode_vector3(id, payload);
  if (!value) return std::nullopt;
  const Vec3 v(value->x, value->y, value->z);
  if (!v.allFinite()) return std::nullopt;
  return v;
}

}  // namespace

const char* to_string(arsdk::FlyingState state) {
  using arsdk::FlyingState;
  switch (state) {
    case FlyingState::Landed: return "landed";
    case FlyingState::TakingOff: return "taking off";
    case FlyingState::Hovering: return "hovering";
    case FlyingState::Flying: return "flying";
    case FlyingState::Landing: return "landing";
    case FlyingState::Emergency: return "emergency";
    case FlyingState::UserTakeOff: return "user take-off";
    case FlyingState::MotorRamping: return "motor ramping";
    case FlyingState::EmergencyLanding: return "emergency landing";
  }
  return "unknown";
}

const char* to_string(CommandOutcome outcome) {
  switch (outcome) {
    case CommandOutcome::Acknowledged: return "acknowledged";
    case CommandOutcome::NotAcknowledged: return "not acknowledged";
    case CommandOutcome::NotConnected: return "not connected";
  }
  return "unknown";
}

BebopConfig bebop_config_for(const std::string& address) {
  BebopConfig config;
  config.drone = net::parse_endpoint(address, config.drone.port);
  return config;
}

BebopAutopilot::BebopAutopilot(BebopConfig config) : config_(std::move(config)), session_(config_.session) {}

BebopAutopilot::~BebopAutopilot() { disconnect(); }

void BebopAutopilot::connect() {
  if (running_) return;
  const std::string where = "Bebop at " + config_.drone.to_string();
  try {
    const net::TcpStream discovery = net::TcpStream::connect(config_.drone, config_.connect_timeout);
    // Listen on the interface that reaches the drone, before telling it our port.
    const std::string local = discovery.local_endpoint().address;
    net::UdpSocket socket = net::UdpSocket::bind(local, config_.d2c_port);
    std::unique_ptr<VideoReceiver> video;
    if (config_.receive_video) {
      video = std::make_unique<VideoReceiver>(local, config_.video_stream_port, config_.video_control_port,
                                              config_.drone.address);
    } else if (config_.video_stream_port == 0 || config_.video_control_port == 0) {
      throw AutopilotError(where + ": the video goes to another program, but its stream and control ports are not set");
    }
    const nlohmann::json request = {{"controller_type", "computer"},
                                    {"controller_name", config_.controller_name},
                                    {"d2c_port", socket.local_port()},
                                    {"arstream2_client_stream_port", video ? video->stream_port() : config_.video_stream_port},
                                    {"arstream2_client_control_port", video ? video->control_port() : config_.video_control_port}};
    discovery.write_all(request.dump());
    discovery.write_all(std::string_view("\0", 1));
    const std::string answer = discovery.read_message(config_.connect_timeout);
    const nlohmann::json reply = nlohmann::json::parse(answer, nullptr, /*allow_exceptions=*/false);
    if (!reply.is_object()) throw AutopilotError(where + ": discovery answer is not a JSON object: '" + answer + "'");
    if (!reply.contains("status") || !reply["status"].is_number_integer()) {
      throw AutopilotError(where + ": discovery answer has no integer 'status'");
    }
    if (const int status = reply["status"].get<int>(); status != 0) {
      throw AutopilotError(where + ": the drone refused the connection (status " + std::to_string(status) +
                           "; another controller may be connected)");
    }
    if (!reply.contains("c2d_port") || !reply["c2d_port"].is_number_integer() || reply["c2d_port"].get<int>() < 1 ||
        reply["c2d_port"].get<int>() > 65535) {
      throw AutopilotError(where + ": discovery answer has no valid 'c2d_port'");
    }
    // The ports the drone streams from, when it names them (a Bebop 2 does).
    const auto port_in = [&](const char* key) -> std::uint16_t {
      if (!reply.contains(key) || !reply[key].is_number_integer()) return 0;
      const int port = reply[key].get<int>();
      return port >= 1 && port <= 65535 ? static_cast<std::uint16_t>(port) : 0;
    };
    if (video) video->expect_sender_ports(port_in("arstream2_server_stream_port"), port_in("arstream2_server_control_port"));
    std::lock_guard lock(mutex_);
    c2d_ = net::Endpoint{config_.drone.address, static_cast<std::uint16_t>(reply["c2d_port"].get<int>())};
    socket_.emplace(std::move(socket));
    video_ = std::move(video);
    session_ = arsdk::Session(config_.session);
    started_ = Clock::now();
    next_pcmd_ = next_ping_ = next_camera_ = started_;
    telemetry_ = Telemetry{};
    // Ask for every state so that telemetry is complete from the start.
    session_.send_acknowledged(arsdk::buffer::kCommandAck, arsdk::encode_command(arsdk::command::kAllStates));
    flush(started_);
  } catch (const net::NetError& e) {
    throw AutopilotError(where + ": " + e.what());
  }
  running_ = true;
  thread_ = std::thread([this] { run(); });
}

void BebopAutopilot::disconnect() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
  std::lock_guard lock(mutex_);
  fail_pending();
  socket_.reset();
}

void BebopAutopilot::fail_pending() {
  for (auto& [ticket, promise] : pending_) promise.set_value(CommandOutcome::NotConnected);
  pending_.clear();
}

std::future<CommandOutcome> BebopAutopilot::send_acknowledged(std::uint8_t buffer, std::vector<std::uint8_t> payload) {
  std::lock_guard lock(mutex_);
  if (!socket_) return ready(CommandOutcome::NotConnected);
  const std::uint64_t ticket = session_.send_acknowledged(buffer, std::move(payload));
  std::future<CommandOutcome> outcome = pending_[ticket].get_future();
  flush(Clock::now());
  return outcome;
}

std::future<CommandOutcome> BebopAutopilot::take_off() {
  return send_acknowledged(arsdk::buffer::kCommandAck, arsdk::encode_command(arsdk::command::kTakeOff));
}

std::future<CommandOutcome> BebopAutopilot::land() {
  return send_acknowledged(arsdk::buffer::kCommandAck, arsdk::encode_command(arsdk::command::kLanding));
}

std::future<CommandOutcome> BebopAutopilot::emergency() {
  return send_acknowledged(arsdk::buffer::kEmergency, arsdk::encode_command(arsdk::command::kEmergency));
}

std::future<CommandOutcome> BebopAutopilot::enable_video(bool on) {
  return send_acknowledged(arsdk::buffer::kCommandAck, arsdk::encode_video_enable(on));
}

std::uint64_t BebopAutopilot::datagrams_sent() const {
  std::lock_guard lock(mutex_);
  return datagrams_sent_;
}

std::uint64_t BebopAutopilot::drone_datagrams_received() const {
  std::lock_guard lock(mutex_);
  return drone_datagrams_ + (video_ ? video_->datagrams() : 0);
}

std::optional<arsdk::CameraOrientation> BebopAutopilot::camera_orientation() const {
  std::lock_guard lock(mutex_);
  return camera_;
}

std::vector<rtp::AccessUnit> BebopAutopilot::take_video() {
  std::lock_guard lock(mutex_);
  return video_ ? video_->take_access_units() : std::vector<rtp::AccessUnit>{};
}

std::optional<double> BebopAutopilot::video_sender_wall_seconds(std::uint32_t rtp_timestamp) const {
  std::lock_guard lock(mutex_);
  return video_ ? video_->sender_wall_seconds(rtp_timestamp) : std::nullopt;
}

VideoStatistics BebopAutopilot::video_statistics() const {
  std::lock_guard lock(mutex_);
  return video_ ? video_->statistics() : VideoStatistics{};
}

std::optional<std::pair<std::uint16_t, std::uint16_t>> BebopAutopilot::video_ports() const {
  std::lock_guard lock(mutex_);
  if (!video_) return std::nullopt;
  return std::pair{video_->stream_port(), video_->control_port()};
}

void BebopAutopilot::set_piloting(const PilotingCommand& command) {
  std::lock_guard lock(mutex_);
  piloting_ = command;
}

void BebopAutopilot::set_camera_orientation(double tilt_deg, double pan_deg) {
  if (!std::isfinite(tilt_deg) || !std::isfinite(pan_deg)) return;  // keep the last valid orientation
  const arsdk::CameraOrientation orientation{clamped_degrees(tilt_deg, -83.0, 17.0),
                                             clamped_degrees(pan_deg, -35.0, 35.0)};
  std::lock_guard lock(mutex_);
  if (camera_ != orientation) camera_dirty_ = true;
  camera_ = orientation;
}

Telemetry BebopAutopilot::telemetry() const {
  std::lock_guard lock(mutex_);
  return telemetry_;
}

LinkStatus BebopAutopilot::link_status() const {
  std::lock_guard lock(mutex_);
  LinkStatus status;
  status.connected = socket_.has_value();
  if (const auto last = session_.last_received()) {
    status.since_last_frame = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - *last);
  }
  if (const auto rtt = session_.round_trip()) status.round_trip = std::chrono::duration_cast<std::chrono::microseconds>(*rtt);
  const arsdk::SessionStatistics& s = session_.statistics();
  status.frames_received = s.frames_received;
  status.malformed_datagrams = s.malformed_datagrams;
  status.malformed_commands = malformed_commands_;
  status.unknown_commands = unknown_commands_;
  status.foreign_datagrams = foreign_datagrams_;
  status.pcmd_sent = pcmd_sent_;
  status.resends = s.resends;
  status.failed_commands = s.failed;
  status.last_error = !last_error_.empty() ? last_error_ : session_.last_error();
  return status;
}

std::uint16_t BebopAutopilot::d2c_port() const {
  std::lock_guard lock(mutex_);
  return socket_ ? socket_->local_port() : 0;
}

void BebopAutopilot::run() {
  while (running_) {
    std::chrono::milliseconds wait = kMaxPollWait;
    {
      std::lock_guard lock(mutex_);
      const Clock::time_point now = Clock::now();
      send_periodic(now);
      flush(now);
      Clock::time_point next = std::min({next_pcmd_, next_ping_, now + kMaxPollWait});
      if (const auto deadline = session_.next_deadline()) next = std::min(next, *deadline);
      wait = std::clamp(std::chrono::ceil<std::chrono::milliseconds>(next - now), std::chrono::milliseconds(0), kMaxPollWait);
    }
    // The socket outlives this thread (disconnect joins first).
    if (!socket_->wait_readable(wait)) continue;
    std::lock_guard receiving(receive_mutex_);
    process_queued();
  }
}

void BebopAutopilot::drain() {
  if (!running_) return;
  std::lock_guard receiving(receive_mutex_);
  process_queued();
  std::lock_guard lock(mutex_);
  if (video_) video_->drain();
}

void BebopAutopilot::process_queued() {
  while (std::optional<net::Datagram> datagram = socket_->try_receive()) {
    std::lock_guard lock(mutex_);
    const Clock::time_point now = Clock::now();
    if (datagram->sender.address != c2d_.address) {
      ++foreign_datagrams_;
      continue;
    }
    if (arsdk::from_drone_stream(datagram->bytes)) ++drone_datagrams_;
    for (const arsdk::Frame& frame : session_.receive(datagram->bytes, now)) handle(frame, now);
    flush(now);
  }
}

void BebopAutopilot::send_piloting_now(const PilotingCommand& command, std::uint32_t stamp_ms) {
  std::lock_guard lock(mutex_);
  piloting_ = command;
  pcmd_stamp_ms_ = stamp_ms;
  if (!socket_) return;
  const Clock::time_point now = Clock::now();
  send_pcmd(now);
  next_pcmd_ = now + config_.pcmd_period;  // the resends go on from this one
  if (camera_ && camera_dirty_) {
    // A new gimbal orientation goes with this tick's PCMD, not at the I/O thread's next wake-up.
    session_.send(arsdk::buffer::kCommandNoAck, arsdk::encode_camera_orientation(*camera_));
    camera_dirty_ = false;
    next_camera_ = now + config_.camera_resend_period;
  }
  flush(now);
}

void BebopAutopilot::send_pcmd(Clock::time_point now) {
  const auto ms = pcmd_stamp_ms_ ? *pcmd_stamp_ms_
                                 : static_cast<std::uint32_t>(
                                       std::chrono::duration_cast<std::chrono::milliseconds>(now - started_).count());
  const arsdk::Pcmd pcmd{static_cast<std::uint8_t>(piloting_.roll != 0 || piloting_.pitch != 0 ? 1 : 0),
                         piloting_.roll, piloting_.pitch, piloting_.yaw, piloting_.gaz,
                         // timestampAndSeqNum: milliseconds in the low 24 bits, a sequence number in the high 8.
                         (ms & 0xFFFFFFU) | (static_cast<std::uint32_t>(pcmd_sequence_++) << 24)};
  session_.send(arsdk::buffer::kCommandNoAck, arsdk::encode_pcmd(pcmd));
  ++pcmd_sent_;
}

void BebopAutopilot::send_periodic(Clock::time_point now) {
  if (now >= next_pcmd_) {
    send_pcmd(now);
    // Keep the 50 ms cadence, without bursts to catch up after a stall.
    next_pcmd_ = std::max(next_pcmd_ + config_.pcmd_period, now);
  }
  if (camera_ && (camera_dirty_ || now >= next_camera_)) {
    session_.send(arsdk::buffer::kCommandNoAck, arsdk::encode_camera_orientation(*camera_));
    camera_dirty_ = false;
    next_camera_ = now + config_.camera_resend_period;
  }
  if (now >= next_ping_) {
    session_.ping(now);
    next_ping_ = now + config_.ping_period;
  }
}

void BebopAutopilot::flush(Clock::time_point now) {
  if (!socket_) return;
  for (const std::vector<std::uint8_t>& datagram : session_.take_outgoing(now)) {
    ++datagrams_sent_;  // sent or lost on the way: the bench waits for it once
    try {
      socket_->send_to(datagram, c2d_);
    } catch (const net::NetError& e) {
      last_error_ = e.what();  // e.g. the network went away: the resends and the failsafes deal with it
    }
  }
  for (const arsdk::Completion& completion : session_.take_completions()) {
    const auto found = pending_.find(completion.ticket);
    if (found == pending_.end()) continue;  // AllStates: nobody waits for it
    found->second.set_value(completion.acknowledged ? CommandOutcome::Acknowledged : CommandOutcome::NotAcknowledged);
    pending_.erase(found);
  }
}

void BebopAutopilot::handle(const arsdk::Frame& frame, Clock::time_point now) {
  namespace command = arsdk::command;
  const std::optional<arsdk::CommandId> id = arsdk::command_of(frame.payload);
  if (!id) {
    ++malformed_commands_;
    last_error_ = "a frame on buffer " + std::to_string(frame.buffer) + " is too short for a command";
    return;
  }
  bool decoded = true;
  if (*id == command::kFlyingStateChanged) {
    if (const auto state = arsdk::decode_flying_state(frame.payload)) telemetry_.flying_state = *state;
    else decoded = false;
  } else if (*id == command::kPositionChanged) {
    if (const auto gps = arsdk::decode_position(frame.payload)) {
      const bool known = gps->latitude != 500.0 && gps->longitude != 500.0 && std::isfinite(gps->latitude) &&
                         std::isfinite(gps->longitude);
      if (known) {
        Vec3 local = gps_to_local(config_.origin, gps->latitude, gps->longitude, gps->altitude);
        if (telemetry_.altitude) local.z() = *telemetry_.altitude;
        telemetry_.position = local;
        ++telemetry_.position_fixes;
      }
    } else {
      decoded = false;
    }
  } else if (*id == command::kSpeedChanged) {
    if (const auto ned = finite_vector3(*id, frame.payload)) telemetry_.velocity = Vec3(ned->y(), ned->x(), -ned->z());
    else decoded = false;
  } else if (*id == command::kAttitudeChanged) {
    if (const auto rpy = finite_vector3(*id, frame.payload)) {
      // The Bebop's yaw is NED (from north, clockwise); ENU yaw is from east, counter-clockwise.
      telemetry_.attitude = Vec3(rpy->x(), rpy->y(), wrap_angle(std::numbers::pi / 2.0 - rpy->z()));
    } else {
      decoded = false;
    }
  } else if (*id == command::kAltitudeChanged) {
    if (const auto altitude = arsdk::decode_altitude(frame.payload); altitude && std::isfinite(*altitude)) {
      telemetry_.altitude = *altitude;
      ++telemetry_.altitude_updates;
      if (telemetry_.position) telemetry_.position->z() = *altitude;
    } else {
      decoded = false;
    }
  } else if (*id == command::kBatteryStateChanged) {
    if (const auto percent = arsdk::decode_battery(frame.payload)) telemetry_.battery_percent = *percent;
    else decoded = false;
  } else {
    ++unknown_commands_;  // a real Bebop sends many states cinemesh does not use
    return;
  }
  if (!decoded) {
    ++malformed_commands_;
    last_error_ = "malformed arguments of command " + std::to_string(id->project) + "." + std::to_string(id->klass) +
                  "." + std::to_string(id->command);
    return;
  }
  telemetry_.updated = now;
}

}  // namespace cinemesh
