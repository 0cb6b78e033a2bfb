// TLS for DeadlineServer, on OpenSSL: a server context (certificate chain, key, TLS 1.2 or
// later) and one session per connection, driven in non-blocking steps so that the caller's
// deadlines bound the handshake and every read (cpp-httplib's SSLServer reads with blocking
// calls and a per-recv timeout only: four clients sending a byte every 2 s held every worker).
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <memory>
#include <string>

#include "solver/status.h"

struct ssl_ctx_st;
struct ssl_st;

namespace handeye::server {

// One non-blocking TLS step: `bytes` (> 0; 0 at the end of the stream) when `wait` is kNone,
// else what the socket must become before the step is tried again, or kFailed.
enum class TlsWait { kNone, kRead, kWrite, kFailed };
struct TlsStep {
  ssize_t bytes = 0;
  TlsWait wait = TlsWait::kNone;
};

class TlsSession {
 public:
  explicit TlsSession(ssl_st* ssl) : ssl_(ssl) {}
  ~TlsSession();
  TlsSession(const TlsSession&) = delete;
  TlsSession& operator=(const TlsSession&) = delete;

  bool handshake_done() const { return handshake_done_; }
  TlsStep Accept();  // one step of the server handshake; bytes 1 once it is complete
  TlsStep Read(char* data, std::size_t size);
  TlsStep Write(const char* data, std::size_t size);
  bool Pending() const;  // decrypted bytes are waiting to be read
  void CloseNotify();    // tells the client the stream ends; call before closing the socket

 private:
  TlsStep Outcome(int result);
  ssl_st* ssl_;
  bool handshake_done_ = false;
};

class TlsContext {
 public:
  // The PEM certificate chain and private key, or OpenSSL's reason (a kInvalidInput error) when
  // they do not load or do not match.
  static Result<std::unique_ptr<TlsContext>> Load(const std::string& cert, const std::string& key);
  ~TlsContext();
  TlsContext(const TlsContext&) = delete;
  TlsContext& operator=(const TlsContext&) = delete;

  // A server session on the non-blocking socket `sock`; nullptr when OpenSSL refuses.
  std::shared_ptr<TlsSession> NewSession(int sock) const;

 private:
  explicit TlsContext(ssl_ctx_st* ctx) : ctx_(ctx) {}
  ssl_ctx_st* ctx_;
};

}  // namespace handeye::server
