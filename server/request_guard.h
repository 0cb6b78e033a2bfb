// Defences against requests a web page makes the browser send to the daemon (DNS rebinding,
// cross-site requests): the Host header must name the daemon, and a state-changing request from
// a browser must come from the daemon's own origin.
//
// DNS rebinding: a page on evil.example re-resolves its own name to 127.0.0.1; its scripts then
// reach the daemon as same-origin requests carrying `Host: evil.example:8080`. Checking the Host
// name against the names the daemon is known by (421 Misdirected Request otherwise) stops them.
// A cross-site form or fetch carries the page's `Origin`; a POST, PATCH, PUT or DELETE whose
// Origin is not the daemon's own is refused (403). Requests without Origin (curl, controllers,
// scripts) pass.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace handeye::server {

class RequestGuard {
 public:
  // `allowed_names`: Host names without port ("*" allows any); `tls`: the daemon's scheme.
  RequestGuard(const std::vector<std::string>& allowed_names, bool tls);

  // True when the Host header (name, name:port, [v6]:port; absent: "") names the daemon. A
  // request without Host (HTTP/1.0) passes: a browser always sends one.
  bool HostAllowed(std::string_view host_header) const;

  // True when a request with this method may carry this Origin (absent: "") to this Host.
  bool OriginAllowed(std::string_view method, std::string_view origin,
                     std::string_view host_header) const;

 private:
  std::vector<std::string> names_;  // lower case, no trailing dot
  bool any_ = false;
  bool tls_ = false;
};

// The name part of a Host header, lower case, without port, brackets or a trailing dot.
std::string HostNameOf(std::string_view host_header);

}  // namespace handeye::server
