#include "cinemesh/common/net.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>

namespace cinemesh::net {
namespace {

[[noreturn]] void fail(const std::string& what) {
  throw NetError(what + ": " + std::strerror(errno));
}

sockaddr_in to_sockaddr(const Endpoint& endpoint) {
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(endpoint.port);
  if (inet_pton(AF_INET, endpoint.address.c_str(), &address.sin_addr) != 1) {
    throw NetError("'" + endpoint.address + "' is not an IPv4 address");
  }
  return address;
}

Endpoint from_sockaddr(const sockaddr_in& address) {
  char text[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &address.sin_addr, text, sizeof text);
  return Endpoint{text, ntohs(address.sin_port)};
}

// Waits until @p fd has @p events; false on timeout.
bool wait_for(int fd, short events, std::chrono::milliseconds timeout) {
  pollfd entry{fd, events, 0};
  for (;;) {
    const int ready = ::poll(&entry, 1, static_cast<int>(timeout.count()));
    if (ready > 0) return true;
    if (ready == 0) return false;
    if (errno != EINTR) fail("poll");
  }
}

FileDescriptor open_socket(int type) {
  FileDescriptor fd(::socket(AF_INET, type | SOCK_CLOEXEC, 0));
  if (!fd.valid()) fail("socket");
  return fd;
}

void bind_to(const FileDescriptor& fd, const Endpoint& endpoint) {
  const sockaddr_in address = to_sockaddr(endpoint);
  if (::bind(fd.get(), reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    fail("bind " + endpoint.to_string());
  }
}

Endpoint socket_name(int fd, bool peer) {
  sockaddr_in address{};
  socklen_t length = sizeof address;
  const int rc = peer ? ::getpeername(fd, reinterpret_cast<sockaddr*>(&address), &length)
                      : ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  if (rc != 0) fail(peer ? "getpeername" : "getsockname");
  return from_sockaddr(address);
}

}  // namespace

Endpoint parse_endpoint(std::string_view text, std::uint16_t default_port) {
  Endpoint endpoint;
  endpoint.port = default_port;
  std::string_view host = text;
  if (const auto colon = text.rfind(':'); colon != std::string_view::npos) {
    host = text.substr(0, colon);
    const std::string_view port_text = text.substr(colon + 1);
    unsigned port = 0;
    const auto [end, error] = std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
    if (error != std::errc{} || end != port_text.data() + port_text.size() || port == 0 || port > 65535) {
      throw NetError("'" + std::string(text) + "': port must be a number in 1..65535");
    }
    endpoint.port = static_cast<std::uint16_t>(port);
  }
  endpoint.address = host == "localhost" ? "127.0.0.1" : std::string(host);
  in_addr parsed{};
  if (inet_pton(AF_INET, endpoint.address.c_str(), &parsed) != 1) {
    throw NetError("'" + std::string(text) + "': expected an IPv4 address such as 192.168.42.1[:PORT]");
  }
  return endpoint;
}

FileDescriptor& FileDescriptor::operator=(FileDescriptor&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.release();
  }
  return *this;
}

FileDescriptor::~FileDescriptor() {
  if (fd_ >= 0) ::close(fd_);
}

int FileDescriptor::release() {
  const int fd = fd_;
  fd_ = -1;
  return fd;
}

UdpSocket UdpSocket::bind(const std::string& address, std::uint16_t port) {
  FileDescriptor fd = open_socket(SOCK_DGRAM);
  bind_to(fd, Endpoint{address, port});
  return UdpSocket(std::move(fd));
}

std::uint16_t UdpSocket::local_port() const { return socket_name(fd_.get(), false).port; }

void UdpSocket::send_to(std::span<const std::uint8_t> bytes, const Endpoint& to) const {
  const sockaddr_in address = to_sockaddr(to);
  const ssize_t sent = ::sendto(fd_.get(), bytes.data(), bytes.size(), MSG_NOSIGNAL,
                                reinterpret_cast<const sockaddr*>(&address), sizeof address);
  // A peer that is not listening yet (ICMP port unreachable) is not an error of ours: UDP loses it.
  if (sent < 0 && errno != ECONNREFUSED) fail("sendto " + to.to_string());
}

std::optional<Datagram> UdpSocket::receive(std::chrono::milliseconds timeout) const {
  if (!wait_readable(timeout)) return std::nullopt;
  return try_receive();
}

void UdpSocket::set_receive_buffer(int bytes) const {
  // Best effort: a smaller buffer only means more loss under a burst, which the video path survives.
  ::setsockopt(fd_.get(), SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes);
}

bool UdpSocket::wait_readable(std::chrono::milliseconds timeout) const { return wait_for(fd_.get(), POLLIN, timeout); }

std::optional<Datagram> UdpSocket::try_receive() const {
  Datagram datagram;
  datagram.bytes.resize(65536);
  sockaddr_in from{};
  socklen_t length = sizeof from;
  const ssize_t n = ::recvfrom(fd_.get(), datagram.bytes.data(), datagram.bytes.size(), MSG_DONTWAIT,
                               reinterpret_cast<sockaddr*>(&from), &length);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == ECONNREFUSED || errno == EINTR) return std::nullopt;
    fail("recvfrom");
  }
  datagram.bytes.resize(static_cast<std::size_t>(n));
  datagram.sender = from_sockaddr(from);
  return datagram;
}

