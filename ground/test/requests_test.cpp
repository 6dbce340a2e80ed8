// The web console's requests: what they change, and the 4xx answers that change nothing.

#include "cinemesh/ground/requests.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace cinemesh::ground {
namespace {

RequestContext team_of_three(bool heading_lattice = false) {
  RequestContext context{3, {}};
  context.planner.lattice.follow_heading = heading_lattice;
  return context;
}

const ShotSettings& settings_of(const RequestResult& result) {
  if (const auto* error = std::get_if<RequestError>(&result)) ADD_FAILURE() << error->status << ": " << error->message;
  return std::get<ShotSettings>(result);
}

RequestError error_of(const RequestResult& result) {
  EXPECT_TRUE(std::holds_alternative<RequestError>(result)) << "the request was taken";
  return std::holds_alternative<RequestError>(result) ? std::get<RequestError>(result) : RequestError{0, ""};
}

TEST(SettingsRequest, ChangesOnlyTheFieldsGiven) {
  const ShotSettings current;
  const ShotSettings next = settings_of(settings_request(
      R"({"weights": {"visibility": 25, "occlusion": 2.5}, "rules": {"no_overhead": 1, "no_overhead_max_deg": 45}})", current,
      team_of_three()));
  EXPECT_DOUBLE_EQ(next.weights.visibility, 25.0);
  EXPECT_DOUBLE_EQ(next.weights.occlusion, 2.5);
  EXPECT_DOUBLE_EQ(next.weights.collision, current.weights.collision);
  EXPECT_DOUBLE_EQ(next.rules.no_overhead, 1.0);
  EXPECT_NEAR(next.rules.no_overhead_max_phi, deg_to_rad(45.0), 1e-12);
  EXPECT_EQ(next.pinned_camera, -1);
}

TEST(SettingsRequest, UnknownFieldsAreRefusedByName) {
  const RequestError top = error_of(settings_request(R"({"weight": {}})", {}, team_of_three()));
  EXPECT_EQ(top.status, 400);
  EXPECT_NE(top.message.find("unknown field 'weight'"), std::string::npos) << top.message;
  const RequestError inner = error_of(settings_request(R"({"weights": {"visibilty": 2}})", {}, team_of_three()));
  EXPECT_EQ(inner.status, 400);
  EXPECT_NE(inner.message.find("'visibilty' in weights"), std::string::npos) << inner.message;
  EXPECT_NE(inner.message.find("visibility"), std::string::npos) << "the known names are listed: " << inner.message;
}

TEST(SettingsRequest, OutOfRangeValuesAreRefused) {
  for (const char* body : {R"({"weights": {"visibility": -1}})", R"({"weights": {"prior": 1e9}})",
                           R"({"rules": {"distance": 0.05}})", R"({"rules": {"no_overhead_max_deg": 120}})"}) {
    const RequestError error = error_of(settings_request(body, {}, team_of_three()));
    EXPECT_EQ(error.status, 422) << body << ": " << error.message;
  }
}

TEST(SettingsRequest, MalformedBodiesAreRefused) {
  for (const char* body : {"", "not json", "[1, 2]", R"({"weights": 3})", R"({"weights": {"visibility": "high"}})",
                           R"({"rules": {"action_line_side": "up"}})"}) {
    EXPECT_EQ(error_of(settings_request(body, {}, team_of_three())).status, 400) << body;
  }
}

TEST(SettingsRequest, OversizedBodiesAreRefusedUnread) {
  const std::string body = R"({"weights": {"visibility": 1}, "pad": ")" + std::string(kMaxRequestBody, ' ') + "\"}";
  EXPECT_EQ(error_of(settings_request(body, {}, team_of_three())).status, 413);
}

TEST(SettingsRequest, TheActionLineNeedsAHeadingLattice) {
  const char* body = R"({"rules": {"action_line": 2, "action_line_side": "right"}})";
  const RequestError error = error_of(settings_request(body, {}, team_of_three(false)));
  EXPECT_EQ(error.status, 422);
  EXPECT_NE(error.message.find("heading"), std::string::npos) << error.message;
  const ShotSettings next = settings_of(settings_request(body, {}, team_of_three(true)));
  EXPECT_DOUBLE_EQ(next.rules.action_line, 2.0);
  EXPECT_EQ(next.rules.action_line_side, -1);
}

TEST(PinRequest, PinsAndReleasesACameraOfTheTeam) {
  const ShotSettings pinned = settings_of(pin_request(R"({"camera": 2})", {}, team_of_three()));
  EXPECT_EQ(pinned.pinned_camera, 2);
  EXPECT_EQ(settings_of(pin_request(R"({"camera": null})", pinned, team_of_three())).pinned_camera, -1);
  EXPECT_EQ(error_of(pin_request(R"({"camera": 3})", {}, team_of_three())).status, 422);
  EXPECT_EQ(error_of(pin_request(R"({"camera": "one"})", {}, team_of_three())).status, 400);
  EXPECT_EQ(error_of(pin_request(R"({"camera": 1, "also": 2})", {}, team_of_three())).status, 400);
}

