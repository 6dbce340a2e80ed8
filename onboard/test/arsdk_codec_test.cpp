#include "cinemesh/onboard/arsdk_codec.hpp"

#include <gtest/gtest.h>

#include <random>

namespace cinemesh::arsdk {
namespace {

using Bytes = std::vector<std::uint8_t>;

TEST(ArsdkCodec, TakeOffOnTheAckBufferGoldenBytes) {
  const Frame takeoff{FrameType::DataWithAck, buffer::kCommandAck, 5, encode_command(command::kTakeOff)};
  EXPECT_EQ(encode(takeoff), (Bytes{0x04, 0x0B, 0x05, 0x0B, 0x00, 0x00, 0x00, 0x01, 0x00, 0x01, 0x00}));
}

TEST(ArsdkCodec, FlyingStateEventAsABebopSendsIt) {
  // DataWithAck on buffer 126, sequence 0, 15 bytes: ardrone3 PilotingState FlyingStateChanged(7).
  const Bytes wire{4, 126, 0, 15, 0, 0, 0, 1, 4, 1, 0, 7, 0, 0, 0};
  const Decoded decoded = decode(wire);
  ASSERT_TRUE(decoded.error.empty()) << decoded.error;
  ASSERT_EQ(decoded.frames.size(), 1U);
  const Frame& frame = decoded.frames[0];
  EXPECT_EQ(frame.type, FrameType::DataWithAck);
  EXPECT_EQ(frame.buffer, buffer::kEventAck);
  EXPECT_EQ(command_of(frame.payload), command::kFlyingStateChanged);
  EXPECT_EQ(decode_flying_state(frame.payload), FlyingState::MotorRamping);
  EXPECT_EQ(encode(frame), wire);
  // Its acknowledgement: type 1 on buffer 128 + 126, carrying the acknowledged sequence.
  EXPECT_EQ(encode(make_ack(frame, 3)), (Bytes{1, 254, 3, 8, 0, 0, 0, 0}));
}

TEST(ArsdkCodec, PcmdGoldenBytesAndRoundTrip) {
  const Pcmd pcmd{1, -20, 50, 0, -100, 0x01020304U};
  const Bytes payload = encode_pcmd(pcmd);
  EXPECT_EQ(payload, (Bytes{0x01, 0x00, 0x02, 0x00, 0x01, 0xEC, 0x32, 0x00, 0x9C, 0x04, 0x03, 0x02, 0x01}));
  EXPECT_EQ(decode_pcmd(payload), pcmd);
}

TEST(ArsdkCodec, EventsRoundTrip) {
  const Vector3Event speed{1.5F, -0.25F, 0.125F};
  EXPECT_EQ(decode_vector3(command::kSpeedChanged, encode_vector3(command::kSpeedChanged, speed)), speed);
  const Vector3Event attitude{0.1F, -0.2F, 3.0F};
  EXPECT_EQ(decode_vector3(command::kAttitudeChanged, encode_vector3(command::kAttitudeChanged, attitude)), attitude);
  const Position position{48.8789, 2.3678, 35.5};
  EXPECT_EQ(decode_position(encode_position(position)), position);
  EXPECT_EQ(decode_altitude(encode_altitude(12.75)), 12.75);
  const CameraOrientation camera{-83, 35};
  EXPECT_EQ(decode_camera_orientation(encode_camera_orientation(camera)), camera);
  for (std::uint32_t s = 0; s <= 8; ++s) {
    EXPECT_EQ(decode_flying_state(encode_flying_state(static_cast<FlyingState>(s))), static_cast<FlyingState>(s));
  }
}

TEST(ArsdkCodec, SeveralFramesInOneDatagram) {
  const Frame a{FrameType::Data, buffer::kCommandNoAck, 200, encode_pcmd({})};
  const Frame b{FrameType::DataWithAck, buffer::kEmergency, 7, encode_command(command::kEmergency)};
  Bytes wire = encode(a);
  const Bytes second = encode(b);
  wire.insert(wire.end(), second.begin(), second.end());
  const Decoded decoded = decode(wire);
  EXPECT_TRUE(decoded.error.empty());
  ASSERT_EQ(decoded.frames.size(), 2U);
  EXPECT_EQ(decoded.frames[0], a);
  EXPECT_EQ(decoded.frames[1], b);
}

TEST(ArsdkCodec, MalformedFramesAreReportedNotTrusted) {
  const Bytes good = encode({FrameType::Data, 10, 1, encode_command(command::kLanding)});
  struct Case {
    Bytes bytes;
    std::string reason;
  };
  Bytes trailing = good;
  trailing.push_back(4);  // one stray byte after a good frame
  const std::vector<Case> cases = {
      {{4, 11, 0}, "truncated header"},
      {{0, 11, 0, 7, 0, 0, 0}, "unknown frame type 0"},
      {{9, 11, 0, 7, 0, 0, 0}, "unknown frame type 9"},
      {{2, 11, 0, 3, 0, 0, 0}, "bad frame size 3"},
      {{2, 11, 0, 0xFF, 0xFF, 0xFF, 0x7F}, "bad frame size"},
      {{2, 11, 0, 20, 0, 0, 0, 1, 0}, "runs past the datagram"},
      {trailing, "truncated header"},
  };
  for (const Case& c : cases) {
    const Decoded decoded = decode(c.bytes);
    EXPECT_NE(decoded.error.find(c.reason), std::string::npos) << decoded.error;
  }
  EXPECT_EQ(decode(trailing).frames.size(), 1U);  // the good frame before the bad bytes is kept
  EXPECT_TRUE(decode(Bytes{}).frames.empty());
}

TEST(ArsdkCodec, PayloadsOfTheWrongCommandOrLengthAreRejected) {
  EXPECT_FALSE(decode_pcmd(encode_command(command::kTakeOff)));
  Bytes short_pcmd = encode_pcmd({});
  short_pcmd.pop_back();
  EXPECT_FALSE(decode_pcmd(short_pcmd));
  Bytes long_state = encode_flying_state(FlyingState::Hovering);
  long_state.push_back(0);
  EXPECT_FALSE(decode_flying_state(long_state));
  EXPECT_FALSE(decode_flying_state(Bytes{1, 4, 1, 0, 9, 0, 0, 0}));  // no flying state 9
  EXPECT_FALSE(decode_vector3(command::kSpeedChanged, encode_vector3(command::kAttitudeChanged, {})));
  EXPECT_FALSE(command_of(Bytes{1, 4, 1}));
}

TEST(ArsdkCodec, RandomBytesNeverCrashTheDecoder) {
  std::mt19937 random(11);
  for (int i = 0; i < 20000; ++i) {
    Bytes bytes(random() % 40);
    for (auto& b : bytes) b = static_cast<std::uint8_t>(random());
    if (i % 2 == 0 && bytes.size() >= kHeaderSize) {  // plausible headers half of the time
      bytes[0] = static_cast<std::uint8_t>(1 + random() % 4);
      bytes[3] = static_cast<std::uint8_t>(random() % 48);
      bytes[4] = bytes[5] = bytes[6] = 0;
    }
    const Decoded decoded = decode(bytes);
    std::size_t consumed = 0;
    for (const Frame& frame : decoded.frames) {
      consumed += kHeaderSize + frame.payload.size();
      decode_pcmd(frame.payload);
      decode_flying_state(frame.payload);
      decode_position(frame.payload);
    }
    if (decoded.error.empty()) {
      EXPECT_EQ(consumed, bytes.size());
    } else {
      EXPECT_LT(consumed, bytes.size());
    }
  }
}

TEST(ArsdkCodec, VideoEnableGoldenBytes) {
  EXPECT_EQ(encode_video_enable(true), (Bytes{1, 21, 0, 0, 1}));
  EXPECT_EQ(decode_video_enable(encode_video_enable(false)), false);
  EXPECT_FALSE(decode_video_enable(Bytes{1, 21, 0, 0, 2}));
}

}  // namespace
}  // namespace cinemesh::arsdk
