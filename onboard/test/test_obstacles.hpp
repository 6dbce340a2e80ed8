#pragma once
// Obstacles for the onboard tests.

#include "cinemesh/common/obstacles.hpp"

namespace cinemesh::testing {

/// An axis-aligned box of full occupancy.
inline Obstacle box(const Vec3& center, const Vec3& size) {
  return Obstacle{"box", {OrientedBox{center, size / 2.0, 0.0}}, 1.0};
}

}  // namespace cinemesh::testing
