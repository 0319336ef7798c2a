// `mission-planner plan MISSION [--method dla|sif|pof|map] [--solver nlopt|ipopt|none]
// [--lambda X | --risk-budget X | --risk-budget-per-mission X] [--pareto LIST] [--json]
// [--out DIR]`: plans the mission's route on the primitive lattice (A*), refines it with the NLP,
// and reports it next to its baselines (plan_baselines.hpp: the mission's start-to-goal
// trajectories and the straight line, each checked for route violations).
// Exit codes: 0 planned, 1 planned but infeasible, 2 bad input or blocked start/goal, 3 no route
// (or none within the risk budget).

#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "evaluator_setup.hpp"
#include "figures.hpp"
#include "plan_baselines.hpp"
#include "riskplan/api/plan.hpp"
#include "riskplan/api/replan.hpp"
#include "riskplan/core/csv_writer.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/file_io.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan/optimizer/flight_margins.hpp"
#include "riskplan/optimizer/plan_pipeline.hpp"
#include "riskplan/plot/figure.hpp"
#include "riskplan/plot/png_writer.hpp"
#include "riskplan/risk/evaluators/map_evaluator.hpp"
#include "route_json.hpp"

namespace riskplan::cli {
namespace {

namespace fs = std::filesystem;

// The name `plan --out` saves the route under in plan_mission.yaml (what --from-state and
// ground stations read).
constexpr const char* kPlannedName = api::kPlannedRouteName;

struct PlanArgs {
  std::string mission_file;
  EvaluatorArgs evaluator;
  std::string solver = "nlopt";
  std::optional<double> lambda_per_s;
  std::optional<double> budget_per_h;
  std::optional<double> budget_per_mission;
  std::string pareto;  // comma-separated lambdas
  std::string out_dir;
  // The NLP stops on iterations, never on the clock: 100 per round keeps the city's runs short.
  std::size_t nlp_iterations = 100;
  std::optional<double> time_limit_s;   // NLP wall-clock limit; none by default (deterministic)
  std::optional<Limit> max_risk_per_h;  // --max-risk: limit on fatalities per flight hour
  std::string from_state;               // --from-state NAME@SECONDS: re-plan along a route
  bool repair_first = false;            // --repair-first: PlanRequest::repair_first
  CommonOptions common;
};

// --from-state NAME@SECONDS: the trajectory's name (which may itself hold '@') and the time.
api::ReplanState parse_from_state(const std::string& text) {
  const auto at = text.rfind('@');
  if (at == std::string::npos || at == 0 || at + 1 == text.size()) {
    throw InputError("--from-state '" + text +
                     "': give TRAJECTORY@SECONDS, e.g. planned@90 (a trajectory of the mission and "
                     "the time along it)");
  }
  const std::string time = text.substr(at + 1);
  const auto t = parse_finite_number(time);
  if (!t || *t < 0.0)
    throw InputError("--from-state '" + text + "': '" + time + "' is not a time >= 0 [s]");
  return {text.substr(0, at), *t};
}

std::vector<double> parse_lambdas(const std::string& text) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto v = parse_finite_number(item);
    if (!v || *v < 0.0)
      throw InputError("--pareto: '" + item + "' is not a lambda >= 0 [fatalities per second]");
    require_option_in(*v, ranges::lambda_per_s, "--pareto");
    out.push_back(*v);
  }
  if (out.empty())
    throw InputError("--pareto: give a comma-separated list of lambda values");
  return out;
}

nlohmann::json primitives_json(const Trajectory& t, const std::vector<PrimitiveFeasibility>& f,
                               double gravity_mps2) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t k = 0; k < t.size(); ++k) {
    const Primitive& p = t.primitives()[k];
    out.push_back({{"airspeed_mps", p.airspeed_mps},
                   {"climb_rate_mps", p.climb_rate_mps},
                   {"turn_rate_radps", p.turn_rate_radps},
                   {"duration_s", p.duration_s},
                   {"bank_deg", bank_angle_rad(p, gravity_mps2) * 180.0 / kPi},
                   {"power_w", number_or_null(f.at(k).power_required_w)}});
  }
  return out;
}

