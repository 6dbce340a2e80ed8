#include "cinemesh/ground/requests.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>

namespace cinemesh::ground {
namespace {

using Json = nlohmann::json;

/// Raised inside the parsers for a refused request; caught at the boundary.
struct Refusal {
  RequestError error;
};

[[noreturn]] void refuse(int status, std::string message) { throw Refusal{{status, std::move(message)}}; }

Json parse_object(const std::string& body) {
  if (body.size() > kMaxRequestBody) refuse(413, fmt::format("the body has {} bytes; at most {} are taken", body.size(), kMaxRequestBody));
  Json json = Json::parse(body, nullptr, false);
  if (json.is_discarded()) refuse(400, "the body is not JSON");
  if (!json.is_object()) refuse(400, "the body must be a JSON object");
  return json;
}

std::string known_list(const std::map<std::string, double*>& fields) {
  std::string names;
  for (const auto& [name, unused] : fields) names += (names.empty() ? "" : ", ") + name;
  return names;
}

/// Copies the numbers of @p object (named @p where) into @p fields, refusing unknown names and non-numbers.
void read_numbers(const Json& object, const char* where, const std::map<std::string, double*>& fields,
                  const std::map<std::string, std::function<void(const Json&)>>& others = {}) {
  if (!object.is_object()) refuse(400, fmt::format("{} must be a JSON object", where));
  for (const auto& [key, value] : object.items()) {
    if (const auto other = others.find(key); other != others.end()) {
      other->second(value);
      continue;
    }
    const auto field = fields.find(key);
    if (field == fields.end()) {
      std::string known = known_list(fields);
      for (const auto& [name, unused] : others) known += ", " + name;
      refuse(400, fmt::format("unknown field '{}' in {} (known: {})", key, where, known));
    }
    if (!value.is_number()) refuse(400, fmt::format("{}.{} must be a number", where, key));
    *field->second = value.get<double>();
  }
}

RequestResult checked(const ShotSettings& settings, const RequestContext& context) {
  if (std::string problem = check_shot_settings(settings, context.cameras, context.planner); !problem.empty()) {
    return RequestError{422, problem};
  }
  return settings;
}

template <typename Parse>
RequestResult guarded(Parse parse) {
  try {
    return parse();
  } catch (const Refusal& refusal) {
    return refusal.error;
  }
}

}  // namespace

RequestResult settings_request(const std::string& body, const ShotSettings& current, const RequestContext& context) {
  return guarded([&]() -> RequestResult {
    const Json json = parse_object(body);
    ShotSettings next = current;
    for (const auto& [key, value] : json.items()) {
      if (key == "weights") {
        CostWeights& w = next.weights;
        read_numbers(value, "weights",
                     {{"diversity", &w.diversity}, {"collision", &w.collision}, {"visibility", &w.visibility},
                      {"obstacle", &w.obstacle}, {"occlusion", &w.occlusion}, {"prior", &w.prior}});
      } else if (key == "rules") {
        ShotRules& r = next.rules;
        double max_deg = rad_to_deg(r.no_overhead_max_phi);
        read_numbers(value, "rules",
                     {{"no_overhead", &r.no_overhead}, {"no_overhead_max_deg", &max_deg}, {"action_line", &r.action_line},
                      {"preferred_distance", &r.preferred_distance}, {"distance", &r.distance}},
                     {{"action_line_side", [&](const Json& side) {
                         if (side == "left") {
                           r.action_line_side = 1;
                         } else if (side == "right") {
                           r.action_line_side = -1;
                         } else {
                           refuse(400, "rules.action_line_side must be \"left\" or \"right\"");
                         }
                       }}});
        r.no_overhead_max_phi = deg_to_rad(max_deg);
      } else {
        refuse(400, fmt::format("unknown field '{}' (known: weights, rules)", key));
      }
    }
    return checked(next, context);
  });
}

RequestResult pin_request(const std::string& body, const ShotSettings& current, const RequestContext& context) {
  return guarded([&]() -> RequestResult {
    const Json json = parse_object(body);
    if (json.size() != 1 || !json.contains("camera")) refuse(400, "expected {\"camera\": I} or {\"camera\": null}");
    const Json& camera = json["camera"];
    ShotSettings next = current;
    if (camera.is_null()) {
      next.pinned_camera = -1;
    } else if (camera.is_number_integer()) {
      const auto id = camera.get<long long>();
      if (id < 0 || id >= context.cameras) {
        refuse(422, fmt::format("camera {} is not in this team's 0..{}", id, context.cameras - 1));
      }
      next.pinned_camera = static_cast<int>(id);
    } else {
      refuse(400, "camera must be a camera number or null");
    }
    return checked(next, context);
  });
}

MissionRequestResult mission_request(const std::string& body, const RequestContext& context) {
  try {
    const Json json = parse_object(body.empty() ? std::string("{}") : body);
    for (const auto& [key, value] : json.items()) {
      if (key != "command" && key != "drone" && key != "x" && key != "y") {
        refuse(400, fmt::format("unknown field '{}' (known: command, drone, x, y)", key));
      }
    }
    if (!json.contains("command") || !json["command"].is_string()) {
      refuse(400, "command must be one of takeoff, shoot, stop, hold, land-all, land, emergency, select");
    }
    const std::optional<MissionCommandKind> kind = mission_command_named(json["command"].get<std::string>());
    if (!kind) refuse(422, "unknown command (known: takeoff, shoot, stop, hold, land-all, land, emergency, select)");
    MissionRequest request{*kind, -1};
    if (*kind == MissionCommandKind::Select) {
      for (const auto& [key, target] : {std::pair{"x", &request.x}, std::pair{"y", &request.y}}) {
        if (!json.contains(key) || !json[key].is_number()) refuse(400, fmt::format("select: {} must be a number (the click's pixel)", key));
        *target = json[key].get<double>();
        if (!(*target >= 0.0 && *target <= kMaxImageSide)) {
          refuse(422, fmt::format("select: {} {} is outside the image (0 .. {})", key, *target, kMaxImageSide));
        }
      }
    } else if (json.contains("x") || json.contains("y")) {
      refuse(400, fmt::format("{} takes no x, y (select does)", to_string(*kind)));
    }
    if (names_a_drone(*kind)) {
      if (!json.contains("drone") || !json["drone"].is_number_integer()) refuse(400, "drone must be a drone number");
      const auto drone = json["drone"].get<std::int64_t>();
      if (drone < 0 || drone >= context.cameras) {
        refuse(422, fmt::format("drone {} is not in the team (drones 0..{})", drone, context.cameras - 1));
      }
      request.drone = static_cast<int>(drone);
    } else if (json.contains("drone")) {
      refuse(400, fmt::format("{} takes no drone", to_string(*kind)));
    }
    return request;
  } catch (const Refusal& r) {
    return r.error;
  }
}

ReplayRequestResult replay_request(const std::string& body, const ReplaySteering& current) {
  try {
    const Json json = parse_object(body.empty() ? std::string("{}") : body);
    ReplaySteering next = current;
    next.step_s = 0.0;
    read_numbers(json, "the replay request", {{"step_s", &next.step_s}, {"rate", &next.rate}},
                 {{"paused", [&](const Json& value) {
                     if (!value.is_boolean()) refuse(400, "paused must be true or false");
                     next.paused = value.get<bool>();
                   }}});
    if (!(next.rate >= 0.1 && next.rate <= 20.0)) refuse(422, fmt::format("rate {} is out of 0.1 .. 20", next.rate));
    if (!(next.step_s >= 0.0 && next.step_s <= 600.0)) refuse(422, fmt::format("step_s {} is out of 0 .. 600", next.step_s));
    if (next.step_s > 0.0 && !next.paused) refuse(422, "a step is taken while paused");
    return next;
  } catch (const Refusal& r) {
    return r.error;
  }
}

MissionRequestResult land_all_request(const std::string& body) {
  try {
    const Json json = parse_object(body.empty() ? std::string("{}") : body);
    if (!json.empty()) refuse(400, fmt::format("land-all takes no fields (got '{}')", json.begin().key()));
    return MissionRequest{MissionCommandKind::LandAll, -1};
  } catch (const Refusal& r) {
    return r.error;
  }
}

namespace {
// Degrees as an operator typed them (30, not 29.999999999999996).
double readable_degrees(double radians) { return std::round(rad_to_deg(radians) * 1e6) / 1e6; }
}  // namespace

nlohmann::json settings_json(const ShotSettings& s) {
  const CostWeights& w = s.weights;
  const ShotRules& r = s.rules;
  return {{"weights",
           {{"diversity", w.diversity},
            {"collision", w.collision},
            {"visibility", w.visibility},
            {"obstacle", w.obstacle},
            {"occlusion", w.occlusion},
            {"prior", w.prior}}},
          {"rules",
           {{"no_overhead", r.no_overhead},
            {"no_overhead_max_deg", readable_degrees(r.no_overhead_max_phi)},
            {"action_line", r.action_line},
            {"action_line_side", r.action_line_side > 0 ? "left" : "right"},
            {"preferred_distance", r.preferred_distance},
            {"distance", r.distance}}},
          {"pinned_camera", s.pinned_camera < 0 ? nlohmann::json() : nlohmann::json(s.pinned_camera)}};
}

namespace {

std::string lower_case(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

/// Every address of this machine's interfaces, IPv6 ones in brackets.
std::vector<std::string> interface_addresses() {
  std::vector<std::string> addresses;
  ifaddrs* list = nullptr;
  if (::getifaddrs(&list) != 0) return addresses;
  for (const ifaddrs* a = list; a != nullptr; a = a->ifa_next) {
    if (a->ifa_addr == nullptr) continue;
    std::array<char, INET6_ADDRSTRLEN> text{};
    if (a->ifa_addr->sa_family == AF_INET) {
      const auto* ip = reinterpret_cast<const sockaddr_in*>(a->ifa_addr);
      if (::inet_ntop(AF_INET, &ip->sin_addr, text.data(), text.size()) != nullptr) addresses.emplace_back(text.data());
    } else if (a->ifa_addr->sa_family == AF_INET6) {
      const auto* ip = reinterpret_cast<const sockaddr_in6*>(a->ifa_addr);
      if (::inet_ntop(AF_INET6, &ip->sin6_addr, text.data(), text.size()) != nullptr) addresses.push_back(fmt::format("[{}]", text.data()));
    }
  }
  ::freeifaddrs(list);
  return addresses;
}

}  // namespace

std::vector<std::string> console_hosts(const std::string& listen_host, int port, const std::vector<std::string>& extra_names) {
  std::vector<std::string> names = extra_names;
  const bool wildcard = listen_host.empty() || listen_host == "0.0.0.0" || listen_host == "::" || listen_host == "[::]";
  if (wildcard) {
    const std::vector<std::string> own = interface_addresses();
    names.insert(names.end(), own.begin(), own.end());
  } else {
    names.push_back(listen_host.find(':') != std::string::npos && listen_host.front() != '[' ? "[" + listen_host + "]" : listen_host);
  }
  const bool loopback = wildcard || listen_host == "localhost" || listen_host.rfind("127.", 0) == 0 || listen_host == "::1" ||
                        listen_host == "[::1]";
  if (loopback) names.emplace_back("localhost");
  std::vector<std::string> hosts;
  for (const std::string& name : names) {
    hosts.push_back(lower_case(fmt::format("{}:{}", name, port)));
    if (port == 80) hosts.push_back(lower_case(name));
  }
  std::sort(hosts.begin(), hosts.end());
  hosts.erase(std::unique(hosts.begin(), hosts.end()), hosts.end());
  return hosts;
}

std::optional<RequestError> check_host_and_origin(const std::string* host, const std::string* origin,
                                                  const std::vector<std::string>& allowed) {
  const auto is_allowed = [&](const std::string& name) {
    return std::find(allowed.begin(), allowed.end(), lower_case(name)) != allowed.end();
  };
  if (host == nullptr || !is_allowed(*host)) {
    const std::vector<std::string> shown(allowed.begin(), allowed.begin() + static_cast<std::ptrdiff_t>(std::min<std::size_t>(allowed.size(), 4)));
    return RequestError{421, fmt::format("this console does not answer to the host '{}' (it answers to {}{}; name others with --allow-host)",
                                         host == nullptr ? "" : host->substr(0, 64), fmt::join(shown, ", "),
                                         allowed.size() > shown.size() ? ", ..." : "")};
  }
  const std::string scheme = "http://";
  if (origin != nullptr && (lower_case(origin->substr(0, scheme.size())) != scheme || !is_allowed(origin->substr(scheme.size())))) {
    return RequestError{403, "a request from another site's page (Origin " + origin->substr(0, 64) + ")"};
  }
  return std::nullopt;
}

}  // namespace cinemesh::ground
