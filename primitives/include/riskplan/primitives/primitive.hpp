#pragma once
// The Avanzini motion primitive (000, "Motion Primitives"): a steady helical arc flown at constant
// airspeed V, climb rate hdot = V sin(gamma) and turn rate chidot for a duration dt.

#include <string>

namespace riskplan {

/// One motion primitive. chidot > 0 is a right turn (heading clockwise from north).
/// Hover (V = 0) requires hdot = 0; a vertical climb has V = |hdot|.
struct Primitive {
  double airspeed_mps = 0.0;     ///< V >= 0 [m/s]
  double climb_rate_mps = 0.0;   ///< hdot [m/s], |hdot| <= V; positive up
  double turn_rate_radps = 0.0;  ///< chidot [rad/s]; positive = right turn
  double duration_s = 0.0;       ///< dt > 0 [s]

  /// Throws InputError naming `where` and the field for NaN/inf, negative speed or duration,
  /// or |hdot| > V.
  void validate(const std::string& where = "primitive") const;

  /// Flight path angle gamma = asin(hdot / V) [rad]; 0 for hover. Throws InputError when V is
  /// not finite or |hdot| > V (the other fields are not checked; use validate()).
  double flight_path_angle_rad() const;
  /// Horizontal speed V cos(gamma) = sqrt(V^2 - hdot^2) [m/s]; 0 for hover and vertical flight.
  /// Throws like flight_path_angle_rad().
  double ground_speed_mps() const;
  /// Distance flown through the air, V dt [m].
  double path_length_m() const { return airspeed_mps * duration_s; }
  /// Length of the ground track, V cos(gamma) dt [m].
  double ground_length_m() const { return ground_speed_mps() * duration_s; }
  /// Heading change chidot dt [rad].
  double heading_change_rad() const { return turn_rate_radps * duration_s; }

  bool operator==(const Primitive&) const = default;
};

}  // namespace riskplan
