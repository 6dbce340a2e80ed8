#pragma once
// Sections that a bench run's report.md (`cinemesh run`) and a recording's
// (`cinemesh report`) share, from the same metrics.json keys.

#include <nlohmann/json.hpp>

#include <ostream>

namespace cinemesh::cli {

/// "## The mission": its phases (phase, from, decided by, why) and the operator's
/// commands, from metrics["mission"] ({"phases": [...], "commands": [...]}); nothing
/// when @p mission is not an object.
void write_mission_section(std::ostream& r, const nlohmann::json& mission);

}  // namespace cinemesh::cli