TEST(LandAllRequest, TakesNoFields) {
  for (const char* body : {"{}", ""}) {
    const auto result = land_all_request(body);
    ASSERT_TRUE(std::holds_alternative<MissionRequest>(result)) << body;
    EXPECT_EQ(std::get<MissionRequest>(result).command, MissionCommandKind::LandAll);
  }
  const auto refused = land_all_request(R"({"drone": 1})");
  ASSERT_TRUE(std::holds_alternative<RequestError>(refused));
  EXPECT_EQ(std::get<RequestError>(refused).status, 400);
}

TEST(ReplayRequest, KeepsWhatItDoesNotNameAndStepsOnlyWhilePaused) {
  const ReplaySteering playing{false, 0.0, 2.0};
  const auto steering_of = [&](const std::string& body) {
    const auto result = replay_request(body, playing);
    EXPECT_TRUE(std::holds_alternative<ReplaySteering>(result)) << body;
    return std::holds_alternative<ReplaySteering>(result) ? std::get<ReplaySteering>(result) : ReplaySteering{};
  };
  const ReplaySteering paused = steering_of(R"({"paused": true})");
  EXPECT_TRUE(paused.paused);
  EXPECT_DOUBLE_EQ(paused.rate, 2.0) << "the rate it did not name stays";
  const ReplaySteering step = steering_of(R"({"paused": true, "step_s": 1})");
  EXPECT_DOUBLE_EQ(step.step_s, 1.0);
  EXPECT_DOUBLE_EQ(steering_of(R"({"rate": 0.5})").step_s, 0.0) << "a step is for its own request only";
  const auto error_of = [&](const std::string& body) {
    const auto result = replay_request(body, playing);
    return std::holds_alternative<RequestError>(result) ? std::get<RequestError>(result) : RequestError{0, ""};
  };
  EXPECT_EQ(error_of(R"({"step_s": 1})").status, 422) << "a step while playing";
  EXPECT_EQ(error_of(R"({"rate": 50})").status, 422);
  EXPECT_EQ(error_of(R"({"rate": 0})").status, 422);
  EXPECT_EQ(error_of(R"({"paused": "yes"})").status, 400);
  EXPECT_EQ(error_of(R"({"seek": 3})").status, 400);
  EXPECT_EQ(error_of("[1]").status, 400);
}

TEST(MissionRequest, NamesACommandAndForOneDroneItsNumber) {
  const auto command_of = [](const std::string& body) {
    const auto result = mission_request(body, team_of_three());
    EXPECT_TRUE(std::holds_alternative<MissionRequest>(result)) << body;
    return std::holds_alternative<MissionRequest>(result) ? std::get<MissionRequest>(result) : MissionRequest{};
  };
  const auto status_of = [](const std::string& body) {
    const auto result = mission_request(body, team_of_three());
    EXPECT_TRUE(std::holds_alternative<RequestError>(result)) << body;
    return std::holds_alternative<RequestError>(result) ? std::get<RequestError>(result).status : 0;
  };
  EXPECT_EQ(command_of(R"({"command": "takeoff"})").command, MissionCommandKind::TakeOff);
  const MissionRequest land = command_of(R"({"command": "land", "drone": 2})");
  EXPECT_EQ(land.command, MissionCommandKind::Land);
  EXPECT_EQ(land.drone, 2);
  EXPECT_EQ(status_of(R"({"command": "dance"})"), 422);
  EXPECT_EQ(status_of(R"({"command": "land", "drone": 3})"), 422);
  EXPECT_EQ(status_of(R"({"command": "land"})"), 400);
  EXPECT_EQ(status_of(R"({"command": "shoot", "drone": 1})"), 400);
  EXPECT_EQ(status_of(R"({"command": "stop", "now": true})"), 400);
  EXPECT_EQ(status_of(R"({"command": 4})"), 400);
  // A click on a person in a camera tile.
  const MissionRequest select = command_of(R"({"command": "select", "drone": 1, "x": 412.5, "y": 230})");
  EXPECT_EQ(select.command, MissionCommandKind::Select);
  EXPECT_EQ(select.drone, 1);
  EXPECT_DOUBLE_EQ(select.x, 412.5);
  EXPECT_DOUBLE_EQ(select.y, 230.0);
  EXPECT_EQ(status_of(R"({"command": "select", "drone": 1, "x": 412.5})"), 400) << "no y";
  EXPECT_EQ(status_of(R"({"command": "select", "drone": 1, "x": -1, "y": 5})"), 422);
  EXPECT_EQ(status_of(R"({"command": "select", "drone": 1, "x": 5, "y": 1e9})"), 422);
  EXPECT_EQ(status_of(R"({"command": "select", "x": 5, "y": 5})"), 400) << "no drone";
  EXPECT_EQ(status_of(R"({"command": "land", "drone": 1, "x": 5, "y": 5})"), 400) << "only select takes a click";
}

