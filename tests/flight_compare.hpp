#pragma once
// Compares two flights' metrics.json figures for the "same flight" tests.

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace cinemesh::testing {

/// @p metrics without what depends on the wall clock: the flight's speed, the latency
/// figures, the master's planning time (its plans' count and costs stay), and each
/// drone's video decode time and latency (its counts stay); and
/// without the team's name, fresh each run, and the recording's figures (its file and its
/// compressed size).
inline nlohmann::json without_wall_clock_figures(nlohmann::json metrics) {
  for (const char* key : {"sim_speed", "plan_age_ms", "obs_to_pcmd_ms", "team", "recording"}) metrics.erase(key);
  if (metrics.contains("planning") && metrics["planning"].is_object()) metrics["planning"].erase("ms");
  if (metrics.contains("video") && metrics["video"].is_array()) {
    for (auto& drone : metrics["video"]) {
      if (drone.is_object()) {
        drone.erase("decode_ms");
        drone.erase("latency_ms");
      }
    }
  }
  return metrics;
}

/// Where two flights' figures differ, or empty when they are the same flight: every key
/// and every count alike, every number within @p tolerance of the other (relative, and
/// absolute near zero). Lock-step runs fly the same flight but not to the last bit: a
/// drone's sighting can still reach the master a frame set apart on a loaded machine
/// (docs/dds.md), which moves the figures by well under a percent.
inline std::string flight_difference(const nlohmann::json& a, const nlohmann::json& b, double tolerance = 0.01,
                                     const std::string& at = "") {
  if (a.is_number_float() || b.is_number_float()) {
    if (!a.is_number() || !b.is_number()) return at + ": " + a.dump() + " vs " + b.dump() + "\n";
    const double x = a.get<double>(), y = b.get<double>();
    const bool close = std::abs(x - y) <= tolerance * std::max({std::abs(x), std::abs(y), 1.0});
    return close ? "" : at + ": " + a.dump() + " vs " + b.dump() + "\n";
  }
  if (a.is_object() && b.is_object()) {
    std::string out;
    for (const auto& [key, value] : a.items()) {
      out += b.contains(key) ? flight_difference(value, b[key], tolerance, at + "/" + key) : at + "/" + key + ": missing\n";
    }
    for (const auto& [key, value] : b.items()) {
      if (!a.contains(key)) out += at + "/" + key + ": only in the second\n";
    }
    return out;
  }
  if (a.is_array() && b.is_array() && a.size() == b.size()) {
    std::string out;
    for (std::size_t i = 0; i < a.size(); ++i) out += flight_difference(a[i], b[i], tolerance, at + "/" + std::to_string(i));
    return out;
  }
  if (a.is_number_integer() && b.is_number_integer() && at.size() >= 7 && at.substr(at.size() - 7) == "/frames") {
    return std::abs(a.get<double>() - b.get<double>()) <= tolerance * std::max(a.get<double>(), 1.0)
               ? ""
               : at + ": " + a.dump() + " vs " + b.dump() + "\n";
  }
  return a == b ? "" : at + ": " + a.dump() + " vs " + b.dump() + "\n";
}

}  // namespace cinemesh::testing
