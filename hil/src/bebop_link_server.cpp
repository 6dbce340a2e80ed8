#include "cinemesh/hil/bebop_link_server.hpp"

#include "cinemesh/common/seeded_random.hpp"

#include <nlohmann/json.hpp>

#include <future>
#include <vector>

namespace cinemesh::hil {
namespace {

constexpr std::chrono::milliseconds kPollWait{10};
constexpr std::size_t kMaxPendingHandshakes = 32;  // discovery connections served at once

}  // namespace

BebopLinkServer::BebopLinkServer(BebopLinkConfig config, CommandHandler on_command)
    : config_(std::move(config)),
      on_command_(std::move(on_command)),
      listener_(net::TcpListener::listen(config_.address, config_.discovery_port)),
      socket_(net::UdpSocket::bind(config_.address, config_.c2d_port)),
      discovery_port_(listener_.local_port()),
      c2d_port_(socket_.local_port()),
      session_(config_.session) {
  discovery_thread_ = std::thread([this] { serve_discovery(); });
  link_thread_ = std::thread([this] { serve_link(); });
}

BebopLinkServer::~BebopLinkServer() {
  running_ = false;
  discovery_thread_.join();
  link_thread_.join();
}

std::optional<net::Endpoint> BebopLinkServer::controller() const {
  std::lock_guard lock(mutex_);
  return controller_;
}

std::optional<BebopLinkServer::VideoClient> BebopLinkServer::video_client() const {
  std::lock_guard lock(mutex_);
  return video_client_;
}

std::optional<BebopLinkServer::Clock::duration> BebopLinkServer::since_controller_heard() const {
  std::lock_guard lock(mutex_);
  const auto last = session_.last_received();
  if (!last) return std::nullopt;
  return Clock::now() - *last;
}

void BebopLinkServer::send_event(std::vector<std::uint8_t> payload, bool acknowledged) {
  std::lock_guard lock(mutex_);
  if (!controller_) return;
  if (acknowledged) {
    session_.send_acknowledged(arsdk::buffer::kEventAck, std::move(payload));
  } else {
    session_.send(arsdk::buffer::kEvent, std::move(payload));
  }
  flush(Clock::now(), !config_.paced);
}

void BebopLinkServer::pump() {
  std::lock_guard lock(mutex_);
  flush(Clock::now(), true);
}

void BebopLinkServer::send_raw(std::vector<std::uint8_t> datagram) {
  std::lock_guard lock(mutex_);
  if (controller_) socket_.send_to(datagram, *controller_);
}

void BebopLinkServer::set_outgoing_filter(OutgoingFilter filter) {
  std::lock_guard lock(mutex_);
  filter_ = std::move(filter);
}

BebopLinkServer::OutgoingFilter BebopLinkServer::drop_fraction(double fraction, std::uint64_t seed) {
  return [fraction, random = SeededRandom(seed)](std::span<const std::uint8_t>) mutable {
    return random.uniform(0.0, 1.0) >= fraction;
  };
}

BebopLinkStatistics BebopLinkServer::statistics() const {
  std::lock_guard lock(mutex_);
  BebopLinkStatistics statistics = statistics_;
  statistics.session = session_.statistics();
  return statistics;
}

void BebopLinkServer::serve_discovery() {
  // Each connection is served on its own while the next is accepted: a connection that
  // sends nothing holds up no controller (a Bebop's discovery serves several at once).
  std::vector<std::future<void>> pending;
  while (running_) {
    std::erase_if(pending, [](const std::future<void>& f) {
      return f.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
    });
    std::optional<net::TcpStream> stream = listener_.accept(kPollWait);
    if (!stream) continue;
    if (pending.size() >= kMaxPendingHandshakes) {
      std::lock_guard lock(mutex_);
      ++statistics_.rejected_handshakes;  // closed at once
      continue;
    }
    pending.push_back(std::async(std::launch::async, [this, accepted = std::move(*stream)] { handshake(accepted); }));
  }
  for (std::future<void>& f : pending) f.wait();  // each within its read timeout
}

void BebopLinkServer::handshake(const net::TcpStream& stream) {
  try {
    const std::string request = stream.read_message(std::chrono::milliseconds(2000));
    const nlohmann::json json = nlohmann::json::parse(request, nullptr, /*allow_exceptions=*/false);
    const bool valid = json.is_object() && json.contains("d2c_port") && json["d2c_port"].is_number_integer() &&
                       json["d2c_port"].get<int>() >= 1 && json["d2c_port"].get<int>() <= 65535;
    if (!valid) {
      // A real Bebop answers a bad request with a non-zero status.
      stream.write_all(nlohmann::json{{"status", -1}}.dump());
      stream.write_all(std::string_view("\0", 1));
      std::lock_guard lock(mutex_);
      ++statistics_.rejected_handshakes;
      return;
    }
    nlohmann::json answer = {{"status", 0}, {"c2d_port", c2d_port_}};
    if (config_.video_server_stream_port != 0) {
      // A Bebop 2 names the ports its stream comes from.
      answer["arstream2_server_stream_port"] = config_.video_server_stream_port;
      answer["arstream2_server_control_port"] = config_.video_server_control_port;
    }
    // The controller's video ports: the stream goes nowhere without them.
    const auto port_of = [&json](const char* key) -> std::uint16_t {
      if (!json.contains(key) || !json[key].is_number_integer()) return 0;
      const int port = json[key].get<int>();
      return port >= 1 && port <= 65535 ? static_cast<std::uint16_t>(port) : 0;
    };
    {
      // A new controller (or the same one restarted) starts a fresh session: its sequences restart.
      std::lock_guard lock(mutex_);
      const std::string address = stream.peer_endpoint().address;
      controller_ = net::Endpoint{address, static_cast<std::uint16_t>(json["d2c_port"].get<int>())};
      video_client_.reset();
      if (const std::uint16_t stream_port = port_of("arstream2_client_stream_port"); stream_port != 0) {
        video_client_ = VideoClient{net::Endpoint{address, stream_port}, std::nullopt};
        if (const std::uint16_t control_port = port_of("arstream2_client_control_port"); control_port != 0) {
          video_client_->control = net::Endpoint{address, control_port};
        }
      }
      session_ = arsdk::Session(config_.session);
      ++statistics_.handshakes;
    }
    stream.write_all(answer.dump());
    stream.write_all(std::string_view("\0", 1));
  } catch (const net::NetError&) {
    std::lock_guard lock(mutex_);
    ++statistics_.rejected_handshakes;  // the controller hung up or never finished its request
  }
}

void BebopLinkServer::serve_link() {
  while (running_) {
    if (socket_.wait_readable(kPollWait)) {
      std::lock_guard receiving(receive_mutex_);
      process_queued();
    }
    std::lock_guard lock(mutex_);
    flush(Clock::now(), !config_.paced);  // resends of unacknowledged events (paced: replies only)
  }
}

void BebopLinkServer::drain() {
  std::lock_guard receiving(receive_mutex_);
  process_queued();
}

void BebopLinkServer::process_queued() {
  while (std::optional<net::Datagram> datagram = socket_.try_receive()) {
    std::vector<arsdk::Frame> commands;
    const Clock::time_point now = Clock::now();
    {
      std::lock_guard lock(mutex_);
      if (controller_ && datagram->sender.address == controller_->address) {
        ++statistics_.controller_datagrams;
        commands = session_.receive(datagram->bytes, now);
      } else {
        ++statistics_.foreign_datagrams;
      }
      flush(now, !config_.paced);
    }
    // Outside the lock: the handler answers with send_event().
    for (const arsdk::Frame& frame : commands) on_command_(frame, now);
  }
}

void BebopLinkServer::flush(Clock::time_point now, bool everything) {
  std::vector<std::vector<std::uint8_t>> outgoing = everything ? session_.take_outgoing(now) : session_.take_queued();
  session_.take_completions();  // events nobody waits on; failures are in the statistics
  if (!controller_) return;
  for (const std::vector<std::uint8_t>& bytes : outgoing) {
    if (arsdk::from_drone_stream(bytes)) ++statistics_.drone_datagrams_sent;
    if (filter_ && !filter_(bytes)) {
      ++statistics_.dropped_outgoing;
      continue;
    }
    try {
      socket_.send_to(bytes, *controller_);
    } catch (const net::NetError&) {
      ++statistics_.dropped_outgoing;  // the controller's host went away; the link's resends cover it
    }
  }
}

}  // namespace cinemesh::hil
