#include "cinemesh/master/spherical_lattice.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace cinemesh {

SphericalLattice::SphericalLattice(const LatticeConfig& config) : config_(config) {
  if (config.n_theta < 1 || config.n_phi < 1 || config.n_rho < 1) {
    throw std::invalid_argument("lattice needs at least one value per axis");
  }
  if (!(config.rho_min > 0.0) || config.rho_max < config.rho_min) throw std::invalid_argument("bad lattice rho range");
  if (config.phi_min < 0.0 || config.phi_max < config.phi_min) throw std::invalid_argument("bad lattice phi range");
  if (config.steps < 1 || !(config.step_dt > 0.0) || config.neighbour_radius < 1) {
    throw std::invalid_argument("lattice needs steps >= 1, step_dt > 0 and neighbour_radius >= 1");
  }
  size_ = config.n_theta * config.n_phi * config.n_rho;
  x_.resize(size_);
  y_.resize(size_);
  z_.resize(size_);
  for (int i = 0; i < size_; ++i) {
    const Vec3 p = offset(i);
    x_[i] = static_cast<float>(p.x());
    y_[i] = static_cast<float>(p.y());
    z_[i] = static_cast<float>(p.z());
  }
}

LatticeCell SphericalLattice::cell(int index) const {
  LatticeCell c;
  c.theta = index % n_theta();
  c.phi = (index / n_theta()) % n_phi();
  c.rho = index / (n_theta() * n_phi());
  return c;
}

double SphericalLattice::theta(int i_theta) const { return 2.0 * std::numbers::pi * i_theta / n_theta(); }

double SphericalLattice::phi(int i_phi) const {
  if (n_phi() == 1) return config_.phi_min;
  return config_.phi_min + (config_.phi_max - config_.phi_min) * i_phi / (n_phi() - 1);
}

double SphericalLattice::rho(int i_rho) const {
  if (n_rho() == 1) return config_.rho_min;
  return config_.rho_min + (config_.rho_max - config_.rho_min) * i_rho / (n_rho() - 1);
}

Vec3 SphericalLattice::ray_direction(int i_theta, int i_phi) const {
  const double t = theta(i_theta);
  const double p = phi(i_phi);
  return {std::cos(t) * std::sin(p), std::sin(t) * std::sin(p), std::cos(p)};
}

Vec3 SphericalLattice::offset(int index) const {
  const LatticeCell c = cell(index);
  return rho(c.rho) * ray_direction(c.theta, c.phi);
}

Vec3 SphericalLattice::world_position(int index, const ActorState& actor) const {
  return actor.position + rotate_yaw(offset(index), actor.heading);
}

namespace {
int nearest_step(double value, double from, double to, int count) {
  if (count == 1 || to <= from) return 0;
  const double step = (to - from) / (count - 1);
  return std::clamp(static_cast<int>(std::lround((value - from) / step)), 0, count - 1);
}
}  // namespace

int SphericalLattice::nearest_cell(const Vec3& point, const ActorState& actor) const {
  const Vec3 local = rotate_yaw(point - actor.position, -actor.heading);
  const double distance = local.norm();
  const double horizontal = std::hypot(local.x(), local.y());
  double yaw = std::atan2(local.y(), local.x());
  if (yaw < 0.0) yaw += 2.0 * std::numbers::pi;
  const double polar = std::atan2(horizontal, local.z());
  LatticeCell c;
  c.theta = static_cast<int>(std::lround(yaw / (2.0 * std::numbers::pi) * n_theta())) % n_theta();
  c.phi = nearest_step(polar, config_.phi_min, config_.phi_max, n_phi());
  c.rho = nearest_step(distance, config_.rho_min, config_.rho_max, n_rho());
  return index(c);
}

bool SphericalLattice::are_neighbours(int a, int b) const {
  const LatticeCell ca = cell(a);
  const LatticeCell cb = cell(b);
  const int r = config_.neighbour_radius;
  const int dt = std::abs(ca.theta - cb.theta);
  const int wrapped = std::min(dt, n_theta() - dt);
  return wrapped <= r && std::abs(ca.phi - cb.phi) <= r && std::abs(ca.rho - cb.rho) <= r;
}

std::vector<int> SphericalLattice::neighbours(int index) const {
  const LatticeCell c = cell(index);
  const int r = config_.neighbour_radius;
  std::vector<int> out;
  for (int rho_i = std::max(0, c.rho - r); rho_i <= std::min(n_rho() - 1, c.rho + r); ++rho_i) {
    for (int phi_i = std::max(0, c.phi - r); phi_i <= std::min(n_phi() - 1, c.phi + r); ++phi_i) {
      for (int d = -r; d <= r; ++d) {
        const int theta_i = ((c.theta + d) % n_theta() + n_theta()) % n_theta();
        out.push_back(this->index({theta_i, phi_i, rho_i}));
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace cinemesh
