#pragma once
/// @file
/// Small RAII wrappers over POSIX IPv4 sockets: the UDP and TCP links of the Bebop
/// protocol (onboard controller and HIL emulator). Errors are NetError exceptions
/// naming the call, the address and the system's reason.

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace cinemesh::net {

/// A socket call failed, or an address could not be understood.
class NetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An IPv4 address and port ("192.168.42.1:44444").
struct Endpoint {
  std::string address = "127.0.0.1";  ///< Dotted IPv4.
  std::uint16_t port = 0;
  std::string to_string() const { return address + ":" + std::to_string(port); }
  bool operator==(const Endpoint&) const = default;
};

/// Parses "A.B.C.D[:PORT]" (or "localhost[:PORT]"); @p default_port when no port is given.
/// Throws NetError naming what was wrong.
Endpoint parse_endpoint(std::string_view text, std::uint16_t default_port);

/// An owned file descriptor, closed on destruction.
class FileDescriptor {
 public:
  FileDescriptor() = default;
  explicit FileDescriptor(int fd) : fd_(fd) {}
  FileDescriptor(FileDescriptor&& other) noexcept : fd_(other.release()) {}
  FileDescriptor& operator=(FileDescriptor&& other) noexcept;
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  ~FileDescriptor();
  int get() const { return fd_; }
  int release();
  bool valid() const { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

/// One received UDP datagram.
struct Datagram {
  std::vector<std::uint8_t> bytes;
  Endpoint sender;
};

/// A bound UDP socket.
class UdpSocket {
 public:
  /// Binds @p address:@p port (port 0: any free port).
  static UdpSocket bind(const std::string& address, std::uint16_t port);
  /// The port actually bound.
  std::uint16_t local_port() const;
  /// Sends one datagram; throws NetError on failure (but not for an unreachable peer).
  void send_to(std::span<const std::uint8_t> bytes, const Endpoint& to) const;
  /// Waits up to @p timeout for one datagram.
  std::optional<Datagram> receive(std::chrono::milliseconds timeout) const;
  /// Waits up to @p timeout until a datagram is queued (without taking it).
  bool wait_readable(std::chrono::milliseconds timeout) const;
  /// Takes one queued datagram, if any, without waiting.
  std::optional<Datagram> try_receive() const;
  /// Asks the kernel for @p bytes of receive buffer (it may grant less: net.core.rmem_max).
  void set_receive_buffer(int bytes) const;
  int fd() const { return fd_.get(); }

 private:
  explicit UdpSocket(FileDescriptor fd) : fd_(std::move(fd)) {}
  FileDescriptor fd_;
};

/// A connected TCP stream.
class TcpStream {
 public:
  /// Connects to @p to within @p timeout; throws NetError ("connection refused", "timed out").
  static TcpStream connect(const Endpoint& to, std::chrono::milliseconds timeout);
  /// Writes every byte of @p text (and nothing else).
  void write_all(std::string_view text) const;
  /// Reads one message: bytes up to a NUL terminator, the peer's close, or
  /// @p max_size bytes, within @p timeout; throws NetError on timeout or overflow.
  std::string read_message(std::chrono::milliseconds timeout, std::size_t max_size = 4096) const;
  /// The local address of this connection (the interface that reaches the peer).
  Endpoint local_endpoint() const;
  Endpoint peer_endpoint() const;

 private:
  friend class TcpListener;
  explicit TcpStream(FileDescriptor fd) : fd_(std::move(fd)) {}
  FileDescriptor fd_;
};

/// A listening TCP socket.
class TcpListener {
 public:
  /// Listens on @p address:@p port (port 0: any free port).
  static TcpListener listen(const std::string& address, std::uint16_t port);
  std::uint16_t local_port() const;
  /// Waits up to @p timeout for a connection.
  std::optional<TcpStream> accept(std::chrono::milliseconds timeout) const;

 private:
  explicit TcpListener(FileDescriptor fd) : fd_(std::move(fd)) {}
  FileDescriptor fd_;
};

}  // namespace cinemesh::net
