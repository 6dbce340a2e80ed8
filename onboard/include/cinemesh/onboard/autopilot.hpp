#pragma once
/// @file
/// What the onboard stack needs from a drone's autopilot, whatever speaks to it:
/// connect, take off, land, emergency, piloting commands, camera orientation and
/// telemetry in the shoot's ENU frame. BebopAutopilot implements it over the
/// Bebop 2's own ARSDK3 protocol; the HIL bench serves the same protocol.

#include "cinemesh/common/geometry.hpp"
#include "cinemesh/onboard/arsdk_codec.hpp"

#include <chrono>
#include <cstdint>
#include <future>
#include <optional>
#include <stdexcept>
#include <string>

namespace cinemesh {

/// The link to the autopilot could not be made or was lost.
class AutopilotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What became of an acknowledged command.
enum class CommandOutcome {
  Acknowledged,     ///< The autopilot confirmed receipt.
  NotAcknowledged,  ///< No ack after every retry.
  NotConnected,     ///< The link was down (or closed before an answer).
};

/// A piloting command in the autopilot's percentages (see arsdk::Pcmd).
struct PilotingCommand {
  std::int8_t roll = 0;   ///< % of max tilt, right positive.
  std::int8_t pitch = 0;  ///< % of max tilt, forward positive.
  std::int8_t yaw = 0;    ///< % of max rotation speed, clockwise positive.
  std::int8_t gaz = 0;    ///< % of max vertical speed, up positive.
  bool operator==(const PilotingCommand&) const = default;
};

/// The latest telemetry, converted to the shoot's frame. A field is empty until
/// the autopilot first reported it.
struct Telemetry {
  using Clock = std::chrono::steady_clock;
  std::optional<arsdk::FlyingState> flying_state;
  std::optional<Vec3> position;     ///< ENU [m]: GPS east/north about the origin, z the altitude above take-off.
  std::optional<Vec3> velocity;     ///< ENU [m/s] (the Bebop reports NED).
  std::optional<Vec3> attitude;     ///< Roll, pitch [rad] and ENU yaw [rad, counter-clockwise from east].
  std::optional<double> altitude;   ///< Above the take-off point [m].
  std::optional<int> battery_percent;
  std::optional<Clock::time_point> updated;  ///< When the last telemetry event arrived.
  std::uint64_t position_fixes = 0;     ///< PositionChanged events so far (to tell a new fix from an old one).
  std::uint64_t altitude_updates = 0;   ///< AltitudeChanged events so far.
};

/// Link health, for status displays and failsafes.
struct LinkStatus {
  bool connected = false;
  std::optional<std::chrono::milliseconds> since_last_frame;  ///< Age of the newest frame from the drone.
  std::optional<std::chrono::microseconds> round_trip;        ///< Last ping round trip.
  std::uint64_t frames_received = 0;
  std::uint64_t malformed_datagrams = 0;  ///< Counted and dropped.
  std::uint64_t malformed_commands = 0;   ///< A known command with bad arguments: dropped.
  std::uint64_t unknown_commands = 0;     ///< Well-formed, but not a command cinemesh decodes: dropped.
  std::uint64_t foreign_datagrams = 0;    ///< From another address than the drone's: dropped.
  std::uint64_t pcmd_sent = 0;
  std::uint64_t resends = 0;
  std::uint64_t failed_commands = 0;
  std::string last_error;  ///< Why the last malformed input was rejected.
};

/// A drone's autopilot. Commands never block on the network: acknowledged ones
/// return a future of their outcome.
class Autopilot {
 public:
  virtual ~Autopilot() = default;

  /// Opens the link; throws AutopilotError naming what failed.
  virtual void connect() = 0;
  /// Closes the link (the drone hovers when piloting commands stop).
  virtual void disconnect() = 0;

  virtual std::future<CommandOutcome> take_off() = 0;
  virtual std::future<CommandOutcome> land() = 0;
  /// Cuts the motors at once, even in flight.
  virtual std::future<CommandOutcome> emergency() = 0;
  /// The piloting command, resent by the link until replaced (all zero: hover).
  virtual void set_piloting(const PilotingCommand& command) = 0;
  /// Gimbal orientation [degrees], clamped to the camera's range.
  virtual void set_camera_orientation(double tilt_deg, double pan_deg) = 0;

  virtual Telemetry telemetry() const = 0;
  virtual LinkStatus link_status() const = 0;
};

/// A printable name of a flying state ("hovering").
const char* to_string(arsdk::FlyingState state);
/// A printable name of an outcome ("acknowledged").
const char* to_string(CommandOutcome outcome);

}  // namespace cinemesh
