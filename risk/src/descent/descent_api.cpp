#include "riskplan/risk/descent/descent_api.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "riskplan/core/enum_names.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/risk/descent/flyaway.hpp"

namespace riskplan {

constexpr EnumName<DescentModelKind> kDescentModelKindNames[] = {
    {DescentModelKind::parabolic, "parabolic"}, {DescentModelKind::ballistic, "ballistic"},
    {DescentModelKind::glide, "glide"},         {DescentModelKind::parachute, "parachute"},
    {DescentModelKind::flyaway, "flyaway"},
};

std::string_view to_string(DescentModelKind kind) {
  return enum_name(kind, kDescentModelKindNames);
}

DescentModelKind parse_descent_model(std::string_view text) {
  return parse_enum(text, kDescentModelKindNames, "descent model");
}

void DescentRequest::validate() const {
  require_positive(mass_kg, "--mass-kg");
  require_non_negative(frontal_area_m2, "--frontal-area-m2");
  require_positive(air_density_kgpm3, "--air-density-kgpm3");
  require_positive(gravity_mps2, "--gravity-mps2");
  inputs.validate();
  wind_speed_mps.validate("--wind-speed-mps");
  wind_from_rad.validate("--wind-from-deg");
  switch (model) {
    case DescentModelKind::parabolic:
      break;
    case DescentModelKind::ballistic:
      require_positive(frontal_area_m2, "--frontal-area-m2");
      break;
    case DescentModelKind::glide:
      require_positive(glide_speed_mps, "--glide-speed-mps");
      break;
    case DescentModelKind::parachute:
      require_positive(parachute_area_m2, "--parachute-area-m2");
      require_non_negative(deploy_delay_s, "--deploy-delay-s");
      break;
    case DescentModelKind::flyaway:
      require_positive(max_range_m, "--max-range-m");
      require_positive(cruise_speed_mps, "--cruise-speed-mps");
      require_positive(sigma_va_m, "--sigma-va-m");
      require_positive(glide_speed_mps, "--glide-speed-mps");
      if (!(flyaway_beta >= 0.0 && flyaway_beta <= 1.0)) {
        throw InputError("--flyaway-beta must be in [0, 1], got " + format_exact(flyaway_beta));
      }
      break;
  }
}

std::unique_ptr<DescentModel> make_descent_model(const DescentRequest& r) {
  r.validate();
  switch (r.model) {
    case DescentModelKind::parabolic:
      return std::make_unique<ParabolicDescent>(ParabolicParams{r.mass_kg, r.gravity_mps2});
    case DescentModelKind::ballistic:
      return std::make_unique<BallisticDescent>(
          BallisticParams{r.mass_kg, r.frontal_area_m2, r.air_density_kgpm3, r.gravity_mps2},
          r.ballistic_method);
    case DescentModelKind::glide:
      return std::make_unique<GlideDescent>(GlideParams{r.mass_kg, r.glide_speed_mps});
    case DescentModelKind::parachute:
      return std::make_unique<ParachuteDescent>(
          ParachuteParams{r.mass_kg, r.frontal_area_m2, r.parachute_area_m2, r.deploy_delay_s,
                          r.air_density_kgpm3, r.gravity_mps2});
    case DescentModelKind::flyaway:
      break;
  }
  throw InputError("descent model flyaway is a density, not a single trajectory");
}

namespace {

WindModel wind_of(const DescentRequest& r) {
  return WindModel(r.wind_speed_mps, r.wind_from_rad);
}

FlyawayDensity flyaway_of(const DescentRequest& r) {
  FlyawayParams p;
  p.max_range_m = r.max_range_m;
  p.cruise_speed_mps = r.cruise_speed_mps;
  p.beta = r.flyaway_beta;
  p.sigma_va_m = r.sigma_va_m;
  p.wind_ne = wind_of(r).mean_velocity_ne();
  p.mass_kg = r.mass_kg;
  return FlyawayDensity(p);
}

/// The glide that ends a flyaway (001 3.4), at the mean glide ratio.
DescentResult flyaway_glide_impact(const DescentRequest& r) {
  const double ratio = r.inputs.glide_ratio.mean();
  require_positive(ratio, "--glide-ratio");
  DescentResult d;
  d.impact_vx_mps = r.glide_speed_mps;
  d.impact_vy_mps = r.glide_speed_mps / ratio;
  finish_impact(d, r.mass_kg);
  return d;
}

/// Track-relative impact after wind, with the velocity in the requested frame.
DescentResult with_wind(const DescentResult& d, double heading, const Vec2& wind, ImpactFrame frame,
                        double mass_kg) {
  DescentResult out = d;
  const Vec2 p = impact_position_ne(d, heading, wind);
  const Vec2 along = track_offset_ne(1.0, 0.0, heading), right = track_offset_ne(0.0, 1.0, heading);
  out.distance_m = p.dot(along);
  out.cross_m = p.dot(right);
  const Vec3 v = impact_velocity_ned(d, heading, wind, frame);
  out.impact_vx_mps = v.head<2>().norm();
  out.impact_vy_mps = v.z();
  finish_impact(out, mass_kg);
  return out;
}

}  // namespace

DescentResult evaluate_descent(const DescentRequest& r) {
  r.validate();
  if (r.model == DescentModelKind::flyaway) {
    DescentResult d = flyaway_glide_impact(r);
    d.distance_m = flyaway_of(r).mean_distance_m();
    d.time_s = d.distance_m / r.cruise_speed_mps;
    d.method = DescentMethod::closed_form;
    return d;
  }
  const auto model = make_descent_model(r);
  const DescentInput in = r.inputs.mean_input();
  return with_wind(model->descend(in), in.heading_rad, wind_of(r).mean_velocity_ne(), r.frame,
                   r.mass_kg);
}

QuantitySummary summarize(std::vector<double> v) {
  if (v.empty())
    throw InputError("cannot summarise an empty list of values");
  double sum = 0.0;
  for (double x : v) {
    require_finite(x, "summarised value");
    sum += x;
  }
  std::sort(v.begin(), v.end());
  const auto quantile = [&](double q) {
    const double h = q * static_cast<double>(v.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(h));
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
  };
  return {sum / static_cast<double>(v.size()), quantile(0.5), quantile(0.05), quantile(0.95)};
}

double descent_summary_bytes(double samples) {
  // Per draw: the sample, its result (twice: the vector may double while growing) and one
  // value of the column being summarised.
  const double per_draw = double(sizeof(ImpactSample) + 2 * sizeof(DescentResult) + sizeof(double));
  return bytes_for(samples, per_draw);
}

DescentSummary summarize_descent(const DescentRequest& r, std::size_t samples, std::uint64_t seed,
                                 const MemoryBudget& budget) {
  r.validate();
  if (samples == 0)
    throw InputError("--samples must be >= 1, got 0");
  budget.require(descent_summary_bytes(double(samples)), "--samples", std::to_string(samples));
  std::vector<DescentResult> results;
  DescentSummary out;
  out.samples = samples;
  if (r.model == DescentModelKind::flyaway) {
    const FlyawayDensity density = flyaway_of(r);
    const DescentResult glide = flyaway_glide_impact(r);
    Rng rng(seed);
    for (std::size_t i = 0; i < samples; ++i) {
      DescentResult d = glide;
      d.distance_m = density.sample(rng).norm();
      d.time_s = d.distance_m / r.cruise_speed_mps;
      results.push_back(d);
    }
  } else {
    const auto model = make_descent_model(r);
    const ImpactSampleSet set =
        sample_impacts(*model, r.inputs, wind_of(r), samples, seed, r.frame);
    out.rejected = set.rejected;
    for (const ImpactSample& s : set.samples) {
      results.push_back(with_wind(s.descent, s.input.heading_rad, s.wind_ne, r.frame, r.mass_kg));
    }
  }
  if (results.empty()) {
    throw InputError("all " + std::to_string(samples) +
                     " samples were rejected (unphysical draws, e.g. negative drag coefficient)");
  }
  const auto column = [&](auto get) {
    std::vector<double> v;
    v.reserve(results.size());
    for (const DescentResult& d : results)
      v.push_back(get(d));
    return summarize(std::move(v));
  };
  out.quantities = {
      {"distance_m", column([](const DescentResult& d) { return d.distance_m; })},
      {"cross_m", column([](const DescentResult& d) { return d.cross_m; })},
      {"time_s", column([](const DescentResult& d) { return d.time_s; })},
      {"impact_speed_mps", column([](const DescentResult& d) { return d.impact_speed_mps; })},
      {"impact_vx_mps", column([](const DescentResult& d) { return d.impact_vx_mps; })},
      {"impact_vy_mps", column([](const DescentResult& d) { return d.impact_vy_mps; })},
      {"impact_angle_deg",
       column([](const DescentResult& d) { return rad_to_deg(d.impact_angle_rad); })},
      {"impact_energy_j", column([](const DescentResult& d) { return d.impact_energy_j; })},
  };
  return out;
}

}  // namespace riskplan