// The `limits` object: each flight limit used and its tightest margin over the route.
nlohmann::json limits_json(const FlightLimits& l, const FlightMargins& m) {
  auto opt = [](const std::optional<double>& v) {
    return v ? number_or_null(*v) : nlohmann::json(nullptr);
  };
  return {
      {"min_airspeed_mps",
       {{"limit", m.min_airspeed_mps}, {"margin", number_or_null(m.airspeed_low_margin_mps)}}},
      {"max_airspeed_mps",
       {{"limit", m.max_airspeed_mps}, {"margin", number_or_null(m.airspeed_high_margin_mps)}}},
      {"power_reserve_fraction",
       {{"limit", l.power_reserve_fraction}, {"margin_w", number_or_null(m.power_margin_w)}}},
      {"max_bank_deg", {{"limit", l.max_bank_deg}, {"margin", opt(m.bank_margin_deg)}}},
      {"max_roll_rate_deg_s",
       {{"limit", l.max_roll_rate_deg_s}, {"margin_deg", opt(m.roll_margin_deg)}}},
      {"max_accel_mps2", {{"limit", l.max_accel_mps2}, {"margin_mps", opt(m.accel_margin_mps)}}},
      {"min_primitive_s",
       {{"limit", l.min_primitive_s}, {"margin", number_or_null(m.duration_margin_s)}}},
      {"max_lost_mass_fraction", {{"limit", l.max_lost_mass_fraction}}},
      {"within", m.within},
      {"tightest", m.tightest}};
}

double nlp_improvement(const PlanResult& r) {
  return r.refinement ? r.refinement->improvement() : 0.0;
}

// The flight flown before the route (a re-plan's, --from-state, or a mission saved by one, which
// holds it as flown_before): the whole flight is that part and the planned route, and a
// per-mission budget covers the whole flight.
struct Flown {
  double requested_time_s = 0.0;        // --from-state's time along its trajectory
  double time_s = 0.0;                  // where the re-plan starts (api::committed_state)
  Trajectory trajectory;                // the mission file's flown_before, then time_s of its route
  double fatalities_per_mission = 0.0;  // exact, by the plan's evaluator
  std::optional<double> budget_per_mission;  // the whole flight's budget, when per mission
  std::optional<double> budget_left;         // what the flown part left of it for the route
};

// The whole flight: the part flown before the route and the route.
api::WholeFlight whole_flight_of(const Flown& flown, const PlanResult& r) {
  return api::join_flights(flown.trajectory.duration_s(), flown.fatalities_per_mission, r.risk);
}

// The whole flight's figures (JSON `whole_flight`): null for a plan from the mission's start.
nlohmann::json whole_flight_figures(const std::optional<Flown>& flown, const PlanResult& r) {
  if (!flown)
    return nullptr;
  nlohmann::json out = whole_flight_json(whole_flight_of(*flown, r));
  out["requested_flown_s"] =
      flown->trajectory.duration_s() - flown->time_s + flown->requested_time_s;
  out["risk_budget_per_mission"] = flown->budget_per_mission
                                       ? nlohmann::json(*flown->budget_per_mission)
                                       : nlohmann::json(nullptr);
  out["risk_budget_per_mission_left"] =
      flown->budget_left ? nlohmann::json(*flown->budget_left) : nlohmann::json(nullptr);
  return out;
}

void print_whole_flight(const std::optional<Flown>& flown, const PlanResult& r) {
  if (!flown)
    return;
  std::cout << "  " << whole_flight_text(whole_flight_of(*flown, r));
  if (flown->time_s != flown->requested_time_s) {
    std::cout << "; re-planned from " << format_number(flown->time_s)
              << " s, the end of the primitive under way at "
              << format_number(flown->requested_time_s)
              << " s, whose rest is shorter than planning.min_primitive_s";
  }
  if (flown->budget_left) {
    std::cout << "; the route's budget is what the flown part left of the whole flight's "
              << format_number(*flown->budget_per_mission) << ": "
              << format_number(*flown->budget_left) << " per mission";
  }
  std::cout << "\n";
}

