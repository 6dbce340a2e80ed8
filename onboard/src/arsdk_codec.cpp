#include "cinemesh/onboard/arsdk_codec.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>

namespace cinemesh::arsdk {
namespace {

// Little-endian writer and bounds-checked reader of command arguments.
class Writer {
 public:
  explicit Writer(CommandId id) {
    u8(id.project);
    u8(id.klass);
    u16(id.command);
  }
  void u8(std::uint8_t v) { bytes_.push_back(v); }
  void i8(std::int8_t v) { bytes_.push_back(static_cast<std::uint8_t>(v)); }
  void u16(std::uint16_t v) { little(v); }
  void u32(std::uint32_t v) { little(v); }
  void f32(float v) { little(std::bit_cast<std::uint32_t>(v)); }
  void f64(double v) { little(std::bit_cast<std::uint64_t>(v)); }
  std::vector<std::uint8_t> take() { return std::move(bytes_); }

 private:
  template <typename T>
  void little(T v) {
    for (std::size_t i = 0; i < sizeof(T); ++i) bytes_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t> bytes_;
};

class Reader {
 public:
  /// Reads arguments of @p id's command; ok() is false for another command or a short payload.
  Reader(std::span<const std::uint8_t> payload, CommandId id, std::size_t argument_bytes)
      : bytes_(payload), at_(4), ok_(command_of(payload) == id && payload.size() == 4 + argument_bytes) {}
  bool ok() const { return ok_; }
  std::uint8_t u8() { return bytes_[at_++]; }
  std::int8_t i8() { return static_cast<std::int8_t>(bytes_[at_++]); }
  std::uint32_t u32() { return little<std::uint32_t>(); }
  float f32() { return std::bit_cast<float>(little<std::uint32_t>()); }
  double f64() { return std::bit_cast<double>(little<std::uint64_t>()); }

 private:
  template <typename T>
  T little() {
    T v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) v |= static_cast<T>(static_cast<T>(bytes_[at_ + i]) << (8 * i));
    at_ += sizeof(T);
    return v;
  }
  std::span<const std::uint8_t> bytes_;
  std::size_t at_;
  bool ok_;
};

bool known_type(std::uint8_t type) { return type >= 1 && type <= 4; }

}  // namespace

std::vector<std::uint8_t> encode(const Frame& frame) {
  const auto size = static_cast<std::uint32_t>(kHeaderSize + frame.payload.size());
  std::vector<std::uint8_t> bytes{static_cast<std::uint8_t>(frame.type), frame.buffer, frame.sequence};
  for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<std::uint8_t>(size >> (8 * i)));
  bytes.insert(bytes.end(), frame.payload.begin(), frame.payload.end());
  return bytes;
}

Decoded decode(std::span<const std::uint8_t> bytes) {
  Decoded result;
  std::size_t at = 0;
  while (at < bytes.size()) {
    if (bytes.size() - at < kHeaderSize) {
      result.error = "truncated header: " + std::to_string(bytes.size() - at) + " bytes left, 7 needed";
      return result;
    }
    const std::uint8_t type = bytes[at];
    std::uint32_t size = 0;
    for (int i = 0; i < 4; ++i) size |= static_cast<std::uint32_t>(bytes[at + 3 + i]) << (8 * i);
    if (!known_type(type)) {
      result.error = "unknown frame type " + std::to_string(type);
      return result;
    }
    if (size < kHeaderSize || size > kMaxFrameSize) {
      result.error = "bad frame size " + std::to_string(size);
      return result;
    }
    if (size > bytes.size() - at) {
      result.error = "frame size " + std::to_string(size) + " runs past the datagram's " +
                     std::to_string(bytes.size() - at) + " bytes";
      return result;
    }
    Frame frame;
    frame.type = static_cast<FrameType>(type);
    frame.buffer = bytes[at + 1];
    frame.sequence = bytes[at + 2];
    frame.payload.assign(bytes.begin() + static_cast<std::ptrdiff_t>(at + kHeaderSize),
                         bytes.begin() + static_cast<std::ptrdiff_t>(at + size));
    result.frames.push_back(std::move(frame));
    at += size;
  }
  return result;
}

Frame make_ack(const Frame& frame, std::uint8_t sequence) {
  return {FrameType::Ack, buffer::ack_buffer_for(frame.buffer), sequence, {frame.sequence}};
}

std::optional<CommandId> command_of(std::span<const std::uint8_t> payload) {
  if (payload.size() < 4) return std::nullopt;
  return CommandId{payload[0], payload[1], static_cast<std::uint16_t>(payload[2] | (payload[3] << 8))};
}

std::vector<std::uint8_t> encode_command(CommandId id) { return Writer(id).take(); }

