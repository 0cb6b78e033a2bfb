#include "server/metrics.h"

#include <algorithm>
#include <array>
#include <sstream>
#include <tuple>

namespace handeye {

namespace {

void WriteHistogram(std::ostringstream& out, const std::string& name, const std::string& labels,
                    const std::array<double, 12>& bounds,
                    const std::array<std::uint64_t, 12>& counts, std::uint64_t count, double sum) {
  const std::string sep = labels.empty() ? "" : ",";
  std::uint64_t cumulative = 0;
  for (std::size_t b = 0; b < bounds.size(); ++b) {
    cumulative += counts[b];
    out << name << "_bucket{" << labels << sep << "le=\"" << bounds[b] << "\"} " << cumulative
        << "\n";
  }
  out << name << "_bucket{" << labels << sep << "le=\"+Inf\"} " << count << "\n";
  out << name << "_sum" << (labels.empty() ? "" : "{" + labels + "}") << " " << sum << "\n";
  out << name << "_count" << (labels.empty() ? "" : "{" + labels + "}") << " " << count << "\n";
}

// The request line's method as its label: a client can send any token there (cpp-httplib
// answers 400 to it), and every distinct one would be a counter kept forever, quotes and all.
const std::string& MethodLabel(const std::string& method) {
  static const std::array<std::string, 9> kMethods = {
      "GET", "HEAD", "POST", "PUT", "PATCH", "DELETE", "OPTIONS", "CONNECT", "TRACE"};
  static const std::string kOther = "other";
  const auto known = std::find(kMethods.begin(), kMethods.end(), method);
  return known != kMethods.end() ? *known : kOther;
}

}  // namespace

void Metrics::Histogram::Observe(double seconds) {
  for (std::size_t b = 0; b < kBuckets.size(); ++b) {
    if (seconds <= kBuckets[b]) {
      ++counts[b];
      break;
    }
  }
  ++count;
  sum += seconds;
}

void Metrics::RecordRequest(const std::string& method, const std::string& route, int status,
                            double seconds) {
  std::lock_guard lock(mutex_);
  ++requests_[{MethodLabel(method), route, status}];
  latency_by_route_[route].Observe(seconds);
}

void Metrics::RecordSolve(const std::string& trigger, const std::string& outcome, double seconds) {
  std::lock_guard lock(mutex_);
  ++solves_[{trigger, outcome}];
  solve_duration_.Observe(seconds);
}

std::string Metrics::Render() const {
  std::ostringstream out;
  {
    std::lock_guard lock(mutex_);
    out << "# HELP handeye_http_requests_total HTTP requests by method, route and status.\n"
        << "# TYPE handeye_http_requests_total counter\n";
    for (const auto& [key, count] : requests_) {
      const auto& [method, route, status] = key;
      out << "handeye_http_requests_total{method=\"" << method << "\",route=\"" << route
          << "\",status=\"" << status << "\"} " << count << "\n";
    }
    out << "# HELP handeye_http_request_duration_seconds HTTP request latency by route.\n"
        << "# TYPE handeye_http_request_duration_seconds histogram\n";
    for (const auto& [route, h] : latency_by_route_) {
      WriteHistogram(out, "handeye_http_request_duration_seconds", "route=\"" + route + "\"",
                     kBuckets, h.counts, h.count, h.sum);
    }
    out << "# HELP handeye_solves_total Solves run, by trigger and outcome.\n"
        << "# TYPE handeye_solves_total counter\n";
    for (const auto& [key, count] : solves_) {
      out << "handeye_solves_total{trigger=\"" << key.first << "\",outcome=\"" << key.second
          << "\"} " << count << "\n";
    }
    out << "# HELP handeye_solve_duration_seconds Duration of solves.\n"
        << "# TYPE handeye_solve_duration_seconds histogram\n";
    WriteHistogram(out, "handeye_solve_duration_seconds", "", kBuckets, solve_duration_.counts,
                   solve_duration_.count, solve_duration_.sum);
  }
  out << "# HELP handeye_poses_stored_total Pose pairs stored since start.\n"
      << "# TYPE handeye_poses_stored_total counter\n"
      << "handeye_poses_stored_total " << poses_stored_.load() << "\n";
  return out.str();
}

}  // namespace handeye
