#include "server/request_guard.h"

#include <algorithm>
#include <cctype>

namespace handeye::server {

namespace {

std::string Lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::string WithoutTrailingDot(std::string name) {
  if (!name.empty() && name.back() == '.') name.pop_back();
  return name;
}

}  // namespace

std::string HostNameOf(std::string_view host_header) {
  std::string_view name = host_header;
  if (!name.empty() && name.front() == '[') {  // [v6] or [v6]:port
    const std::size_t close = name.find(']');
    name = close == std::string_view::npos ? name.substr(1) : name.substr(1, close - 1);
  } else if (const std::size_t colon = name.find(':');
             colon != std::string_view::npos &&
             name.find(':', colon + 1) == std::string_view::npos) {
    name = name.substr(0, colon);  // name:port (a bare IPv6 address has more than one colon)
  }
  return WithoutTrailingDot(Lower(name));
}

RequestGuard::RequestGuard(const std::vector<std::string>& allowed_names, bool tls) : tls_(tls) {
  for (const std::string& name : allowed_names) {
    if (name == "*") any_ = true;
    names_.push_back(HostNameOf(name.find(':') != std::string::npos && name.front() != '['
                                    ? "[" + name + "]"  // a bare IPv6 address
                                    : name));
  }
}

bool RequestGuard::HostAllowed(std::string_view host_header) const {
  if (any_ || host_header.empty()) return true;
  return std::find(names_.begin(), names_.end(), HostNameOf(host_header)) != names_.end();
}

bool RequestGuard::OriginAllowed(std::string_view method, std::string_view origin,
                                 std::string_view host_header) const {
  if (origin.empty() || method == "GET" || method == "HEAD" || method == "OPTIONS") return true;
  const std::string own = std::string(tls_ ? "https://" : "http://") + Lower(host_header);
  return Lower(origin) == own;
}

}  // namespace handeye::server
