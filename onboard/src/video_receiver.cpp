#include "cinemesh/onboard/video_receiver.hpp"

namespace cinemesh {
namespace {

// Room for a burst of a few intra pictures between two reads (a tick of 20 ms at 30 fps
// holds about one; a stalled reader many more).
constexpr int kReceiveBufferBytes = 4 << 20;

}  // namespace

VideoReceiver::VideoReceiver(const std::string& address, std::uint16_t stream_port, std::uint16_t control_port,
                             std::string sender)
    : stream_(net::UdpSocket::bind(address, stream_port)),
      control_(net::UdpSocket::bind(address, control_port)),
      stream_port_(stream_.local_port()),
      control_port_(control_.local_port()),
      sender_(std::move(sender)) {
  stream_.set_receive_buffer(kReceiveBufferBytes);
}

void VideoReceiver::expect_sender_ports(std::uint16_t stream, std::uint16_t control) {
  std::lock_guard lock(mutex_);
  sender_stream_port_ = stream;
  sender_control_port_ = control;
}

void VideoReceiver::drain() {
  std::lock_guard lock(mutex_);
  while (std::optional<net::Datagram> datagram = stream_.try_receive()) {
    if ((!sender_.empty() && datagram->sender.address != sender_) ||
        (sender_stream_port_ != 0 && datagram->sender.port != sender_stream_port_)) {
      ++statistics_.foreign_datagrams;
      continue;
    }
    ++datagrams_;
    depacketizer_.add(datagram->bytes);
  }
  while (std::optional<net::Datagram> datagram = control_.try_receive()) {
    if ((!sender_.empty() && datagram->sender.address != sender_) ||
        (sender_control_port_ != 0 && datagram->sender.port != sender_control_port_)) {
      ++statistics_.foreign_datagrams;
      continue;
    }
    ++datagrams_;
    std::string why;
    if (const std::optional<rtp::SenderReport> report = rtp::parse_sender_report(datagram->bytes, why)) {
      sender_clock_.add(*report);
      ++statistics_.sender_reports;
    } else {
      ++statistics_.malformed_reports;
      last_error_ = why;
    }
  }
}

std::vector<rtp::AccessUnit> VideoReceiver::take_access_units() {
  drain();
  std::lock_guard lock(mutex_);
  return depacketizer_.take_access_units();
}

std::optional<double> VideoReceiver::sender_wall_seconds(std::uint32_t rtp_timestamp) const {
  std::lock_guard lock(mutex_);
  return sender_clock_.wall_seconds(rtp_timestamp);
}

std::uint64_t VideoReceiver::datagrams() const {
  std::lock_guard lock(mutex_);
  return datagrams_;
}

VideoStatistics VideoReceiver::statistics() const {
  std::lock_guard lock(mutex_);
  VideoStatistics s = statistics_;
  s.stream = depacketizer_.statistics();
  return s;
}

std::string VideoReceiver::last_error() const {
  std::lock_guard lock(mutex_);
  return !depacketizer_.last_error().empty() ? depacketizer_.last_error() : last_error_;
}

}  // namespace cinemesh
