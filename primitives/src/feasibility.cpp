#include "riskplan/primitives/feasibility.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "riskplan/core/atmosphere.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/types.hpp"
#include "riskplan/primitives/feasibility_model.hpp"

namespace riskplan {
namespace {

// Short human-readable number for reasons and notes ("3.22", "551").
std::string num(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", value);
  return buffer;
}

void add_reason(PrimitiveFeasibility& r, const std::string& text) {
  if (!r.reason.empty())
    r.reason += "; ";
  r.reason += text;
}

void check_power(PrimitiveFeasibility& r, double max_power_w) {
  r.power_margin_w = max_power_w - r.power_required_w;
  if (r.power_margin_w < 0.0) {
    add_reason(r, "power required " + num(r.power_required_w) + " W exceeds available " +
                      num(max_power_w) + " W");
  }
}

PrimitiveFeasibility fixed_wing(const Primitive& p, const Vehicle& v, double rho, double g) {
  const FixedWingParams& fw = v.fixed_wing;
  PrimitiveFeasibility r;
  r.air_density_kgpm3 = rho;
  const double speed = p.airspeed_mps;
  if (speed == 0.0) {
    // Lift and the induced-power term of the corrected eq 7 have no finite value at V = 0:
    // induced power 2 K (n W)^2 / (rho S V) grows without bound as V -> 0.
    r.load_factor = 1.0;
    r.load_factor_margin = fw.load_factor_max - 1.0;
    r.power_required_w = std::numeric_limits<double>::infinity();
    r.power_margin_w = -std::numeric_limits<double>::infinity();
    r.reason = "fixed wing cannot fly at 0 m/s";
    return r;
  }
  // Corrected 000 eqs 5-7 (feasibility_model.hpp): lift balances W cos(gamma) in the vertical
  // plane of the flight path and the centripetal force m V cos(gamma) chidot horizontally, so
  // tan(bank) = V chidot / g; power is (parasite + induced drag) x V + climb power.
  const FixedWingPerformance<double> perf =
      fixed_wing_performance(speed, p.climb_rate_mps, p.turn_rate_radps, rho, v, g);
  r.load_factor = perf.load_factor;
  r.lift_coefficient = perf.lift_coefficient;
  r.power_required_w = perf.power_required_w;
  r.load_factor_margin = fw.load_factor_max - r.load_factor;
  r.lift_coefficient_margin = fw.cl_max - *r.lift_coefficient;
  if (*r.load_factor_margin < 0.0) {
    add_reason(r,
               "load factor " + num(r.load_factor) + " exceeds limit " + num(fw.load_factor_max));
  }
  if (*r.lift_coefficient_margin < 0.0) {
    add_reason(
        r, "lift coefficient " + num(*r.lift_coefficient) + " exceeds C_Lmax " + num(fw.cl_max));
  }
  check_power(r, v.max_power_w);
  return r;
}

PrimitiveFeasibility rotorcraft(const Primitive& p, const Vehicle& v, double rho, double g) {
  const RotorcraftParams& rc = v.rotorcraft;
  PrimitiveFeasibility r;
  r.air_density_kgpm3 = rho;
  const double speed = p.airspeed_mps;
  const RotorcraftPerformance<double> flow =
      rotorcraft_performance(speed, p.climb_rate_mps, p.turn_rate_radps, rho, v, g);
  r.load_factor = flow.thrust_n / v.weight_n(g);
  r.airspeed_margin_mps = rc.max_speed_mps - speed;
  if (*r.airspeed_margin_mps < 0.0) {
    add_reason(
        r, "airspeed " + num(speed) + " m/s exceeds max speed " + num(rc.max_speed_mps) + " m/s");
  }
  r.power_required_w = flow.power_required_w;
  switch (flow.regime) {
    case RotorRegime::no_upward_thrust:
      // Drag along a steep fast descent outweighs the weight: the rotors would have to push down.
      r.note = "outside momentum-theory range: the required thrust has no upward component";
      add_reason(r, "descent too fast: drag " + num(flow.drag_n) + " N at flight path angle " +
                        num(rad_to_deg(p.flight_path_angle_rad())) + " deg outweighs the weight " +
                        num(v.weight_n(g)) + " N, the rotors would have to push downward");
      break;
    case RotorRegime::vortex_ring:
      // The wake is neither blown clear downward nor swept away edgewise and momentum theory
      // has no valid solution; hover power at the same thrust is the estimate.
      r.note = "outside momentum-theory range (vortex ring state): descent rate through the disc " +
               num(-flow.v_perp_mps) + " m/s below 2 v_h = " + num(2.0 * flow.v_hover_mps) +
               " m/s with edgewise speed " + num(flow.v_par_mps) +
               " m/s below v_h; power estimated as hover power kappa T v_h";
      break;
    case RotorRegime::windmill_brake:
      r.note = "windmill-brake state: the descent drives the rotors";
      break;
    case RotorRegime::momentum:
      break;
  }
  check_power(r, v.max_power_w);
  return r;
}

PrimitiveFeasibility checked(const Primitive& p, const Vehicle& v,
                             const FlightConditions& conditions) {
  const double rho = isa_density_kgpm3(conditions.altitude_msl_m);
  PrimitiveFeasibility r = v.type == VehicleType::fixed_wing
                               ? fixed_wing(p, v, rho, conditions.gravity_mps2)
                               : rotorcraft(p, v, rho, conditions.gravity_mps2);
  r.feasible = r.reason.empty();
  return r;
}

}  // namespace

// Root of Glauert's v (V_par^2 + (V_perp + v)^2)^(1/2) = v_h^2 on [0, v_h], for flow outside
// the vortex ring region. The left side minus v_h^2 is -v_h^2 at 0 and >= 0 at v_h (the root
// factor is >= v_h when V_perp >= 0, V_par >= v_h or V_perp <= -2 v_h), and it increases on
// [0, v_h]: the derivative of its square has the sign of V_par^2 + w^2 + v w with w = V_perp + v,
// which is positive for w >= 0, for V_par^2 > V_perp^2 / 8, and for v <= -V_perp / 2. So the
// root is unique and a Newton iteration kept inside the bracket converges to it.
double glauert_induced_velocity(double v_par, double v_perp, double v_hover) {
  const double tolerance = 1e-15 * v_hover;
  double lo = 0.0;
  double hi = v_hover;
  double v = v_hover;
  for (int iteration = 0; iteration < 200 && hi - lo > tolerance; ++iteration) {
    const double root = std::hypot(v_par, v_perp + v);
    const double f = v * root - v_hover * v_hover;
    if (f == 0.0)
      return v;
    (f < 0.0 ? lo : hi) = v;
    const double slope = root + v * (v_perp + v) / root;
    double next = v - f / slope;
    if (!(next > lo && next < hi))
      next = 0.5 * (lo + hi);  // Newton left the bracket: bisect
    if (std::abs(next - v) <= tolerance)
      return next;
    v = next;
  }
  return v;
}

PrimitiveFeasibility check_feasibility(const Primitive& primitive, const Vehicle& vehicle,
                                       const FlightConditions& conditions) {
  vehicle.validate();
  primitive.validate("primitive");
  require_positive(conditions.gravity_mps2, "flight conditions gravity_mps2");
  return checked(primitive, vehicle, conditions);
}

std::vector<PrimitiveFeasibility> check_feasibility(const Trajectory& trajectory,
                                                    const Vehicle& vehicle,
                                                    double reference_alt_msl_m,
                                                    double gravity_mps2) {
  vehicle.validate();
  require_finite(reference_alt_msl_m, "reference_alt_msl_m");
  require_positive(gravity_mps2, "gravity_mps2");
  std::vector<PrimitiveFeasibility> out;
  out.reserve(trajectory.size());
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    const double h_max = std::max(trajectory.primitive_start(k).altitude_m(),
                                  trajectory.primitive_start(k + 1).altitude_m());
    // Primitives were validated by the Trajectory constructor; only the density can still fail.
    try {
      out.push_back(checked(trajectory.primitives()[k], vehicle,
                            {reference_alt_msl_m + h_max, gravity_mps2}));
    } catch (const InputError& e) {
      throw InputError("primitive " + std::to_string(k) + ": " + e.what());
    }
  }
  return out;
}

}  // namespace riskplan