nlohmann::json plan_json(const PlanArgs& args, const PlanResult& r, const BaselineSet& base,
                         const PlanPipeline& pipeline, const Mission& mission,
                         const std::optional<Flown>& flown) {
  nlohmann::json baselines = nlohmann::json::array();
  for (const Baseline& b : base.baselines)
    baselines.push_back(baseline_json(b));
  nlohmann::json other_routes = nlohmann::json::array();
  for (const Baseline& b : base.other_routes)
    other_routes.push_back(baseline_json(b));
  nlohmann::json nlp = {
      {"status", "not_run"}, {"iterations", 0}, {"seconds", 0.0}, {"improvement", 0.0}};
  if (r.refinement) {
    nlohmann::json round_log = nlohmann::json::array();
    for (const RefinementRound& round : r.refinement->round_log) {
      round_log.push_back({{"iterations", round.iterations},
                           {"status", round.status},
                           {"accepted", round.accepted},
                           {"start_objective", number_or_null(round.start_objective)},
                           {"final_objective", number_or_null(round.final_objective)},
                           {"start_violations", round.start_violations},
                           {"trust_fraction", round.trust_fraction},
                           {"clearance_m", round.clearance_m}});
    }
    nlp = {{"status", r.refinement->summary.status},
           {"iterations", r.refinement->summary.iterations},
           {"evaluations", r.refinement->summary.evaluations},
           {"rounds", r.refinement->rounds},
           {"round_log", round_log},
           {"improved", r.refinement->improved},
           // "lattice"; "warm_start": the NLP's answer from the rest of the route being
           // flown (--from-state) beat the one from the new lattice route; "reference_route":
           // a mission route from the start (reference_route) beat both.
           {"started_from", started_from(r)},
           // false when --repair-first kept the refined old route without refining the new
           // lattice route
           {"lattice_route_refined", r.lattice_route_refined},
           {"seconds", r.refinement->summary.seconds},
           {"improvement", nlp_improvement(r)},
           {"field_fatalities_per_mission",
            number_or_null(r.refinement->field_fatalities_per_mission)}};
  }
  const double exact = r.risk.fatalities_per_mission;
  const double surrogate = r.surrogate_fatalities_per_mission;
  const PlanningProblem& problem = pipeline.problem();
  nlohmann::json from_state = nullptr;
  if (!args.from_state.empty()) {
    const api::ReplanState s = parse_from_state(args.from_state);
    // time_s: where the route starts (the end of the primitive under way when less than
    // planning.min_primitive_s of it was left at the requested time).
    from_state = {{"trajectory", s.trajectory},
                  {"time_s", flown ? flown->time_s : s.time_s},
                  {"requested_time_s", s.time_s},
                  {"repair_first", args.repair_first},
                  {"north_m", mission.start.position_ned_m.x()},
                  {"east_m", mission.start.position_ned_m.y()},
                  {"altitude_m", -mission.start.position_ned_m.z()},
                  {"heading_deg", mission.start.heading_rad * 180.0 / kPi}};
  }
  return {{"method", args.evaluator.method},
          {"solver", args.solver},
          {"from_state", from_state},
          {"status", to_string(r.status)},
          {"lambda_per_s", r.lambda_per_s},
          // The mission route (from the planning start) the route is, or is refined from, when
          // it beat the planner's own; null otherwise.
          {"reference_route",
           r.reference_route.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.reference_route)},
          // A re-plan's whole flight: the part flown before the state and the planned route.
          {"whole_flight", whole_flight_figures(flown, r)},
          {"planned",
           {{"fatalities_per_mission", number_or_null(exact)},
            {"fatalities_per_flight_hour", number_or_null(r.risk.fatalities_per_flight_hour)},
            {"surrogate_fatalities_per_mission", number_or_null(surrogate)},
            {"surrogate_error_relative",
             exact > 0.0 ? number_or_null((surrogate - exact) / exact) : nlohmann::json(nullptr)},
            {"lost_mass", number_or_null(r.risk.lost_mass)},
            {"duration_s", r.trajectory.duration_s()},
            {"length_m", r.trajectory.length_m()},
            {"feasible", r.feasible},
            {"primitives",
             primitives_json(r.trajectory, r.feasibility, problem.library.gravity_mps2)}}},
          {"limits",
           limits_json(problem.limits,
                       flight_margins(r.trajectory, mission.vehicle, problem.limits,
                                      pipeline.library().min_airspeed_mps(),
                                      pipeline.library().max_airspeed_mps(),
                                      mission.reference.alt_m, problem.library.gravity_mps2))},
          {"baselines", baselines},
          {"other_routes", other_routes},
          {"lattice",
           {{"status", std::string(to_string(r.lattice.status))},
            {"expanded", r.lattice.expanded},
            {"seconds", r.lattice.seconds},
            // The A* heuristic, its bound on the optimal lattice cost at the start, and the time of
            // its set-up (shared by the pipeline's searches) plus its table for this search.
            {"heuristic",
             {{"kind", std::string(to_string(r.lattice.heuristic))},
              {"lower_bound", number_or_null(r.lattice.lower_bound)},
              {"seconds", pipeline.heuristic_setup_seconds() + r.lattice.heuristic_seconds}}},
            {"airspeeds_mps", pipeline.library().airspeeds_mps()},
            {"moves", pipeline.library().moves().size()},
            {"states", pipeline.lattice().state_count()}}},
          {"nlp", nlp}};
}

