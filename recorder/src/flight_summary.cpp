#include "cinemesh/recorder/flight_summary.hpp"

#include "cinemesh/common/statistics.hpp"
#include "cinemesh/common/topics.hpp"
#include "cinemesh/recorder/cdr.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace cinemesh::recorder {
namespace {

// Two drones' estimates this close in time are compared (a lock-step flight's share a stamp).
constexpr double kSameInstant = 0.05;

double seconds(std::uint64_t ns) { return static_cast<double>(ns) / 1e9; }

// Decodes and checks one sample; counts a failure against its topic.
class Decoder {
 public:
  explicit Decoder(FlightSummary& summary) : summary_(summary) {}

  template <typename Accept>
  void handle(const std::string& topic, const mcap::Message& m, Accept accept) {
    const dds_topic_descriptor_t* descriptor = topic_descriptor(topic);
    if (descriptor == nullptr) return;
    auto sample = samples_.try_emplace(topic, descriptor).first;
    std::string why;
    if (!sample->second.decode(m.data, why) || !accept(sample->second, why)) reject(topic, why);
  }

 private:
  void reject(const std::string& topic, const std::string& why) {
    if (summary_.rejected.empty()) summary_.first_rejection = topic + ": " + why;
    ++summary_.rejected[topic];
  }
  FlightSummary& summary_;
  std::map<std::string, DecodedSample> samples_;
};

void add_closest(FlightSummary& s, int drone, const StatePoint& p, std::map<int, StatePoint>& newest) {
  newest[drone] = p;
  if (p.position.z() <= 0.05) return;
  for (const auto& [other, q] : newest) {
    if (other == drone || q.position.z() <= 0.05 || std::abs(q.stamp - p.stamp) > kSameInstant) continue;
    const double d = (p.position - q.position).norm() - 2.0 * kAirframeRadius;
    if (!s.closest || d < s.closest->surface_m) s.closest = ClosestPair{d, p.stamp, std::min(drone, other), std::max(drone, other)};
  }
}

// The bench's truth at each tick, by its stamp in ms (a lock-step flight's samples share the tick's).
struct TruthAt {
  Vec3 actor = Vec3::Zero();
  std::vector<Vec3> drones;
};
std::int64_t stamp_key(double stamp) { return std::llround(stamp * 1000.0); }

// The truth's figures: the closest pair as the bench judges it, and the estimates' misses.
TruthFigures judge(const std::map<std::int64_t, TruthAt>& truth, const std::map<int, std::vector<StatePoint>>& drones,
                   const std::vector<std::pair<double, Vec3>>& fused_fixes) {
  TruthFigures f;
  f.samples = truth.size();
  for (const auto& [key, at] : truth) {
    for (std::size_t i = 0; i < at.drones.size(); ++i) {
      for (std::size_t j = i + 1; j < at.drones.size(); ++j) {
        if (at.drones[i].z() <= 0.05 || at.drones[j].z() <= 0.05) continue;
        const double d = (at.drones[i] - at.drones[j]).norm() - 2.0 * kAirframeRadius;
        if (!f.closest || d < f.closest->surface_m) {
          f.closest = ClosestPair{d, static_cast<double>(key) / 1000.0, static_cast<int>(i), static_cast<int>(j)};
        }
      }
    }
  }
  for (const auto& [drone, path] : drones) {
    for (const StatePoint& p : path) {
      const auto at = truth.find(stamp_key(p.stamp));
      if (at == truth.end() || drone < 0 || static_cast<std::size_t>(drone) >= at->second.drones.size()) continue;
      f.state_error_m.push_back((p.position - at->second.drones[static_cast<std::size_t>(drone)]).norm());
    }
  }
  for (const auto& [stamp, position] : fused_fixes) {
    const auto at = truth.find(stamp_key(stamp));
    if (at == truth.end()) continue;
    f.actor_error_m.push_back((position - at->second.actor).head<2>().norm());
  }
  return f;
}

}  // namespace

