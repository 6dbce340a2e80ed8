#include "cinemesh/ground/http_server.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <map>
#include <optional>
#include <stdexcept>
#include <thread>

namespace cinemesh::ground {
namespace {

using Clock = std::chrono::steady_clock;

/// At most this much of a client's text goes into an error message.
constexpr std::size_t kShownBytes = 40;

/// @p text cut to kShownBytes, control characters and non-ASCII as '?'.
std::string shown(std::string_view text) {
  std::string out(text.substr(0, kShownBytes));
  for (char& c : out) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  }
  return text.size() > kShownBytes ? out + "..." : out;
}

std::string lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::string_view trimmed(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

/// RFC 9110 token characters (method and header names).
bool is_token(std::string_view text) {
  static constexpr std::string_view kSpecials = "!#$%&'*+-.^_`|~";
  return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || kSpecials.find(c) != std::string_view::npos;
  });
}

/// Whether the comma-separated header value @p value lists @p token (case-insensitive).
bool lists(std::string_view value, std::string_view token) {
  std::size_t start = 0;
  while (start <= value.size()) {
    const std::size_t comma = std::min(value.find(',', start), value.size());
    if (lower(trimmed(value.substr(start, comma - start))) == token) return true;
    start = comma + 1;
  }
  return false;
}