std::string margins_text(const PrimitiveFeasibility& f) {
  std::string out = "power " + format_number(f.power_margin_w) + " W";
  if (f.load_factor_margin)
    out += ", load factor " + format_number(*f.load_factor_margin);
  if (f.lift_coefficient_margin)
    out += ", C_L " + format_number(*f.lift_coefficient_margin);
  if (f.airspeed_margin_mps)
    out += ", airspeed " + format_number(*f.airspeed_margin_mps) + " m/s";
  return out;
}

// What an NLP that found nothing better left as the route.
const char* kept_unrefined(const PlanResult& r) {
  if (!r.reference_route.empty())
    return "route";
  return r.from_warm_start ? "the rest of the old route" : "lattice route";
}

void print_text(const PlanArgs& args, const PlanResult& r, const BaselineSet& base,
                const std::optional<Flown>& flown) {
  std::cout << "planned route (" << args.evaluator.method << ", solver " << args.solver
            << ", lambda " << format_number(r.lambda_per_s) << " per s): " << r.trajectory.size()
            << " primitives, " << format_number(r.trajectory.duration_s()) << " s, "
            << format_number(r.trajectory.length_m()) << " m, "
            << (r.feasible ? "feasible" : "NOT feasible") << "\n";
  std::cout << "  risk " << format_number(r.risk.fatalities_per_mission)
            << " fatalities per mission, " << format_number(r.risk.fatalities_per_flight_hour)
            << " per flight hour (exact " << args.evaluator.method << "; the optimiser's surrogate "
            << format_number(r.surrogate_fatalities_per_mission) << ")\n";
  print_whole_flight(flown, r);
  std::cout << "  #  airspeed_mps  climb_rate_mps  turn_rate_radps  duration_s  margins\n";
  for (std::size_t k = 0; k < r.trajectory.size(); ++k) {
    const Primitive& p = r.trajectory.primitives()[k];
    std::cout << "  " << k << "  " << format_number(p.airspeed_mps) << "  "
              << format_number(p.climb_rate_mps) << "  " << format_number(p.turn_rate_radps) << "  "
              << format_number(p.duration_s) << "  " << margins_text(r.feasibility[k]) << "\n";
  }
  print_baselines(base, r.risk.fatalities_per_mission);
  if (!r.reference_route.empty()) {
    std::cout << "the route is the mission's '" << r.reference_route << "'"
              << (r.refinement && r.refinement->improved ? ", refined" : "")
              << ": it beats the planner's own route\n";
  } else if (r.from_warm_start) {
    const bool refined = r.refinement && r.refinement->improved;
    if (r.lattice.status != LatticeStatus::found) {
      std::cout << "lattice: no route (" << to_string(r.lattice.status) << ": " << r.lattice.message
                << "); ";
    }
    if (!refined)
      std::cout << "the route is the rest of the old one as it is: no re-planned route beats "
                   "flying on\n";
    else if (r.lattice.status != LatticeStatus::found)
      std::cout << "the route is the refined rest of the old one\n";
  }
  std::cout << "lattice: " << r.lattice.expanded << " states expanded in "
            << format_number(r.lattice.seconds) << " s, risk "
            << format_number(r.lattice.risk_per_mission) << " per mission\n";
  if (r.refinement) {
    const RefinementResult& n = *r.refinement;
    std::cout << "nlp: " << n.summary.solver << " " << n.summary.status << ", "
              << n.summary.iterations << " iterations, " << n.summary.evaluations
              << " evaluations, " << format_number(n.summary.seconds) << " s, improvement "
              << format_number(100.0 * n.improvement()) << "%"
              << (n.improved ? ""
                             : " (" + std::string(kept_unrefined(r)) + " kept: " + n.reason + ")")
              << (r.from_warm_start ? ", from the rest of the old route" : "")
              << (r.from_warm_start && r.lattice.status == LatticeStatus::found &&
                          !r.lattice_route_refined
                      ? " (--repair-first: the new lattice route was not refined)"
                      : "")
              << "\n";
  }
}

std::string primitives_csv(const PlanResult& r) {
  CsvWriter csv(
      {"index", "airspeed_mps", "climb_rate_mps", "turn_rate_radps", "duration_s", "feasible"});
  for (std::size_t k = 0; k < r.trajectory.size(); ++k) {
    const Primitive& p = r.trajectory.primitives()[k];
    csv.integer(static_cast<long long>(k)).number(p.airspeed_mps).number(p.climb_rate_mps);
    csv.number(p.turn_rate_radps).number(p.duration_s);
    csv.integer(r.feasibility[k].feasible ? 1 : 0).end_row();
  }
  return csv.str();
}

