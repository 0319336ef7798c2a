#pragma once
// Whether the vehicle can fly a primitive: load factor, lift coefficient and required power
// (000 eqs 5-7, corrected; see below) for fixed wings, momentum theory plus parasite power for
// rotorcraft. Each limit is reported as a margin (limit - value) an optimiser can constrain >= 0.

#include <optional>
#include <string>

#include "riskplan/core/vehicle.hpp"
#include "riskplan/primitives/primitive.hpp"
#include "riskplan/primitives/trajectory.hpp"

namespace riskplan {

/// Conditions the primitive is flown in.
struct FlightConditions {
  double altitude_msl_m = 0.0;   ///< highest altitude above sea level on the primitive [m]
  double gravity_mps2 = 9.80665;
};

/// Values and margins of one primitive. Margins are positive when within the limit.
struct PrimitiveFeasibility {
  bool feasible = false;
  std::string reason;            ///< empty when feasible, else names the violated limit(s)
  double air_density_kgpm3 = 0.0;
  double load_factor = 0.0;      ///< n_z = L / W
  std::optional<double> lift_coefficient;   ///< C_L (fixed wing only; absent for hover)
  double power_required_w = 0.0; ///< P_n [W]
  std::optional<double> load_factor_margin;  ///< n_z,max - n_z (fixed wing only)
  std::optional<double> lift_coefficient_margin;  ///< C_L,max - C_L (fixed wing)
  double power_margin_w = 0.0;   ///< P_max - P_n [W]
};

/// Feasibility of one primitive. Never returns NaN: a fixed wing at zero airspeed is infeasible
/// with reason "fixed wing cannot fly at 0 m/s". Throws InputError for an invalid vehicle or
/// primitive.
PrimitiveFeasibility check_feasibility(const Primitive& primitive, const Vehicle& vehicle,
                                       const FlightConditions& conditions = {});

/// Feasibility of each primitive of a trajectory, with the density at each primitive's highest
/// altitude (reference altitude `reference_alt_msl_m` + h).
std::vector<PrimitiveFeasibility> check_feasibility(const Trajectory& trajectory,
                                                    const Vehicle& vehicle,
                                                    double reference_alt_msl_m,
                                                    double gravity_mps2 = 9.80665);

}  // namespace riskplan
