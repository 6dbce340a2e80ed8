#include "commands.hpp"

#include <stdexcept>

namespace cinemesh::cli {

std::filesystem::path resolve_scenario(const std::string& name_or_path) {
  std::filesystem::path given(name_or_path);
  if (std::filesystem::exists(given)) return given;
  if (!given.has_parent_path() && !given.has_extension()) {
    std::filesystem::path shipped = std::filesystem::path(CINEMESH_SCENARIO_DIR) / (name_or_path + ".yaml");
    if (std::filesystem::exists(shipped)) return shipped;
    throw std::runtime_error("no scenario file '" + name_or_path + "' and no shipped scenario of that name in " +
                             std::string(CINEMESH_SCENARIO_DIR));
  }
  throw std::runtime_error("no scenario file '" + name_or_path + "'");
}

}  // namespace cinemesh::cli