TcpStream TcpStream::connect(const Endpoint& to, std::chrono::milliseconds timeout) {
  FileDescriptor fd = open_socket(SOCK_STREAM);
  const sockaddr_in address = to_sockaddr(to);
  const int flags = ::fcntl(fd.get(), F_GETFL);
  ::fcntl(fd.get(), F_SETFL, flags | O_NONBLOCK);
  if (::connect(fd.get(), reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    if (errno != EINPROGRESS) fail("connect " + to.to_string());
    if (!wait_for(fd.get(), POLLOUT, timeout)) {
      throw NetError("connect " + to.to_string() + ": timed out after " + std::to_string(timeout.count()) + " ms");
    }
    int error = 0;
    socklen_t length = sizeof error;
    ::getsockopt(fd.get(), SOL_SOCKET, SO_ERROR, &error, &length);
    if (error != 0) {
      errno = error;
      fail("connect " + to.to_string());
    }
  }
  ::fcntl(fd.get(), F_SETFL, flags);
  return TcpStream(std::move(fd));
}

void TcpStream::write_all(std::string_view text) const {
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::send(fd_.get(), text.data() + written, text.size() - written, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("send");
    }
    written += static_cast<std::size_t>(n);
  }
}

std::string TcpStream::read_message(std::chrono::milliseconds timeout, std::size_t max_size) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::string message;
  char byte = 0;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0 || !wait_for(fd_.get(), POLLIN, left)) {
      throw NetError("no complete message within " + std::to_string(timeout.count()) + " ms (got " +
                     std::to_string(message.size()) + " bytes)");
    }
    const ssize_t n = ::recv(fd_.get(), &byte, 1, 0);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("recv");
    }
    if (n == 0 || byte == '\0') return message;
    message.push_back(byte);
    if (message.size() > max_size) throw NetError("message longer than " + std::to_string(max_size) + " bytes");
  }
}

Endpoint TcpStream::local_endpoint() const { return socket_name(fd_.get(), false); }
Endpoint TcpStream::peer_endpoint() const { return socket_name(fd_.get(), true); }

TcpListener TcpListener::listen(const std::string& address, std::uint16_t port) {
  FileDescriptor fd = open_socket(SOCK_STREAM);
  const int yes = 1;
  ::setsockopt(fd.get(), SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  bind_to(fd, Endpoint{address, port});
  // A backlog a burst of connections fits in: a connection the queue cannot take waits a
  // whole SYN retransmission (1 s) before it is tried again.
  if (::listen(fd.get(), 64) != 0) fail("listen");
  return TcpListener(std::move(fd));
}

std::uint16_t TcpListener::local_port() const { return socket_name(fd_.get(), false).port; }

std::optional<TcpStream> TcpListener::accept(std::chrono::milliseconds timeout) const {
  if (!wait_for(fd_.get(), POLLIN, timeout)) return std::nullopt;
  FileDescriptor fd(::accept4(fd_.get(), nullptr, nullptr, SOCK_CLOEXEC));
  if (!fd.valid()) {
    if (errno == EAGAIN || errno == EINTR || errno == ECONNABORTED) return std::nullopt;
    fail("accept");
  }
  return TcpStream(std::move(fd));
}

}  // namespace cinemesh::net
