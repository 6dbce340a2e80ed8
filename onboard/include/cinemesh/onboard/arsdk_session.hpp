#pragma once
/// @file
/// One end of an ARSDK3 link, without sockets: sequence numbers per buffer,
/// acknowledgements of received DataWithAck frames (duplicates acked again but
/// delivered once), resending our own DataWithAck frames until acked or out of
/// retries (one frame in flight per buffer, as ARSDK does), answering pings and
/// measuring round trips. Time is passed in, so it is deterministic to test; the
/// controller (BebopAutopilot) and the HIL emulator each wrap one around a socket.

#include "cinemesh/onboard/arsdk_codec.hpp"

#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace cinemesh::arsdk {

/// Resend policy of acknowledged buffers.
struct SessionConfig {
  std::chrono::milliseconds ack_timeout{150};  ///< Resend a DataWithAck frame not acked within this.
  int max_retries = 5;                         ///< Resends before the frame is reported failed.
};

/// Counters of everything the session saw and did.
struct SessionStatistics {
  std::uint64_t datagrams_received = 0;
  std::uint64_t frames_received = 0;      ///< Well-formed frames, of every type.
  std::uint64_t malformed_datagrams = 0;  ///< Datagrams with a bad frame (the frames before it are kept).
  std::uint64_t duplicate_frames = 0;     ///< DataWithAck frames seen before (acked again, not delivered).
  std::uint64_t unexpected_acks = 0;      ///< Acks of nothing in flight.
  std::uint64_t frames_sent = 0;          ///< Including acks, pongs and resends.
  std::uint64_t acks_sent = 0;
  std::uint64_t resends = 0;
  std::uint64_t acknowledged = 0;         ///< Our DataWithAck frames that were acked.
  std::uint64_t failed = 0;               ///< Our DataWithAck frames that ran out of retries.
  std::uint64_t pings_answered = 0;
};

/// What became of one DataWithAck frame we sent.
struct Completion {
  std::uint64_t ticket = 0;
  bool acknowledged = false;  ///< False: no ack after every retry.
  int attempts = 0;           ///< Times it was sent.
};

/// One end of the link. Not thread-safe: its owner serializes calls.
class Session {
 public:
  using Clock = std::chrono::steady_clock;

  explicit Session(SessionConfig config = {});

  /// Takes one received datagram at @p now. Returns the frames for the application
  /// (Data, LowLatency and first-seen DataWithAck frames, not pings, pongs or acks);
  /// acks and pongs it owes are queued for take_outgoing(). Malformed input is counted
  /// (last_error() says why) and never throws.
  std::vector<Frame> receive(std::span<const std::uint8_t> datagram, Clock::time_point now);

  /// Queues a frame that is not acknowledged (Data or LowLatency) on @p buffer.
  void send(std::uint8_t buffer, std::vector<std::uint8_t> payload, FrameType type = FrameType::Data);

  /// Queues a DataWithAck frame on @p buffer; its Completion carries the returned ticket.
  std::uint64_t send_acknowledged(std::uint8_t buffer, std::vector<std::uint8_t> payload);

  /// Queues a ping (buffer 0) stamped with @p now; its pong gives round_trip().
  void ping(Clock::time_point now);

  /// The datagrams due at @p now: acks, pongs, queued frames, first sends and resends.
  std::vector<std::vector<std::uint8_t>> take_outgoing(Clock::time_point now);
  /// Only what is queued already (acks, pongs, unacknowledged frames), without
  /// starting or resending acknowledged frames: for an owner that paces those itself.
  std::vector<std::vector<std::uint8_t>> take_queued();

  /// Completions since the last call.
  std::vector<Completion> take_completions();

  /// The earliest resend deadline, if a frame is in flight.
  std::optional<Clock::time_point> next_deadline() const;

  /// When the last well-formed frame arrived (nothing yet: nullopt).
  std::optional<Clock::time_point> last_received() const { return last_received_; }
  /// The last measured ping round trip.
  std::optional<Clock::duration> round_trip() const { return round_trip_; }
  const SessionStatistics& statistics() const { return statistics_; }
  /// Why the last malformed datagram was rejected.
  const std::string& last_error() const { return last_error_; }

 private:
  struct InFlight {
    std::uint64_t ticket = 0;
    Frame frame;
    int attempts = 0;
    Clock::time_point deadline{};
  };
  struct AckedBuffer {
    std::deque<InFlight> queue;  ///< Front is in flight once attempts > 0.
  };

  std::uint8_t next_sequence(std::uint8_t buffer) { return sequence_[buffer]++; }
  void emit(const Frame& frame);
  void take_ack(const Frame& frame);

  SessionConfig config_;
  std::array<std::uint8_t, 256> sequence_{};
  std::array<std::optional<std::uint8_t>, 256> last_delivered_{};  ///< Last DataWithAck sequence per buffer.
  std::array<AckedBuffer, 256> acked_{};
  std::vector<std::vector<std::uint8_t>> outgoing_;
  std::vector<Completion> completions_;
  std::uint64_t next_ticket_ = 1;
  std::optional<Clock::time_point> last_received_;
  std::optional<Clock::duration> round_trip_;
  SessionStatistics statistics_;
  std::string last_error_;
};

}  // namespace cinemesh::arsdk
