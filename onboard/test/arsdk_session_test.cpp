// The ARSDK3 link's bookkeeping on a simulated clock: acks, resends, duplicates, pings.

#include "cinemesh/onboard/arsdk_session.hpp"

#include <gtest/gtest.h>

namespace cinemesh::arsdk {
namespace {

using namespace std::chrono_literals;
using Clock = Session::Clock;

std::vector<Frame> frames_of(const std::vector<std::vector<std::uint8_t>>& datagrams) {
  std::vector<Frame> frames;
  for (const auto& datagram : datagrams) {
    Decoded decoded = decode(datagram);
    EXPECT_TRUE(decoded.error.empty()) << decoded.error;
    frames.insert(frames.end(), decoded.frames.begin(), decoded.frames.end());
  }
  return frames;
}

std::vector<std::uint8_t> datagram_of(const Frame& frame) { return encode(frame); }

TEST(ArsdkSession, AcknowledgedFrameIsResentWithTheSameSequenceUntilAcked) {
  Session session(SessionConfig{100ms, 3});
  const Clock::time_point t0{};
  const std::uint64_t ticket = session.send_acknowledged(buffer::kCommandAck, encode_command(command::kTakeOff));

  const std::vector<Frame> first = frames_of(session.take_outgoing(t0));
  ASSERT_EQ(first.size(), 1U);
  EXPECT_EQ(first[0].type, FrameType::DataWithAck);
  EXPECT_EQ(first[0].buffer, buffer::kCommandAck);
  EXPECT_TRUE(frames_of(session.take_outgoing(t0 + 99ms)).empty()) << "resent before the ack timeout";

  const std::vector<Frame> resent = frames_of(session.take_outgoing(t0 + 100ms));
  ASSERT_EQ(resent.size(), 1U);
  EXPECT_EQ(resent[0], first[0]) << "a resend must repeat the frame and its sequence number";
  EXPECT_EQ(session.statistics().resends, 1U);

  session.receive(datagram_of(make_ack(first[0], 0)), t0 + 120ms);
  const std::vector<Completion> done = session.take_completions();
  ASSERT_EQ(done.size(), 1U);
  EXPECT_EQ(done[0].ticket, ticket);
  EXPECT_TRUE(done[0].acknowledged);
  EXPECT_EQ(done[0].attempts, 2);
  EXPECT_TRUE(frames_of(session.take_outgoing(t0 + 500ms)).empty()) << "nothing left to resend";
  EXPECT_FALSE(session.next_deadline().has_value());
}

TEST(ArsdkSession, FrameWithoutAckFailsAfterTheLastRetry) {
  Session session(SessionConfig{50ms, 2});
  const Clock::time_point t0{};
  session.send_acknowledged(buffer::kCommandAck, encode_command(command::kLanding));
  int sends = 0;
  for (auto t = 0ms; t <= 400ms; t += 10ms) sends += static_cast<int>(session.take_outgoing(t0 + t).size());
  EXPECT_EQ(sends, 3) << "the first send and two retries";
  const std::vector<Completion> done = session.take_completions();
  ASSERT_EQ(done.size(), 1U);
  EXPECT_FALSE(done[0].acknowledged);
  EXPECT_EQ(session.statistics().failed, 1U);
}

TEST(ArsdkSession, OneFramePerBufferInFlightAndTheNextGoesAfterTheAck) {
  Session session;
  const Clock::time_point t0{};
  session.send_acknowledged(buffer::kCommandAck, encode_command(command::kTakeOff));
  session.send_acknowledged(buffer::kCommandAck, encode_command(command::kLanding));
  session.send_acknowledged(buffer::kEmergency, encode_command(command::kEmergency));
  const std::vector<Frame> sent = frames_of(session.take_outgoing(t0));
  ASSERT_EQ(sent.size(), 2U) << "TakeOff on 11 and Emergency on 12; Landing waits";
  session.receive(datagram_of(make_ack(sent[0], 0)), t0 + 1ms);
  const std::vector<Frame> next = frames_of(session.take_outgoing(t0 + 2ms));
  ASSERT_EQ(next.size(), 1U);
  EXPECT_EQ(command_of(next[0].payload), command::kLanding);
  EXPECT_EQ(next[0].sequence, static_cast<std::uint8_t>(sent[0].sequence + 1));
}

TEST(ArsdkSession, ReceivedDuplicatesAreAckedAgainButDeliveredOnce) {
  Session session;
  const Frame event{FrameType::DataWithAck, buffer::kEventAck, 7, encode_flying_state(FlyingState::Hovering)};
  EXPECT_EQ(session.receive(datagram_of(event), Clock::time_point{}).size(), 1U);
  EXPECT_TRUE(session.receive(datagram_of(event), Clock::time_point{}).empty());
  const std::vector<Frame> acks = frames_of(session.take_outgoing(Clock::time_point{}));
  ASSERT_EQ(acks.size(), 2U) << "the peer resent because our ack was lost: ack again";
  for (const Frame& ack : acks) {
    EXPECT_EQ(ack.type, FrameType::Ack);
    EXPECT_EQ(ack.buffer, buffer::ack_buffer_for(buffer::kEventAck));
    EXPECT_EQ(ack.payload, std::vector<std::uint8_t>{7});
  }
  EXPECT_EQ(session.statistics().duplicate_frames, 1U);
  const Frame next{FrameType::DataWithAck, buffer::kEventAck, 8, encode_flying_state(FlyingState::Flying)};
  EXPECT_EQ(session.receive(datagram_of(next), Clock::time_point{}).size(), 1U);
}

TEST(ArsdkSession, PingsAreAnsweredAndPongsGiveTheRoundTrip) {
  Session drone;
  Session controller;
  const Clock::time_point t0 = Clock::time_point{} + 1000s;
  controller.ping(t0);
  std::vector<std::vector<std::uint8_t>> to_drone = controller.take_outgoing(t0);
  ASSERT_EQ(to_drone.size(), 1U);
  EXPECT_TRUE(drone.receive(to_drone[0], t0 + 3ms).empty()) << "pings are not for the application";
  std::vector<std::vector<std::uint8_t>> to_controller = drone.take_outgoing(t0 + 3ms);
  ASSERT_EQ(to_controller.size(), 1U);
  EXPECT_EQ(frames_of(to_controller)[0].buffer, buffer::kPong);
  controller.receive(to_controller[0], t0 + 7ms);
  ASSERT_TRUE(controller.round_trip().has_value());
  EXPECT_EQ(*controller.round_trip(), std::chrono::duration_cast<Clock::duration>(7ms));
  EXPECT_EQ(drone.statistics().pings_answered, 1U);
}

TEST(ArsdkSession, MalformedAndStrayInputIsCountedNotThrown) {
  Session session;
  const std::vector<std::uint8_t> garbage{9, 9, 9};
  EXPECT_TRUE(session.receive(garbage, Clock::time_point{}).empty());
  EXPECT_EQ(session.statistics().malformed_datagrams, 1U);
  EXPECT_FALSE(session.last_error().empty());
  const Frame stray_ack{FrameType::Ack, buffer::ack_buffer_for(buffer::kCommandAck), 0, {42}};
  EXPECT_TRUE(session.receive(datagram_of(stray_ack), Clock::time_point{}).empty());
  const Frame bad_ack{FrameType::Ack, 3, 0, {1, 2}};
  EXPECT_TRUE(session.receive(datagram_of(bad_ack), Clock::time_point{}).empty());
  EXPECT_EQ(session.statistics().unexpected_acks, 2U);
  const Frame short_pong{FrameType::Data, buffer::kPong, 0, {1}};
  session.receive(datagram_of(short_pong), Clock::time_point{});
  EXPECT_FALSE(session.round_trip().has_value()) << "a pong that is not ours gives no round trip";
}

}  // namespace
}  // namespace cinemesh::arsdk
