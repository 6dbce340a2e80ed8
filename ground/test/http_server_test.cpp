// The console's HTTP server: the head parser on plain bytes, then the server on
// loopback with raw sockets, as slow, idle and greedy clients would use it.

#include "raw_client.hpp"

#include "cinemesh/ground/http_server.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace cinemesh::ground {
namespace {

using namespace std::chrono_literals;
using cinemesh::testing::RawClient;

HttpError error_of(std::string_view bytes, const HttpLimits& limits = {}) {
  const HeadParse parsed = parse_request_head(bytes, limits);
  EXPECT_TRUE(std::holds_alternative<HttpError>(parsed)) << bytes;
  return std::holds_alternative<HttpError>(parsed) ? std::get<HttpError>(parsed) : HttpError{0, ""};
}

TEST(RequestHead, ParsesTheRequestLineAndTheHeaders) {
  const std::string bytes = "POST /api/pin?x=1 HTTP/1.1\r\nHost: 127.0.0.1:8080\r\nContent-Length:  12 \r\nX-Empty:\r\n\r\n{\"camera\":1}";
  const HeadParse parsed = parse_request_head(bytes, {});
  ASSERT_TRUE(std::holds_alternative<RequestHead>(parsed));
  const RequestHead& head = std::get<RequestHead>(parsed);
  EXPECT_EQ(head.request.method, "POST");
  EXPECT_EQ(head.request.target, "/api/pin?x=1");
  EXPECT_EQ(head.request.path, "/api/pin");
  ASSERT_NE(head.request.header("host"), nullptr);
  EXPECT_EQ(*head.request.header("host"), "127.0.0.1:8080");
  EXPECT_EQ(*head.request.header("x-empty"), "");
  EXPECT_EQ(head.request.header("origin"), nullptr);
  EXPECT_EQ(head.content_length, 12U);
  EXPECT_EQ(bytes.substr(head.head_bytes), "{\"camera\":1}");
  EXPECT_TRUE(head.keep_alive);
}

TEST(RequestHead, TakesBareLineFeedsAndTellsKeepAliveByVersion) {
  const HeadParse parsed = parse_request_head("GET / HTTP/1.0\nConnection: keep-alive\n\n", {});
  ASSERT_TRUE(std::holds_alternative<RequestHead>(parsed));
  EXPECT_TRUE(std::get<RequestHead>(parsed).keep_alive);
  const HeadParse closing = parse_request_head("GET / HTTP/1.1\r\nConnection: Close\r\n\r\n", {});
  EXPECT_FALSE(std::get<RequestHead>(closing).keep_alive);
  const HeadParse old = parse_request_head("GET / HTTP/1.0\r\n\r\n", {});
  EXPECT_FALSE(std::get<RequestHead>(old).keep_alive);
}

TEST(RequestHead, WaitsForTheWholeHead) {
  EXPECT_TRUE(std::holds_alternative<HeadIncomplete>(parse_request_head("GET / HTTP/1.1\r\nHost: a\r\n", {})));
  EXPECT_TRUE(std::holds_alternative<HeadIncomplete>(parse_request_head("", {})));
}

TEST(RequestHead, RefusesWhatIsNotAWellFormedRequestAndSaysWhy) {
  EXPECT_EQ(error_of("HELLO\r\n\r\n").status, 400);
  // Found by requests_fuzz: a head of empty lines only.
  EXPECT_NE(error_of("\n\n").message.find("empty line"), std::string::npos);
  EXPECT_EQ(error_of("\r\n\r\n").status, 400);
  EXPECT_NE(error_of("GET  / HTTP/1.1\r\n\r\n").message.find("request line"), std::string::npos);
  EXPECT_NE(error_of("GET http://evil/ HTTP/1.1\r\n\r\n").message.find("starting with '/'"), std::string::npos);
  EXPECT_EQ(error_of("GET / HTTP/2.0\r\n\r\n").status, 505);
  EXPECT_EQ(error_of("GET / FTP/1.0\r\n\r\n").status, 400);
  EXPECT_NE(error_of("GET / HTTP/1.1\r\nHost: a\r\n folded\r\n\r\n").message.find("folded"), std::string::npos);
  EXPECT_NE(error_of("GET / HTTP/1.1\r\nno colon here\r\n\r\n").message.find("not a header line"), std::string::npos);
  EXPECT_NE(error_of("GET / HTTP/1.1\r\nBad Name: x\r\n\r\n").message.find("not a header line"), std::string::npos);
  EXPECT_NE(error_of("POST / HTTP/1.1\r\nContent-Length: -1\r\n\r\n").message.find("Content-Length"), std::string::npos);
  EXPECT_NE(error_of("POST / HTTP/1.1\r\nContent-Length: 2\r\nContent-Length: 3\r\n\r\n").message.find("two different"),
            std::string::npos);
  // A message shows at most 40 characters of the client's text, control characters as '?'.
  const HttpError long_line = error_of("GET / HTTP/1.1\r\n" + std::string(500, '\x01') + "\r\n\r\n");
  EXPECT_LT(long_line.message.size(), 100U) << long_line.message;
  EXPECT_NE(long_line.message.find("????"), std::string::npos) << long_line.message;
}

TEST(RequestHead, RefusesBodiesWithoutALengthOrOverTheLimit) {
  const HttpError no_length = error_of("POST /api/land-all HTTP/1.1\r\nHost: a\r\n\r\n{}");
  EXPECT_EQ(no_length.status, 411);
  EXPECT_NE(no_length.message.find("Content-Length"), std::string::npos);
  EXPECT_EQ(error_of("POST / HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n").status, 411);
  HttpLimits limits;
  limits.max_body_bytes = 10;
  const HttpError large = error_of("POST / HTTP/1.1\r\nContent-Length: 11\r\n\r\n", limits);
  EXPECT_EQ(large.status, 413);
  EXPECT_NE(large.message.find("larger than 10 bytes"), std::string::npos);
}

TEST(RequestHead, RefusesHeadsOverTheLimit) {
  HttpLimits limits;
  limits.max_head_bytes = 100;
  EXPECT_EQ(error_of("GET / HTTP/1.1\r\nX: " + std::string(200, 'a'), limits).status, 431) << "before the head ends";
  EXPECT_EQ(error_of("GET / HTTP/1.1\r\nX: " + std::string(200, 'a') + "\r\n\r\n", limits).status, 431);
  limits.max_head_bytes = 8192;
  limits.max_headers = 3;
  EXPECT_EQ(error_of("GET / HTTP/1.1\r\nA: 1\r\nB: 2\r\nC: 3\r\nD: 4\r\n\r\n", limits).status, 431);
}

const char* kGet = "GET /state HTTP/1.1\r\nHost: console\r\n\r\n";

/// A server whose handler echoes the method, path, body and client.
class HttpServerTest : public ::testing::Test {
 protected:
  void start(HttpLimits limits = {}) {
    server_ = std::make_unique<HttpServer>("127.0.0.1", 0, limits);
    server_->start([](const HttpRequest& r) {
      if (r.path == "/throw") throw std::runtime_error("broken handler");
      return HttpResponse{200, "text/plain", r.method + " " + r.path + " [" + r.body + "] from " + r.client, {}};
    });
  }
  std::unique_ptr<HttpServer> server_;
};

TEST_F(HttpServerTest, AnswersRequestsOneAfterAnotherOnOneConnection) {
  start();
  RawClient client(server_->port());
  ASSERT_TRUE(client.connected());
  ASSERT_TRUE(client.send(kGet));
  const std::string first = client.answer();
  EXPECT_EQ(first.rfind("HTTP/1.1 200 OK\r\n", 0), 0U) << first;
  EXPECT_NE(first.find("Connection: keep-alive"), std::string::npos) << first;
  EXPECT_NE(first.find("GET /state [] from 127.0.0.1"), std::string::npos) << first;
  // Two pipelined requests in one write, the second with a body, both answered in order.
  ASSERT_TRUE(client.send(std::string(kGet) + "POST /x HTTP/1.1\r\nContent-Length: 5\r\n\r\nhello"));
  std::string both = client.answer();
  both += client.answer();
  const auto get_at = both.find("GET /state");
  const auto post_at = both.find("POST /x [hello]");
  ASSERT_NE(get_at, std::string::npos) << both;
  ASSERT_NE(post_at, std::string::npos) << both;
  EXPECT_LT(get_at, post_at);
  EXPECT_EQ(server_->counts().answered, 3U);
}

TEST_F(HttpServerTest, ClosesAfterAnAnswerWhenAskedAndAfterAnError) {
  start();
  RawClient closing(server_->port());
  ASSERT_TRUE(closing.send("GET / HTTP/1.1\r\nConnection: close\r\n\r\n"));
  const std::string answer = closing.answer();
  EXPECT_NE(answer.find("Connection: close"), std::string::npos) << answer;
  EXPECT_TRUE(closing.closed_by_server());

  RawClient bad(server_->port());
  ASSERT_TRUE(bad.send("NOT HTTP AT ALL\r\n\r\n"));
  const std::string refused = bad.answer();
  EXPECT_EQ(refused.rfind("HTTP/1.1 400 Bad Request", 0), 0U) << refused;
  EXPECT_NE(refused.find("{\"error\":"), std::string::npos) << refused;
  EXPECT_TRUE(bad.closed_by_server());
  EXPECT_EQ(server_->counts().bad_requests, 1U);

  // A body over the limit is answered 413 although its bytes keep coming after it.
  HttpLimits limits;
  limits.max_body_bytes = 16;
  start(limits);
  RawClient large(server_->port());
  ASSERT_TRUE(large.send("POST /x HTTP/1.1\r\nContent-Length: 100000\r\n\r\n" + std::string(100000, 'x')));
  const std::string too_large = large.answer();
  EXPECT_EQ(too_large.rfind("HTTP/1.1 413 Content Too Large", 0), 0U) << too_large.substr(0, 200);
}

TEST_F(HttpServerTest, AHandlersExceptionIsAnswered500AndTheServerGoesOn) {
  start();
  RawClient client(server_->port());
  ASSERT_TRUE(client.send("GET /throw HTTP/1.1\r\n\r\n"));
  const std::string failed = client.answer();
  EXPECT_EQ(failed.rfind("HTTP/1.1 500", 0), 0U) << failed;
  EXPECT_NE(failed.find("broken handler"), std::string::npos) << failed;
  ASSERT_TRUE(client.send(kGet));
  EXPECT_NE(client.answer().find("200 OK"), std::string::npos);
}

TEST_F(HttpServerTest, SendsContinueBeforeTheBodyWhenAskedTo) {
  start();
  RawClient client(server_->port());
  ASSERT_TRUE(client.send("POST /x HTTP/1.1\r\nContent-Length: 2\r\nExpect: 100-continue\r\n\r\n"));
  EXPECT_EQ(client.receive(2000ms, 25), "HTTP/1.1 100 Continue\r\n\r\n");
  ASSERT_TRUE(client.send("{}"));
  EXPECT_NE(client.answer().find("POST /x [{}]"), std::string::npos);
}

TEST_F(HttpServerTest, ASlowRequestIsCutAtItsDeadline) {
  HttpLimits limits;
  limits.request_deadline = 400ms;
  start(limits);
  RawClient slow(server_->port());
  RawClient idle(server_->port());
  ASSERT_TRUE(slow.send("GET / HTTP/1.1\r\n"));
  std::string answer;
  for (int k = 0; k < 10 && answer.empty(); ++k) {  // one header line every 100 ms, never the end
    ASSERT_TRUE(slow.send("X-Slow: " + std::to_string(k) + "\r\n") || k > 3);
    answer = slow.receive(100ms);
  }
  EXPECT_EQ(answer.rfind("HTTP/1.1 408 Request Timeout", 0), 0U) << answer;
  EXPECT_NE(answer.find("within 400 ms"), std::string::npos) << answer;
  EXPECT_TRUE(slow.closed_by_server());
  EXPECT_TRUE(idle.closed_by_server(1000ms)) << "a connection that never sends is closed too";
  EXPECT_EQ(server_->counts().timed_out, 1U) << "an idle connection closing is not news";
}

TEST_F(HttpServerTest, OneAddressHoldsAtMostItsShareAndItsNewestIsHeard) {
  HttpLimits limits;
  limits.max_per_client = 4;
  start(limits);
  std::vector<std::unique_ptr<RawClient>> greedy;
  for (int k = 0; k < 20; ++k) {
    greedy.push_back(std::make_unique<RawClient>(server_->port(), "127.0.0.2"));
    ASSERT_TRUE(greedy.back()->connected());
  }
  RawClient newest(server_->port(), "127.0.0.2");
  ASSERT_TRUE(newest.send(kGet));
  const std::string answer = newest.answer();
  EXPECT_NE(answer.find("from 127.0.0.2"), std::string::npos) << answer;
  int open = 0;
  for (const auto& client : greedy) open += client->closed_by_server(20ms) ? 0 : 1;
  EXPECT_LE(open, 3) << "with the newest, at most 4 from one address";
  EXPECT_GE(server_->counts().closed_for_room, 17U);
  // Another address is not touched by it.
  RawClient other(server_->port(), "127.0.0.3");
  ASSERT_TRUE(other.send(kGet));
  EXPECT_NE(other.answer().find("from 127.0.0.3"), std::string::npos);
}

TEST_F(HttpServerTest, AnswersWithinASecondUnderSlowLorisAndIdleFloods) {
  start();  // the console's limits
  const cinemesh::testing::Flood flood(server_->port(), "/");
  for (int k = 0; k < 5; ++k) {
    RawClient operator_client(server_->port());
    const auto asked = std::chrono::steady_clock::now();
    ASSERT_TRUE(operator_client.send("POST /land-all HTTP/1.1\r\nContent-Length: 2\r\n\r\n{}"));
    const std::string answer = operator_client.answer(1000ms);
    const auto took = std::chrono::steady_clock::now() - asked;
    EXPECT_NE(answer.find("POST /land-all [{}]"), std::string::npos) << "request " << k << ": " << answer;
    EXPECT_LT(took, 1s);
    std::this_thread::sleep_for(300ms);
  }
  EXPECT_GT(server_->counts().closed_for_room, 100U);
}

TEST_F(HttpServerTest, StopsWithConnectionsOpen) {
  start();
  RawClient half(server_->port());
  ASSERT_TRUE(half.send("GET / HTTP/1.1\r\n"));
  RawClient idle(server_->port());
  std::this_thread::sleep_for(50ms);
  server_.reset();
  EXPECT_TRUE(half.closed_by_server(1000ms));
}

TEST(HttpServer, SaysWhichAddressItCannotListenOn) {
  const HttpServer taken("127.0.0.1", 0, {});
  try {
    const HttpServer again("127.0.0.1", taken.port(), {});
    FAIL() << "a second server listened on a taken port";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot listen on 127.0.0.1:" + std::to_string(taken.port())), std::string::npos) << e.what();
  }
  EXPECT_THROW(HttpServer("192.0.2.1", 0, {}), std::runtime_error) << "an address of no interface here";
}

}  // namespace
}  // namespace cinemesh::ground
