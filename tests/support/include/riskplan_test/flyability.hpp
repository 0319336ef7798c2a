#pragma once
// The one independent flyability checker of the tests (issue 11 part 5, "Must show"): it reads
// only the primitives and the limits, with its own arithmetic, never the planner's library,
// constraint or margins code. Power comes from the vehicle model (check_feasibility), the one
// physical model the planner and the checker must share.

#include <string>
#include <vector>

#include "riskplan/core/vehicle.hpp"
#include "riskplan/primitives/primitive.hpp"
#include "riskplan/primitives/trajectory.hpp"

namespace riskplan::test {

/// The limits a route is checked against (the `planning:` keys; the airspeed band resolved).
struct FlyabilityLimits {
  double min_airspeed_mps = 0.0;
  double max_airspeed_mps = 0.0;
  double power_reserve_fraction = 0.2;
  double max_bank_deg = 30.0;
  double max_roll_rate_deg_s = 30.0;
  double max_accel_mps2 = 1.5;
  double min_primitive_s = 2.0;
};

/// Every violation of the primitives, one line each ("primitive 3: bank 31.2 deg above 30");
/// empty when the route is flyable. Rules: each duration >= min_primitive_s; airspeed in the
/// band (hover V = 0 allowed for rotorcraft); the vehicle feasible (check_feasibility at the
/// density of each primitive's highest altitude) with power <= (1 - reserve) max_power_w;
/// fixed wings |atan(V chidot / g)| <= max_bank_deg; between consecutive primitives (and from
/// wings level into the first) |bank step| <= max_roll_rate * min(d_i, d_i+1, 1 s) and
/// |V step| <= max_accel * min(d_i, d_i+1). Rounding of 1e-9 relative is allowed.
std::vector<std::string> check_flyability(const std::vector<Primitive>& primitives,
                                          double start_altitude_m, const Vehicle& vehicle,
                                          const FlyabilityLimits& limits,
                                          double reference_alt_msl_m,
                                          double gravity_mps2 = 9.80665);

/// The same for a trajectory: its primitives, from its start altitude (-z of the start).
std::vector<std::string> check_flyability(const Trajectory& trajectory, const Vehicle& vehicle,
                                          const FlyabilityLimits& limits,
                                          double reference_alt_msl_m,
                                          double gravity_mps2 = 9.80665);

}  // namespace riskplan::test
