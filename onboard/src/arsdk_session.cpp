#include "cinemesh/onboard/arsdk_session.hpp"

#include <utility>

namespace cinemesh::arsdk {
namespace {

// Pings carry a struct timespec (seconds i64, nanoseconds i64), little-endian, as ARSDK sends them.
std::vector<std::uint8_t> encode_stamp(Session::Clock::time_point now) {
  const auto since = now.time_since_epoch();
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(since);
  const auto nanoseconds = std::chrono::duration_cast<std::chrono::nanoseconds>(since - seconds);
  std::vector<std::uint8_t> bytes;
  for (const std::int64_t value : {static_cast<std::int64_t>(seconds.count()), static_cast<std::int64_t>(nanoseconds.count())}) {
    const auto bits = static_cast<std::uint64_t>(value);
    for (int i = 0; i < 8; ++i) bytes.push_back(static_cast<std::uint8_t>(bits >> (8 * i)));
  }
  return bytes;
}

std::optional<Session::Clock::time_point> decode_stamp(std::span<const std::uint8_t> bytes) {
  if (bytes.size() != 16) return std::nullopt;
  std::int64_t values[2] = {0, 0};
  for (int v = 0; v < 2; ++v) {
    std::uint64_t bits = 0;
    for (int i = 0; i < 8; ++i) bits |= static_cast<std::uint64_t>(bytes[8 * v + i]) << (8 * i);
    values[v] = static_cast<std::int64_t>(bits);
  }
  if (values[1] < 0 || values[1] >= 1'000'000'000) return std::nullopt;
  return Session::Clock::time_point(std::chrono::duration_cast<Session::Clock::duration>(
      std::chrono::seconds(values[0]) + std::chrono::nanoseconds(values[1])));
}

}  // namespace

Session::Session(SessionConfig config) : config_(config) {}

std::vector<Frame> Session::receive(std::span<const std::uint8_t> datagram, Clock::time_point now) {
  ++statistics_.datagrams_received;
  Decoded decoded = decode(datagram);
  if (!decoded.error.empty()) {
    ++statistics_.malformed_datagrams;
    last_error_ = decoded.error;
  }
  std::vector<Frame> delivered;
  for (Frame& frame : decoded.frames) {
    ++statistics_.frames_received;
    last_received_ = now;
    if (frame.type == FrameType::Ack) {
      take_ack(frame);
      continue;
    }
    if (frame.buffer == buffer::kPing) {
      Frame pong{FrameType::Data, buffer::kPong, next_sequence(buffer::kPong), frame.payload};
      emit(pong);
      ++statistics_.pings_answered;
      continue;
    }
    if (frame.buffer == buffer::kPong) {
      if (const auto stamp = decode_stamp(frame.payload); stamp && *stamp <= now) round_trip_ = now - *stamp;
      continue;
    }
    if (frame.type == FrameType::DataWithAck) {
      emit(make_ack(frame, next_sequence(buffer::ack_buffer_for(frame.buffer))));
      ++statistics_.acks_sent;
      std::optional<std::uint8_t>& last = last_delivered_[frame.buffer];
      if (last && *last == frame.sequence) {
        ++statistics_.duplicate_frames;  // our ack was lost and the peer resent it
        continue;
      }
      last = frame.sequence;
    }
    delivered.push_back(std::move(frame));
  }
  return delivered;
}

void Session::take_ack(const Frame& frame) {
  // An ack travels on 128 + id, its payload the acknowledged sequence number.
  if (frame.buffer < 128 || frame.payload.size() != 1) {
    ++statistics_.unexpected_acks;
    return;
  }
  AckedBuffer& acked = acked_[frame.buffer - 128];
  if (acked.queue.empty() || acked.queue.front().attempts == 0 || acked.queue.front().frame.sequence != frame.payload[0]) {
    ++statistics_.unexpected_acks;
    return;
  }
  const InFlight& done = acked.queue.front();
  completions_.push_back(Completion{done.ticket, true, done.attempts});
  ++statistics_.acknowledged;
  acked.queue.pop_front();
}

void Session::send(std::uint8_t buffer, std::vector<std::uint8_t> payload, FrameType type) {
  emit(Frame{type, buffer, next_sequence(buffer), std::move(payload)});
}

std::uint64_t Session::send_acknowledged(std::uint8_t buffer, std::vector<std::uint8_t> payload) {
  InFlight entry;
  entry.ticket = next_ticket_++;
  entry.frame = Frame{FrameType::DataWithAck, buffer, 0, std::move(payload)};
  acked_[buffer].queue.push_back(std::move(entry));
  return acked_[buffer].queue.back().ticket;
}

void Session::ping(Clock::time_point now) { send(buffer::kPing, encode_stamp(now)); }

void Session::emit(const Frame& frame) {
  outgoing_.push_back(encode(frame));
  ++statistics_.frames_sent;
}

std::vector<std::vector<std::uint8_t>> Session::take_outgoing(Clock::time_point now) {
  for (AckedBuffer& acked : acked_) {
    while (!acked.queue.empty()) {
      InFlight& head = acked.queue.front();
      if (head.attempts == 0) {
        head.frame.sequence = next_sequence(head.frame.buffer);  // a retry keeps this number
      } else if (now < head.deadline) {
        break;
      } else if (head.attempts > config_.max_retries) {
        completions_.push_back(Completion{head.ticket, false, head.attempts});
        ++statistics_.failed;
        acked.queue.pop_front();
        continue;
      } else {
        ++statistics_.resends;
      }
      ++head.attempts;
      head.deadline = now + config_.ack_timeout;
      emit(head.frame);
      break;
    }
  }
  return std::exchange(outgoing_, {});
}

std::vector<std::vector<std::uint8_t>> Session::take_queued() { return std::exchange(outgoing_, {}); }

std::vector<Completion> Session::take_completions() { return std::exchange(completions_, {}); }

std::optional<Session::Clock::time_point> Session::next_deadline() const {
  std::optional<Clock::time_point> earliest;
  for (const AckedBuffer& acked : acked_) {
    if (acked.queue.empty()) continue;
    const InFlight& head = acked.queue.front();
    const Clock::time_point due = head.attempts == 0 ? Clock::time_point::min() : head.deadline;
    if (!earliest || due < *earliest) earliest = due;
  }
  return earliest;
}

}  // namespace cinemesh::arsdk
