// `mission-planner descent MODEL`: one descent at the mean inputs, or a seeded Monte Carlo
// summary with --samples. The models and their numbers live in risk/descent/descent_api.hpp; this
// file only maps options to a DescentRequest and prints.

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include "cli_common.hpp"
#include "commands.hpp"
#include "riskplan/missions/vehicle_catalogue.hpp"
#include "riskplan/risk/descent/descent_api.hpp"

namespace riskplan::cli {
namespace {

struct DescentArgs {
  std::string model = "ballistic";
  std::string method = "accurate";
  std::string vehicle;
  std::string impact_frame = "air";
  std::map<std::string, std::string> distributions;  // option name -> text, only when given
  std::map<std::string, double> scalars;             // option name -> value, only when given
  double air_density_kgpm3 = kSeaLevelDensity_kgpm3;
  double gravity_mps2 = kStandardGravity_mps2;
  std::string samples = "0";  // --samples as written
  CommonOptions common;
};

// --samples: digits or a whole number in exponent form ("1e6"). A count no memory could hold is
// refused by the budget, naming it as written, before anything is drawn.
std::size_t sample_count(const std::string& text, const MemoryBudget& budget) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value) || value < 0.0 ||
      value != std::floor(value)) {
    throw InputError("--samples must be a whole number >= 0, got '" + text + "'");
  }
  budget.require(descent_summary_bytes(value), "--samples", text);
  return static_cast<std::size_t>(value);
}

// Options that take a distribution ("x", "mean,std" or "lo:hi").
const char* const kDistributionOptions[] = {
    "--altitude-m",          "--vx-mps",        "--vy-mps",
    "--heading-deg",         "--drag-coef",     "--glide-ratio",
    "--parachute-drag-coef", "--wind-from-deg", "--wind-speed-mps"};
// Options that take one number.
const char* const kScalarOptions[] = {
    "--mass-kg",           "--frontal-area-m2", "--glide-speed-mps",
    "--parachute-area-m2", "--deploy-delay-s",  "--max-range-m",
    "--cruise-speed-mps",  "--flyaway-beta",    "--sigma-va-m"};

Distribution degrees_to_radians(const Distribution& d) {
  return {d.kind, deg_to_rad(d.a), d.kind == Distribution::Kind::fixed ? 0.0 : deg_to_rad(d.b)};
}

// Fills the request from a catalogue vehicle; explicit options override it afterwards.
void apply_vehicle(const Vehicle& v, DescentRequest& r) {
  r.mass_kg = v.mass_kg;
  r.frontal_area_m2 = v.descent.frontal_area_m2;
  r.inputs.drag_coef = v.descent.ballistic_drag_coef;
  r.inputs.airspeed_mps = v.descent.initial_speed_mps;
  r.inputs.vertical_speed_mps = v.descent.initial_vertical_speed_mps;
  r.inputs.glide_ratio = v.descent.glide_ratio;
  r.inputs.parachute_drag_coef = v.descent.parachute_drag_coef;
  r.glide_speed_mps = v.descent.glide_speed_mps;
  r.parachute_area_m2 = v.descent.parachute_area_m2;
  r.deploy_delay_s = v.descent.parachute_deploy_delay_s;
  r.cruise_speed_mps = v.cruise_speed_mps;
  // Flyaway range: what is left of the endurance at cruise speed, the longest it can fly away.
  if (v.endurance_s > 0.0)
    r.max_range_m = v.cruise_speed_mps * v.endurance_s;
}

// Ranges of the angle options [deg] and of the flyaway's range and spread [m].
constexpr PhysicalRange kAngleDeg{-360.0, 360.0, "deg"};
constexpr PhysicalRange kFlyawayRangeM{0.0, 1e7, "m", true};
constexpr PhysicalRange kShare{0.0, 1.0, ""};

