#include "cinemesh/common/scenario.hpp"

#include <stdexcept>
#include <system_error>

namespace cinemesh {
namespace {

std::filesystem::path shipped_scenario_dir() { return shipped_path("scenarios", CINEMESH_SCENARIO_DIR); }

}  // namespace

std::filesystem::path shipped_path(const std::filesystem::path& installed, const std::filesystem::path& in_source_tree) {
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    std::filesystem::path beside = exe.parent_path().parent_path() / "share" / "cinemesh" / installed;
    if (std::filesystem::exists(beside, error)) return beside;
  }
  return in_source_tree;
}

std::filesystem::path resolve_scenario(const std::string& name_or_path) {
  std::filesystem::path given(name_or_path);
  if (std::filesystem::exists(given)) return given;
  if (!given.has_parent_path() && !given.has_extension()) {
    const std::filesystem::path dir = shipped_scenario_dir();
    std::filesystem::path shipped = dir / (name_or_path + ".yaml");
    if (std::filesystem::exists(shipped)) return shipped;
    throw std::runtime_error("no scenario file '" + name_or_path + "' and no shipped scenario of that name in " +
                             dir.string());
  }
  throw std::runtime_error("no scenario file '" + name_or_path + "'");
}

}  // namespace cinemesh
