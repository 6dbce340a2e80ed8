// libFuzzer target: the scenario loader on arbitrary text. Every input either loads or
// is refused with a ScenarioError; nothing else may escape, crash or trip a sanitizer.

#include "cinemesh/common/scenario.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const cinemesh::Scenario scenario = cinemesh::parse_scenario(text, "fuzz.yaml");
    // A scenario that loads must give every drone a start, as the nodes ask for them.
    const auto starts = cinemesh::drone_start_positions(scenario, scenario.drones.count);
    if (starts.size() != static_cast<std::size_t>(scenario.drones.count)) std::abort();
  } catch (const cinemesh::ScenarioError&) {
  }
  return 0;
}
