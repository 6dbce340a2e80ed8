#pragma once
/// @file
/// The Parrot ARSDK3 network protocol as the Bebop 2 speaks it: frames on UDP and
/// the ardrone3 commands and events cinemesh uses. Shared by the onboard
/// BebopAutopilot and the HIL Bebop emulator, so that both ends use one codec.
///
/// Frame (little-endian): type u8, buffer id u8, sequence u8 (per buffer), size u32
/// (whole frame, 7-byte header included), payload. Command payload: project u8,
/// class u8, command u16, then the arguments (enums as u32).

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace cinemesh::arsdk {

/// Frame types.
enum class FrameType : std::uint8_t {
  Ack = 1,          ///< Acknowledges a DataWithAck frame; payload: the sequence number.
  Data = 2,         ///< Fire and forget.
  LowLatency = 3,   ///< Fire and forget, prioritized (the Bebop 1's ARStream video).
  DataWithAck = 4,  ///< Must be acknowledged; resent until it is.
};

/// Buffer (channel) ids.
namespace buffer {
inline constexpr std::uint8_t kPing = 0;            ///< Pings from the peer.
inline constexpr std::uint8_t kPong = 1;            ///< Answers to pings.
inline constexpr std::uint8_t kCommandNoAck = 10;   ///< Controller to drone, e.g. PCMD.
inline constexpr std::uint8_t kCommandAck = 11;     ///< Controller to drone, acknowledged.
inline constexpr std::uint8_t kEmergency = 12;      ///< Controller to drone, acknowledged, first served.
inline constexpr std::uint8_t kEventAck = 126;      ///< Drone to controller, acknowledged.
inline constexpr std::uint8_t kEvent = 127;         ///< Drone to controller, not acknowledged.
/// The buffer that acknowledgements of frames on buffer @p id travel on.
constexpr std::uint8_t ack_buffer_for(std::uint8_t id) { return static_cast<std::uint8_t>(128 + id); }
}  // namespace buffer

inline constexpr std::size_t kHeaderSize = 7;
inline constexpr std::size_t kMaxFrameSize = 65536;  ///< Larger size fields are rejected as malformed.

/// One protocol frame.
struct Frame {
  FrameType type = FrameType::Data;
  std::uint8_t buffer = 0;
  std::uint8_t sequence = 0;
  std::vector<std::uint8_t> payload;
  bool operator==(const Frame&) const = default;
};

/// The bytes of @p frame.
std::vector<std::uint8_t> encode(const Frame& frame);

/// Frames decoded from one datagram (a datagram may carry several) and, if the
/// datagram was malformed, why: decoding stops at the first bad frame.
struct Decoded {
  std::vector<Frame> frames;
  std::string error;  ///< Empty when every byte was a valid frame.
};

/// Decodes a datagram; never reads outside @p bytes.
Decoded decode(std::span<const std::uint8_t> bytes);

/// Whether a datagram's first frame is on one of the drone's own buffers (events,
/// acknowledged or not): what the drone sends of itself, not in answer. (A Bebop 2's
/// video is not on this link: RTP, see rtp_h264.hpp.)
bool from_drone_stream(std::span<const std::uint8_t> datagram);

/// The acknowledgement of @p frame (a DataWithAck frame), with its own @p sequence on the ack buffer.
Frame make_ack(const Frame& frame, std::uint8_t sequence);

/// The ardrone3 commands and events used here: (project, class, command).
struct CommandId {
  std::uint8_t project = 0;
  std::uint8_t klass = 0;
  std::uint16_t command = 0;
  bool operator==(const CommandId&) const = default;
};

namespace command {
inline constexpr CommandId kAllStates{0, 4, 0};              ///< common.Common.AllStates: ask for every state.
inline constexpr CommandId kBatteryStateChanged{0, 5, 1};    ///< common.CommonState: u8 percent.
inline constexpr CommandId kFlatTrim{1, 0, 0};
inline constexpr CommandId kTakeOff{1, 0, 1};
inline constexpr CommandId kPcmd{1, 0, 2};
inline constexpr CommandId kLanding{1, 0, 3};
inline constexpr CommandId kEmergency{1, 0, 4};
inline constexpr CommandId kCameraOrientation{1, 1, 0};
inline constexpr CommandId kVideoEnable{1, 21, 0};  ///< ardrone3.MediaStreaming.VideoEnable: u8 1 on, 0 off.
inline constexpr CommandId kFlyingStateChanged{1, 4, 1};
inline constexpr CommandId kPositionChanged{1, 4, 4};
inline constexpr CommandId kSpeedChanged{1, 4, 5};
inline constexpr CommandId kAttitudeChanged{1, 4, 6};
inline constexpr CommandId kAltitudeChanged{1, 4, 8};
}  // namespace command

/// Flying states reported by FlyingStateChanged.
enum class FlyingState : std::uint32_t {
  Landed = 0,
  TakingOff = 1,
  Hovering = 2,
  Flying = 3,
  Landing = 4,
  Emergency = 5,
  UserTakeOff = 6,
  MotorRamping = 7,
  EmergencyLanding = 8,
};

/// Whether a drone in @p state flies on PCMD (hovering or flying).
constexpr bool piloted(FlyingState state) { return state == FlyingState::Hovering || state == FlyingState::Flying; }

/// Piloting command: percentages of the configured limits, resent every 50 ms.
struct Pcmd {
  std::uint8_t flag = 0;  ///< 1: roll and pitch are used.
  std::int8_t roll = 0;   ///< [-100, 100] of the max tilt, right positive.
  std::int8_t pitch = 0;  ///< [-100, 100] of the max tilt, forward positive.
  std::int8_t yaw = 0;    ///< [-100, 100] of the max rotation speed, clockwise positive.
  std::int8_t gaz = 0;    ///< [-100, 100] of the max vertical speed, up positive.
  std::uint32_t timestamp_and_sequence = 0;
  bool operator==(const Pcmd&) const = default;
};

/// Gimbal orientation [degrees]: tilt [-83, 17], pan [-35, 35].
struct CameraOrientation {
  std::int8_t tilt = 0;
  std::int8_t pan = 0;
  bool operator==(const CameraOrientation&) const = default;
};

/// A three-float event (SpeedChanged: NED m/s; AttitudeChanged: roll, pitch, yaw rad).
struct Vector3Event {
  float x = 0.0F, y = 0.0F, z = 0.0F;
  bool operator==(const Vector3Event&) const = default;
};

/// PositionChanged: GPS position (500 for each when unknown).
struct Position {
  double latitude = 500.0, longitude = 500.0, altitude = 500.0;
  bool operator==(const Position&) const = default;
};

/// Command payloads.
std::vector<std::uint8_t> encode_command(CommandId id);
std::vector<std::uint8_t> encode_video_enable(bool enable);
std::vector<std::uint8_t> encode_pcmd(const Pcmd& pcmd);
std::vector<std::uint8_t> encode_camera_orientation(const CameraOrientation& orientation);
std::vector<std::uint8_t> encode_flying_state(FlyingState state);
std::vector<std::uint8_t> encode_vector3(CommandId id, const Vector3Event& value);
std::vector<std::uint8_t> encode_position(const Position& position);
std::vector<std::uint8_t> encode_altitude(double altitude);
std::vector<std::uint8_t> encode_battery(std::uint8_t percent);

/// The command id of a payload, if it has the 4 bytes of one.
std::optional<CommandId> command_of(std::span<const std::uint8_t> payload);

/// Payload decoders: nothing when the id or the length does not match (a malformed command).
std::optional<Pcmd> decode_pcmd(std::span<const std::uint8_t> payload);
std::optional<CameraOrientation> decode_camera_orientation(std::span<const std::uint8_t> payload);
std::optional<bool> decode_video_enable(std::span<const std::uint8_t> payload);
std::optional<FlyingState> decode_flying_state(std::span<const std::uint8_t> payload);
std::optional<Vector3Event> decode_vector3(CommandId id, std::span<const std::uint8_t> payload);
std::optional<Position> decode_position(std::span<const std::uint8_t> payload);
std::optional<double> decode_altitude(std::span<const std::uint8_t> payload);
/// Battery percentage; values above 100 are malformed.
std::optional<std::uint8_t> decode_battery(std::span<const std::uint8_t> payload);

}  // namespace cinemesh::arsdk
