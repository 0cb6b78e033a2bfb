// HTTPS against the real daemon (issue 11 item 7): the same header and request deadlines as
// plain HTTP. A self-signed certificate is made here with the openssl command; raw OpenSSL
// clients play the slow ones (a request sent one byte at a time after the handshake, and a
// handshake sent one byte at a time), cpp-httplib's SSLClient the normal one.
#include <gtest/gtest.h>
#include <openssl/err.h>
#include <openssl/ssl.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "daemon_fixture.h"
#include "raw_http_client.h"

namespace handeye::testing {
namespace {

// A TLS client on a RawClient's socket, blocking, without certificate checks (the test's own
// self-signed certificate).
class TlsClient {
 public:
  explicit TlsClient(int port) : tcp_(port), ctx_(SSL_CTX_new(TLS_client_method())) {
    ssl_ = SSL_new(ctx_);
    SSL_set_fd(ssl_, tcp_.fd());
    handshake_ok_ = tcp_.connected() && SSL_connect(ssl_) == 1;
  }
  ~TlsClient() {
    SSL_free(ssl_);
    SSL_CTX_free(ctx_);
  }
  TlsClient(const TlsClient&) = delete;
  TlsClient& operator=(const TlsClient&) = delete;

  bool handshake_ok() const { return handshake_ok_; }

  // Sends `bytes` one at a time, `gap` apart, until the daemon answers or closes; then reads
  // until it closes or `timeout` passes. What it received and when.
  Exchange Trickle(const std::string& bytes, std::chrono::milliseconds gap,
                   std::chrono::milliseconds timeout) {
    Exchange exchange;
    const auto start = Clock::now();
    for (char byte : bytes) {
      if (SSL_write(ssl_, &byte, 1) != 1) break;
      ++exchange.bytes_sent;
      if (tcp_.WaitReadable(gap)) break;  // an answer (or the close) arrived
    }
    while (SecondsSince(start) < std::chrono::duration<double>(timeout).count()) {
      if (!tcp_.WaitReadable(100ms) && SSL_pending(ssl_) == 0) continue;
      char buffer[4096];
      const int n = SSL_read(ssl_, buffer, sizeof buffer);
      if (n <= 0) {
        exchange.closed = true;
        exchange.seconds_to_close = SecondsSince(start);
        break;
      }
      if (exchange.received.empty()) exchange.seconds_to_answer = SecondsSince(start);
      exchange.received.append(buffer, static_cast<std::size_t>(n));
    }
    ERR_clear_error();
    return exchange;
  }

 private:
  RawClient tcp_;
  SSL_CTX* ctx_;
  SSL* ssl_ = nullptr;
  bool handshake_ok_ = false;
};

class DaemonTlsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    cert_ = daemon_.dir() + "/cert.pem";
    key_ = daemon_.dir() + "/key.pem";
    const std::string command =
        "openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days 1 "
        "-subj /CN=localhost -keyout " +
        key_ + " -out " + cert_ + " > " + daemon_.dir() + "/openssl.log 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << ReadWholeFile(daemon_.dir() + "/openssl.log");
  }
  ::testing::AssertionResult StartTls(std::vector<std::string> flags) {
    flags.insert(flags.end(), {"--tls-cert", cert_, "--tls-key", key_});
    return daemon_.Start(flags);
  }
  HttpReply HttpsGet(const std::string& path) const {
    httplib::SSLClient client("127.0.0.1", daemon_.port());
    client.enable_server_certificate_verification(false);
    client.set_connection_timeout(5, 0);
    client.set_read_timeout(20, 0);
    return ToReply(client.Get(path));
  }

  Daemon daemon_;
  std::string cert_;
  std::string key_;
};

TEST_F(DaemonTlsTest, RequestTrickledInAfterTheHandshakeGets408AtTheHeaderTimeout) {
  ASSERT_TRUE(StartTls({"--header-timeout", "2"}));
  EXPECT_EQ(HttpsGet("/healthz").status, 200);
  TlsClient slow(daemon_.port());
  ASSERT_TRUE(slow.handshake_ok());

  const Exchange exchange = slow.Trickle(kHealthzRequest, 1s, 8s);

  EXPECT_TRUE(IsRequestTimeout(exchange, "headers did not arrive within 2 s"));
  EXPECT_GE(exchange.seconds_to_answer, 1.9);
  EXPECT_LE(exchange.seconds_to_answer, 4.0);
  std::printf("figure: tls slow client: 408 after %.2f s (header timeout 2 s)\n",
              exchange.seconds_to_answer);
}

TEST_F(DaemonTlsTest, BodyTrickledInGets408AtTheRequestTimeout) {
  ASSERT_TRUE(StartTls({"--request-timeout", "3"}));
  TlsClient slow(daemon_.port());
  ASSERT_TRUE(slow.handshake_ok());
  const std::string request =
      "POST /v1/sessions HTTP/1.1\r\nHost: localhost\r\nContent-Type: application/json\r\n"
      "Content-Length: 100\r\n\r\n";
  const Exchange exchange = slow.Trickle(request + std::string(100, ' '), 200ms, 10s);
  EXPECT_TRUE(IsRequestTimeout(exchange, "completely within 3 s"));
  EXPECT_GE(exchange.seconds_to_answer, 2.9);
  EXPECT_LE(exchange.seconds_to_answer, 5.0);
}

TEST_F(DaemonTlsTest, HandshakeTrickledInIsClosedAtTheHeaderTimeout) {
  ASSERT_TRUE(StartTls({"--header-timeout", "2"}));
  RawClient slow(daemon_.port());
  ASSERT_TRUE(slow.connected());
  // The start of a ClientHello record, then one byte a second.
  const std::string hello =
      std::string("\x16\x03\x01\x01\x00\x01\x00\x00\xfc\x03\x03", 11) + std::string(32, '\x42');
  const Exchange exchange = slow.Trickle(hello, 1s, 10s);
  EXPECT_TRUE(exchange.closed);
  EXPECT_GE(exchange.seconds_to_close, 1.9);
  EXPECT_LE(exchange.seconds_to_close, 4.0);
  std::printf("figure: tls slow handshake: closed after %.2f s (header timeout 2 s)\n",
              exchange.seconds_to_close);
}

TEST_F(DaemonTlsTest, SlowClientsOnEveryWorkerAreCutAndANormalClientIsServed) {
  ASSERT_TRUE(StartTls({"--threads", "4", "--header-timeout", "2"}));
  std::vector<Exchange> exchanges(4);
  std::vector<std::thread> slow_clients;
  for (Exchange& exchange : exchanges) {
    slow_clients.emplace_back([this, &exchange] {
      TlsClient slow(daemon_.port());
      if (slow.handshake_ok()) exchange = slow.Trickle(kHealthzRequest, 2s, 10s);
    });
  }
  std::this_thread::sleep_for(500ms);  // every worker holds a slow client
  const auto start = Clock::now();
  const HttpReply normal = HttpsGet("/healthz");
  const double seconds = SecondsSince(start);
  for (std::thread& client : slow_clients) client.join();
  EXPECT_EQ(normal.status, 200);
  EXPECT_LE(seconds, 4.0);
  std::printf("figure: tls: a normal client behind 4 slow ones on 4 workers: %.2f s\n", seconds);
  for (const Exchange& exchange : exchanges) {
    const std::vector<HttpReply> replies = ParseResponses(exchange.received);
    ASSERT_EQ(replies.size(), 1u) << exchange.received;
    EXPECT_EQ(replies[0].status, 408);
  }
}

}  // namespace
}  // namespace handeye::testing
