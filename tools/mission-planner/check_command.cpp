// `mission-planner check MISSION [--json]`: validates the mission and reports per-primitive
// feasibility and the route violations of missions/route_check.hpp (no-fly zones, obstacles,
// terrain clearance, the map border, the goal). Exit 0 when valid, feasible and clear, 1 when any
// trajectory is infeasible or violates a rule, 2 for bad input.

#include <iomanip>
#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "commands.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan/missions/mission_check.hpp"
#include "riskplan/missions/route_check.hpp"
#include "route_json.hpp"

namespace riskplan::cli {
namespace {

struct CheckArgs {
  std::string mission_file;
  CommonOptions common;
};

nlohmann::json optional_number(const std::optional<double>& value) {
  return value ? number_or_null(*value) : nlohmann::json(nullptr);
}

nlohmann::json primitive_json(std::size_t index, const Primitive& p,
                              const PrimitiveFeasibility& f) {
  return {{"index", index},
          {"feasible", f.feasible},
          {"reason", f.reason},
          {"airspeed_mps", p.airspeed_mps},
          {"climb_rate_mps", p.climb_rate_mps},
          {"turn_rate_radps", p.turn_rate_radps},
          {"duration_s", p.duration_s},
          {"load_factor", number_or_null(f.load_factor)},
          {"lift_coefficient", optional_number(f.lift_coefficient)},
          {"power_required_w", number_or_null(f.power_required_w)},
          {"load_factor_margin", optional_number(f.load_factor_margin)},
          {"lift_coefficient_margin", optional_number(f.lift_coefficient_margin)},
          {"power_margin_w", number_or_null(f.power_margin_w)},
          {"air_density_kgpm3", number_or_null(f.air_density_kgpm3)}};
}

// One trajectory's verdicts: the vehicle's limits and the route's rules.
struct Verdict {
  TrajectoryCheck check;
  std::vector<RouteViolation> violations;
  bool ok() const { return check.feasible && violations.empty(); }
};

nlohmann::json trajectory_json(const NamedTrajectory& named, const Verdict& verdict) {
  const TrajectoryCheck& check = verdict.check;
  nlohmann::json primitives = nlohmann::json::array();
  for (std::size_t k = 0; k < check.primitives.size(); ++k) {
    primitives.push_back(primitive_json(k, named.trajectory.primitives()[k], check.primitives[k]));
  }
  return {{"name", check.name},
          {"feasible", check.feasible},
          {"duration_s", check.duration_s},
          {"length_m", check.length_m},
          {"min_agl_m", check.min_agl_m},
          {"max_agl_m", check.max_agl_m},
          {"reasons", check.reasons},
          {"violations", violations_json(verdict.violations)},
          {"primitives", primitives}};
}

/// Where the population came from: reprojected or not, and the people of the source the map
/// does not hold (null for a population read in the mission frame as it is).
nlohmann::json population_source_json(const Mission& m) {
  const LayerSource& s = m.layer_sources.front();
  return {{"file", s.file.string()},
          {"reprojected", s.reprojected},
          {"source_people", s.source_people ? nlohmann::json(*s.source_people) : nullptr},
          {"people_outside_map",
           s.people_outside_map ? nlohmann::json(*s.people_outside_map) : nullptr}};
}

/// The terrain file and what its heights were measured from (null without a terrain layer).
nlohmann::json terrain_source_json(const Mission& m) {
  const LayerSource* s = m.layer_source("terrain");
  if (s == nullptr)
    return nullptr;
  return {{"file", s->file.string()}, {"vertical_datum", s->vertical_datum}};
}

std::string terrain_line(const Mission& m) {
  const LayerSource* s = m.layer_source("terrain");
  if (s == nullptr)
    return "";
  const std::string from = s->vertical_datum == "egm96"       ? "mean sea level (EGM96)"
                           : s->vertical_datum == "ellipsoid" ? "the WGS84 ellipsoid"
                                                              : "the reference point";
  return "  terrain    " + s->file.filename().string() + ": heights above " + from +
         (s->vertical_datum == "reference" ? "" : ", held above the reference point") + "\n";
}

// A re-planned mission continues a flight (Mission::flown_before): how long it was flown and from
// where (its take-off), so that a reader of `check` knows the figures are the rest of a flight.
nlohmann::json flown_before_json(const Mission& m) {
  if (!m.flown_before)
    return nullptr;
  const Vec3& from = m.flown_before->start().position_ned_m;
  return {{"duration_s", m.flown_before->duration_s()},
          {"primitives", m.flown_before->size()},
          {"length_m", m.flown_before->length_m()},
          {"start", {{"north_m", from.x()}, {"east_m", from.y()}, {"altitude_m", -from.z()}}}};
}

std::string flown_before_line(const Mission& m) {
  if (!m.flown_before)
    return "";
  const Vec3& from = m.flown_before->start().position_ned_m;
  return "  flown      " + format_number(m.flown_before->duration_s()) + " s (" +
         format_number(m.flown_before->length_m()) + " m) before the start, from north " +
         format_number(from.x()) + " m, east " + format_number(from.y()) +
         " m (flown_before: the mission continues that flight)\n";
}

nlohmann::json mission_json(const Mission& m) {
  const auto& g = m.layers.geometry();
  return {{"name", m.name},
          {"file", m.file.string()},
          {"reference",
           {{"lat_deg", m.reference.lat_deg},
            {"lon_deg", m.reference.lon_deg},
            {"alt_m", m.reference.alt_m}}},
          {"vehicle",
           {{"name", m.vehicle.name},
            {"type", to_string(m.vehicle.type)},
            {"mass_kg", m.vehicle.mass_kg}}},
          {"grid",
           {{"rows", g.rows},
            {"cols", g.cols},
            {"cell_m", g.cell_m},
            {"north_m", g.north_m},
            {"west_m", g.west_m}}},
          {"people", integrate(m.layers.population_ppm2)},
          {"population_source", population_source_json(m)},
          {"terrain_source", terrain_source_json(m)},
          {"flown_before", flown_before_json(m)},
          {"seed", m.seed}};
}

std::string population_line(const Mission& m) {
  const LayerSource& s = m.layer_sources.front();
  if (!s.reprojected || !s.source_people || !s.people_outside_map)
    return "";
  return "  population reprojected from " + s.file.filename().string() + ": " +
         format_number(*s.source_people, 6) + " people in the file, " +
         format_number(*s.people_outside_map, 6) + " of them outside the map\n";
}

void print_human(const Mission& m, const std::vector<Verdict>& verdicts) {
  const auto& g = m.layers.geometry();
  std::cout << "Mission " << m.name << " (" << m.file.string() << ")\n"
            << "  reference  " << m.reference.lat_deg << ", " << m.reference.lon_deg << ", "
            << m.reference.alt_m << " m\n"
            << "  vehicle    " << m.vehicle.name << " (" << to_string(m.vehicle.type) << ", "
            << m.vehicle.mass_kg << " kg)\n"
            << "  map        " << g.describe() << ", "
            << format_number(integrate(m.layers.population_ppm2), 6) << " people\n"
            << population_line(m) << terrain_line(m) << "  wind       from "
            << format_number(rad_to_deg(m.wind.from_rad)) << " deg at "
            << format_number(m.wind.speed_mps) << " m/s\n"
            << flown_before_line(m);
  for (std::size_t t = 0; t < verdicts.size(); ++t) {
    const auto& c = verdicts[t].check;
    std::cout << "\nTrajectory " << c.name << ": " << (c.feasible ? "feasible" : "INFEASIBLE")
              << ", " << format_number(c.duration_s) << " s, " << format_number(c.length_m)
              << " m, " << format_number(c.min_agl_m) << "-" << format_number(c.max_agl_m)
              << " m AGL\n";
    std::cout
        << "   #     V m/s  hdot m/s  chidot deg/s    dt s      n_z     C_L     P W  verdict\n";
    const auto& prims = m.trajectories[t].trajectory.primitives();
    for (std::size_t k = 0; k < c.primitives.size(); ++k) {
      const auto& p = prims[k];
      const auto& f = c.primitives[k];
      std::cout << std::setw(4) << k << std::setw(10) << format_number(p.airspeed_mps)
                << std::setw(10) << format_number(p.climb_rate_mps) << std::setw(14)
                << format_number(rad_to_deg(p.turn_rate_radps)) << std::setw(8)
                << format_number(p.duration_s) << std::setw(9) << format_number(f.load_factor, 3)
                << std::setw(8)
                << (f.lift_coefficient ? format_number(*f.lift_coefficient, 3) : std::string("-"))
                << std::setw(8) << format_number(f.power_required_w, 4) << "  "
                << (f.feasible ? "ok" : f.reason) << "\n";
    }
    for (const auto& r : c.reasons)
      std::cout << "  ! " << r << "\n";
    // Unflyable primitives are in the table and the reasons above already.
    for (const RouteViolation& v : verdicts[t].violations) {
      if (v.kind != RouteViolationKind::feasibility)
        std::cout << "  ! " << v.message << "\n";
    }
  }
}

std::string verdict_text(const std::vector<Verdict>& verdicts) {
  bool feasible = true;
  std::size_t violations = 0;
  std::string names;
  for (const Verdict& v : verdicts) {
    feasible = feasible && v.check.feasible;
    std::size_t route = 0;
    for (const RouteViolation& r : v.violations)
      route += r.kind == RouteViolationKind::feasibility ? 0 : 1;
    violations += route;
    if (route > 0)
      names += (names.empty() ? "" : ", ") + v.check.name;
  }
  if (feasible && violations == 0)
    return "valid and feasible";
  std::string out = feasible ? "valid and feasible, but" : "valid, but not feasible";
  if (violations > 0) {
    out += std::string(feasible ? "" : ", and") + " the route breaks " +
           std::to_string(violations) + " rule" + (violations == 1 ? "" : "s") + " (" + names + ")";
  }
  return out;
}

int run_check(const CheckArgs& args) {
  const Mission mission = load_mission(args.mission_file);
  std::vector<Verdict> verdicts;
  for (const NamedTrajectory& t : mission.trajectories)
    verdicts.push_back({check_trajectory(mission, t), find_route_violations(mission, t)});
  bool feasible = true;
  for (const std::string& w : mission.warnings)
    std::cerr << "warning: " << w << "\n";
  bool ok = true;
  for (const auto& v : verdicts) {
    feasible = feasible && v.check.feasible;
    ok = ok && v.ok();
  }
  if (args.common.json) {
    nlohmann::json trajectories = nlohmann::json::array();
    for (std::size_t t = 0; t < verdicts.size(); ++t)
      trajectories.push_back(trajectory_json(mission.trajectories[t], verdicts[t]));
    print_json({{"valid", true},
                {"feasible", feasible},
                {"route_clear", ok},
                {"mission", mission_json(mission)},
                {"warnings", mission.warnings},
                {"trajectories", trajectories}});
  } else if (!args.common.quiet) {
    print_human(mission, verdicts);
    std::cout << "\n" << verdict_text(verdicts) << "\n";
  }
  return ok ? kOk : kOutsideLimits;
}

}  // namespace

void register_check_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* cmd = app.add_subcommand("check",
                                     "Validate a mission and check that its trajectories "
                                     "can be flown and keep out of no-fly zones, obstacles, "
                                     "terrain and off the map border, and reach the goal (exit 0 "
                                     "ok, 1 infeasible or a route violation, 2 bad input)");
  cmd->add_option("mission", args->mission_file, "Mission file (riskplan-mission/1 YAML)")
      ->required();
  add_common_options(*cmd, args->common);
  cmd->footer("Example:\n  mission-planner check missions/examples/coastal_town.yaml --json");
  cmd->callback([args, &exit_code] {
    exit_code = run_guarded(args->common, [&] { return run_check(*args); });
  });
}

}  // namespace riskplan::cli
