#include "cinemesh/common/mission.hpp"

#include <array>

namespace cinemesh {
namespace {

constexpr std::array<const char*, kMissionPhaseCount> kPhaseNames{"preflight", "takeoff", "climb", "shoot",
                                                                   "hold",      "return",  "land",  "done"};
constexpr std::array<const char*, kMissionCommandCount> kCommandNames{"takeoff",  "shoot", "stop",     "hold",
                                                                      "land-all", "land",  "emergency", "select"};
constexpr std::array<const char*, 3> kOrderNames{"fly", "land", "emergency"};

}  // namespace

const char* to_string(MissionPhase phase) { return kPhaseNames[static_cast<std::size_t>(phase)]; }

std::optional<MissionPhase> mission_phase_of(int number) {
  if (number < 0 || number >= kMissionPhaseCount) return std::nullopt;
  return static_cast<MissionPhase>(number);
}

bool airborne(MissionPhase phase) {
  return phase == MissionPhase::TakeOff || phase == MissionPhase::Climb || phase == MissionPhase::Shoot ||
         phase == MissionPhase::Hold || phase == MissionPhase::Return || phase == MissionPhase::Land;
}

const char* to_string(MissionCommandKind kind) { return kCommandNames[static_cast<std::size_t>(kind)]; }

std::optional<MissionCommandKind> mission_command_named(std::string_view name) {
  for (std::size_t k = 0; k < kCommandNames.size(); ++k) {
    if (name == kCommandNames[k]) return static_cast<MissionCommandKind>(k);
  }
  return std::nullopt;
}

std::optional<MissionCommandKind> mission_command_of(int number) {
  if (number < 0 || number >= kMissionCommandCount) return std::nullopt;
  return static_cast<MissionCommandKind>(number);
}

bool names_a_drone(MissionCommandKind kind) {
  return kind == MissionCommandKind::Land || kind == MissionCommandKind::Emergency || kind == MissionCommandKind::Select;
}

const char* to_string(DroneOrder order) { return kOrderNames[static_cast<std::size_t>(order)]; }

std::optional<DroneOrder> drone_order_of(int number) {
  if (number < 0 || number >= static_cast<int>(kOrderNames.size())) return std::nullopt;
  return static_cast<DroneOrder>(number);
}

}  // namespace cinemesh