std::string error_body(const std::string& message) {
  return nlohmann::json{{"error", message}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string serialized(const HttpResponse& response, bool keep_alive) {
  std::string out = fmt::format("HTTP/1.1 {} {}\r\nContent-Type: {}\r\nContent-Length: {}\r\nConnection: {}\r\n", response.status,
                                reason_phrase(response.status), response.content_type, response.body.size(),
                                keep_alive ? "keep-alive" : "close");
  for (const auto& [name, value] : response.headers) out += name + ": " + value + "\r\n";
  out += "\r\n";
  out += response.body;
  return out;
}

void close_quietly(int fd) {
  if (fd >= 0) ::close(fd);
}

}  // namespace

const std::string* HttpRequest::header(std::string_view lower_case_name) const {
  for (const auto& [name, value] : headers) {
    if (name == lower_case_name) return &value;
  }
  return nullptr;
}

std::string_view reason_phrase(int status) {
  static const std::map<int, std::string_view> kPhrases{
      {100, "Continue"}, {200, "OK"}, {400, "Bad Request"}, {403, "Forbidden"}, {404, "Not Found"},
      {405, "Method Not Allowed"}, {408, "Request Timeout"}, {411, "Length Required"}, {413, "Content Too Large"},
      {415, "Unsupported Media Type"}, {421, "Misdirected Request"}, {422, "Unprocessable Content"},
      {431, "Request Header Fields Too Large"}, {500, "Internal Server Error"}, {503, "Service Unavailable"},
      {505, "HTTP Version Not Supported"}};
  const auto found = kPhrases.find(status);
  return found == kPhrases.end() ? "Unknown" : found->second;
}

HeadParse parse_request_head(std::string_view bytes, const HttpLimits& limits) {
  // The head ends at the first empty line (CRLF CRLF, or LF LF from a hand-typed request).
  std::size_t end = bytes.find("\r\n\r\n");
  std::size_t body_at = end == std::string_view::npos ? end : end + 4;
  if (const std::size_t bare = bytes.find("\n\n"); bare != std::string_view::npos && bare < end) {
    end = bare;
    body_at = bare + 2;
  }
  const std::string too_large = fmt::format("the request's head is larger than {} bytes", limits.max_head_bytes);
  if (end == std::string_view::npos) {
    if (bytes.size() > limits.max_head_bytes) return HttpError{431, too_large};
    return HeadIncomplete{};
  }
  if (body_at > limits.max_head_bytes) return HttpError{431, too_large};

  std::vector<std::string_view> lines;
  for (std::size_t start = 0; start < end;) {
    std::size_t stop = std::min(bytes.find('\n', start), end);
    std::string_view line = bytes.substr(start, stop - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    start = stop + 1;
  }
  if (lines.empty() || lines.front().empty()) return HttpError{400, "the request starts with an empty line, not METHOD /path HTTP/1.1"};
  RequestHead head;
  head.head_bytes = body_at;
  const std::string_view request_line = lines.front();
  const std::size_t space1 = request_line.find(' ');
  const std::size_t space2 = space1 == std::string_view::npos ? space1 : request_line.find(' ', space1 + 1);
  if (space2 == std::string_view::npos || request_line.find(' ', space2 + 1) != std::string_view::npos) {
    return HttpError{400, "not an HTTP request line (METHOD /path HTTP/1.1): " + shown(request_line)};
  }
  const std::string_view method = request_line.substr(0, space1);
  const std::string_view target = request_line.substr(space1 + 1, space2 - space1 - 1);
  const std::string_view version = request_line.substr(space2 + 1);
  if (!is_token(method)) return HttpError{400, "not a method: " + shown(method)};
  if (target.empty() || target.front() != '/') return HttpError{400, "the target must be a path starting with '/': " + shown(target)};
  if (version != "HTTP/1.1" && version != "HTTP/1.0") {
    if (version.rfind("HTTP/", 0) == 0) return HttpError{505, "only HTTP/1.0 and HTTP/1.1 are served, not " + shown(version)};
    return HttpError{400, "not an HTTP version: " + shown(version)};
  }
  head.request.method = std::string(method);
  head.request.target = std::string(target);
  head.request.path = std::string(target.substr(0, target.find('?')));
  if (lines.size() - 1 > limits.max_headers) {
    return HttpError{431, fmt::format("the request has {} header lines; at most {} are taken", lines.size() - 1, limits.max_headers)};
  }

  std::optional<std::size_t> content_length;
  bool keep_alive = version == "HTTP/1.1";
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const std::string_view line = lines[k];
    if (!line.empty() && (line.front() == ' ' || line.front() == '\t')) {
      return HttpError{400, "folded header lines are not taken: " + shown(line)};
    }
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos || !is_token(line.substr(0, colon))) {
      return HttpError{400, "not a header line (Name: value): " + shown(line)};
    }
    std::string name = lower(line.substr(0, colon));
    const std::string_view value = trimmed(line.substr(colon + 1));
    if (name == "content-length") {
      if (value.empty() || value.size() > 18 || value.find_first_not_of("0123456789") != std::string_view::npos) {
        return HttpError{400, "Content-Length is not a number of bytes: " + shown(value)};
      }
      const std::size_t length = std::stoull(std::string(value));
      if (content_length && *content_length != length) return HttpError{400, "two different Content-Length headers"};
      content_length = length;
    } else if (name == "transfer-encoding") {
      return HttpError{411, "a body must come with its Content-Length (a Transfer-Encoding is not taken)"};
    } else if (name == "connection") {
      if (lists(value, "close")) keep_alive = false;
      if (lists(value, "keep-alive")) keep_alive = true;
    } else if (name == "expect") {
      head.expects_continue = lower(value) == "100-continue";
    }
    head.request.headers.emplace_back(std::move(name), std::string(value));
  }
  if (!content_length && (method == "POST" || method == "PUT")) {
    return HttpError{411, fmt::format("a {} needs its Content-Length", method)};
  }
  head.content_length = content_length.value_or(0);
  if (head.content_length > limits.max_body_bytes) {
    return HttpError{413, fmt::format("the body is larger than {} bytes", limits.max_body_bytes)};
  }
  head.keep_alive = keep_alive;
  return head;
}

struct HttpServer::Impl {
  /// One client connection.
  struct Connection {
    int fd = -1;
    std::string client;
    std::string received;  ///< Bytes not yet answered (pipelined requests included).
    std::string answer;    ///< Bytes to send.
    std::size_t sent = 0;
    Clock::time_point waiting_since;  ///< Accept or the previous answer's last byte.
    Clock::time_point answer_started;
    bool close_after_answer = false;
    bool continue_sent = false;
    bool draining = false;  ///< Answered and half-closed: reads and drops until the peer closes.

