#pragma once
/// @file
/// The console's HTTP/1.1 server. One thread serves every connection on non-blocking
/// sockets under poll(), so no client, however slow, holds up another's request (a
/// land-all among them). Every connection is bounded: its whole request must arrive
/// within HttpLimits::request_deadline of its accept or of its previous answer, one
/// address holds at most max_per_client connections and all together max_connections
/// (a new connection beyond either closes the one of them that has waited longest
/// for its request, so the newest client is always heard), heads are at most
/// max_head_bytes and bodies max_body_bytes (413 before the body is read).

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace cinemesh::ground {

/// One request, as the handler gets it.
struct HttpRequest {
  std::string method;  ///< "GET", "POST", ...
  std::string target;  ///< As sent: the path and any query.
  std::string path;    ///< The target up to its '?'.
  std::vector<std::pair<std::string, std::string>> headers;  ///< Names in lower case, values trimmed, in order.
  std::string body;
  std::string client;  ///< The peer's address ("127.0.0.1").

  /// The value of header @p lower_case_name, nullptr if the request has none.
  [[nodiscard]] const std::string* header(std::string_view lower_case_name) const;
};

/// What the handler answers.
struct HttpResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;  ///< Extra headers (Cache-Control, ...).
};

/// The server's bounds.
struct HttpLimits {
  std::size_t max_connections = 64;
  std::size_t max_per_client = 8;
  /// From a connection's accept, or its previous answer, to the last byte of its request.
  std::chrono::milliseconds request_deadline{3000};
  /// From the first byte of an answer to its last (a client that does not read is closed).
  std::chrono::milliseconds answer_deadline{5000};
  std::size_t max_head_bytes = 8192;
  std::size_t max_headers = 64;
  std::size_t max_body_bytes = 4096;
};

/// A request head that cannot be served: the status to answer (400, 411, 413, 431,
/// 505) and why.
struct HttpError {
  int status = 400;
  std::string message;
};

/// A whole request head: the request without its body and client, and what follows it.
struct RequestHead {
  HttpRequest request;
  std::size_t head_bytes = 0;      ///< Where the body starts.
  std::size_t content_length = 0;  ///< The body's length.
  bool keep_alive = true;          ///< HTTP/1.1 unless "Connection: close"; HTTP/1.0 only with "keep-alive".
  bool expects_continue = false;   ///< "Expect: 100-continue".
};

/// Not yet a whole head: more bytes are needed.
struct HeadIncomplete {};

using HeadParse = std::variant<HeadIncomplete, RequestHead, HttpError>;

/// Parses the request head at the start of @p bytes (lines end in CRLF or LF) against
/// @p limits: an origin-form target, HTTP/1.0 or 1.1, header lines with a token name,
/// no folding, a Content-Length (digits, repeated only with the same value) on every
/// POST and PUT, no Transfer-Encoding.
HeadParse parse_request_head(std::string_view bytes, const HttpLimits& limits);

/// The reason phrase of @p status ("Not Found"); "Unknown" for a status not used here.
std::string_view reason_phrase(int status);

/// What the server has done with connections since it started.
struct HttpCounts {
  std::uint64_t accepted = 0;
  std::uint64_t answered = 0;      ///< Requests answered (by the handler or with an error).
  std::uint64_t closed_for_room = 0;  ///< Closed to make room under max_per_client or max_connections.
  std::uint64_t timed_out = 0;     ///< Closed at request_deadline with a request begun, or at answer_deadline.
  std::uint64_t bad_requests = 0;  ///< Heads refused by parse_request_head().
};

/// Listens from construction, serves from start() to destruction, on its own thread.
class HttpServer {
 public:
  /// Runs on the server's thread for each whole request; an exception is answered 500.
  using Handler = std::function<HttpResponse(const HttpRequest&)>;

  /// Listens on @p host : @p port (0: any free port); connections wait in the backlog
  /// until start(). Throws std::runtime_error naming the address when it cannot.
  HttpServer(const std::string& host, int port, HttpLimits limits);
  /// stop().
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  /// Starts serving with @p handler; throws std::logic_error when called twice.
  void start(Handler handler);
  /// Stops the thread (the handler is not called after it returns) and closes every
  /// connection; nothing if not serving.
  void stop();
  /// The port it listens on.
  [[nodiscard]] int port() const;
  /// The counts so far (safe from any thread).
  [[nodiscard]] HttpCounts counts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cinemesh::ground
