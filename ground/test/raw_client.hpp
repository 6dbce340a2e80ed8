#pragma once
/// @file
/// A raw TCP client on loopback for the console's tests: it connects from any
/// 127.x.y.z address and sends and reads bytes as a slow, idle or greedy client would.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace cinemesh::testing {

/// A raw TCP client on loopback, from @p from (any 127.x.y.z).
class RawClient {
 public:
  explicit RawClient(int port, const char* from = "127.0.0.1") : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in local{};
    local.sin_family = AF_INET;
    ::inet_pton(AF_INET, from, &local.sin_addr);
    sockaddr_in server{};
    server.sin_family = AF_INET;
    server.sin_port = htons(static_cast<std::uint16_t>(port));
    ::inet_pton(AF_INET, "127.0.0.1", &server.sin_addr);
    connected_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<sockaddr*>(&local), sizeof local) == 0 &&
                 ::connect(fd_, reinterpret_cast<sockaddr*>(&server), sizeof server) == 0;
  }
  ~RawClient() {
    if (fd_ >= 0) ::close(fd_);
  }
  RawClient(const RawClient&) = delete;
  RawClient& operator=(const RawClient&) = delete;

  [[nodiscard]] bool connected() const { return connected_; }
  bool send(std::string_view bytes) const {
    return ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(bytes.size());
  }
  /// Whatever arrives within @p wait, until @p enough bytes or the peer closes.
  std::string receive(std::chrono::milliseconds wait = std::chrono::seconds(2), std::size_t enough = SIZE_MAX) {
    const auto deadline = std::chrono::steady_clock::now() + wait;
    std::string got;
    while (got.size() < enough) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      pollfd p{fd_, POLLIN, 0};
      if (left.count() <= 0 || ::poll(&p, 1, static_cast<int>(left.count())) <= 0) break;
      std::array<char, 4096> buffer{};
      const ssize_t n = ::recv(fd_, buffer.data(), buffer.size(), 0);
      if (n <= 0) {
        closed_ = true;
        break;
      }
      got.append(buffer.data(), static_cast<std::size_t>(n));
    }
    return got;
  }
  /// One whole answer (its head and Content-Length bytes of body).
  std::string answer(std::chrono::milliseconds wait = std::chrono::seconds(2)) {
    std::string got;
    const auto deadline = std::chrono::steady_clock::now() + wait;
    while (std::chrono::steady_clock::now() < deadline) {
      got += receive(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()), 1);
      const auto end = got.find("\r\n\r\n");
      const auto length_at = got.find("Content-Length: ");
      if (end != std::string::npos && length_at != std::string::npos &&
          got.size() >= end + 4 + std::stoul(got.substr(length_at + 16))) {
        break;
      }
      if (closed_) break;
    }
    return got;
  }
  /// Whether the server has closed this connection (waiting up to @p wait).
  bool closed_by_server(std::chrono::milliseconds wait = std::chrono::seconds(2)) {
    receive(wait);
    return closed_;
  }

 private:
  int fd_;
  bool connected_ = false;
  bool closed_ = false;
};

/// The floods a console must stand, held while this lives: 8 slow-loris sockets (a
/// request begun with GET @p path, then a header line every 200 ms, never its end) and
/// 200 idle connections, half of them from the operator's own 127.0.0.1 and half
/// from 127.0.1.1 .. 127.0.1.20.
class Flood {
 public:
  Flood(int port, const std::string& path) {
    for (int k = 0; k < 208; ++k) {
      const std::string from = k % 2 == 0 ? "127.0.0.1" : "127.0.1." + std::to_string(1 + k % 20);
      sockets_.push_back(std::make_unique<RawClient>(port, from.c_str()));
      if (k < kSlowLoris) sockets_.back()->send("GET " + path + " HTTP/1.1\r\nX-Slow: 0\r\n");
    }
    dribble_ = std::thread([this] {
      for (int line = 1; flooding_; ++line) {
        for (int k = 0; k < kSlowLoris; ++k) sockets_[static_cast<std::size_t>(k)]->send("X-Slow: " + std::to_string(line) + "\r\n");
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
    });
  }
  ~Flood() {
    flooding_ = false;
    dribble_.join();
  }
  Flood(const Flood&) = delete;
  Flood& operator=(const Flood&) = delete;

 private:
  static constexpr int kSlowLoris = 8;
  std::vector<std::unique_ptr<RawClient>> sockets_;
  std::atomic<bool> flooding_{true};
  std::thread dribble_;
};

}  // namespace cinemesh::testing