FlightSummary summarize(const std::filesystem::path& file) {
  FlightSummary s;
  Decoder decoder(s);
  const msg::Limits limits;
  std::map<int, StatePoint> newest;
  std::map<std::uint32_t, msg::MissionRecord> commands;
  std::map<std::int64_t, TruthAt> truth;
  std::vector<std::pair<double, Vec3>> fused_fixes;  // forecasts of 2+ cameras: stamp, her position
  s.file = mcap::read(file, [&](const mcap::Schema&, const mcap::Channel& channel, const mcap::Message& m) {
    ChannelFigures& c = s.channels[channel.id];
    if (c.samples == 0) {
      c.topic = channel.topic;
      const auto partition = channel.metadata.find("partition");
      c.partition = partition == channel.metadata.end() ? "" : partition->second;
      c.first_s = seconds(m.log_time);
    }
    ++c.samples;
    c.bytes += m.data.size();
    c.last_s = seconds(m.log_time);
    if (m.publish_time > 0) c.delivery_ms.push_back((static_cast<double>(m.log_time) - static_cast<double>(m.publish_time)) / 1e6);
    const std::string& topic = channel.topic;
    if (topic == dds::topic::kDroneState) {
      decoder.handle(topic, m, [&](const DecodedSample& d, std::string& why) {
        const auto& raw = d.as<cinemesh_msg_DroneState>();
        const std::optional<msg::DroneState> state = msg::accept(raw, raw.stamp, limits, why);
        if (!state) return false;
        const StatePoint p{state->stamp, state->position, state->flying_state};
        s.drones[state->drone].push_back(p);
        if (s.flight_start_s == 0.0 || p.stamp < s.flight_start_s) s.flight_start_s = p.stamp;
        s.flight_end_s = std::max(s.flight_end_s, p.stamp);
        add_closest(s, state->drone, p, newest);
        return true;
      });
    } else if (topic == dds::topic::kPlan) {
      decoder.handle(topic, m, [&](const DecodedSample& d, std::string& why) {
        const auto& raw = d.as<cinemesh_msg_Plan>();
        const std::optional<msg::Plan> plan = msg::accept(raw, raw.stamp, limits, why);
        if (!plan) return false;
        ++s.plans;
        if (plan->wall_stamp > 0.0) s.plan_delivery_ms.push_back(1000.0 * (seconds(m.log_time) - plan->wall_stamp));
        return true;
      });
    } else if (topic == dds::topic::kActor) {
      decoder.handle(topic, m, [&](const DecodedSample& d, std::string& why) {
        const auto& raw = d.as<cinemesh_msg_ActorForecast>();
        const std::optional<msg::TimedPoints> forecast = msg::accept(raw, raw.stamp, limits, why);
        if (!forecast) return false;
        if (!forecast->points.empty()) s.actor_path.push_back(forecast->points.front());
        if (!forecast->points.empty() && forecast->seen_by >= 2) fused_fixes.emplace_back(forecast->stamp, forecast->points.front());
        return true;
      });
    } else if (topic == dds::topic::kTruth) {
      decoder.handle(topic, m, [&](const DecodedSample& d, std::string& why) {
        const auto& raw = d.as<cinemesh_msg_BenchTruth>();
        const auto vec = [](const cinemesh_msg_Vector3& v) { return Vec3(v.x, v.y, v.z); };
        TruthAt at{vec(raw.actor), {}};
        for (std::uint32_t i = 0; i < raw.drones._length; ++i) at.drones.push_back(vec(raw.drones._buffer[i]));
        const bool finite = std::isfinite(raw.stamp) && at.actor.allFinite() &&
                            std::all_of(at.drones.begin(), at.drones.end(), [](const Vec3& p) { return p.allFinite(); });
        if (!finite) {
          why = "a number that is not finite";
          return false;
        }
        truth[stamp_key(raw.stamp)] = std::move(at);
        return true;
      });
    } else if (topic == dds::topic::kCut) {
      decoder.handle(topic, m, [&](const DecodedSample& d, std::string& why) {
        const std::optional<msg::DirectorCut> cut = msg::accept(d.as<cinemesh_msg_DirectorCut>(), limits, why);
        if (!cut) return false;
        s.cuts.push_back(*cut);
        return true;
      });
    } else if (topic == dds::topic::kMission) {
      decoder.handle(topic, m, [&](const DecodedSample& d, std::string& why) {
        const std::optional<msg::MissionState> mission = msg::accept(d.as<cinemesh_msg_MissionState>(), why);
        if (!mission) return false;
        // Every mission starts in preflight: the phases are the changes from it (as a bench run lists them).
        const MissionPhase before = s.phases.empty() ? MissionPhase::Preflight : s.phases.back().phase;
        if (mission->phase != before) {
          s.phases.push_back(PhaseChange{mission->phase, mission->phase_start, mission->phase_decided_by, mission->phase_reason});
        }
        for (const msg::MissionRecord& r : mission->commands) commands[r.id] = r;
        return true;
      });
    }
  });
  for (auto& [id, r] : commands) s.commands.push_back(r);
  std::sort(s.commands.begin(), s.commands.end(), [](const auto& a, const auto& b) { return a.stamp < b.stamp; });
  for (auto& [drone, path] : s.drones) {
    std::stable_sort(path.begin(), path.end(), [](const StatePoint& a, const StatePoint& b) { return a.stamp < b.stamp; });
  }
  if (!truth.empty()) s.truth = judge(truth, s.drones, fused_fixes);
  return s;
}

