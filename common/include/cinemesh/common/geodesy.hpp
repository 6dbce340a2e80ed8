#pragma once
/// @file
/// GPS (WGS-84 latitude/longitude) to the local ENU frame of a shoot and back.
/// A Bebop reports its position as GPS; the planners work in metres around the
/// shoot's origin. A local tangent plane (equirectangular) is exact to a few
/// centimetres over the few hundred metres of a film set.

#include "cinemesh/common/geometry.hpp"

#include <cmath>
#include <numbers>

namespace cinemesh {

/// The geodetic point that is the ENU origin of a shoot.
struct GeoOrigin {
  double latitude = 48.8787;   ///< Degrees north (default: Parrot's home town, Paris).
  double longitude = 2.3677;   ///< Degrees east.
  double altitude = 0.0;       ///< Metres above the ellipsoid at ENU z = 0.
};

/// Metres per degree of latitude and of longitude at the origin (WGS-84 radii of curvature).
inline Vec2 metres_per_degree(const GeoOrigin& origin) {
  constexpr double a = 6378137.0;                // equatorial radius
  constexpr double e2 = 6.69437999014e-3;        // first eccentricity squared
  const double phi = deg_to_rad(origin.latitude);
  const double w = std::sqrt(1.0 - e2 * std::sin(phi) * std::sin(phi));
  const double meridian = a * (1.0 - e2) / (w * w * w);
  const double normal = a / w;
  return {deg_to_rad(1.0) * meridian, deg_to_rad(1.0) * normal * std::cos(phi)};
}

/// ENU metres of a GPS fix.
inline Vec3 gps_to_local(const GeoOrigin& origin, double latitude, double longitude, double altitude) {
  const Vec2 scale = metres_per_degree(origin);
  return {(longitude - origin.longitude) * scale.y(), (latitude - origin.latitude) * scale.x(),
          altitude - origin.altitude};
}

/// The GPS fix (latitude, longitude, altitude) of an ENU point.
inline Vec3 local_to_gps(const GeoOrigin& origin, const Vec3& local) {
  const Vec2 scale = metres_per_degree(origin);
  return {origin.latitude + local.y() / scale.x(), origin.longitude + local.x() / scale.y(),
          origin.altitude + local.z()};
}

}  // namespace cinemesh
