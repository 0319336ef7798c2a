#include "riskplan/risk/descent/descent.hpp"

#include <cmath>

#include "riskplan/core/error.hpp"
#include "riskplan/risk/descent/ode.hpp"

namespace riskplan {

std::string_view to_string(DescentMethod method) {
  switch (method) {
    case DescentMethod::closed_form:
      return "closed_form";
    case DescentMethod::printed_003:
      return "003";
    case DescentMethod::semi_decoupled:
      return "semi_decoupled";
    case DescentMethod::table:
      return "table";
    case DescentMethod::ode:
      return "ode";
    case DescentMethod::ode_then_terminal:
      return "ode_then_terminal";
  }
  return "unknown";
}

void DescentInput::validate() const {
  // Fast path without building messages: this runs once per descent on the hot path.
  if (altitude_m >= 0.0 && airspeed_mps >= 0.0 && std::isfinite(altitude_m) &&
      std::isfinite(airspeed_mps) && std::isfinite(vertical_speed_mps) &&
      std::isfinite(heading_rad) && std::isfinite(drag_coef) && std::isfinite(glide_ratio) &&
      std::isfinite(parachute_drag_coef)) {
    return;
  }
  require_non_negative(altitude_m, "descent altitude_m");
  require_non_negative(airspeed_mps, "descent airspeed_mps");
  require_finite(vertical_speed_mps, "descent vertical_speed_mps");
  require_finite(heading_rad, "descent heading_rad");
  require_finite(drag_coef, "descent drag_coef");
  require_finite(glide_ratio, "descent glide_ratio");
  require_finite(parachute_drag_coef, "descent parachute_drag_coef");
}

void finish_impact(DescentResult& result, double mass_kg) {
  const double vx = result.impact_vx_mps, vy = result.impact_vy_mps;
  const double speed2 = vx * vx + vy * vy;
  result.impact_speed_mps = std::sqrt(speed2);
  result.impact_angle_rad = std::atan2(vy, vx);
  result.impact_energy_j = 0.5 * mass_kg * speed2;
}

void ParabolicParams::validate() const {
  require_positive(mass_kg, "parabolic mass_kg");
  require_positive(gravity_mps2, "parabolic gravity_mps2");
}

ParabolicDescent::ParabolicDescent(const ParabolicParams& params) : params_(params) {
  params_.validate();
}

DescentResult ParabolicDescent::descend(const DescentInput& input) const {
  input.validate();
  const DragDescentSolution s =
      solve_drag_descent({params_.mass_kg, 0.0, params_.gravity_mps2, input.altitude_m,
                          input.airspeed_mps, input.vertical_speed_mps});
  DescentResult r;
  r.distance_m = s.distance_m;
  r.time_s = s.time_s;
  r.impact_vx_mps = s.vx_mps;
  r.impact_vy_mps = s.vy_mps;
  r.method = DescentMethod::closed_form;
  finish_impact(r, params_.mass_kg);
  return r;
}

void GlideParams::validate() const {
  require_positive(mass_kg, "glide mass_kg");
  require_positive(glide_speed_mps, "glide glide_speed_mps");
}

GlideDescent::GlideDescent(const GlideParams& params) : params_(params) {
  params_.validate();
}

DescentResult GlideDescent::descend(const DescentInput& input) const {
  input.validate();
  require_positive(input.glide_ratio, "glide glide_ratio");
  DescentResult r;
  r.distance_m = input.glide_ratio * input.altitude_m;  // 004 2.2.2: x(y) = gamma y
  r.time_s = r.distance_m / params_.glide_speed_mps;    // t_drop = x / v_g
  r.impact_vx_mps = params_.glide_speed_mps;
  r.impact_vy_mps = params_.glide_speed_mps / input.glide_ratio;
  r.method = DescentMethod::closed_form;
  finish_impact(r, params_.mass_kg);
  return r;
}

void ParachuteParams::validate() const {
  require_positive(mass_kg, "parachute mass_kg");
  require_non_negative(frontal_area_m2, "parachute frontal_area_m2");
  require_positive(parachute_area_m2, "parachute parachute_area_m2");
  require_non_negative(deploy_delay_s, "parachute deploy_delay_s");
  require_positive(air_density_kgpm3, "parachute air_density_kgpm3");
  require_positive(gravity_mps2, "parachute gravity_mps2");
}

double parachute_drop_speed_mps(double mass_kg, double gravity_mps2, double air_density_kgpm3,
                                double parachute_area_m2, double parachute_drag_coef) {
  require_positive(mass_kg, "parachute mass_kg");
  require_positive(gravity_mps2, "parachute gravity_mps2");
  require_positive(air_density_kgpm3, "parachute air_density_kgpm3");
  require_positive(parachute_area_m2, "parachute parachute_area_m2");
  require_positive(parachute_drag_coef, "parachute parachute_drag_coef");
  return std::sqrt(2.0 * mass_kg * gravity_mps2 /
                   (air_density_kgpm3 * parachute_area_m2 * parachute_drag_coef));
}

ParachuteDescent::ParachuteDescent(const ParachuteParams& params) : params_(params) {
  params_.validate();
}

std::uint32_t ParachuteDescent::uses() const {
  std::uint32_t used = kUsesAltitude | kUsesParachuteDragCoef;
  if (params_.deploy_delay_s > 0.0) {
    used |= kUsesAirspeed | kUsesVerticalSpeed | kUsesDragCoef;
  }
  return used;
}

DescentResult ParachuteDescent::descend(const DescentInput& input) const {
  input.validate();
  const double v_drop =
      parachute_drop_speed_mps(params_.mass_kg, params_.gravity_mps2, params_.air_density_kgpm3,
                               params_.parachute_area_m2, input.parachute_drag_coef);
  DescentResult r;
  double remaining_m = input.altitude_m;
  r.method = DescentMethod::closed_form;
  if (params_.deploy_delay_s > 0.0) {
    require_non_negative(input.drag_coef, "parachute drag_coef");
    const DragDescentProblem free_fall{
        params_.mass_kg,
        0.5 * params_.air_density_kgpm3 * input.drag_coef * params_.frontal_area_m2,
        params_.gravity_mps2,
        input.altitude_m,
        input.airspeed_mps,
        input.vertical_speed_mps};
    const DragStateAtTime delay = drag_state_after(free_fall, params_.deploy_delay_s);
    r.distance_m = delay.distance_m;
    r.time_s = delay.time_s;
    if (delay.reached_ground) {
      r.impact_vx_mps = delay.vx_mps;
      r.impact_vy_mps = delay.vy_mps;
      r.method = DescentMethod::ode;
      finish_impact(r, params_.mass_kg);
      return r;
    }
    remaining_m = input.altitude_m - delay.fallen_m;
    r.method = DescentMethod::ode_then_terminal;
  }
  r.time_s += remaining_m / v_drop;  // 004 eq 2 with rho restored (DESIGN.md)
  r.impact_vx_mps = 0.0;
  r.impact_vy_mps = v_drop;
  finish_impact(r, params_.mass_kg);
  return r;
}

}  // namespace riskplan