std::vector<std::uint8_t> encode_pcmd(const Pcmd& pcmd) {
  Writer w(command::kPcmd);
  w.u8(pcmd.flag);
  w.i8(pcmd.roll);
  w.i8(pcmd.pitch);
  w.i8(pcmd.yaw);
  w.i8(pcmd.gaz);
  w.u32(pcmd.timestamp_and_sequence);
  return w.take();
}

std::vector<std::uint8_t> encode_camera_orientation(const CameraOrientation& orientation) {
  Writer w(command::kCameraOrientation);
  w.i8(orientation.tilt);
  w.i8(orientation.pan);
  return w.take();
}

std::vector<std::uint8_t> encode_flying_state(FlyingState state) {
  Writer w(command::kFlyingStateChanged);
  w.u32(static_cast<std::uint32_t>(state));
  return w.take();
}

std::vector<std::uint8_t> encode_vector3(CommandId id, const Vector3Event& value) {
  Writer w(id);
  w.f32(value.x);
  w.f32(value.y);
  w.f32(value.z);
  return w.take();
}

std::vector<std::uint8_t> encode_position(const Position& position) {
  Writer w(command::kPositionChanged);
  w.f64(position.latitude);
  w.f64(position.longitude);
  w.f64(position.altitude);
  return w.take();
}

std::vector<std::uint8_t> encode_altitude(double altitude) {
  Writer w(command::kAltitudeChanged);
  w.f64(altitude);
  return w.take();
}

std::vector<std::uint8_t> encode_battery(std::uint8_t percent) {
  Writer w(command::kBatteryStateChanged);
  w.u8(percent);
  return w.take();
}

std::optional<Pcmd> decode_pcmd(std::span<const std::uint8_t> payload) {
  Reader r(payload, command::kPcmd, 9);
  if (!r.ok()) return std::nullopt;
  Pcmd pcmd;
  pcmd.flag = r.u8();
  pcmd.roll = r.i8();
  pcmd.pitch = r.i8();
  pcmd.yaw = r.i8();
  pcmd.gaz = r.i8();
  pcmd.timestamp_and_sequence = r.u32();
  return pcmd;
}

std::vector<std::uint8_t> encode_video_enable(bool enable) {
  Writer w(command::kVideoEnable);
  w.u8(enable ? 1 : 0);
  return w.take();
}

std::optional<bool> decode_video_enable(std::span<const std::uint8_t> payload) {
  Reader r(payload, command::kVideoEnable, 1);
  if (!r.ok()) return std::nullopt;
  const std::uint8_t enable = r.u8();
  if (enable > 1) return std::nullopt;
  return enable == 1;
}

std::optional<CameraOrientation> decode_camera_orientation(std::span<const std::uint8_t> payload) {
  Reader r(payload, command::kCameraOrientation, 2);
  if (!r.ok()) return std::nullopt;
  CameraOrientation orientation;
  orientation.tilt = r.i8();
  orientation.pan = r.i8();
  return orientation;
}

std::optional<FlyingState> decode_flying_state(std::span<const std::uint8_t> payload) {
  Reader r(payload, command::kFlyingStateChanged, 4);
  if (!r.ok()) return std::nullopt;
  const std::uint32_t state = r.u32();
  if (state > static_cast<std::uint32_t>(FlyingState::EmergencyLanding)) return std::nullopt;
  return static_cast<FlyingState>(state);
}

std::optional<Vector3Event> decode_vector3(CommandId id, std::span<const std::uint8_t> payload) {
  Reader r(payload, id, 12);
  if (!r.ok()) return std::nullopt;
  Vector3Event value;
  value.x = r.f32();
  value.y = r.f32();
  value.z = r.f32();
  return value;
}

std::optional<Position> decode_position(std::span<const std::uint8_t> payload) {
  Reader r(payload, command::kPositionChanged, 24);
  if (!r.ok()) return std::nullopt;
  Position position;
  position.latitude = r.f64();
  position.longitude = r.f64();
  position.altitude = r.f64();
  return position;
}

std::optional<double> decode_altitude(std::span<const std::uint8_t> payload) {
  Reader r(payload, command::kAltitudeChanged, 8);
  if (!r.ok()) return std::nullopt;
  return r.f64();
}

std::optional<std::uint8_t> decode_battery(std::span<const std::uint8_t> payload) {
  Reader r(payload, command::kBatteryStateChanged, 1);
  if (!r.ok()) return std::nullopt;
  const std::uint8_t percent = r.u8();
  if (percent > 100) return std::nullopt;
  return percent;
}

bool from_drone_stream(std::span<const std::uint8_t> datagram) {
  if (datagram.size() < kHeaderSize) return false;
  const std::uint8_t id = datagram[1];
  return id == buffer::kEvent || id == buffer::kEventAck;
}

}  // namespace cinemesh::arsdk
