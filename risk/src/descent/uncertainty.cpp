#include "riskplan/risk/descent/uncertainty.hpp"

#include <cmath>

#include "riskplan/core/error.hpp"

namespace riskplan {

DescentUncertainty DescentUncertainty::fixed(const DescentInput& in) {
  DescentUncertainty u;
  u.altitude_m = Distribution::fixed(in.altitude_m);
  u.airspeed_mps = Distribution::fixed(in.airspeed_mps);
  u.vertical_speed_mps = Distribution::fixed(in.vertical_speed_mps);
  u.heading_rad = Distribution::fixed(in.heading_rad);
  u.drag_coef = Distribution::fixed(in.drag_coef);
  u.glide_ratio = Distribution::fixed(in.glide_ratio);
  u.parachute_drag_coef = Distribution::fixed(in.parachute_drag_coef);
  return u;
}

DescentInput DescentUncertainty::mean_input() const {
  return {altitude_m.mean(), airspeed_mps.mean(), vertical_speed_mps.mean(), heading_rad.mean(),
          drag_coef.mean(),  glide_ratio.mean(),  parachute_drag_coef.mean()};
}

void DescentUncertainty::validate() const {
  altitude_m.validate("altitude_m");
  airspeed_mps.validate("airspeed_mps");
  vertical_speed_mps.validate("vertical_speed_mps");
  heading_rad.validate("heading_rad");
  drag_coef.validate("drag_coef");
  glide_ratio.validate("glide_ratio");
  parachute_drag_coef.validate("parachute_drag_coef");
}

bool is_physical(const DescentModel& model, const DescentInput& in) {
  const std::uint32_t used = model.uses();
  if ((used & kUsesAltitude) && !(in.altitude_m >= 0.0))
    return false;
  if ((used & kUsesAirspeed) && !(in.airspeed_mps >= 0.0))
    return false;
  if ((used & kUsesDragCoef) && !(in.drag_coef >= 0.0))
    return false;
  if ((used & kUsesGlideRatio) && !(in.glide_ratio > 0.0))
    return false;
  if ((used & kUsesParachuteDragCoef) && !(in.parachute_drag_coef > 0.0))
    return false;
  return true;
}

Vec2 track_offset_ne(double along_m, double cross_m, double heading_rad) {
  const double c = std::cos(heading_rad), s = std::sin(heading_rad);
  // Along-track unit (cos, sin) in (north, east); right of track is (-sin, cos).
  return Vec2(along_m * c - cross_m * s, along_m * s + cross_m * c);
}

Vec2 impact_position_ne(const DescentResult& d, double heading_rad, const Vec2& wind_ne) {
  return track_offset_ne(d.distance_m, d.cross_m, heading_rad) + wind_drift_ne(wind_ne, d.time_s);
}

Vec3 impact_velocity_ned(const DescentResult& d, double heading_rad, const Vec2& wind_ne,
                         ImpactFrame frame) {
  Vec2 horizontal = track_offset_ne(d.impact_vx_mps, 0.0, heading_rad);
  if (frame == ImpactFrame::ground)
    horizontal += wind_ne;
  return Vec3(horizontal.x(), horizontal.y(), d.impact_vy_mps);
}

ImpactSampleSet sample_impacts(const DescentModel& model, const DescentUncertainty& u,
                               const WindModel& wind, std::size_t count, std::uint64_t seed,
                               ImpactFrame frame) {
  u.validate();
  if (count == 0)
    throw InputError("Monte Carlo sample count must be >= 1, got 0");
  Rng rng(seed);
  ImpactSampleSet set;
  set.frame = frame;
  set.mass_kg = model.mass_kg();
  set.samples.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    ImpactSample s;
    s.input = {u.altitude_m.sample(rng),         u.airspeed_mps.sample(rng),
               u.vertical_speed_mps.sample(rng), u.heading_rad.sample(rng),
               u.drag_coef.sample(rng),          u.glide_ratio.sample(rng),
               u.parachute_drag_coef.sample(rng)};
    const auto w = wind.sample(rng);
    ++set.drawn;
    if (!w || !is_physical(model, s.input)) {
      ++set.rejected;
      continue;
    }
    s.wind_ne = *w;
    s.descent = model.descend(s.input);
    s.position_ne = impact_position_ne(s.descent, s.input.heading_rad, s.wind_ne);
    s.velocity_ned = impact_velocity_ned(s.descent, s.input.heading_rad, s.wind_ne, frame);
    s.speed_mps = s.velocity_ned.norm();
    s.angle_rad = std::atan2(s.velocity_ned.z(), s.velocity_ned.head<2>().norm());
    s.energy_j = 0.5 * set.mass_kg * s.speed_mps * s.speed_mps;
    set.samples.push_back(s);
  }
  return set;
}

}  // namespace riskplan
