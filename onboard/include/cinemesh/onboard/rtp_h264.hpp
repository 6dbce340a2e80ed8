#pragma once
/// @file
/// The Bebop 2's video stream without sockets or codecs: RTP packets (RFC 3550) carrying
/// H.264 (RFC 6184, non-interleaved mode: single NAL unit packets, STAP-A and FU-A),
/// RTCP sender reports, the packetizer the HIL emulator sends with and the depacketizer
/// the onboard receiver puts access units back together with. Plain bytes in and out,
/// so it is deterministic to test and fuzz; libavcodec (H264Decoder) takes it from here.

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <vector>

namespace cinemesh::rtp {

inline constexpr std::uint8_t kH264PayloadType = 96;     ///< Parrot's SDP: `a=rtpmap:96 H264/90000`.
inline constexpr std::uint32_t kClockRate = 90000;       ///< RTP timestamp units per second for video.
inline constexpr std::size_t kHeaderBytes = 12;          ///< Fixed RTP header, without CSRCs or extension.
inline constexpr std::size_t kMaxPayloadBytes = 1400;    ///< Keeps a datagram within a 1500-byte MTU.
inline constexpr std::uint16_t kStreamPort = 55004;      ///< ARSDK's default arstream2_client_stream_port.
inline constexpr std::uint16_t kControlPort = 55005;     ///< ARSDK's default arstream2_client_control_port.

/// One RTP packet; payload views the datagram it was parsed from.
struct Packet {
  std::uint8_t payload_type = kH264PayloadType;
  bool marker = false;  ///< Set on the last packet of an access unit.
  std::uint16_t sequence = 0;
  std::uint32_t timestamp = 0;
  std::uint32_t ssrc = 0;
  std::span<const std::uint8_t> payload;
};

/// Parses one RTP datagram (version 2; CSRCs, a header extension and padding are
/// skipped). Nothing, with @p why set, for anything else.
std::optional<Packet> parse_packet(std::span<const std::uint8_t> datagram, std::string& why);
/// The datagram of @p packet (fixed header, then the payload).
std::vector<std::uint8_t> encode_packet(const Packet& packet);

/// The NAL units of an Annex-B byte stream (start codes 00 00 01 or 00 00 00 01 removed).
std::vector<std::span<const std::uint8_t>> split_annex_b(std::span<const std::uint8_t> stream);

/// H.264 NAL unit types cinemesh looks at.
namespace nal {
inline constexpr std::uint8_t kIdrSlice = 5;
inline constexpr std::uint8_t kSps = 7;
inline constexpr std::uint8_t kPps = 8;
inline constexpr std::uint8_t kStapA = 24;
inline constexpr std::uint8_t kFuA = 28;
}  // namespace nal

/// Cuts access units into RTP packets: a NAL unit that fits one packet goes alone
/// (single NAL unit packet), a larger one in FU-A fragments; the marker bit ends the
/// access unit. Counts what it sent, for the RTCP sender reports.
class H264Packetizer {
 public:
  H264Packetizer(std::uint32_t ssrc, std::uint16_t first_sequence, std::size_t max_payload = kMaxPayloadBytes);

  /// The datagrams of one access unit (@p nal_units without start codes) at @p timestamp.
  std::vector<std::vector<std::uint8_t>> packetize(std::span<const std::span<const std::uint8_t>> nal_units,
                                                   std::uint32_t timestamp);
  std::uint32_t ssrc() const { return ssrc_; }
  std::uint32_t packets_sent() const { return packets_; }
  std::uint32_t octets_sent() const { return octets_; }  ///< Payload bytes, as RTCP counts them.

 private:
  void emit(std::vector<std::vector<std::uint8_t>>& out, std::span<const std::uint8_t> payload, std::uint32_t timestamp,
            bool marker);

