#include "cinemesh/master/planning_world.hpp"

namespace cinemesh {

PlanningWorld::PlanningWorld(OccupancyGrid occupancy, double obstacle_radius)
    : occupancy_(std::move(occupancy)),
      obstacle_radius_(obstacle_radius),
      obstacle_field_(occupancy_within_radius(occupancy_, obstacle_radius)),
      free_distance_(distance_to_occupied(occupancy_)) {}

PlanningWorld PlanningWorld::from_scenario(const Scenario& scenario) {
  return PlanningWorld(rasterize(scenario.obstacles, scenario.world.bounds, scenario.world.resolution),
                       scenario.planner.obstacle_radius);
}

AlignedBox PlanningWorld::bounds() const {
  const auto& d = occupancy_.dims();
  return {occupancy_.origin(), occupancy_.origin() + occupancy_.resolution() * Vec3(d[0], d[1], d[2])};
}

std::size_t PlanningWorld::memory_bytes() const {
  return occupancy_.memory_bytes() + obstacle_field_.memory_bytes() + free_distance_.memory_bytes();
}

}  // namespace cinemesh