std::string pareto_csv(const std::vector<ParetoPoint>& pareto) {
  CsvWriter csv({"lambda_per_s", "status", "fatalities_per_mission", "exact_fatalities_per_mission",
                 "duration_s", "length_m"});
  for (const ParetoPoint& p : pareto) {
    csv.number(p.lambda_per_s).text(to_string(p.status)).number(p.fatalities_per_mission);
    csv.number(p.exact_fatalities_per_mission).number(p.duration_s).number(p.length_m).end_row();
  }
  return csv.str();
}

// JSON `pareto`: one object per --pareto lambda, as pareto.csv's rows (the lattice route of each
// weight, its edge-model and exact risk); null without --pareto.
nlohmann::json pareto_json(const std::vector<ParetoPoint>& pareto, bool asked) {
  if (!asked)
    return nullptr;
  nlohmann::json out = nlohmann::json::array();
  for (const ParetoPoint& p : pareto) {
    const bool planned = p.status == PlanStatus::planned;
    const auto figure = [&](double v) {
      return planned ? number_or_null(v) : nlohmann::json(nullptr);
    };
    out.push_back({{"lambda_per_s", p.lambda_per_s},
                   {"status", std::string(to_string(p.status))},
                   {"fatalities_per_mission", figure(p.fatalities_per_mission)},
                   {"exact_fatalities_per_mission", figure(p.exact_fatalities_per_mission)},
                   {"duration_s", figure(p.duration_s)},
                   {"length_m", figure(p.length_m)}});
  }
  return out;
}

void print_pareto(const std::vector<ParetoPoint>& pareto) {
  if (pareto.empty())
    return;
  std::cout << "Pareto front (--pareto; the lattice route of each lambda, exact "
               "fatalities per mission):\n  lambda_per_s  exact risk  duration_s  length_m\n";
  for (const ParetoPoint& p : pareto) {
    std::cout << "  " << format_number(p.lambda_per_s) << "  ";
    if (p.status != PlanStatus::planned)
      std::cout << to_string(p.status) << "\n";
    else
      std::cout << format_number(p.exact_fatalities_per_mission) << "  "
                << format_number(p.duration_s) << "  " << format_number(p.length_m) << "\n";
  }
}

plot::Image plan_map(const PlanArgs& args, const Mission& mission, const PlanResult& r,
                     const BaselineSet& base) {
  plot::MapFigure fig(mission.layers.geometry());
  fig.set_title(figure_title(mission, args.evaluator.method) + " · planned route");
  fig.set_subtitle(
      "cells: population (people per m²); lines: the planned route and the "
      "mission's other routes");
  fig.add_raster(mission.layers.population_ppm2,
                 plot::scale_for(mission.layers.population_ppm2.values(), "people per m²",
                                 plot::ColourScale::Palette::grey));
  std::size_t colour = 1;  // series colour 0 is the planned route's alone
  for (const auto* list : {&base.baselines, &base.other_routes}) {
    for (const Baseline& b : *list) {
      fig.add_track(b.trajectory.ground_track(mission.layers.geometry().cell_m),
                    plot::series_colour(colour++), 2, b.name);
    }
  }
  fig.add_track(r.trajectory.ground_track(mission.layers.geometry().cell_m), plot::series_colour(0),
                4, kPlannedName);
  add_mission_context(fig, mission);
  return fig.render();
}

// The Pareto front's chart; nothing when no point was planned. Points of the same route (same
// flight time and risk to 1e-9 relative: several lambdas giving one route) are merged into
// one point labelled with all their lambdas.
std::optional<plot::Image> pareto_chart(const std::vector<ParetoPoint>& pareto) {
  plot::LineChart chart;
  chart.title = "risk against flight time";
  chart.x_label = "flight time [s]";
  chart.y_label = "fatalities per mission";
  chart.log_y = true;
  plot::Series front{"Pareto front (λ in s⁻¹ per point)", {}, {}, std::nullopt};
  const auto same = [](double a, double b) {
    return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b));
  };
  for (const ParetoPoint& p : pareto) {
    if (p.status != PlanStatus::planned)
      continue;
    const std::string lambda = plot::format_tick(p.lambda_per_s);
    bool merged = false;
    for (std::size_t i = 0; i < front.x.size() && !merged; ++i) {
      if (same(front.x[i], p.duration_s) && same(front.y[i], p.exact_fatalities_per_mission)) {
        front.point_labels[i] += ", " + lambda;
        merged = true;
      }
    }
    if (!merged) {
      front.x.push_back(p.duration_s);
      front.y.push_back(p.exact_fatalities_per_mission);
      front.point_labels.push_back("λ = " + lambda);
    }
  }
  if (front.x.empty())
    return std::nullopt;
  if (front.x.size() == 1)
    chart.notes.push_back("every λ of the sweep gave the same route");
  chart.series.push_back(front);
  return chart.render();
}

