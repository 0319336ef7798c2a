#pragma once
// Flyability limits of a planned route (issue 11 part 5): the `planning:` keys a pilot sets. The
// lattice enforces them on its moves and the NLP as constraints; neither may bypass them.

#include "riskplan/primitives/primitive.hpp"

namespace riskplan {

/// Limits a planned route must respect. Units in the names; defaults a pilot would accept.
struct FlightLimits {
  /// Lowest airspeed a primitive may fly [m/s], >= 0; 0: from the vehicle (its feasibility
  /// envelope: stall speed, or hover for a rotorcraft).
  double min_airspeed_mps = 0.0;
  /// Highest airspeed a primitive may fly [m/s], >= 0; 0: from the vehicle (power-limited top
  /// speed, or the rotorcraft's max_speed_mps).
  double max_airspeed_mps = 0.0;
  /// Share of the vehicle's maximum power kept in reserve, in [0, 1): power <= (1 - f) * max.
  double power_reserve_fraction = 0.2;
  /// Largest bank angle of a fixed wing [deg], in (0, 90); bank = atan(V * chidot / g).
  double max_bank_deg = 30.0;
  /// Largest roll rate [deg/s], > 0. Bounds the bank change between consecutive primitives:
  /// |bank_(i+1) - bank_i| <= max_roll_rate_deg_s * min(duration_i, duration_(i+1), 1 s)
  /// (the roll is flown within the shorter neighbour, at most a 1 s transition).
  double max_roll_rate_deg_s = 30.0;
  /// Largest airspeed change rate [m/s^2], > 0. Bounds the airspeed step between consecutive
  /// primitives: |V_(i+1) - V_i| <= max_accel_mps2 * min(duration_i, duration_(i+1)).
  double max_accel_mps2 = 1.5;
  /// Shortest primitive [s], > 0.
  double min_primitive_s = 2.0;
  /// Largest share of a primitive's impact probability mass that may fall off the map, in
  /// [0, 1], for every event whose footprint fits the map.
  double max_lost_mass_fraction = 0.001;

  /// Throws InputError naming the field (and the value) when a limit is out of its range, or
  /// the airspeed band is empty (min > max, both set).
  void validate() const;
};

/// Relative slack within which a route keeps a limit [-]: the solver's variables and sums of
/// durations round, so a primitive the NLP left on min_primitive_s can come out 2e-16 s short of
/// it. Every judge of the limits uses this one figure (flight_limit_violations, the flight
/// margins, the NLP's start blending, a re-plan's committed state), so that a route one calls
/// legal no other moves or refuses.
inline constexpr double kLimitRoundingRelative = 1e-9;

/// Bank angle of a coordinated turn [rad]: atan(V chidot / g) (000 eq 5, corrected; signed like
/// the turn rate). Zero for V = 0.
double bank_angle_rad(const Primitive& primitive, double gravity_mps2);

/// The planner's bound on |climb rate| [m/s]: `max_climb_rate_mps` when > 0, else a quarter of
/// `cruise_speed_mps`. The lattice's moves (PrimitiveLibraryOptions) and the NLP's variables
/// (TrajectoryProblemOptions) share it, so that a lattice route lies inside the NLP's bounds
/// (before, a re-plan's 58 m layer gap gave a 5.6 m/s descent the NLP refused to start from).
double climb_rate_bound_mps(double max_climb_rate_mps, double cruise_speed_mps);

/// Roll transition time [s] between two consecutive primitives of these durations (see
/// FlightLimits::max_roll_rate_deg_s): min(a, b, 1 s).
double roll_transition_s(double duration_a_s, double duration_b_s);

}  // namespace riskplan