// Every option is checked against its documented range (missions/README.md) before it is used.
void apply_options(const DescentArgs& a, DescentRequest& r) {
  const auto dist = [&](const char* option, Distribution& target, const PhysicalRange& range,
                        bool degrees = false) {
    const auto it = a.distributions.find(option);
    if (it == a.distributions.end())
      return;
    const Distribution d = parse_distribution(it->second, option);
    require_distribution_in(d, range, option);
    target = degrees ? degrees_to_radians(d) : d;
  };
  dist("--altitude-m", r.inputs.altitude_m, ranges::altitude_m);
  dist("--vx-mps", r.inputs.airspeed_mps, ranges::speed_or_zero_mps);
  dist("--vy-mps", r.inputs.vertical_speed_mps, ranges::vertical_speed_mps);
  dist("--heading-deg", r.inputs.heading_rad, kAngleDeg, true);
  dist("--drag-coef", r.inputs.drag_coef, ranges::drag_coef);
  dist("--glide-ratio", r.inputs.glide_ratio, ranges::glide_ratio);
  dist("--parachute-drag-coef", r.inputs.parachute_drag_coef, ranges::drag_coef);
  dist("--wind-from-deg", r.wind_from_rad, kAngleDeg, true);
  dist("--wind-speed-mps", r.wind_speed_mps, ranges::wind_speed_mps);
  const auto scalar = [&](const char* option, double& target, const PhysicalRange& range) {
    const auto it = a.scalars.find(option);
    if (it == a.scalars.end())
      return;
    require_option_in(it->second, range, option);
    target = it->second;
  };
  scalar("--mass-kg", r.mass_kg, ranges::mass_kg);
  scalar("--frontal-area-m2", r.frontal_area_m2, ranges::area_m2);
  scalar("--glide-speed-mps", r.glide_speed_mps, ranges::speed_mps);
  scalar("--parachute-area-m2", r.parachute_area_m2, ranges::area_or_zero_m2);
  scalar("--deploy-delay-s", r.deploy_delay_s, ranges::delay_s);
  scalar("--max-range-m", r.max_range_m, kFlyawayRangeM);
  scalar("--cruise-speed-mps", r.cruise_speed_mps, ranges::speed_mps);
  scalar("--flyaway-beta", r.flyaway_beta, kShare);
  scalar("--sigma-va-m", r.sigma_va_m, kFlyawayRangeM);
}

DescentRequest build_request(const DescentArgs& a) {
  DescentRequest r;
  r.model = parse_descent_model(a.model);
  r.ballistic_method = parse_ballistic_method(a.method);
  if (r.model != DescentModelKind::ballistic && r.ballistic_method != BallisticMethod::accurate) {
    throw InputError("--method " + a.method + " selects a ballistic solution; model '" + a.model +
                     "' has only one");
  }
  if (a.impact_frame != "air" && a.impact_frame != "ground") {
    throw InputError("--impact-frame: '" + a.impact_frame + "' is not 'air' or 'ground'");
  }
  r.frame = a.impact_frame == "air" ? ImpactFrame::air : ImpactFrame::ground;
  if (!a.vehicle.empty())
    apply_vehicle(catalogue_vehicle(a.vehicle), r);
  apply_options(a, r);
  require_option_in(a.air_density_kgpm3, ranges::air_density_kgpm3, "--air-density-kgpm3");
  require_option_in(a.gravity_mps2, ranges::gravity_mps2, "--gravity-mps2");
  r.air_density_kgpm3 = a.air_density_kgpm3;
  r.gravity_mps2 = a.gravity_mps2;
  r.validate();
  return r;
}

nlohmann::json single_json(const DescentRequest& r, const DescentResult& d) {
  return {{"model", std::string(to_string(r.model))},
          {"distance_m", d.distance_m},
          {"cross_m", d.cross_m},
          {"time_s", d.time_s},
          {"impact_speed_mps", d.impact_speed_mps},
          {"impact_vx_mps", d.impact_vx_mps},
          {"impact_vy_mps", d.impact_vy_mps},
          {"impact_angle_deg", rad_to_deg(d.impact_angle_rad)},
          {"impact_energy_j", d.impact_energy_j},
          {"method", std::string(to_string(d.method))}};
}

nlohmann::json summary_json(const DescentRequest& r, const DescentSummary& s, std::uint64_t seed) {
  nlohmann::json out = {{"model", std::string(to_string(r.model))},
                        {"samples", s.samples},
                        {"rejected", s.rejected},
                        {"seed", seed}};
  for (const auto& [name, q] : s.quantities) {
    out[name] = {{"mean", q.mean}, {"median", q.median}, {"p05", q.p05}, {"p95", q.p95}};
  }
  return out;
}

