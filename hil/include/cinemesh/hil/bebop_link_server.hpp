#pragma once
/// @file
/// The drone's side of the Bebop 2 ARSDK3 link, as the HIL bench serves it: a
/// discovery TCP listener answering the controller's JSON handshake, and the UDP
/// link (acks, resends, pings) to the controller that connected. Commands from the
/// controller reach a handler; events go back acknowledged (buffer 126) or not (127).
/// The Bebop emulator is this plus flight dynamics; tests use it as a fake drone.

#include "cinemesh/common/net.hpp"
#include "cinemesh/onboard/arsdk_session.hpp"

#include <atomic>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

namespace cinemesh::hil {

/// Where the emulated drone listens.
struct BebopLinkConfig {
  std::string address = "127.0.0.1";  ///< Interface to listen on (loopback for the bench).
  std::uint16_t discovery_port = 0;   ///< TCP discovery port (a real Bebop: 44444); 0: any free port.
  std::uint16_t c2d_port = 0;         ///< UDP port for the controller's frames (a real Bebop: 54321); 0: any.
  arsdk::SessionConfig session;
  /// Lock-step: acknowledged events start (and resend) only on pump(), called by
  /// the bench's step, never when an ack happens to arrive between steps.
  bool paced = false;
  /// The UDP ports the drone's video (RTP) and its sender reports (RTCP) leave from, told
  /// to the controller in the handshake (arstream2_server_stream_port, _control_port); 0: not told.
  std::uint16_t video_server_stream_port = 0;
  std::uint16_t video_server_control_port = 0;
};

/// Counters of the server's side.
struct BebopLinkStatistics {
  arsdk::SessionStatistics session;
  std::uint64_t handshakes = 0;           ///< Controllers accepted.
  std::uint64_t rejected_handshakes = 0;  ///< Discovery requests that were not valid JSON with a d2c_port,
                                         ///< or not sent in time, or beyond the connections served at once.
  std::uint64_t foreign_datagrams = 0;    ///< UDP from another address than the controller's.
  std::uint64_t dropped_outgoing = 0;     ///< Datagrams the outgoing filter dropped.
  /// Datagrams of the drone's own (events, acknowledged or not, and video) sent to the
  /// controller, dropped ones included: what a lock-step controller waits to have.
  std::uint64_t drone_datagrams_sent = 0;
  /// Datagrams taken in from the controller (its commands handled by the time drain()
  /// returns): lock-step waits for as many as the controller says it sent.
  std::uint64_t controller_datagrams = 0;
};

/// One emulated drone's network side. Threads: one for discovery, one for UDP.
class BebopLinkServer {
 public:
  using Clock = arsdk::Session::Clock;
  /// Receives each command frame from the controller (delivered once, even if resent).
  using CommandHandler = std::function<void(const arsdk::Frame& frame, Clock::time_point received)>;
  /// Returns false to drop an outgoing datagram (loss injection in tests and fault runs).
  using OutgoingFilter = std::function<bool(std::span<const std::uint8_t> datagram)>;

  BebopLinkServer(BebopLinkConfig config, CommandHandler on_command);
  ~BebopLinkServer();
  BebopLinkServer(const BebopLinkServer&) = delete;
  BebopLinkServer& operator=(const BebopLinkServer&) = delete;

  std::uint16_t discovery_port() const { return discovery_port_; }
  std::uint16_t c2d_port() const { return c2d_port_; }
  /// The controller's UDP endpoint, once one has connected.
  std::optional<net::Endpoint> controller() const;
  /// Where a controller wants the video: its arstream2_client_stream_port (RTP) and
  /// arstream2_client_control_port (RTCP, optional) at its address.
  struct VideoClient {
    net::Endpoint stream;
    std::optional<net::Endpoint> control;
  };
  /// The connected controller's video ports, if its handshake named them.
  std::optional<VideoClient> video_client() const;
  /// How long since anything came from the controller (nothing yet: nullopt).
  std::optional<Clock::duration> since_controller_heard() const;

  /// Sends an event payload to the controller (no controller yet: dropped).
  void send_event(std::vector<std::uint8_t> payload, bool acknowledged);
  /// Sends raw bytes as one datagram to the controller (malformed-input tests).
  void send_raw(std::vector<std::uint8_t> datagram);
  void set_outgoing_filter(OutgoingFilter filter);
  /// A filter that drops each datagram with probability @p fraction (seeded: repeatable).
  static OutgoingFilter drop_fraction(double fraction, std::uint64_t seed);

  BebopLinkStatistics statistics() const;
  /// Sends what is due, acknowledged events included (paced mode: once per step).
  void pump();
  /// Hands every datagram already queued from the controller to the handler before
  /// returning (lock-step: the commands of a tick are in before the bench steps).
  void drain();

 private:
  void serve_discovery();
  void handshake(const net::TcpStream& stream);  // one controller's discovery request and the answer
  void serve_link();
  void process_queued();  // with receive_mutex_ held
  void flush(Clock::time_point now, bool everything);

  BebopLinkConfig config_;
  CommandHandler on_command_;
  net::TcpListener listener_;
  net::UdpSocket socket_;
  std::uint16_t discovery_port_ = 0;
  std::uint16_t c2d_port_ = 0;
  std::mutex receive_mutex_;  // one thread takes and handles datagrams at a time (link thread or drain)
  mutable std::mutex mutex_;  // guards the session, the controller, the filter and the counters
  arsdk::Session session_;
  std::optional<net::Endpoint> controller_;
  std::optional<VideoClient> video_client_;
  OutgoingFilter filter_;
  BebopLinkStatistics statistics_;
  std::atomic<bool> running_{true};
  std::thread discovery_thread_;
  std::thread link_thread_;
};

}  // namespace cinemesh::hil
