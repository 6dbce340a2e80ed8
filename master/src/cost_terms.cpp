#include "cinemesh/master/cost_terms.hpp"

#include <cmath>
#include <numbers>

namespace cinemesh {

double prior_cost(const SphericalLattice& lattice, int index, const std::vector<PriorSpec>& priors) {
  const LatticeCell cell = lattice.cell(index);
  const double theta = lattice.theta(cell.theta);
  const double phi = lattice.phi(cell.phi);
  const double rho = lattice.rho(cell.rho);
  double total = 0.0;
  for (const PriorSpec& prior : priors) {
    double cost = 0.0;
    switch (prior.kind) {
      case PriorSpec::Kind::NoOverhead:
        cost = phi < prior.max_phi ? 1.0 - phi / prior.max_phi : 0.0;
        break;
      case PriorSpec::Kind::ActionLine:
        // The actor moves along +x of its frame: sin(theta) > 0 is its left side.
        cost = std::sin(theta) * prior.side < -1e-9 ? 1.0 : 0.0;
        break;
      case PriorSpec::Kind::PreferredDistance: {
        const double span = lattice.config().rho_max - lattice.config().rho_min;
        cost = span > 0.0 ? std::min(1.0, std::abs(rho - prior.distance) / span) : 0.0;
        break;
      }
      case PriorSpec::Kind::Region: {
        // Yaw ranges may be given in (-180, 180]: compare on the wrapped difference.
        const double width = prior.theta_to - prior.theta_from;
        double from_start = std::fmod(theta - prior.theta_from, 2.0 * std::numbers::pi);
        if (from_start < 0.0) from_start += 2.0 * std::numbers::pi;
        const bool in_theta = width >= 2.0 * std::numbers::pi - 1e-9 || from_start <= width + 1e-9;
        const bool in_phi = phi >= prior.phi_from - 1e-9 && phi <= prior.phi_to + 1e-9;
        const bool in_rho = rho >= prior.rho_from - 1e-9 && rho <= prior.rho_to + 1e-9;
        cost = in_theta && in_phi && in_rho ? 1.0 : 0.0;
        break;
      }
    }
    total += prior.weight * cost;
  }
  return total;
}

}  // namespace cinemesh