TEST(SettingsJson, RoundTripsThroughASettingsRequest) {
  ShotSettings s;
  s.weights.visibility = 7.0;
  s.rules.preferred_distance = 0.5;
  s.rules.distance = 5.5;
  nlohmann::json json = settings_json(s);
  EXPECT_TRUE(json["pinned_camera"].is_null());
  const nlohmann::json body{{"weights", json["weights"]}, {"rules", json["rules"]}};
  const ShotSettings back = settings_of(settings_request(body.dump(), ShotSettings{}, team_of_three()));
  EXPECT_EQ(back.weights, s.weights);
  EXPECT_DOUBLE_EQ(back.rules.distance, 5.5);
  EXPECT_NEAR(back.rules.no_overhead_max_phi, s.rules.no_overhead_max_phi, 1e-12);
}

TEST(ShotSettings, ReplaceTheScenariosPriorsButKeepItsRegions) {
  PlannerConfig config;
  PriorSpec region;
  region.kind = PriorSpec::Kind::Region;
  PriorSpec overhead;
  overhead.kind = PriorSpec::Kind::NoOverhead;
  overhead.weight = 3.0;
  config.priors = {region, overhead};
  ShotSettings settings = shot_settings_of(config);
  EXPECT_DOUBLE_EQ(settings.rules.no_overhead, 3.0);
  settings.rules.no_overhead = 0.0;  // off
  settings.rules.preferred_distance = 2.0;
  const PlannerConfig changed = with_shot_settings(config, settings);
  ASSERT_EQ(changed.priors.size(), 2U);
  EXPECT_EQ(changed.priors[0].kind, PriorSpec::Kind::Region);
  EXPECT_EQ(changed.priors[1].kind, PriorSpec::Kind::PreferredDistance);
  EXPECT_EQ(describe_change(shot_settings_of(config), settings), "rules.no_overhead 3 -> 0, rules.preferred_distance 0 -> 2");
}

TEST(ConsoleHosts, NameTheListenAddressAndOnLoopbackLocalhost) {
  const std::vector<std::string> hosts = console_hosts("127.0.0.1", 8080, {"Base.Local"});
  EXPECT_EQ(hosts, (std::vector<std::string>{"127.0.0.1:8080", "base.local:8080", "localhost:8080"}));
  const std::vector<std::string> field = console_hosts("10.1.2.3", 80, {});
  EXPECT_EQ(field, (std::vector<std::string>{"10.1.2.3", "10.1.2.3:80"})) << "no localhost for a crew network's address";
  const std::vector<std::string> any = console_hosts("0.0.0.0", 9000, {});
  EXPECT_NE(std::find(any.begin(), any.end(), "127.0.0.1:9000"), any.end()) << "a wildcard takes every interface's address";
  EXPECT_EQ(std::find(any.begin(), any.end(), "0.0.0.0:9000"), any.end());
}

TEST(ConsoleHosts, ARequestNamingAnotherSiteIsRefused) {
  const std::vector<std::string> hosts = console_hosts("127.0.0.1", 8080, {});
  const std::string own = "127.0.0.1:8080", own_upper = "LOCALHOST:8080", foreign = "evil.example:8080";
  EXPECT_EQ(check_host_and_origin(&own, nullptr, hosts), std::nullopt);
  EXPECT_EQ(check_host_and_origin(&own_upper, nullptr, hosts), std::nullopt) << "host names are case-insensitive";
  const std::optional<RequestError> rebound = check_host_and_origin(&foreign, nullptr, hosts);
  ASSERT_TRUE(rebound.has_value());
  EXPECT_EQ(rebound->status, 421);
  EXPECT_NE(rebound->message.find("'evil.example:8080'"), std::string::npos) << rebound->message;
  EXPECT_NE(rebound->message.find("--allow-host"), std::string::npos) << rebound->message;
  EXPECT_EQ(check_host_and_origin(nullptr, nullptr, hosts)->status, 421) << "a request without a Host";
  // Host and Origin both naming the other site, as DNS rebinding sends them.
  const std::string foreign_origin = "http://evil.example:8080";
  EXPECT_EQ(check_host_and_origin(&foreign, &foreign_origin, hosts)->status, 421);
  EXPECT_EQ(check_host_and_origin(&own, &foreign_origin, hosts)->status, 403);
  const std::string own_origin = "http://127.0.0.1:8080", null_origin = "null", https_origin = "https://127.0.0.1:8080";
  EXPECT_EQ(check_host_and_origin(&own, &own_origin, hosts), std::nullopt);
  EXPECT_EQ(check_host_and_origin(&own, &null_origin, hosts)->status, 403);
  EXPECT_EQ(check_host_and_origin(&own, &https_origin, hosts)->status, 403);
}

}  // namespace
}  // namespace cinemesh::ground