    [[nodiscard]] bool answering() const { return sent < answer.size(); }
  };

  HttpLimits limits;
  Handler handler;
  int listen_fd = -1;
  int port = 0;
  std::array<int, 2> wake{-1, -1};  ///< A pipe: a byte on it stops the thread.
  std::map<int, Connection> connections;
  Clock::time_point accept_paused_until;
  std::atomic<std::uint64_t> accepted{0}, answered{0}, closed_for_room{0}, timed_out{0}, bad_requests{0};
  std::thread thread;

  ~Impl() {
    for (auto& [fd, connection] : connections) close_quietly(fd);
    close_quietly(listen_fd);
    close_quietly(wake[0]);
    close_quietly(wake[1]);
  }

  void run() {
    std::vector<pollfd> polled;
    for (;;) {
      polled.clear();
      polled.push_back({wake[0], POLLIN, 0});
      // Out of descriptors, accepting waits a moment (the backlog keeps the clients).
      polled.push_back({listen_fd, static_cast<short>(Clock::now() < accept_paused_until ? 0 : POLLIN), 0});
      for (const auto& [fd, connection] : connections) {
        polled.push_back({fd, static_cast<short>(connection.answering() ? POLLOUT : POLLIN), 0});
      }
      if (::poll(polled.data(), polled.size(), static_cast<int>(wait_ms())) < 0 && errno != EINTR) return;
      if (polled[0].revents != 0) return;
      for (std::size_t k = 2; k < polled.size(); ++k) {
        if (polled[k].revents == 0) continue;
        const auto found = connections.find(polled[k].fd);
        if (found == connections.end()) continue;
        if ((polled[k].revents & POLLOUT) != 0) {
          if (send_answer(found->second)) serve(found->second);
        } else {
          receive(found->second);
        }
      }
      if (polled[1].revents != 0) accept_new();
      enforce_deadlines();
    }
  }

  /// Until the nearest deadline (or accepting again), at most 1 s.
  [[nodiscard]] long wait_ms() const {
    const Clock::time_point now = Clock::now();
    Clock::time_point nearest = now + std::chrono::seconds(1);
    for (const auto& [fd, connection] : connections) nearest = std::min(nearest, deadline_of(connection));
    if (accept_paused_until > now) nearest = std::min(nearest, accept_paused_until);
    return std::max<long>(0, std::chrono::duration_cast<std::chrono::milliseconds>(nearest - now).count() + 1);
  }

  [[nodiscard]] Clock::time_point deadline_of(const Connection& connection) const {
    return connection.answering() ? connection.answer_started + limits.answer_deadline
                                  : connection.waiting_since + limits.request_deadline;
  }

  void close_connection(int fd) {
    close_quietly(fd);
    connections.erase(fd);
  }

  void accept_new() {
    for (int k = 0; k < 64; ++k) {  // a burst at a time, then back to the open connections
      sockaddr_storage peer{};
      socklen_t size = sizeof peer;
      const int fd = ::accept4(listen_fd, reinterpret_cast<sockaddr*>(&peer), &size, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd < 0) {
        if (errno == EMFILE || errno == ENFILE) accept_paused_until = Clock::now() + std::chrono::milliseconds(100);
        return;  // EAGAIN: no more for now
      }
      ++accepted;
      std::array<char, INET6_ADDRSTRLEN> text{};
      const void* address = peer.ss_family == AF_INET6 ? static_cast<const void*>(&reinterpret_cast<sockaddr_in6*>(&peer)->sin6_addr)
                                                       : static_cast<const void*>(&reinterpret_cast<sockaddr_in*>(&peer)->sin_addr);
      const std::string client = ::inet_ntop(peer.ss_family, address, text.data(), text.size()) != nullptr ? text.data() : "?";
      if (!make_room_for(client)) {
        ++closed_for_room;
        close_quietly(fd);
        continue;
      }
      Connection& connection = connections[fd];
      connection.fd = fd;
      connection.client = client;
      connection.waiting_since = Clock::now();
    }
  }

