#include "server/tls_session.h"

#include <openssl/err.h>
#include <openssl/ssl.h>

#include <algorithm>

namespace handeye::server {

namespace {

std::string OpenSslError() {
  const unsigned long code = ERR_get_error();
  if (code == 0) return "unknown OpenSSL error";
  char text[256];
  ERR_error_string_n(code, text, sizeof text);
  ERR_clear_error();
  return text;
}

}  // namespace

// Never touches the socket: it may be closed, and its number taken by another connection.
TlsSession::~TlsSession() { SSL_free(ssl_); }

void TlsSession::CloseNotify() {
  if (handshake_done_) SSL_shutdown(ssl_);  // one non-blocking try, no wait for the client's
  ERR_clear_error();
}

TlsStep TlsSession::Outcome(int result) {
  if (result > 0) return {result, TlsWait::kNone};
  switch (SSL_get_error(ssl_, result)) {
    case SSL_ERROR_WANT_READ:
      return {0, TlsWait::kRead};
    case SSL_ERROR_WANT_WRITE:
      return {0, TlsWait::kWrite};
    case SSL_ERROR_ZERO_RETURN:
      return {0, TlsWait::kNone};  // the client's close_notify: end of the stream
    default:
      ERR_clear_error();
      return {0, TlsWait::kFailed};
  }
}

TlsStep TlsSession::Accept() {
  const TlsStep step = Outcome(SSL_accept(ssl_));
  if (step.wait == TlsWait::kNone && step.bytes > 0) handshake_done_ = true;
  if (step.wait == TlsWait::kNone && step.bytes == 0) return {0, TlsWait::kFailed};
  return step;
}

TlsStep TlsSession::Read(char* data, std::size_t size) {
  return Outcome(SSL_read(ssl_, data, static_cast<int>(std::min<std::size_t>(size, 1 << 30))));
}

TlsStep TlsSession::Write(const char* data, std::size_t size) {
  const TlsStep step =
      Outcome(SSL_write(ssl_, data, static_cast<int>(std::min<std::size_t>(size, 1 << 30))));
  return step.wait == TlsWait::kNone && step.bytes == 0 ? TlsStep{0, TlsWait::kFailed} : step;
}

bool TlsSession::Pending() const { return SSL_pending(ssl_) > 0; }

Result<std::unique_ptr<TlsContext>> TlsContext::Load(const std::string& cert,
                                                     const std::string& key) {
  SSL_CTX* ctx = SSL_CTX_new(TLS_server_method());
  if (ctx == nullptr) return Error::InvalidInput("", OpenSslError());
  SSL_CTX_set_min_proto_version(ctx, TLS1_2_VERSION);
  SSL_CTX_set_options(ctx, SSL_OP_NO_COMPRESSION | SSL_OP_NO_RENEGOTIATION);
  // Writes may be partial and resumed from a moved buffer (SendAll's loop).
  SSL_CTX_set_mode(ctx, SSL_MODE_ENABLE_PARTIAL_WRITE | SSL_MODE_ACCEPT_MOVING_WRITE_BUFFER);
  if (SSL_CTX_use_certificate_chain_file(ctx, cert.c_str()) != 1 ||
      SSL_CTX_use_PrivateKey_file(ctx, key.c_str(), SSL_FILETYPE_PEM) != 1 ||
      SSL_CTX_check_private_key(ctx) != 1) {
    const std::string why = OpenSslError();
    SSL_CTX_free(ctx);
    return Error::InvalidInput("", why);
  }
  return std::unique_ptr<TlsContext>(new TlsContext(ctx));
}

TlsContext::~TlsContext() { SSL_CTX_free(ctx_); }

std::shared_ptr<TlsSession> TlsContext::NewSession(int sock) const {
  SSL* ssl = SSL_new(ctx_);
  if (ssl == nullptr) return nullptr;
  if (SSL_set_fd(ssl, sock) != 1) {
    SSL_free(ssl);
    return nullptr;
  }
  SSL_set_accept_state(ssl);
  return std::make_shared<TlsSession>(ssl);
}

}  // namespace handeye::server