nlohmann::json summary_metrics(const FlightSummary& s) {
  const auto summary = [](const std::vector<double>& samples) {
    if (samples.empty()) return nlohmann::json(nullptr);
    return nlohmann::json{{"p50", percentile(samples, 0.5)}, {"p99", percentile(samples, 0.99)}, {"samples", samples.size()}};
  };
  nlohmann::json link = nlohmann::json::array();
  std::uint64_t samples = 0, bytes = 0, camera_bytes = 0;
  for (const auto& [id, c] : s.channels) {
    const double span = c.last_s - c.first_s;
    link.push_back({{"topic", c.topic},
                    {"partition", c.partition},
                    {"samples", c.samples},
                    {"bytes", c.bytes},
                    {"rate_hz", span > 0.0 ? static_cast<double>(c.samples - 1) / span : 0.0},
                    {"delivery_ms", summary(c.delivery_ms)}});
    samples += c.samples;
    bytes += c.bytes;
    if (c.topic == dds::topic::kCamera) camera_bytes += c.bytes;
  }
  nlohmann::json phases = nlohmann::json::array(), commands = nlohmann::json::array(), cuts = nlohmann::json::array();
  for (const PhaseChange& p : s.phases) {
    phases.push_back({{"phase", to_string(p.phase)}, {"at_s", p.at_s}, {"decided_by", msg::planner_name(p.planner)}, {"reason", p.reason}});
  }
  for (const msg::MissionRecord& r : s.commands) {
    commands.push_back({{"command", to_string(r.command)}, {"drone", r.drone}, {"sender", r.sender}, {"accepted", r.accepted},
                        {"outcome", r.outcome}, {"at_s", r.stamp}});
  }
  for (const msg::DirectorCut& c : s.cuts) {
    cuts.push_back({{"stamp", c.stamp}, {"camera", c.camera}, {"score", c.score}, {"shot_type", c.shot_type}, {"reason", c.reason},
                    {"planner", msg::planner_name(c.planner)}});
  }
  nlohmann::json m = {
      {"recording", {{"complete", s.file.complete}, {"stopped", s.file.stopped}, {"messages", s.file.messages},
                     {"chunks", s.file.chunks}, {"readable_bytes", s.file.readable_bytes}, {"cdr_bytes", bytes},
                     {"camera_bytes", camera_bytes}, {"samples", samples}}},
      {"drones", s.drones.size()},
      {"flight_clock_s", {{"from", s.flight_start_s}, {"to", s.flight_end_s}}},
      {"min_drone_drone_m", s.closest ? nlohmann::json(s.closest->surface_m) : nlohmann::json(nullptr)},
      {"closest_pair", s.closest ? nlohmann::json{{"drones", {s.closest->first, s.closest->second}}, {"at_s", s.closest->stamp}}
                                 : nlohmann::json(nullptr)},
      {"plans", s.plans},
      {"plan_delivery_ms", summary(s.plan_delivery_ms)},
      {"actor_forecasts", s.actor_path.size()},
      {"cuts", cuts},
      {"mission", {{"phases", phases}, {"commands", commands}}},
      {"link", link},
      {"rejected_samples", s.rejected},
  };
  if (s.truth) {
    const auto rms = [](const std::vector<double>& v) {
      if (v.empty()) return nlohmann::json(nullptr);
      double sum = 0.0;
      for (const double x : v) sum += x * x;
      return nlohmann::json(std::sqrt(sum / static_cast<double>(v.size())));
    };
    const auto largest = [](const std::vector<double>& v) {
      return v.empty() ? nlohmann::json(nullptr) : nlohmann::json(*std::max_element(v.begin(), v.end()));
    };
    const TruthFigures& t = *s.truth;
    m["truth"] = {{"samples", t.samples},
                  {"min_drone_drone_m", t.closest ? nlohmann::json(t.closest->surface_m) : nlohmann::json(nullptr)},
                  {"state_error_rms_m", rms(t.state_error_m)},
                  {"state_error_max_m", largest(t.state_error_m)},
                  {"states_judged", t.state_error_m.size()},
                  {"actor_error_rms_m", rms(t.actor_error_m)},
                  {"actor_fixes_judged", t.actor_error_m.size()}};
  }
  return m;
}

}  // namespace cinemesh::recorder