// The names `plan --out` may write.
std::vector<fs::path> output_names(const fs::path& dir) {
  return {dir / "plan_primitives.csv", dir / "plan_mission.yaml", dir / "plan_map.png",
          dir / "pareto.csv", dir / "pareto.png"};
}

// Every file or none: staged in one set, never onto an input, committed when all are written.
void write_outputs(const PlanArgs& args, const Mission& mission, const PlanResult& r,
                   const BaselineSet& base, const std::vector<ParetoPoint>& pareto) {
  args.common.stage("writing the outputs");
  const fs::path dir(args.out_dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw FileError(dir.string() + ": cannot create the output folder (" + ec.message() + ")");
  OutputSet outputs(inputs_of(mission, args.common));
  outputs.stage_text(dir / "plan_primitives.csv", primitives_csv(r));
  Mission planned = mission;
  planned.trajectories.insert(planned.trajectories.begin(),
                              NamedTrajectory{kPlannedName, r.trajectory, "primitives", {}, {}});
  outputs.stage_text(dir / "plan_mission.yaml",
                     mission_to_yaml(planned, fs::absolute(dir).lexically_normal()));
  const plot::Image map = plan_map(args, mission, r, base);
  outputs.stage_with(dir / "plan_map.png",
                     [&map](const fs::path& temp) { plot::write_png(map, temp); });
  if (!pareto.empty()) {
    outputs.stage_text(dir / "pareto.csv", pareto_csv(pareto));
    if (const auto chart = pareto_chart(pareto)) {
      outputs.stage_with(dir / "pareto.png",
                         [&chart](const fs::path& temp) { plot::write_png(*chart, temp); });
    }
  }
  outputs.commit();
}

int exit_for(PlanStatus s) {
  switch (s) {
    case PlanStatus::planned:
      return kOk;
    case PlanStatus::start_blocked:
    case PlanStatus::goal_blocked:
      return kBadInput;
    case PlanStatus::no_path:
    case PlanStatus::over_budget:
      return kNoSolution;
  }
  return kNoSolution;
}

// The request of the flags, on the loaded (and, with --from-state, re-posed) mission. Throws
// InputError for --repair-first where it would be dropped silently.
api::PlanRequest plan_request(const PlanArgs& args, const Mission& mission) {
  api::PlanRequest request;
  request.solver = args.solver;
  request.lambda_per_s = args.lambda_per_s;
  request.nlp_iterations = args.nlp_iterations;
  request.time_limit_s = args.time_limit_s;
  request.threads = args.common.thread_count();
  if (!args.from_state.empty())
    request.warm_start = mission.trajectories.front().trajectory;  // replan_mission put it first
  if (args.budget_per_h || args.budget_per_mission)
    request.budget = RiskBudget{args.budget_per_mission, args.budget_per_h};
  request.repair_first = args.repair_first;
  if (args.repair_first) {
    // Nothing a user asks for is dropped silently: without a solver nothing is refined, and the
    // budget search plans from the new lattice routes only. Refused here, naming the flags,
    // before the evaluator and lattice are built (api::plan refuses it too).
    if (args.solver == "none")
      throw InputError("--repair-first needs an NLP solver (--solver nlopt or ipopt)");
    if (api::plan_budget(mission, request))
      throw InputError("--repair-first does not apply to a risk budget search (" +
                       mission.file.string() +
                       (request.budget ? ", --risk-budget" : ", planning risk budget") +
                       "): it refines the new lattice routes only");
  }
  return request;
}

// The flown part's exact risk, and a per-mission budget (the flag's or the mission's) with what
// the flown part left of it for the route: api::plan gives the route that, and refuses a budget
// the flown part has spent (here before anything is planned). A per-hour budget is a rate the
// route keeps on its own.
void score_flown(const Mission& mission, const api::PlanRequest& request,
                 const RiskEvaluator& evaluator, const RiskScene& scene, Flown& flown) {
  if (!flown.trajectory.empty())
    flown.fatalities_per_mission =
        evaluator.evaluate(flown.trajectory, scene).fatalities_per_mission;
  const std::optional<RiskBudget> budget = api::plan_budget(mission, request);
  if (!budget || !budget->per_mission)
    return;
  flown.budget_per_mission = budget->per_mission;
  flown.budget_left = api::remaining_budget(budget, flown.fatalities_per_mission)->per_mission;
}

// The flight before the route: a re-plan's and the mission's flown_before (replan_mission joined
// them into the posed mission's); none for a plan from the start of a flight.
std::optional<Flown> flown_part(const Mission& posed,
                                const std::optional<api::ReplanState>& requested,
                                const std::optional<api::ReplanState>& state) {
  if (!posed.flown_before && !requested)
    return std::nullopt;
  Flown flown;
  if (requested) {
    flown.requested_time_s = requested->time_s;
    flown.time_s = state->time_s;
  }
  if (posed.flown_before)
    flown.trajectory = *posed.flown_before;
  return flown;
}

int run_plan(PlanArgs& args) {
  args.common.stage("loading the mission");
  Mission mission = load_mission(args.mission_file);
  std::optional<api::ReplanState> requested;
  std::optional<api::ReplanState> state;
  if (!args.from_state.empty()) {
    requested = parse_from_state(args.from_state);
    state = api::committed_state(mission, *requested);
    mission = api::replan_mission(mission, *state);
  }
  std::optional<Flown> flown = flown_part(mission, requested, state);
  api::rename_earlier_planned(mission);
  if (!args.out_dir.empty()) {
    const OutputSet outputs(inputs_of(mission, args.common));
    for (const fs::path& f : output_names(args.out_dir))
      outputs.require_not_input(f);
  }
  api::PlanRequest request = plan_request(args, mission);
  const RiskScene scene = scene_for(mission, args.common);
  args.common.stage("building the " + args.evaluator.method + " evaluator");

  args.evaluator.keep_cells = true;  // the lattice's stencils are the evaluator's cells
  const auto evaluator = make_evaluator(args.evaluator, mission, scene, args.common);
  if (flown)
    score_flown(mission, request, *evaluator, scene, *flown);
  if (flown && mission.flown_before)  // scored above by the plan's evaluator: once is enough
    request.flown_fatalities_per_mission = flown->fatalities_per_mission;
  args.common.stage("planning the route");
  const PlanningProblem problem = api::planning_problem(mission);
  const PlanPipeline pipeline(*evaluator, scene, problem, api::planner_map(*evaluator));
  const PlanResult result = api::plan(pipeline, mission, request);
  if (result.status == PlanStatus::over_budget) {
    // Exit 3, but show the lowest exact risk found and its route (issue 11 part 2).
    std::cerr << mission.file.string() << ": no route within the risk budget: " << result.message
              << "\n";
    const BaselineSet base = make_baselines(mission, result.trajectory, *evaluator, scene, pipeline,
                                            api::plan_options(mission, request));
    if (args.common.json) {
      nlohmann::json out = plan_json(args, result, base, pipeline, mission, flown);
      out["pareto"] = nullptr;  // not swept when no route is within the budget
      print_json(out);
    } else if (!args.common.quiet) {
      print_text(args, result, base, flown);
    }
    return exit_for(result.status);
  }
  if (result.status != PlanStatus::planned) {
    const std::string message = mission.file.string() + ": no route planned (" +
                                std::string(to_string(result.status)) + "): " + result.message;
    std::cerr << message << "\n";
    if (args.common.json)
      print_json({{"valid", false}, {"status", to_string(result.status)}, {"error", message}});
    return exit_for(result.status);
  }
  require_finite_result(result.risk.fatalities_per_flight_hour,
                        "the planned route's fatalities per flight hour", "planning the route");
  require_finite_result(result.risk.fatalities_per_mission,
                        "the planned route's fatalities per mission", "planning the route");
  args.common.stage("scoring the baselines");
  const BaselineSet base = make_baselines(mission, result.trajectory, *evaluator, scene, pipeline,
                                          api::plan_options(mission, request));
  std::vector<ParetoPoint> pareto;
  if (!args.pareto.empty()) {
    args.common.stage("sweeping the Pareto front (--pareto)");
    pareto = pipeline.pareto(parse_lambdas(args.pareto), api::plan_options(mission, request));
  }
  if (!args.out_dir.empty()) {
    // The saved mission starts at the route's start and holds the flight before it as
    // flown_before; it keeps the whole flight's per-mission budget, so that planning or
    // re-planning it keeps the whole flight within the budget.
    if (flown && flown->budget_per_mission) {
      mission.planning.risk_budget_per_mission = flown->budget_per_mission;
      mission.planning.risk_budget_per_h.reset();
    }
    write_outputs(args, mission, result, base, pareto);
  }
  if (args.common.json) {
    nlohmann::json out = plan_json(args, result, base, pipeline, mission, flown);
    out["pareto"] = pareto_json(pareto, !args.pareto.empty());
    print_json(out);
  } else if (!args.common.quiet) {
    print_text(args, result, base, flown);
    print_pareto(pareto);
  }
  const bool within_max_risk =
      !args.max_risk_per_h ||
      within_limit(result.risk.fatalities_per_flight_hour, *args.max_risk_per_h, "--max-risk",
                   "planning the route");
  if (!within_max_risk && !args.common.quiet) {
    std::cerr << "mission-planner: the planned route's risk "
              << format_number(result.risk.fatalities_per_flight_hour)
              << " fatalities per flight hour is above --max-risk " << args.max_risk_per_h->text
              << "\n";
  }
  return result.feasible && within_max_risk ? kOk : kOutsideLimits;
}

}  // namespace

