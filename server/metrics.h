// Prometheus metrics of the daemon, rendered in the text exposition format (version 0.0.4).
// Thread-safe: request threads record, the /metrics handler renders.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <tuple>

namespace handeye {

class Metrics {
 public:
  // One finished HTTP request. `route` is the route pattern (e.g. "/v1/sessions/{id}"), never the
  // raw path, and a method other than HTTP's own is counted as "other", so the label set stays
  // bounded and every label is safe to write.
  void RecordRequest(const std::string& method, const std::string& route, int status,
                     double seconds);
  void RecordPosesStored(std::size_t count) { poses_stored_ += count; }
  void RecordSolve(const std::string& trigger, const std::string& outcome, double seconds);

  // The counters and histograms; the gauges computed from the store at scrape time are the
  // handler's (server/session_gauges.cc).

  std::string Render() const;

 private:
  static constexpr std::array<double, 12> kBuckets = {0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025,
                                                      0.05,   0.1,   0.25,   0.5,   1.0,  2.5};
  struct Histogram {
    std::array<std::uint64_t, kBuckets.size()> counts{};
    std::uint64_t count = 0;
    double sum = 0.0;
    void Observe(double seconds);
  };

  mutable std::mutex mutex_;
  std::map<std::tuple<std::string, std::string, int>, std::uint64_t> requests_;
  std::map<std::string, Histogram> latency_by_route_;
  std::map<std::pair<std::string, std::string>, std::uint64_t> solves_;
  Histogram solve_duration_;
  std::atomic<std::uint64_t> poses_stored_{0};
};

}  // namespace handeye
