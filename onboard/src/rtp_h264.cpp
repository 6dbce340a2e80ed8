#include "cinemesh/onboard/rtp_h264.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iterator>
#include <utility>

namespace cinemesh::rtp {
namespace {

constexpr std::uint8_t kStartCode[] = {0, 0, 0, 1};
constexpr std::uint8_t kRtcpSenderReport = 200;
constexpr double kNtpEpochOffset = 2208988800.0;  // seconds from 1900 (NTP) to 1970 (Unix)
constexpr std::size_t kReleasedMemory = 256;      // released sequence numbers kept to tell duplicates
constexpr std::int64_t kRestartJump = 3000;       // a sequence jump this large is a new stream

std::uint16_t read_u16(std::span<const std::uint8_t> b, std::size_t at) {
  return static_cast<std::uint16_t>((b[at] << 8U) | b[at + 1]);
}
std::uint32_t read_u32(std::span<const std::uint8_t> b, std::size_t at) {
  return (static_cast<std::uint32_t>(b[at]) << 24U) | (static_cast<std::uint32_t>(b[at + 1]) << 16U) |
         (static_cast<std::uint32_t>(b[at + 2]) << 8U) | b[at + 3];
}
void write_u16(std::vector<std::uint8_t>& out, std::uint16_t v) {
  out.push_back(static_cast<std::uint8_t>(v >> 8U));
  out.push_back(static_cast<std::uint8_t>(v));
}
void write_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(v >> static_cast<unsigned>(shift)));
}

// Whether an RTP payload begins a picture: a NAL unit that precedes slices (SEI, SPS, PPS,
// access unit delimiter) or a slice whose first_mb_in_slice is 0 (ue(v) 0: a leading 1 bit).
bool starts_picture(std::span<const std::uint8_t> payload) {
  const auto begins = [](std::uint8_t type, std::span<const std::uint8_t> rest) {
    if (type >= 6 && type <= 9) return true;
    return (type == 1 || type == nal::kIdrSlice) && !rest.empty() && (rest[0] & 0x80U) != 0;
  };
  if (payload.empty()) return false;
  const std::uint8_t type = payload[0] & 0x1FU;
  if (type == nal::kFuA) return payload.size() > 1 && (payload[1] & 0x80U) != 0 && begins(payload[1] & 0x1FU, payload.subspan(2));
  if (type == nal::kStapA) return payload.size() > 3 && begins(payload[3] & 0x1FU, payload.subspan(4));
  return begins(type, payload.subspan(1));
}

}  // namespace

std::optional<Packet> parse_packet(std::span<const std::uint8_t> datagram, std::string& why) {
  if (datagram.size() < kHeaderBytes) {
    why = "an RTP packet of " + std::to_string(datagram.size()) + " bytes, under the 12-byte header";
    return std::nullopt;
  }
  if ((datagram[0] >> 6U) != 2) {
    why = "RTP version " + std::to_string(datagram[0] >> 6U) + ", not 2";
    return std::nullopt;
  }
  const bool padding = (datagram[0] & 0x20U) != 0;
  const bool extension = (datagram[0] & 0x10U) != 0;
  const std::size_t csrcs = datagram[0] & 0x0FU;
  Packet packet;
  packet.marker = (datagram[1] & 0x80U) != 0;
  packet.payload_type = datagram[1] & 0x7FU;
  packet.sequence = read_u16(datagram, 2);
  packet.timestamp = read_u32(datagram, 4);
  packet.ssrc = read_u32(datagram, 8);
  std::size_t begin = kHeaderBytes + 4 * csrcs;
  std::size_t end = datagram.size();
  if (begin > end) {
    why = "an RTP packet shorter than its " + std::to_string(csrcs) + " CSRCs";
    return std::nullopt;
  }
  if (extension) {
    if (begin + 4 > end) {
      why = "an RTP packet shorter than its header extension";
      return std::nullopt;
    }
    begin += 4 + 4 * static_cast<std::size_t>(read_u16(datagram, begin + 2));
    if (begin > end) {
      why = "an RTP header extension longer than its packet";
      return std::nullopt;
    }
  }
  if (padding) {
    const std::size_t pad = datagram.back();
    if (pad == 0 || begin + pad > end) {
      why = "RTP padding of " + std::to_string(pad) + " bytes in a packet of " + std::to_string(end - begin);
      return std::nullopt;
    }
    end -= pad;
  }
  packet.payload = datagram.subspan(begin, end - begin);
  return packet;
}

