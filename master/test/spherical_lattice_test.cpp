#include "cinemesh/master/spherical_lattice.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace cinemesh {
namespace {

TEST(SphericalLattice, DefaultsAreThePapersLattice) {
  const SphericalLattice lattice{LatticeConfig{}};
  EXPECT_EQ(lattice.size(), 576);
  EXPECT_DOUBLE_EQ(lattice.rho(0), 2.0);
  EXPECT_DOUBLE_EQ(lattice.rho(5), 7.0);
  EXPECT_DOUBLE_EQ(lattice.phi(5), std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(lattice.theta(4), std::numbers::pi / 2);
}

TEST(SphericalLattice, PositionsUseTheConsistentSphericalForm) {
  const SphericalLattice lattice{LatticeConfig{}};
  ActorState actor;
  actor.position = Vec3(1.0, 2.0, 0.9);
  actor.heading = std::numbers::pi / 2;  // facing north
  // theta = 0 is in front of the actor; phi index 3 = 54 degrees from the vertical; rho 4 m.
  const int cell = lattice.index({0, 3, 2});
  const double phi = lattice.phi(3);
  const Vec3 expected = actor.position + 4.0 * Vec3(0.0, std::sin(phi), std::cos(phi));
  EXPECT_LT((lattice.world_position(cell, actor) - expected).norm(), 1e-12);
  EXPECT_NEAR((lattice.world_position(cell, actor) - actor.position).norm(), 4.0, 1e-12);
}

TEST(SphericalLattice, NearestCellInvertsWorldPosition) {
  const SphericalLattice lattice{LatticeConfig{}};
  ActorState actor;
  actor.position = Vec3(-3.0, 5.0, 0.9);
  actor.heading = 0.7;
  for (int cell = 0; cell < lattice.size(); ++cell) {
    const LatticeCell c = lattice.cell(cell);
    if (c.phi == 0) continue;  // overhead: every yaw is the same point
    EXPECT_EQ(lattice.nearest_cell(lattice.world_position(cell, actor), actor), cell);
  }
}

TEST(SphericalLattice, NeighboursWrapInYawOnly) {
  LatticeConfig config;
  const SphericalLattice lattice(config);
  const int corner = lattice.index({0, 0, 0});
  const auto n = lattice.neighbours(corner);
  EXPECT_EQ(n.size(), 3U * 2U * 2U);
  EXPECT_TRUE(lattice.are_neighbours(corner, lattice.index({15, 1, 1})));
  EXPECT_FALSE(lattice.are_neighbours(corner, lattice.index({2, 0, 0})));
  EXPECT_FALSE(lattice.are_neighbours(corner, lattice.index({0, 2, 0})));
  for (int a = 0; a < lattice.size(); ++a) {
    for (int b : lattice.neighbours(a)) EXPECT_TRUE(lattice.are_neighbours(b, a));
  }
  config.neighbour_radius = 2;
  EXPECT_EQ(SphericalLattice(config).neighbours(lattice.index({5, 3, 3})).size(), 5U * 5U * 5U);
}

TEST(SphericalLattice, RejectsEmptyLattices) {
  LatticeConfig config;
  config.n_rho = 0;
  EXPECT_THROW(SphericalLattice{config}, std::invalid_argument);
}

}  // namespace
}  // namespace cinemesh
