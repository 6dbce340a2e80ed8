#pragma once
/// @file
/// The actor-centred spherical lattice of camera positions (paper, Sec. IV-A).
///
/// A cell is (i_theta, i_phi, i_rho): yaw theta around the actor relative to its
/// heading, polar angle phi from the vertical, and distance rho. Its position is
///   p = a + rho * [cos(psi_a + theta) sin(phi), sin(psi_a + theta) sin(phi), cos(phi)],
/// the consistent spherical form (the paper prints cos(phi) in the y row, a typo).

#include "cinemesh/common/actor_script.hpp"
#include "cinemesh/common/planner_config.hpp"
#include "cinemesh/master/lattice_dp.hpp"

#include <array>
#include <vector>

namespace cinemesh {

/// Lattice coordinates of one cell.
struct LatticeCell {
  int theta = 0;  ///< Yaw index, wraps around.
  int phi = 0;    ///< Polar index, 0 = the top ring.
  int rho = 0;    ///< Distance index, 0 = closest.
  bool operator==(const LatticeCell&) const = default;
};

/// The lattice: cell indexing, geometry in the actor's frame and neighbourhoods.
/// Cells are numbered with theta fastest: index = (i_rho * n_phi + i_phi) * n_theta + i_theta.
class SphericalLattice {
 public:
  /// Throws std::invalid_argument for a lattice with no cells or a bad range.
  explicit SphericalLattice(const LatticeConfig& config);

  const LatticeConfig& config() const { return config_; }
  int size() const { return size_; }
  int n_theta() const { return config_.n_theta; }
  int n_phi() const { return config_.n_phi; }
  int n_rho() const { return config_.n_rho; }
  int steps() const { return config_.steps; }

  int index(const LatticeCell& c) const { return (c.rho * n_phi() + c.phi) * n_theta() + c.theta; }
  LatticeCell cell(int index) const;

  double theta(int i_theta) const;  ///< [rad] in [0, 2 pi)
  double phi(int i_phi) const;      ///< [rad]
  double rho(int i_rho) const;      ///< [m]

  /// Offset of cell @p index from the actor, in the actor's frame (heading along +x).
  Vec3 offset(int index) const;
  /// World position of cell @p index around @p actor.
  Vec3 world_position(int index, const ActorState& actor) const;
  /// The cell whose (theta, phi, rho) are nearest to @p point's, seen from @p actor.
  int nearest_cell(const Vec3& point, const ActorState& actor) const;

  /// Unit direction from the actor to cells of ray (i_theta, i_phi), actor frame.
  Vec3 ray_direction(int i_theta, int i_phi) const;

  /// Offsets as separate float arrays (x, y, z), for vectorized cost loops.
  const std::vector<float>& offsets_x() const { return x_; }
  const std::vector<float>& offsets_y() const { return y_; }
  const std::vector<float>& offsets_z() const { return z_; }

  /// The lattice as a grid for LatticeDP: axes (theta, wrapping), phi, rho.
  GridShape shape() const { return {{n_theta(), n_phi(), n_rho()}, {true, false, false}}; }

  /// True when one step may move from @p a to @p b (every index changes by at most the radius; yaw wraps).
  bool are_neighbours(int a, int b) const;
  /// The cells one step can reach from @p index (itself included), in increasing index order.
  std::vector<int> neighbours(int index) const;

 private:
  LatticeConfig config_;
  int size_ = 0;
  std::vector<float> x_, y_, z_;
};

}  // namespace cinemesh
