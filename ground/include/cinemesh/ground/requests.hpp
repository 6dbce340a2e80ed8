#pragma once
/// @file
/// The web console's requests: JSON bodies turned into the operator's next settings,
/// or a 4xx status with a message naming what was wrong. Nothing here changes
/// anything: the caller publishes a result only when it is one.

#include "cinemesh/common/mission.hpp"
#include "cinemesh/common/planner_config.hpp"
#include "cinemesh/common/shot_settings.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace cinemesh::ground {

/// Bodies larger than this are refused (413) before they are parsed [bytes].
inline constexpr std::size_t kMaxRequestBody = 4096;

/// A refused request: the HTTP status (400 malformed or unknown fields, 413 too large,
/// 422 values out of range) and why.
struct RequestError {
  int status = 400;
  std::string message;
};

using RequestResult = std::variant<ShotSettings, RequestError>;

/// What a request is checked against: the team and the planner configuration.
struct RequestContext {
  int cameras = 0;
  PlannerConfig planner;  ///< The scenario's (its lattice says whether the 180-degree rule can hold).
};

/// POST /api/settings: {"weights": {...}, "rules": {...}}, every field optional; the
/// fields given replace @p current's. Weights: diversity, collision, visibility,
/// obstacle, occlusion, prior. Rules: no_overhead, no_overhead_max_deg, action_line,
/// action_line_side ("left" or "right"), preferred_distance, distance.
RequestResult settings_request(const std::string& body, const ShotSettings& current, const RequestContext& context);

/// POST /api/pin: {"camera": I} keeps camera I live; {"camera": null} lets the director choose.
RequestResult pin_request(const std::string& body, const ShotSettings& current, const RequestContext& context);

/// A mission command the operator asked for (the ground station sends it as a MissionCommand).
struct MissionRequest {
  MissionCommandKind command = MissionCommandKind::LandAll;
  int drone = -1;           ///< For land, emergency and select.
  double x = 0.0, y = 0.0;  ///< Select: the click in the drone's camera image [px].
};

/// The largest coordinate a click in a camera image may have [px].
inline constexpr double kMaxImageSide = 8192.0;
using MissionRequestResult = std::variant<MissionRequest, RequestError>;

/// POST /api/mission: {"command": "takeoff" | "shoot" | "stop" | "hold" | "land-all" |
/// "land" | "emergency" | "select", "drone": I (land, emergency and select only),
/// "x": X, "y": Y (select only: the click in drone I's camera image, in its pixels)}.
MissionRequestResult mission_request(const std::string& body, const RequestContext& context);

/// POST /api/land-all: {} (an empty object): every drone lands where it is.
MissionRequestResult land_all_request(const std::string& body);

/// How the operator steers a replay (`cinemesh replay`): the whole of it in every request.
struct ReplaySteering {
  bool paused = false;
  double step_s = 0.0;  ///< With paused: replay this much more, then pause again.
  double rate = 1.0;    ///< Recording seconds per wall second, 0.1 .. 20.
};
using ReplayRequestResult = std::variant<ReplaySteering, RequestError>;

/// POST /api/replay: {"paused": bool, "step_s": S, "rate": R}, every field optional
/// (the ones given replace @p current's; a step is for this request only, 0 .. 600 s).
ReplayRequestResult replay_request(const std::string& body, const ReplaySteering& current);

/// The Host header values that name this console, as "name:port" (and "name" alone on
/// port 80): @p listen_host; for a wildcard address (0.0.0.0, ::) every address of
/// this machine's interfaces; for a loopback address "localhost" too; and each of
/// @p extra_names (--allow-host).
std::vector<std::string> console_hosts(const std::string& listen_host, int port, const std::vector<std::string>& extra_names);

/// Why a request naming @p host (its Host header; nullptr if it has none) and sent
/// from @p origin (its Origin header; nullptr if none) is refused: 421 when the Host
/// is not one of @p allowed (a page of another site, reached through DNS rebinding,
/// names its own), 403 when the Origin is not "http://" and one of them. Case-insensitive;
/// nullopt when both are right.
std::optional<RequestError> check_host_and_origin(const std::string* host, const std::string* origin,
                                                  const std::vector<std::string>& allowed);

/// The settings as the console shows them and settings_request() takes them (plus
/// pinned_camera).
nlohmann::json settings_json(const ShotSettings& settings);

}  // namespace cinemesh::ground
