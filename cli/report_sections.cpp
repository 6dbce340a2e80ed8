#include "report_sections.hpp"

#include <fmt/format.h>

namespace cinemesh::cli {

void write_mission_section(std::ostream& r, const nlohmann::json& mission) {
  if (!mission.is_object()) return;
  r << "\n## The mission\n\n| phase | from (flight clock) | decided by | why |\n|---|---|---|---|\n";
  for (const auto& p : mission.value("phases", nlohmann::json::array())) {
    r << fmt::format("| {} | {:.2f} s | {} | {} |\n", p.value("phase", "?"), p.value("at_s", 0.0), p.value("decided_by", "?"),
                     p.value("reason", ""));
  }
  if (const auto commands = mission.value("commands", nlohmann::json::array()); !commands.empty()) {
    r << "\n| operator command | at | sent by | | outcome |\n|---|---|---|---|---|\n";
    for (const auto& c : commands) {
      const int drone = c.value("drone", -1);
      r << fmt::format("| {}{} | {:.2f} s | {} | {} | {} |\n", c.value("command", "?"), drone >= 0 ? fmt::format(" {}", drone) : "",
                       c.value("at_s", 0.0), c.value("sender", "?"), c.value("accepted", false) ? "accepted" : "refused",
                       c.value("outcome", ""));
    }
  }
}

}  // namespace cinemesh::cli
