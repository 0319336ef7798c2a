#pragma once
// The formulas behind check_feasibility (feasibility.hpp gives the equations: 000 eqs 5-7
// corrected for fixed wings, momentum theory for rotorcraft), templated on the number type so
// that an optimiser can differentiate them exactly with a forward-mode dual number (issue 14
// part 1): check_feasibility evaluates them with double, the trajectory NLP with its dual type.
// A number type T needs +, -, *, / with T and double, sqrt and hypot found by argument-dependent
// lookup, and value_of(T) -> double; every branch tests value_of(x), so a dual number takes the
// branch its value takes.

#include <cmath>
#include <type_traits>

#include "riskplan/core/types.hpp"
#include "riskplan/core/vehicle.hpp"

namespace riskplan {

/// The value of a plain number (a dual number type supplies its own overload).
inline double value_of(double x) {
  return x;
}

/// Lift, load factor and power of a fixed wing in a steady primitive.
template <class T>
struct FixedWingPerformance {
  T load_factor{};       ///< n_z = cos(gamma) sqrt(1 + (V chidot / g)^2)  (000 eq 5 corrected)
  T lift_coefficient{};  ///< C_L = n_z W / (q S)                          (000 eq 6)
  T power_required_w{};  ///< P = V (q S C_D0 + K (n_z W)^2 / (q S)) + W hdot  (000 eq 7 corr.)
};

/// Fixed-wing performance at airspeed V > 0 [m/s], climb rate |hdot| <= V [m/s], turn rate
/// [rad/s] and air density [kg/m^3], for gravity g [m/s^2]. The caller checks V > 0 (V = 0 has
/// no finite lift coefficient or power, see check_feasibility) and the vehicle.
template <class T>
FixedWingPerformance<T> fixed_wing_performance(const T& airspeed_mps, const T& climb_rate_mps,
                                               const T& turn_rate_radps, const T& air_density_kgpm3,
                                               const Vehicle& vehicle, double gravity_mps2) {
  using std::hypot;
  using std::sqrt;
  const FixedWingParams& fw = vehicle.fixed_wing;
  const double weight = vehicle.weight_n(gravity_mps2);
  const T& speed = airspeed_mps;
  FixedWingPerformance<T> out;
  // V cos(gamma) in the factored form of Primitive::ground_speed_mps.
  const T cos_gamma = sqrt((speed - climb_rate_mps) * (speed + climb_rate_mps)) / speed;
  out.load_factor = cos_gamma * hypot(1.0, speed * turn_rate_radps / gravity_mps2);
  const T q_s = 0.5 * air_density_kgpm3 * speed * speed * fw.wing_area_m2;  // q S [N]
  const T lift = out.load_factor * weight;
  out.lift_coefficient = lift / q_s;
  const T drag = q_s * fw.cd0 + fw.induced_drag_k * lift * lift / q_s;
  out.power_required_w = drag * speed + weight * climb_rate_mps;
  return out;
}

/// Which model gave a rotorcraft's power (feasibility.hpp, check_feasibility).
enum class RotorRegime {
  momentum,          ///< Glauert's momentum theory, normal working state
  windmill_brake,    ///< momentum theory, V_perp <= -2 v_h: the descent drives the rotors
  vortex_ring,       ///< outside momentum theory: hover power kappa T v_h at the same thrust
  no_upward_thrust,  ///< drag outweighs the weight in a steep fast descent: infeasible
};

/// Thrust, freestream and power of a rotorcraft in a steady primitive.
template <class T>
struct RotorcraftPerformance {
  T drag_n{};            ///< parasite drag D = 0.5 rho V^2 f [N]
  T up_n{};              ///< vertical component of the thrust vector [N]
  T thrust_n{};          ///< |T| [N]
  T v_perp_mps{};        ///< freestream along the thrust axis, > 0 climbing through the disc
  T v_par_mps{};         ///< freestream in the disc plane [m/s]
  T v_hover_mps{};       ///< v_h = sqrt(T / (2 rho A)) [m/s] (0 without upward thrust)
  T power_required_w{};  ///< [W]; drag x V + climb power without upward thrust
  RotorRegime regime = RotorRegime::momentum;
};

/// Root of Glauert's v (V_par^2 + (V_perp + v)^2)^(1/2) = v_h^2 on [0, v_h] for flow outside the
/// vortex ring region (feasibility.cpp proves it unique), by a bracketed Newton iteration to
/// 1e-15 v_h [m/s].
double glauert_induced_velocity(double v_par_mps, double v_perp_mps, double v_hover_mps);

/// Rotorcraft performance at airspeed V >= 0, climb rate |hdot| <= V, turn rate and air
/// density, for gravity g. The induced velocity is found in double precision and, for a number
/// type other than double, given its derivatives by the implicit function theorem (one Newton
/// correction whose value is exactly zero), so they are exact at the converged root.
template <class T>
RotorcraftPerformance<T> rotorcraft_performance(const T& airspeed_mps, const T& climb_rate_mps,
                                                const T& turn_rate_radps,
                                                const T& air_density_kgpm3, const Vehicle& vehicle,
                                                double gravity_mps2) {
  using std::hypot;
  using std::sqrt;
  const RotorcraftParams& rc = vehicle.rotorcraft;
  const T& speed = airspeed_mps;
  const T& rho = air_density_kgpm3;
  RotorcraftPerformance<T> out;
  // cos/sin(gamma) from the speeds, so that vertical flight has exactly cos(gamma) = 0.
  const bool moving = value_of(speed) > 0.0;
  const T cg = moving ? sqrt((speed - climb_rate_mps) * (speed + climb_rate_mps)) / speed : T(1.0);
  const T sg = moving ? climb_rate_mps / speed : T(0.0);
  out.drag_n = 0.5 * rho * speed * speed * rc.parasite_drag_area_m2;
  // Thrust = weight relief + drag along the velocity + centripetal force, in (track, right, up).
  const T t_track = out.drag_n * cg;
  const T t_right = vehicle.mass_kg * speed * cg * turn_rate_radps;
  out.up_n = vehicle.weight_n(gravity_mps2) + out.drag_n * sg;
  out.thrust_n = sqrt(t_track * t_track + t_right * t_right + out.up_n * out.up_n);
  if (value_of(out.thrust_n) > 0.0) {
    // The disc is normal to the thrust: V_perp = V u . T / T, V_par = V |u x T| / T with the
    // velocity direction u = (cos g, 0, sin g).
    out.v_perp_mps = speed * (cg * t_track + sg * out.up_n) / out.thrust_n;
    out.v_par_mps = speed * hypot(t_right, sg * t_track - cg * out.up_n) / out.thrust_n;
  }
  if (value_of(out.up_n) <= 0.0) {
    out.regime = RotorRegime::no_upward_thrust;
    out.power_required_w =
        out.drag_n * speed + vehicle.weight_n(gravity_mps2) * climb_rate_mps;  // no induced
    return out;
  }
  const double disc_area = rc.rotor_count * kPi * rc.rotor_radius_m * rc.rotor_radius_m;
  out.v_hover_mps = sqrt(out.thrust_n / (2.0 * rho * disc_area));
  const double kappa = rc.induced_power_factor;
  const T& v_perp = out.v_perp_mps;
  const T& v_hover = out.v_hover_mps;
  if (value_of(v_perp) < 0.0 && value_of(v_perp) > -2.0 * value_of(v_hover) &&
      value_of(out.v_par_mps) < value_of(v_hover)) {
    out.regime = RotorRegime::vortex_ring;
    out.power_required_w = kappa * out.thrust_n * v_hover;
    return out;
  }
  const double v0 =
      glauert_induced_velocity(value_of(out.v_par_mps), value_of(v_perp), value_of(v_hover));
  T v_induced = T(v0);
  if constexpr (!std::is_same_v<T, double>) {
    // F(v, p) = v |(V_par, V_perp + v)| - v_h^2 = 0 at the root: dv = -F_p dp / F_v. F(v0, p)
    // in T carries F_p dp with a value of (nearly) zero, which is subtracted so that the value
    // stays v0 exactly: first derivatives exact. A second such step, with F_v in T, makes second
    // derivatives exact too (Newton doubles the order of the derivative parts), for a T that
    // carries them.
    const T f = v0 * hypot(out.v_par_mps, v_perp + v0) - v_hover * v_hover;
    const double root = std::hypot(value_of(out.v_par_mps), value_of(v_perp) + v0);
    const double slope = root > 0.0 ? root + v0 * (value_of(v_perp) + v0) / root : 0.0;
    if (slope != 0.0) {
      v_induced = v_induced - (f - value_of(f)) / slope;
      const T r = hypot(out.v_par_mps, v_perp + v_induced);
      const T f2 = v_induced * r - v_hover * v_hover;
      const T slope2 = r + v_induced * (v_perp + v_induced) / r;
      v_induced = v_induced - (f2 - value_of(f2)) / slope2;
    }
  }
  // T . (V + v_i n) with kappa on the induced part: induced + parasite (D V) + climb (W hdot).
  out.power_required_w = out.thrust_n * (kappa * v_induced + v_perp);
  out.regime = value_of(v_perp) <= -2.0 * value_of(v_hover) ? RotorRegime::windmill_brake
                                                            : RotorRegime::momentum;
  return out;
}

}  // namespace riskplan