void print_single(const DescentRequest& r, const DescentResult& d) {
  std::cout << to_string(r.model) << " descent (" << to_string(d.method) << ")\n"
            << "  impact       " << format_number(d.distance_m) << " m along, "
            << format_number(d.cross_m) << " m right, after " << format_number(d.time_s) << " s\n"
            << "  velocity     " << format_number(d.impact_speed_mps) << " m/s ("
            << format_number(d.impact_vx_mps) << " horizontal, " << format_number(d.impact_vy_mps)
            << " down), " << format_number(rad_to_deg(d.impact_angle_rad))
            << " deg below horizontal\n"
            << "  energy       " << format_number(d.impact_energy_j) << " J\n";
}

void print_summary(const DescentRequest& r, const DescentSummary& s) {
  require_finite_json(summary_json(r, s, 0), "the descent summary");
  std::cout << to_string(r.model) << " descent, " << s.samples << " samples (" << s.rejected
            << " rejected as unphysical)\n"
            << "  quantity             mean     median        p05        p95\n";
  for (const auto& [name, q] : s.quantities) {
    std::printf("  %-16s %10.4g %10.4g %10.4g %10.4g\n", name.c_str(), q.mean, q.median, q.p05,
                q.p95);
  }
}

int run_descent(const DescentArgs& a) {
  const DescentRequest request = build_request(a);
  const std::size_t samples = sample_count(a.samples, a.common.budget());
  a.common.stage(samples > 0
                     ? std::string("drawing ") + std::to_string(samples) + " descents (--samples)"
                     : std::string("computing the descent"));
  if (samples > 0) {
    const DescentSummary summary =
        summarize_descent(request, samples, a.common.seed_or(1), a.common.budget());
    if (a.common.json) {
      print_json(summary_json(request, summary, a.common.seed_or(1)));
    } else if (!a.common.quiet) {
      print_summary(request, summary);
    }
    return kOk;
  }
  const DescentResult result = evaluate_descent(request);
  require_finite_json(single_json(request, result), "the descent");
  if (a.common.json) {
    print_json(single_json(request, result));
  } else if (!a.common.quiet) {
    print_single(request, result);
  }
  return kOk;
}

void add_value_options(CLI::App& cmd, DescentArgs& a) {
  for (const char* name : kDistributionOptions) {
    cmd.add_option_function<std::string>(
        name, [&a, name](const std::string& v) { a.distributions[name] = v; },
        "Value, 'mean,std' (normal) or 'lo:hi' (uniform)");
  }
  for (const char* name : kScalarOptions) {
    cmd.add_option_function<double>(name, [&a, name](double v) { a.scalars[name] = v; })
        ->check(finite_number());
  }
}

}  // namespace

void register_descent_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<DescentArgs>();
  CLI::App* cmd = app.add_subcommand(
      "descent", "Where and how hard a vehicle hits the ground after a failure (003, 004, 000)");
  cmd->add_option("model", args->model, "parabolic | ballistic | glide | parachute | flyaway")
      ->required();
  cmd->add_option("--method", args->method,
                  "Ballistic solution: accurate (default), 003 (the printed closed form), "
                  "semi_decoupled, ode");
  cmd->add_option("--vehicle", args->vehicle,
                  "Catalogue vehicle giving the defaults (e.g. Talon, 'Phantom 4', 'Penguin C')");
  add_value_options(*cmd, *args);
  add_number_option(*cmd, "--air-density-kgpm3", args->air_density_kgpm3,
                    "Air density (default 1.225, ISA sea level)", Domain::positive);
  add_number_option(*cmd, "--gravity-mps2", args->gravity_mps2, "Gravity (default 9.80665)",
                    Domain::positive);
  cmd->add_option("--impact-frame", args->impact_frame,
                  "Impact velocity relative to the air (default) or the ground");
  cmd->add_option("--samples", args->samples,
                  "Monte Carlo draws, e.g. 10000 or 1e4 (0: one descent at the means)");
  add_common_options(*cmd, args->common);
  cmd->footer(
      "Vertical speed is positive downwards, as in 003.\n"
      "Examples:\n"
      "  mission-planner descent ballistic --mass-kg 3.75 --frontal-area-m2 0.1 --drag-coef 0.9 "
      "--altitude-m 100 --vx-mps 18 --json\n"
      "  mission-planner descent ballistic --vehicle Talon --altitude-m 100 --samples 10000 "
      "--seed 7 --json\n"
      "  mission-planner descent parachute --vehicle Talon --altitude-m 50 --wind-speed-mps 5 "
      "--wind-from-deg 270");
  cmd->callback([args, &exit_code] {
    exit_code = run_guarded(args->common, [&] { return run_descent(*args); });
  });
}

}  // namespace riskplan::cli