std::vector<std::uint8_t> encode_packet(const Packet& packet) {
  std::vector<std::uint8_t> out;
  out.reserve(kHeaderBytes + packet.payload.size());
  out.push_back(0x80);  // version 2, no padding, extension or CSRCs
  out.push_back(static_cast<std::uint8_t>((packet.marker ? 0x80U : 0U) | (packet.payload_type & 0x7FU)));
  write_u16(out, packet.sequence);
  write_u32(out, packet.timestamp);
  write_u32(out, packet.ssrc);
  out.insert(out.end(), packet.payload.begin(), packet.payload.end());
  return out;
}

std::vector<std::span<const std::uint8_t>> split_annex_b(std::span<const std::uint8_t> stream) {
  std::vector<std::span<const std::uint8_t>> units;
  // Positions just after each 00 00 01; a fourth leading zero belongs to the start code.
  std::vector<std::size_t> starts;
  for (std::size_t i = 0; i + 2 < stream.size(); ++i) {
    if (stream[i] == 0 && stream[i + 1] == 0 && stream[i + 2] == 1) {
      starts.push_back(i + 3);
      i += 2;
    }
  }
  for (std::size_t k = 0; k < starts.size(); ++k) {
    std::size_t end = k + 1 < starts.size() ? starts[k + 1] - 3 : stream.size();
    while (end > starts[k] && stream[end - 1] == 0) --end;  // trailing zeros: the next start code's, or padding
    if (end > starts[k]) units.push_back(stream.subspan(starts[k], end - starts[k]));
  }
  return units;
}

H264Packetizer::H264Packetizer(std::uint32_t ssrc, std::uint16_t first_sequence, std::size_t max_payload)
    : ssrc_(ssrc), sequence_(first_sequence), max_payload_(std::max<std::size_t>(max_payload, 3)) {}

void H264Packetizer::emit(std::vector<std::vector<std::uint8_t>>& out, std::span<const std::uint8_t> payload,
                          std::uint32_t timestamp, bool marker) {
  out.push_back(encode_packet(Packet{kH264PayloadType, marker, sequence_++, timestamp, ssrc_, payload}));
  ++packets_;
  octets_ += static_cast<std::uint32_t>(payload.size());
}

std::vector<std::vector<std::uint8_t>> H264Packetizer::packetize(std::span<const std::span<const std::uint8_t>> nal_units,
                                                                 std::uint32_t timestamp) {
  std::vector<std::vector<std::uint8_t>> out;
  for (std::size_t u = 0; u < nal_units.size(); ++u) {
    const std::span<const std::uint8_t> unit = nal_units[u];
    if (unit.empty()) continue;
    const bool last_unit = u + 1 == nal_units.size();
    if (unit.size() <= max_payload_) {
      emit(out, unit, timestamp, last_unit);
      continue;
    }
    // FU-A: the indicator keeps F and NRI with type 28; the header has S/E and the unit's type.
    const std::uint8_t indicator = static_cast<std::uint8_t>((unit[0] & 0xE0U) | nal::kFuA);
    const std::uint8_t type = unit[0] & 0x1FU;
    std::vector<std::uint8_t> fragment;
    const std::size_t chunk = max_payload_ - 2;
    for (std::size_t at = 1; at < unit.size(); at += chunk) {
      const std::size_t n = std::min(chunk, unit.size() - at);
      const bool first = at == 1;
      const bool last = at + n == unit.size();
      fragment.assign({indicator, static_cast<std::uint8_t>((first ? 0x80U : 0U) | (last ? 0x40U : 0U) | type)});
      fragment.insert(fragment.end(), unit.begin() + static_cast<std::ptrdiff_t>(at),
                      unit.begin() + static_cast<std::ptrdiff_t>(at + n));
      emit(out, fragment, timestamp, last_unit && last);
    }
  }
  return out;
}

