#pragma once
/// @file
/// A team's name: every node of one team takes the same (`--team`), and a team's
/// topics travel in its own DDS partition (dds::team_partition).

#include <string>

namespace cinemesh {

/// A team's name when none is given: nodes started by hand without one are one team.
/// `cinemesh run` gives each run a team of its own.
inline constexpr const char* kDefaultTeam = "cinemesh";

/// Empty when @p team is a team name (1..32 of letters, digits, '-', '_'), else why not.
inline std::string check_team_name(const std::string& team) {
  const bool ok = !team.empty() && team.size() <= 32 &&
                  team.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_") == std::string::npos;
  return ok ? std::string() : "a team name: 1..32 letters, digits, '-' or '_'";
}

}  // namespace cinemesh