  std::uint32_t ssrc_;
  std::uint16_t sequence_;
  std::size_t max_payload_;
  std::uint32_t packets_ = 0;
  std::uint32_t octets_ = 0;
};

/// An RTCP sender report: the sender's wall clock at the instant of an RTP timestamp.
struct SenderReport {
  std::uint32_t ssrc = 0;
  double wall_seconds = 0.0;  ///< Since the Unix epoch (carried as a 64-bit NTP timestamp).
  std::uint32_t rtp_timestamp = 0;
  std::uint32_t packet_count = 0;
  std::uint32_t octet_count = 0;
};
std::vector<std::uint8_t> encode_sender_report(const SenderReport& report);
/// The sender report in an RTCP datagram (it may be compound: the first SR is taken);
/// nothing, with @p why set, when there is none or the datagram is malformed.
std::optional<SenderReport> parse_sender_report(std::span<const std::uint8_t> datagram, std::string& why);

/// One access unit (a coded picture with its parameter sets), as received.
struct AccessUnit {
  std::vector<std::uint8_t> annex_b;  ///< Its NAL units, each after a 00 00 00 01 start code.
  std::uint32_t timestamp = 0;        ///< RTP timestamp [1/90000 s].
  bool complete = false;              ///< Every packet of it came (none lost, no fragment missing).
  bool keyframe = false;              ///< It holds an IDR slice.
};

/// What the depacketizer saw.
struct DepacketizerStatistics {
  std::uint64_t packets = 0;          ///< Well-formed RTP packets of the H.264 payload type.
  std::uint64_t bytes = 0;            ///< Their datagrams' bytes.
  std::uint64_t malformed = 0;        ///< Not RTP, another payload type, or a bad H.264 payload.
  std::uint64_t unsupported = 0;      ///< Interleaved-mode payloads (STAP-B, MTAP, FU-B): dropped.
  std::uint64_t duplicates = 0;       ///< A packet that came twice.
  std::uint64_t late = 0;             ///< A packet that came after its place was given up on.
  std::uint64_t lost = 0;             ///< Sequence numbers given up on (never came in time).
  std::uint64_t restarts = 0;         ///< The stream began anew (another SSRC, or its sequence jumped).
  std::uint64_t frames_complete = 0;  ///< Access units with every packet.
  std::uint64_t frames_incomplete = 0;  ///< Access units with packets or fragments missing.
};

/// Puts access units back together from RTP packets that may come reordered, twice, or
/// not at all. Packets are released in sequence order; a missing one is given up on once
/// an access unit after it has ended (its marker came) or the stream ran kReorderWindow
/// packets past it, so loss costs at most a frame's delay and nothing depends on timing
/// (lock-step runs stay alike). Bounded memory whatever arrives.
class H264Depacketizer {
 public:
  static constexpr std::uint32_t kReorderWindow = 64;             ///< Packets past a gap before it is given up.
  static constexpr std::size_t kMaxAccessUnitBytes = 4U << 20U;  ///< Larger: cut off as incomplete.

  /// Takes one datagram from the stream port. Malformed input is counted, never thrown.
  void add(std::span<const std::uint8_t> datagram);
  /// The access units finished since the last call, oldest first.
  std::vector<AccessUnit> take_access_units();
  const DepacketizerStatistics& statistics() const { return statistics_; }
  /// Why the last malformed datagram was rejected.
  const std::string& last_error() const { return last_error_; }

 private:
  struct Buffered {
    std::vector<std::uint8_t> payload;
    std::uint32_t timestamp = 0;
    bool marker = false;
  };
  void restart(std::uint32_t ssrc, std::uint64_t first);
  void release();
  void give_up_gap();
  void consume(const Buffered& packet);
  void append_nal(std::span<const std::uint8_t> nal_unit);
  void finish_access_unit();
  void malformed(std::string why);

  std::optional<std::uint32_t> ssrc_;
  std::uint64_t highest_ = 0;   ///< Extended (wrap-free) sequence number of the newest packet.
  std::uint64_t expected_ = 0;  ///< The next extended sequence number to release.
  std::map<std::uint64_t, Buffered> pending_;  ///< Received, not yet released.
  std::set<std::uint64_t> released_;           ///< The last few released sequence numbers (duplicates).
  std::optional<AccessUnit> current_;          ///< The access unit being assembled.
  std::vector<std::uint8_t> fragment_;         ///< An FU-A NAL unit being assembled.
  bool in_fragment_ = false;
  std::vector<AccessUnit> finished_;
  DepacketizerStatistics statistics_;
  std::string last_error_;
};

/// The sender's wall clock of an RTP timestamp, from the newest sender reports: what the
/// render-to-decoded latency is measured against (the same clock on one machine, or
/// NTP-synchronised ones).
class SenderClock {
 public:
  void add(const SenderReport& report);
  /// The sender's wall time [s since the epoch] at @p rtp_timestamp, if a report came.
  std::optional<double> wall_seconds(std::uint32_t rtp_timestamp) const;

 private:
  std::map<std::uint32_t, double> reports_;  ///< RTP timestamp -> wall seconds, the last few.
};

}  // namespace cinemesh::rtp