std::vector<std::uint8_t> encode_sender_report(const SenderReport& report) {
  std::vector<std::uint8_t> out;
  out.push_back(0x80);  // version 2, no reception report blocks
  out.push_back(kRtcpSenderReport);
  write_u16(out, 6);  // length in 32-bit words, minus one
  write_u32(out, report.ssrc);
  const double ntp = report.wall_seconds + kNtpEpochOffset;
  const double whole = std::floor(ntp);
  write_u32(out, static_cast<std::uint32_t>(static_cast<std::uint64_t>(whole)));
  write_u32(out, static_cast<std::uint32_t>((ntp - whole) * 4294967296.0));
  write_u32(out, report.rtp_timestamp);
  write_u32(out, report.packet_count);
  write_u32(out, report.octet_count);
  return out;
}

std::optional<SenderReport> parse_sender_report(std::span<const std::uint8_t> datagram, std::string& why) {
  std::size_t at = 0;
  while (at + 4 <= datagram.size()) {
    if ((datagram[at] >> 6U) != 2) {
      why = "an RTCP packet of version " + std::to_string(datagram[at] >> 6U);
      return std::nullopt;
    }
    const std::size_t length = 4 * (static_cast<std::size_t>(read_u16(datagram, at + 2)) + 1);
    if (at + length > datagram.size()) {
      why = "an RTCP packet of " + std::to_string(length) + " bytes in " + std::to_string(datagram.size() - at);
      return std::nullopt;
    }
    if (datagram[at + 1] == kRtcpSenderReport) {
      if (length < 28) {
        why = "an RTCP sender report of " + std::to_string(length) + " bytes, under 28";
        return std::nullopt;
      }
      SenderReport report;
      report.ssrc = read_u32(datagram, at + 4);
      report.wall_seconds = static_cast<double>(read_u32(datagram, at + 8)) - kNtpEpochOffset +
                            static_cast<double>(read_u32(datagram, at + 12)) / 4294967296.0;
      report.rtp_timestamp = read_u32(datagram, at + 16);
      report.packet_count = read_u32(datagram, at + 20);
      report.octet_count = read_u32(datagram, at + 24);
      return report;
    }
    at += length;
  }
  why = "an RTCP datagram of " + std::to_string(datagram.size()) + " bytes without a sender report";
  return std::nullopt;
}

void H264Depacketizer::malformed(std::string why) {
  ++statistics_.malformed;
  last_error_ = std::move(why);
}

void H264Depacketizer::restart(std::uint32_t ssrc, std::uint64_t first) {
  // What the old stream left: released in order, its gaps given up on.
  while (!pending_.empty()) {
    give_up_gap();
    release();
  }
  if (current_) {
    current_->complete = false;
    finish_access_unit();
  }
  if (ssrc_) ++statistics_.restarts;
  ssrc_ = ssrc;
  highest_ = expected_ = first;
  released_.clear();
}