void register_plan_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plan", "Plan a minimum-risk route on the primitive lattice and refine it with an NLP");
  cmd->add_option("mission", args->mission_file, "Mission file (riskplan-mission/1 YAML)")
      ->required();
  add_evaluator_options(*cmd, args->evaluator);
  cmd->add_option("--solver", args->solver,
                  "NLP refinement: nlopt | nlopt-cobyla | ipopt | ipopt-exact (Ipopt with the "
                  "exact Hessian) | none")
      ->check(CLI::IsMember({"nlopt", "nlopt-cobyla", "ipopt", "ipopt-exact", "none"}));
  auto* lambda = add_number_option(*cmd, "--lambda", args->lambda_per_s,
                                   "Weight of flight time [fatalities per second]; 0: minimum risk",
                                   Domain::non_negative);
  lambda->check(in_range(ranges::lambda_per_s));
  auto* per_h = add_number_option(*cmd, "--risk-budget", args->budget_per_h,
                                  "Fastest route under this risk [fatalities per flight hour]",
                                  Domain::positive);
  per_h->check(in_range(ranges::risk_per_h));
  auto* per_mission =
      add_number_option(*cmd, "--risk-budget-per-mission", args->budget_per_mission,
                        "Fastest route under this risk [fatalities per mission]", Domain::positive);
  per_mission->check(in_range(ranges::risk_per_mission));
  lambda->excludes(per_h)->excludes(per_mission);
  per_h->excludes(per_mission);
  cmd->add_option("--pareto", args->pareto,
                  "Comma-separated lambda values for a risk-time Pareto sweep (CSV/PNG in --out)");
  cmd->add_option("--out", args->out_dir,
                  "Folder for plan_primitives.csv, plan_mission.yaml, plan_map.png (and pareto.*)");
  add_whole_option(*cmd, "--nlp-iterations", args->nlp_iterations,
                   "Iteration limit of the NLP per round (default 100)", 1, 100'000'000);
  add_number_option(*cmd, "--time-limit-s", args->time_limit_s,
                    "Wall-clock limit of the NLP [s] (default none: the result then depends only "
                    "on the inputs; a stopped run reports nlp.status time_limit)",
                    Domain::positive)
      ->check(in_range(ranges::duration_s));
  add_limit_option(*cmd, "--max-risk", args->max_risk_per_h,
                   "Exit code 1 when the planned route is above this [fatalities per flight hour]")
      ->check(in_range(ranges::risk_per_h));
  auto* from_state =
      cmd->add_option("--from-state", args->from_state,
                      "Re-plan from TRAJECTORY@SECONDS: the state that many seconds along a "
                      "trajectory of the mission (e.g. planned@90 in the plan_mission.yaml of "
                      "--out); the rest of that trajectory becomes a baseline, and (without a risk "
                      "budget) the NLP refines it beside the new lattice route and keeps the "
                      "better");
  cmd->add_flag("--repair-first", args->repair_first,
                "With --from-state: keep the refined rest of the route when it beats the new "
                "lattice route unrefined, without refining that route (faster; the default "
                "refines both)")
      ->needs(from_state);
  add_common_options(*cmd, args->common);
  cmd->footer(
      "Examples:\n"
      "  mission-planner plan missions/examples/coastal_town.yaml\n"
      "  mission-planner plan missions/examples/city_crossing.yaml --method map --solver none "
      "--out plan --json\n"
      "  mission-planner plan missions/examples/city_crossing.yaml --risk-budget 1e-3 "
      "--pareto 0,1e-8,1e-7,1e-6 --out pareto");
  cmd->callback([args, &exit_code] {
    exit_code = run_guarded(args->common, [&] { return run_plan(*args); });
  });
}

}  // namespace riskplan::cli
