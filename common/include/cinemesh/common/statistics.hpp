#pragma once
// Timing and summary statistics of timing samples, for the benchmarks and reports.

#include <algorithm>
#include <chrono>
#include <numeric>
#include <vector>

namespace cinemesh {

using Clock = std::chrono::steady_clock;

/// Milliseconds elapsed since @p start.
inline double milliseconds_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

/// The mean of @p values; 0 for no values.
inline double mean(const std::vector<double>& values) {
  return values.empty() ? 0.0 : std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

/// The @p q quantile (0..1) of @p values, interpolated between neighbours; 0 for no values.
inline double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double position = q * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(position);
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (position - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

}  // namespace cinemesh
