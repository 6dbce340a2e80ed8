#include "cinemesh/master/planning_world.hpp"

#include <algorithm>

namespace cinemesh {

PlanningWorld::PlanningWorld(OccupancyGrid occupancy, double obstacle_radius)
    : occupancy_(std::move(occupancy)),
      obstacle_radius_(obstacle_radius),
      obstacle_field_(occupancy_within_radius(occupancy_, obstacle_radius)),
      sight_field_(VoxelGrid<std::int8_t>::like(occupancy_)) {
  const VoxelGrid<float> distance = distance_to_occupied(occupancy_);
  const double voxels_per_metre = 1.0 / occupancy_.resolution();
  for (std::size_t i = 0; i < sight_field_.size(); ++i) {
    const float occupied = occupancy_.data()[i];
    const int value = occupied > 0.0F
                          ? occupancy_level(occupied)
                          : -std::clamp(static_cast<int>(distance.data()[i] * voxels_per_metre + 1e-6), 1,
                                        kOccupancyLevels);
    sight_field_.data()[i] = static_cast<std::int8_t>(value);
  }
}

PlanningWorld PlanningWorld::from_scenario(const Scenario& scenario) {
  return PlanningWorld(rasterize(scenario.obstacles, scenario.world.bounds, scenario.world.resolution),
                       scenario.planner.obstacle_radius);
}

AlignedBox PlanningWorld::bounds() const {
  const auto& d = occupancy_.dims();
  return {occupancy_.origin(), occupancy_.origin() + occupancy_.resolution() * Vec3(d[0], d[1], d[2])};
}

std::size_t PlanningWorld::memory_bytes() const {
  return occupancy_.memory_bytes() + obstacle_field_.memory_bytes() + sight_field_.memory_bytes();
}

}  // namespace cinemesh
