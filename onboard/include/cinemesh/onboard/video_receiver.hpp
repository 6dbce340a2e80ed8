#pragma once
/// @file
/// The receiving end of a Bebop 2's video stream ("stream v2"): the RTP (H.264) and RTCP
/// ports the controller names in its discovery JSON, read without blocking, with the
/// depacketizer behind them and the sender reports' clock. Decoding is the caller's
/// (H264Decoder), so this stays free of codecs.

#include "cinemesh/common/net.hpp"
#include "cinemesh/onboard/rtp_h264.hpp"

#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace cinemesh {

/// What came in on the video ports.
struct VideoStatistics {
  rtp::DepacketizerStatistics stream;  ///< The RTP port's packets and access units.
  std::uint64_t sender_reports = 0;    ///< RTCP sender reports taken.
  std::uint64_t malformed_reports = 0; ///< RTCP datagrams without a readable sender report.
  /// From another address than the drone's, or another port than those it named: dropped.
  std::uint64_t foreign_datagrams = 0;
};

/// The two video ports of one drone. Thread-safe.
class VideoReceiver {
 public:
  /// Binds the stream and control ports on @p address (0: any free port); only datagrams
  /// from @p sender count (empty: any sender). @throws net::NetError when a port is taken.
  VideoReceiver(const std::string& address, std::uint16_t stream_port, std::uint16_t control_port,
                std::string sender = {});

  std::uint16_t stream_port() const { return stream_port_; }
  std::uint16_t control_port() const { return control_port_; }
  /// Only datagrams from these ports of the sender count from now on: the drone's
  /// arstream2_server_stream_port and _control_port (0: any port). On a shared interface
  /// (one address, many drones) a stream that was another controller's is kept out.
  void expect_sender_ports(std::uint16_t stream, std::uint16_t control);
  /// Takes every datagram queued on both ports.
  void drain();
  /// Drains, then the access units finished since the last call, oldest first.
  std::vector<rtp::AccessUnit> take_access_units();
  /// The sender's wall clock at @p rtp_timestamp [s since the epoch], once a sender report came.
  std::optional<double> sender_wall_seconds(std::uint32_t rtp_timestamp) const;
  /// Datagrams from the drone taken in so far, on both ports (lock-step counts them).
  std::uint64_t datagrams() const;
  VideoStatistics statistics() const;
  /// Why the last malformed datagram was rejected.
  std::string last_error() const;

 private:
  net::UdpSocket stream_;
  net::UdpSocket control_;
  std::uint16_t sender_stream_port_ = 0, sender_control_port_ = 0;  // 0: any
  std::uint16_t stream_port_ = 0;
  std::uint16_t control_port_ = 0;
  std::string sender_;
  mutable std::mutex mutex_;  // guards everything below
  rtp::H264Depacketizer depacketizer_;
  rtp::SenderClock sender_clock_;
  std::uint64_t datagrams_ = 0;
  VideoStatistics statistics_;
  std::string last_error_;
};

}  // namespace cinemesh
