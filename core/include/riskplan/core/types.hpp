#pragma once
// Basic vector types and physical constants. Frames: local North-East-Down (NED) with the origin
// at the mission reference point; x north, y east, z down, so altitude h = -z (DESIGN.md).

#include <Eigen/Core>

namespace riskplan {

using Vec2 = Eigen::Vector2d;  ///< (north_m, east_m) in the local horizontal plane.
using Vec3 = Eigen::Vector3d;  ///< (north_m, east_m, down_m) in local NED.

/// Standard gravity [m/s^2]; models that take a gravity parameter default to it.
inline constexpr double kStandardGravity_mps2 = 9.80665;
/// ISA sea-level air density [kg/m^3].
inline constexpr double kSeaLevelDensity_kgpm3 = 1.225;
inline constexpr double kPi = 3.14159265358979323846;

/// Degrees to radians.
constexpr double deg_to_rad(double deg) {
  return deg * kPi / 180.0;
}
/// Radians to degrees.
constexpr double rad_to_deg(double rad) {
  return rad * 180.0 / kPi;
}

/// Wraps an angle to (-pi, pi] [rad].
double wrap_pi(double angle_rad);
/// Wraps an angle to [0, 2 pi) [rad].
double wrap_two_pi(double angle_rad);

}  // namespace riskplan
