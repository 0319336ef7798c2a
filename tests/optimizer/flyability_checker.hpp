#pragma once
// An independent flyability checker for the tests (issue 11 part 5): from the returned
// primitives only, with its own arithmetic (not the planner's constraint code), it lists every
// primitive that is too short, banks too far, rolls or accelerates too fast between neighbours,
// or needs more than the power left after the reserve. Power comes from the vehicle model
// (check_feasibility), the one physical model both the planner and the checker must share.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "riskplan/core/vehicle.hpp"
#include "riskplan/primitives/feasibility.hpp"
#include "riskplan/primitives/trajectory.hpp"

namespace riskplan::test {

struct FlyabilityLimits {
  double min_primitive_s = 2.0;
  double max_bank_deg = 30.0;
  double max_roll_rate_deg_s = 30.0;  // over min(neighbour durations, 1 s)
  double max_accel_mps2 = 1.5;        // over min(neighbour durations)
  double power_reserve_fraction = 0.2;
};

/// Every broken limit, one line each; empty when the trajectory is flyable.
inline std::vector<std::string> flyability_problems(const Trajectory& t, const Vehicle& vehicle,
                                                    double reference_alt_msl_m,
                                                    const FlyabilityLimits& lim) {
  constexpr double kG = 9.80665;
  constexpr double kRad2Deg = 57.29577951308232;
  // Relative slack for the solver's rounding (its constraints keep 1e-3 of every limit).
  constexpr double kSlack = 1e-6;
  std::vector<std::string> out;
  const auto feas = check_feasibility(t, vehicle, reference_alt_msl_m, kG);
  const auto& ps = t.primitives();
  double previous_bank_deg = 0.0;  // the route starts wings level
  for (std::size_t k = 0; k < ps.size(); ++k) {
    const Primitive& p = ps[k];
    const std::string at = "primitive " + std::to_string(k) + ": ";
    if (p.duration_s < lim.min_primitive_s * (1.0 - kSlack))
      out.push_back(at + "duration " + std::to_string(p.duration_s) + " s");
    const bool fixed = vehicle.type == VehicleType::fixed_wing;
    const double bank_deg =
        fixed ? std::atan(p.airspeed_mps * p.turn_rate_radps / kG) * kRad2Deg : 0.0;
    if (std::abs(bank_deg) > lim.max_bank_deg * (1.0 + kSlack))
      out.push_back(at + "bank " + std::to_string(bank_deg) + " deg");
    const double prev_dt = k > 0 ? ps[k - 1].duration_s : p.duration_s;
    const double roll_window = std::min({prev_dt, p.duration_s, 1.0});
    if (fixed && std::abs(bank_deg - previous_bank_deg) >
                     lim.max_roll_rate_deg_s * roll_window * (1.0 + kSlack))
      out.push_back(at + "bank step " + std::to_string(bank_deg - previous_bank_deg) + " deg in " +
                    std::to_string(roll_window) + " s");
    previous_bank_deg = bank_deg;
    if (k > 0) {
      const double dv = std::abs(p.airspeed_mps - ps[k - 1].airspeed_mps);
      if (dv > lim.max_accel_mps2 * std::min(prev_dt, p.duration_s) * (1.0 + kSlack))
        out.push_back(at + "airspeed step " + std::to_string(dv) + " m/s");
    }
    const double available = (1.0 - lim.power_reserve_fraction) * vehicle.max_power_w;
    if (feas[k].power_required_w > available * (1.0 + kSlack))
      out.push_back(at + "power " + std::to_string(feas[k].power_required_w) + " W above " +
                    std::to_string(available) + " W");
  }
  return out;
}

}  // namespace riskplan::test
