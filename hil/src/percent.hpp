#pragma once
// The bench's and the film's share of frames, in percent (0 of nothing).

#include <cstdint>

namespace cinemesh::hil {

inline double percent(std::uint64_t part, std::uint64_t whole) {
  return whole == 0 ? 0.0 : 100.0 * static_cast<double>(part) / static_cast<double>(whole);
}

}  // namespace cinemesh::hil
