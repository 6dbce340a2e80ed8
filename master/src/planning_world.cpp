#include "cinemesh/master/planning_world.hpp"

#include "cinemesh/master/cost_terms.hpp"

#include <algorithm>
#include <cmath>

namespace cinemesh {

SightField::SightField(const OccupancyGrid& occupancy) {
  const auto& dims = occupancy.dims();
  bricks_x_ = static_cast<std::size_t>((dims[0] + 3) / 4);
  bricks_y_ = static_cast<std::size_t>((dims[1] + 3) / 4);
  const auto bricks_z = static_cast<std::size_t>((dims[2] + 3) / 4);
  data_.assign(bricks_x_ * bricks_y_ * bricks_z * 64, static_cast<std::int8_t>(-kOccupancyLevels));
  const VoxelGrid<float> distance = distance_to_occupied(occupancy);
  const double voxels_per_metre = 1.0 / occupancy.resolution();
  for (int k = 0; k < dims[2]; ++k) {
    for (int j = 0; j < dims[1]; ++j) {
      for (int i = 0; i < dims[0]; ++i) {
        const float occupied = occupancy.at(i, j, k);
        const int value =
            occupied > 0.0F ? occupancy_level(occupied)
                            : -std::clamp(static_cast<int>(distance.at(i, j, k) * voxels_per_metre + 1e-6), 1,
                                          kOccupancyLevels);
        const std::size_t brick =
            (static_cast<std::size_t>(k >> 2) * bricks_y_ + static_cast<std::size_t>(j >> 2)) * bricks_x_ +
            static_cast<std::size_t>(i >> 2);
        data_[brick * 64 + static_cast<std::size_t>(((k & 3) << 4) | ((j & 3) << 2) | (i & 3))] =
            static_cast<std::int8_t>(value);
      }
    }
  }
}

PlanningWorld::PlanningWorld(OccupancyGrid occupancy, double obstacle_radius)
    : occupancy_(std::move(occupancy)),
      obstacle_radius_(obstacle_radius),
      obstacle_field_(occupancy_within_radius(occupancy_, obstacle_radius)),
      sight_field_(occupancy_) {}

PlanningWorld PlanningWorld::from_scenario(const Scenario& scenario) {
  return PlanningWorld(rasterize(scenario.obstacles, scenario.world.bounds, scenario.world.resolution),
                       scenario.planner.obstacle_radius);
}

AlignedBox PlanningWorld::bounds() const {
  const auto& d = occupancy_.dims();
  return {occupancy_.origin(), occupancy_.origin() + occupancy_.resolution() * Vec3(d[0], d[1], d[2])};
}

bool PlanningWorld::crosses_no_fly(const Vec3& from, const Vec3& to) const {
  const double length = (to - from).norm();
  const int samples = 1 + static_cast<int>(std::ceil(2.0 * length / occupancy_.resolution()));
  bool out = false;  // left the no-fly voxels a drone may start in (a grazed wall's rasterized edge)
  for (int k = 0; k <= samples; ++k) {
    const auto v = occupancy_.voxel_of(from + (to - from) * (static_cast<double>(k) / samples));
    const bool no_fly = v && is_no_fly_sight(sight_field_.at((*v)[0], (*v)[1], (*v)[2]));
    if (no_fly && out) return true;
    out = out || !no_fly;
  }
  return false;
}

std::size_t PlanningWorld::memory_bytes() const {
  return occupancy_.memory_bytes() + obstacle_field_.memory_bytes() + sight_field_.memory_bytes();
}

}  // namespace cinemesh