void H264Depacketizer::add(std::span<const std::uint8_t> datagram) {
  std::string why;
  const std::optional<Packet> packet = parse_packet(datagram, why);
  if (!packet) return malformed(std::move(why));
  if (packet->payload_type != kH264PayloadType) {
    return malformed("an RTP packet of payload type " + std::to_string(packet->payload_type) + ", not H.264's " +
                     std::to_string(kH264PayloadType));
  }
  if (packet->payload.empty()) return malformed("an RTP packet without payload");
  ++statistics_.packets;
  statistics_.bytes += datagram.size();
  // Extended sequence numbers: the 16-bit one placed nearest the newest seen.
  const auto delta = static_cast<std::int16_t>(static_cast<std::uint16_t>(packet->sequence - static_cast<std::uint16_t>(highest_)));
  std::uint64_t extended = highest_ + static_cast<std::uint64_t>(static_cast<std::int64_t>(delta));
  if (!ssrc_ || *ssrc_ != packet->ssrc) {
    restart(packet->ssrc, packet->sequence + (std::uint64_t{1} << 32U));  // room below for late packets
    extended = expected_;
  }
  const auto ahead = static_cast<std::int64_t>(extended) - static_cast<std::int64_t>(expected_);
  if (ahead > kRestartJump || ahead < -kRestartJump) {
    restart(packet->ssrc, extended);  // the sender started over with another sequence
  }
  if (extended < expected_) {
    if (released_.contains(extended)) ++statistics_.duplicates;
    else ++statistics_.late;
    return;
  }
  if (pending_.contains(extended)) {
    ++statistics_.duplicates;
    return;
  }
  highest_ = std::max(highest_, extended);
  pending_.emplace(extended, Buffered{{packet->payload.begin(), packet->payload.end()}, packet->timestamp, packet->marker});
  release();
  // A gap ends when an access unit after it has ended, or the stream ran far past it.
  while (!pending_.empty() && pending_.begin()->first != expected_) {
    const bool later_unit_ended = std::any_of(pending_.begin(), pending_.end(), [](const auto& p) { return p.second.marker; });
    if (!later_unit_ended && highest_ - expected_ < kReorderWindow) break;
    give_up_gap();
    release();
  }
}

void H264Depacketizer::release() {
  while (!pending_.empty() && pending_.begin()->first == expected_) {
    consume(pending_.begin()->second);
    released_.insert(expected_);
    if (released_.size() > kReleasedMemory) released_.erase(released_.begin());
    pending_.erase(pending_.begin());
    ++expected_;
  }
}

void H264Depacketizer::give_up_gap() {
  if (pending_.empty() || pending_.begin()->first == expected_) return;
  const std::uint64_t next = pending_.begin()->first;
  statistics_.lost += next - expected_;
  expected_ = next;
  in_fragment_ = false;  // a fragmented NAL unit across the gap is gone
  fragment_.clear();
  const std::uint32_t next_timestamp = pending_.begin()->second.timestamp;
  if (current_) {
    current_->complete = false;
    // The gap held the current unit's end: it is over.
    if (current_->timestamp != next_timestamp) finish_access_unit();
  }
  // The next unit's first packets may have been in the gap too, unless it begins with its picture's start.
  if (!current_) current_ = AccessUnit{{}, next_timestamp, starts_picture(pending_.begin()->second.payload), false};
}

void H264Depacketizer::append_nal(std::span<const std::uint8_t> nal_unit) {
  if (nal_unit.empty()) return;
  const std::uint8_t type = nal_unit[0] & 0x1FU;
  if (type == nal::kIdrSlice) current_->keyframe = true;
  current_->annex_b.insert(current_->annex_b.end(), std::begin(kStartCode), std::end(kStartCode));
  current_->annex_b.insert(current_->annex_b.end(), nal_unit.begin(), nal_unit.end());
}

