#pragma once
// Vehicle descriptions: performance data for the feasibility limits of 000 (eqs 5-7) and the
// descent parameters of 001 (Table 2), 003 (Table I) and 004 (Table 2).

#include <filesystem>
#include <string>
#include <vector>

#include "riskplan/core/random.hpp"

namespace riskplan {

enum class VehicleType { fixed_wing, rotorcraft };

/// "fixed_wing" / "rotorcraft".
std::string to_string(VehicleType type);

/// Fixed-wing performance with a parabolic polar C_D = C_D0 + K C_L^2 (000 eqs 5-7).
struct FixedWingParams {
  double wing_area_m2 = 0.0;     ///< S, > 0
  double wing_span_m = 0.0;      ///< b, > 0
  double cd0 = 0.0;              ///< parasite drag coefficient C_D0, >= 0
  double induced_drag_k = 0.0;   ///< induced drag factor K, >= 0
  double cl_max = 0.0;           ///< maximum lift coefficient, > 0
  double load_factor_max = 0.0;  ///< structural limit n_z,max, >= 1
  bool operator==(const FixedWingParams&) const = default;
};

/// Rotorcraft performance for momentum theory plus parasite power.
struct RotorcraftParams {
  double rotor_radius_m = 0.0;         ///< radius of one rotor [m], > 0
  int rotor_count = 0;                 ///< number of rotors, >= 1
  double induced_power_factor = 1.15;  ///< kappa, induced power over ideal momentum power, >= 1
  double parasite_drag_area_m2 = 0.0;  ///< f = C_D A of the body in forward flight [m^2], >= 0
  double max_speed_mps = 0.0;          ///< top airspeed [m/s], > 0 (001: U(0, v_max))
  bool operator==(const RotorcraftParams&) const = default;
};

/// What the descent and harm models need (001 Table 2, 003 Table I, 004 Table 2).
struct DescentParams {
  double frontal_area_m2 = 0.0;             ///< area for drag in ballistic descent, > 0
  Distribution ballistic_drag_coef;         ///< C_D in ballistic descent, mean > 0
  Distribution initial_speed_mps;           ///< horizontal speed at failure, mean >= 0
  Distribution initial_vertical_speed_mps;  ///< vertical speed at failure, down positive
  double glide_speed_mps = 0.0;             ///< uncontrolled glide speed, > 0
  Distribution glide_ratio;                 ///< glide ratio L/D, mean > 0
  double parachute_area_m2 = 0.0;           ///< A_p, >= 0 (0: no parachute)
  Distribution parachute_drag_coef;         ///< C_d,p, mean > 0 when A_p > 0
  double parachute_deploy_delay_s = 0.0;    ///< time from failure to open canopy, >= 0
  double impact_area_ballistic_m2 = 0.0;    ///< area hitting a person, ballistic (004), >= 0
  double impact_area_glide_m2 = 0.0;        ///< area hitting a person, glide/flyaway, >= 0
  double characteristic_radius_m = 0.0;     ///< half span or rotor-tip radius, >= 0 (001)
  bool operator==(const DescentParams&) const = default;
};

/// A vehicle. Exactly one of fixed_wing / rotorcraft is meaningful, chosen by `type`.
struct Vehicle {
  std::string name;
  VehicleType type = VehicleType::fixed_wing;
  double mass_kg = 0.0;           ///< take-off mass, > 0
  double max_power_w = 0.0;       ///< maximum power available for flight [W], > 0
  double cruise_speed_mps = 0.0;  ///< nominal airspeed [m/s], > 0
  double endurance_s = 0.0;       ///< maximum flight time [s], >= 0 (0: unknown)
  FixedWingParams fixed_wing;
  RotorcraftParams rotorcraft;
  DescentParams descent;
  /// Free text, e.g. which values are assumptions and where the others come from.
  std::string notes;

  /// Weight [N] under gravity g [m/s^2].
  double weight_n(double gravity_mps2) const { return mass_kg * gravity_mps2; }

  /// Throws InputError naming the vehicle and every field outside its documented range, in one
  /// message ("vehicle 'Talon': fixed_wing.wing_area_m2 must be > 0, got 0; ..."). Only the
  /// parameter block of `type` is checked; a rotorcraft's cruise speed must not exceed its
  /// max_speed_mps. Distributions go through Distribution::validate, and a uniform one may not
  /// reach below 0.
  void validate() const;
  bool operator==(const Vehicle&) const = default;
};

}  // namespace riskplan