  /// Closes, if needed, the connection that has waited longest for its request: among
  /// @p client's when it is at max_per_client, else among all at max_connections.
  /// False when every candidate is being answered (the new one is refused).
  bool make_room_for(const std::string& client) {
    const auto from_client = [&](const Connection& c) { return c.client == client; };
    const std::size_t mine = static_cast<std::size_t>(
        std::count_if(connections.begin(), connections.end(), [&](const auto& entry) { return from_client(entry.second); }));
    const bool client_full = mine >= limits.max_per_client;
    if (!client_full && connections.size() < limits.max_connections) return true;
    const Connection* oldest = nullptr;
    for (const auto& [fd, connection] : connections) {
      if (connection.answering() || (client_full && !from_client(connection))) continue;
      if (oldest == nullptr || connection.waiting_since < oldest->waiting_since) oldest = &connection;
    }
    if (oldest == nullptr) return false;
    ++closed_for_room;
    close_connection(oldest->fd);
    return true;
  }

  void receive(Connection& connection) {
    std::array<char, 16384> buffer{};
    const std::size_t room = limits.max_head_bytes + limits.max_body_bytes + buffer.size();
    for (;;) {
      const ssize_t got = ::recv(connection.fd, buffer.data(), buffer.size(), 0);
      if (got == 0 || (got < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
        return close_connection(connection.fd);  // the peer closed, or reset
      }
      if (got < 0) break;
      if (!connection.draining) connection.received.append(buffer.data(), static_cast<std::size_t>(got));
      if (connection.received.size() >= room) break;  // a head or body over its bound: answered below
    }
    if (!connection.draining) serve(connection);
  }

  /// Answers every whole request received, in order, until one is being sent (or the
  /// connection closed).
  void serve(Connection& connection) {
    while (!connection.answering() && !connection.close_after_answer && !connection.received.empty()) {
      const HeadParse parsed = parse_request_head(connection.received, limits);
      if (std::holds_alternative<HeadIncomplete>(parsed)) return;
      if (const auto* error = std::get_if<HttpError>(&parsed)) {
        ++bad_requests;
        start_answer(connection, {error->status, "application/json", error_body(error->message), {}}, false);
        send_answer(connection);
        return;
      }
      const auto& head = std::get<RequestHead>(parsed);
      if (connection.received.size() < head.head_bytes + head.content_length) {
        if (head.expects_continue && !connection.continue_sent) {
          connection.continue_sent = true;
          connection.answer = "HTTP/1.1 100 Continue\r\n\r\n";
          connection.sent = 0;
          connection.answer_started = Clock::now();
          send_answer(connection);
        }
        return;
      }
      HttpRequest request = head.request;
      request.body = connection.received.substr(head.head_bytes, head.content_length);
      request.client = connection.client;
      connection.received.erase(0, head.head_bytes + head.content_length);
      connection.continue_sent = false;
      HttpResponse response;
      try {
        response = handler(request);
      } catch (const std::exception& e) {
        response = {500, "application/json", error_body(std::string("the console failed on this request: ") + e.what()), {}};
      }
      start_answer(connection, response, head.keep_alive);
      if (!send_answer(connection)) return;
    }
  }

  void start_answer(Connection& connection, const HttpResponse& response, bool keep_alive) {
    ++answered;
    connection.answer = serialized(response, keep_alive);
    connection.sent = 0;
    connection.answer_started = Clock::now();
    connection.close_after_answer = !keep_alive;
  }

  /// Sends what it can of the answer; false when the connection is closed (and gone).
  bool send_answer(Connection& connection) {
    while (connection.answering()) {
      const ssize_t sent = ::send(connection.fd, connection.answer.data() + connection.sent, connection.answer.size() - connection.sent,
                                  MSG_NOSIGNAL);
      if (sent < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return true;  // POLLOUT brings us back
      if (sent <= 0) {
        close_connection(connection.fd);
        return false;
      }
      connection.sent += static_cast<std::size_t>(sent);
    }
    connection.answer.clear();
    connection.sent = 0;
    connection.waiting_since = Clock::now();
    if (connection.close_after_answer) {
      // Half-close and read what is still coming, so that the peer sees the answer
      // rather than a reset for the bytes it sent after it.
      if (!connection.draining) ::shutdown(connection.fd, SHUT_WR);
      connection.draining = true;
      connection.received.clear();
    }
    return true;
  }

  void enforce_deadlines() {
    const Clock::time_point now = Clock::now();
    std::vector<int> late;
    for (const auto& [fd, connection] : connections) {
      if (now >= deadline_of(connection)) late.push_back(fd);
    }
    for (const int fd : late) {
      Connection& connection = connections.at(fd);
      // A connection between requests (a browser's idle keep-alive) or half-closed just
      // goes; one whose answer is not read, or that started a request, counts as timed
      // out, and the latter is told why before it goes.
      if (connection.answering() || connection.draining || connection.received.empty()) {
        if (connection.answering()) ++timed_out;
        close_connection(fd);
        continue;
      }
      ++timed_out;
      const auto ms = limits.request_deadline.count();
      start_answer(connection, {408, "application/json", error_body(fmt::format("the request did not arrive within {} ms", ms)), {}},
                   false);
      send_answer(connection);
    }
  }
};

HttpServer::HttpServer(const std::string& host, int port, HttpLimits limits) : impl_(std::make_unique<Impl>()) {
  impl_->limits = limits;
  const std::string address = fmt::format("{}:{}", host, port);
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  if (const int rc = ::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found); rc != 0) {
    throw std::runtime_error(fmt::format("cannot listen on {}: {}", address, ::gai_strerror(rc)));
  }
  std::string why = "no address";
  for (const addrinfo* a = found; a != nullptr && impl_->listen_fd < 0; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    const int on = 1;
    if (fd >= 0 && ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on) == 0 && ::bind(fd, a->ai_addr, a->ai_addrlen) == 0 &&
        ::listen(fd, 128) == 0) {
      impl_->listen_fd = fd;
    } else {
      why = std::strerror(errno);
      close_quietly(fd);
    }
  }
  ::freeaddrinfo(found);
  if (impl_->listen_fd < 0) throw std::runtime_error(fmt::format("cannot listen on {}: {}", address, why));
  sockaddr_storage bound{};
  socklen_t size = sizeof bound;
  ::getsockname(impl_->listen_fd, reinterpret_cast<sockaddr*>(&bound), &size);
  impl_->port = ntohs(bound.ss_family == AF_INET6 ? reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port
                                                  : reinterpret_cast<sockaddr_in*>(&bound)->sin_port);
  if (::pipe2(impl_->wake.data(), O_CLOEXEC) != 0) throw std::runtime_error(fmt::format("cannot make a pipe: {}", std::strerror(errno)));
}

void HttpServer::start(Handler handler) {
  if (impl_->thread.joinable()) throw std::logic_error("HttpServer::start called twice");
  impl_->handler = std::move(handler);
  impl_->thread = std::thread([impl = impl_.get()] { impl->run(); });
}

HttpServer::~HttpServer() { stop(); }

void HttpServer::stop() {
  if (!impl_->thread.joinable()) return;
  const char byte = 1;
  [[maybe_unused]] const ssize_t written = ::write(impl_->wake[1], &byte, 1);
  impl_->thread.join();
  for (auto& [fd, connection] : impl_->connections) close_quietly(fd);
  impl_->connections.clear();
}

int HttpServer::port() const { return impl_->port; }

HttpCounts HttpServer::counts() const {
  return {impl_->accepted.load(), impl_->answered.load(), impl_->closed_for_room.load(), impl_->timed_out.load(),
          impl_->bad_requests.load()};
}

}  // namespace cinemesh::ground