void H264Depacketizer::consume(const Buffered& packet) {
  if (current_ && current_->timestamp != packet.timestamp) {
    // A new timestamp without the last unit's marker: that unit is over (markers are advisory).
    if (in_fragment_) current_->complete = false;
    finish_access_unit();
  }
  if (!current_) current_ = AccessUnit{{}, packet.timestamp, true, false};
  const std::span<const std::uint8_t> payload(packet.payload);
  const std::uint8_t type = payload[0] & 0x1FU;
  if ((payload[0] & 0x80U) != 0) {
    malformed("an H.264 payload with the forbidden bit set");
    current_->complete = false;
  } else if (type >= 1 && type <= 23) {
    if (in_fragment_) current_->complete = false;  // a fragmented unit that never ended
    in_fragment_ = false;
    append_nal(payload);
  } else if (type == nal::kStapA) {
    for (std::size_t at = 1; at < payload.size();) {
      if (at + 2 > payload.size() || at + 2 + read_u16(payload, at) > payload.size() || read_u16(payload, at) == 0) {
        malformed("a STAP-A packet whose unit sizes overrun it");
        current_->complete = false;
        break;
      }
      const std::size_t size = read_u16(payload, at);
      append_nal(payload.subspan(at + 2, size));
      at += 2 + size;
    }
  } else if (type == nal::kFuA) {
    if (payload.size() < 3) {
      malformed("an FU-A packet of " + std::to_string(payload.size()) + " bytes");
      current_->complete = false;
    } else {
      const bool start = (payload[1] & 0x80U) != 0;
      const bool end = (payload[1] & 0x40U) != 0;
      if (start) {
        if (in_fragment_) current_->complete = false;
        fragment_.assign({static_cast<std::uint8_t>((payload[0] & 0xE0U) | (payload[1] & 0x1FU))});
        in_fragment_ = true;
      }
      if (in_fragment_) {
        fragment_.insert(fragment_.end(), payload.begin() + 2, payload.end());
        if (end) {
          append_nal(fragment_);
          in_fragment_ = false;
          fragment_.clear();
        }
      } else {
        current_->complete = false;  // the unit's start never came
      }
    }
  } else if (type >= 25 && type <= 29) {
    ++statistics_.unsupported;
    last_error_ = "an interleaved-mode H.264 payload (type " + std::to_string(type) + ")";
    current_->complete = false;
  } else {
    malformed("an H.264 payload of reserved type " + std::to_string(type));
    current_->complete = false;
  }
  if (current_->annex_b.size() + fragment_.size() > kMaxAccessUnitBytes) {
    malformed("an access unit over " + std::to_string(kMaxAccessUnitBytes) + " bytes");
    current_->complete = false;
    in_fragment_ = false;
    fragment_.clear();
    finish_access_unit();
    return;
  }
  if (packet.marker) {
    if (in_fragment_) current_->complete = false;
    in_fragment_ = false;
    fragment_.clear();
    finish_access_unit();
  }
}

void H264Depacketizer::finish_access_unit() {
  if (!current_) return;
  if (!current_->annex_b.empty()) {
    ++(current_->complete ? statistics_.frames_complete : statistics_.frames_incomplete);
    finished_.push_back(std::move(*current_));
  } else {
    ++statistics_.frames_incomplete;  // nothing of it came but its place
  }
  current_.reset();
}

std::vector<AccessUnit> H264Depacketizer::take_access_units() { return std::exchange(finished_, {}); }

void SenderClock::add(const SenderReport& report) {
  reports_.insert_or_assign(report.rtp_timestamp, report.wall_seconds);
  while (reports_.size() > 32) reports_.erase(reports_.begin());
}

std::optional<double> SenderClock::wall_seconds(std::uint32_t rtp_timestamp) const {
  if (reports_.empty()) return std::nullopt;
  // The report nearest in RTP time (wrap-safe), extrapolated at the clock rate.
  const auto nearest = std::min_element(reports_.begin(), reports_.end(), [&](const auto& a, const auto& b) {
    return std::abs(std::int64_t{static_cast<std::int32_t>(rtp_timestamp - a.first)}) <
           std::abs(std::int64_t{static_cast<std::int32_t>(rtp_timestamp - b.first)});
  });
  return nearest->second + static_cast<double>(static_cast<std::int32_t>(rtp_timestamp - nearest->first)) / kClockRate;
}

}  // namespace cinemesh::rtp
