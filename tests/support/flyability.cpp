#include "riskplan_test/flyability.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "riskplan/primitives/feasibility.hpp"

namespace riskplan::test {
namespace {

constexpr double kDegPerRad = 57.295779513082320876;
// Relative rounding allowed on every comparison: lattice moves land on their points to 1e-9 of
// a spacing, so durations may fall short of a limit by that much.
constexpr double kRel = 1e-9;

bool above(double value, double limit) {
  return value > limit + kRel * std::max(1.0, std::abs(limit));
}

}  // namespace

std::vector<std::string> check_flyability(const std::vector<Primitive>& ps, double altitude_m,
                                          const Vehicle& vehicle, const FlyabilityLimits& lim,
                                          double reference_alt_msl_m, double g) {
  std::vector<std::string> out;
  auto say = [&](std::size_t i, const std::string& what) {
    std::ostringstream o;
    o.precision(6);
    o << "primitive " << i << ": " << what;
    out.push_back(o.str());
  };
  double h = altitude_m;
  double prev_bank = 0.0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const Primitive& p = ps[i];
    if (above(lim.min_primitive_s, p.duration_s))
      say(i, "duration " + std::to_string(p.duration_s) + " s below min_primitive_s");
    const bool hover = p.airspeed_mps == 0.0 && vehicle.type == VehicleType::rotorcraft;
    if (!hover && (above(lim.min_airspeed_mps, p.airspeed_mps) ||
                   above(p.airspeed_mps, lim.max_airspeed_mps)))
      say(i, "airspeed " + std::to_string(p.airspeed_mps) + " m/s outside the band");
    const double h_end = h + p.climb_rate_mps * p.duration_s;
    FlightConditions c;
    c.altitude_msl_m = reference_alt_msl_m + std::max(h, h_end);
    c.gravity_mps2 = g;
    const PrimitiveFeasibility f = check_feasibility(p, vehicle, c);
    if (!f.feasible)
      say(i, "infeasible: " + f.reason);
    const double usable = (1.0 - lim.power_reserve_fraction) * vehicle.max_power_w;
    if (above(f.power_required_w, usable))
      say(i, "power " + std::to_string(f.power_required_w) + " W above the reserve limit " +
                 std::to_string(usable) + " W");
    const double bank = std::atan(p.airspeed_mps * p.turn_rate_radps / g) * kDegPerRad;
    if (vehicle.type == VehicleType::fixed_wing && above(std::abs(bank), lim.max_bank_deg))
      say(i, "bank " + std::to_string(bank) + " deg above max_bank_deg");
    const double d_prev = i == 0 ? p.duration_s : ps[i - 1].duration_s;
    const double roll_s = std::min({d_prev, p.duration_s, 1.0});
    if (above(std::abs(bank - prev_bank), lim.max_roll_rate_deg_s * roll_s))
      say(i, "bank step " + std::to_string(bank - prev_bank) + " deg faster than the roll rate");
    if (i > 0) {
      const double dv = std::abs(p.airspeed_mps - ps[i - 1].airspeed_mps);
      if (above(dv, lim.max_accel_mps2 * std::min(d_prev, p.duration_s)))
        say(i, "airspeed step " + std::to_string(dv) + " m/s faster than max_accel_mps2");
    }
    prev_bank = bank;
    h = h_end;
  }
  return out;
}

std::vector<std::string> check_flyability(const Trajectory& t, const Vehicle& vehicle,
                                          const FlyabilityLimits& lim, double reference_alt_msl_m,
                                          double g) {
  return check_flyability(t.primitives(), -t.start().position_ned_m.z(), vehicle, lim,
                          reference_alt_msl_m, g);
}

}  // namespace riskplan::test
