#include "cinemesh/hil/bebop_link_server.hpp"

#include "cinemesh/common/seeded_random.hpp"

#include <nlohmann/json.hpp>

namespace cinemesh::hil {
namespace {

constexpr std::chrono::milliseconds kPollWait{10};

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

void BebopLinkServer::send_low_latency(std::uint8_t buffer, std::vector<std::uint8_t> payload) {
  std::lock_guard lock(mutex_);
  if (!controller_) return;
  session_.send(buffer, std::move(payload), arsdk::FrameType::LowLatency);
  flush(Clock::now(), false);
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
  while (running_) {
    std::optional<net::TcpStream> stream = listener_.accept(kPollWait);
    if (!stream) continue;
    try {
      const std::string request = stream->read_message(std::chrono::milliseconds(2000));
      const nlohmann::json json = nlohmann::json::parse(request, nullptr, /*allow_exceptions=*/false);
      const bool valid = json.is_object() && json.contains("d2c_port") && json["d2c_port"].is_number_integer() &&
                         json["d2c_port"].get<int>() >= 1 && json["d2c_port"].get<int>() <= 65535;
      if (!valid) {
        // A real Bebop answers a bad request with a non-zero status.
        stream->write_all(nlohmann::json{{"status", -1}}.dump());
        stream->write_all(std::string_view("\0", 1));
        std::lock_guard lock(mutex_);
        ++statistics_.rejected_handshakes;
        continue;
      }
      const nlohmann::json answer = {{"status", 0},
                                     {"c2d_port", c2d_port_},
                                     {"arstream_fragment_size", 65000},
                                     {"arstream_fragment_maximum_number", 4}};
      {
        // A new controller (or the same one restarted) starts a fresh session: its sequences restart.
        std::lock_guard lock(mutex_);
        controller_ = net::Endpoint{stream->peer_endpoint().address, static_cast<std::uint16_t>(json["d2c_port"].get<int>())};
        session_ = arsdk::Session(config_.session);
        ++statistics_.handshakes;
      }
      stream->write_all(answer.dump());
      stream->write_all(std::string_view("\0", 1));
    } catch (const net::NetError&) {
      std::lock_guard lock(mutex_);
      ++statistics_.rejected_handshakes;  // the controller hung up or never finished its request
    }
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
