// `mission-planner evaluate MISSION [--method dla|sif|pof|map] [--trajectory NAME] [--json]
// [--csv FILE] [--png FILE]`: per-primitive and total risk of the mission's named trajectories by
// the DLA or SIF corridor of 000, the path POF of 004 or the risk map of 001. The evaluator
// flags and construction are in evaluator_setup.{hpp,cpp}, shared with plan and study.

#include <algorithm>
#include <filesystem>
#include <iomanip>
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
#include "progress.hpp"
#include "riskplan/api/api.hpp"
#include "riskplan/core/csv_writer.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/file_io.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan/plot/figure.hpp"
#include "riskplan/risk/evaluators/dla_corridor.hpp"
#include "riskplan/risk/evaluators/path_pof.hpp"
#include "riskplan/risk/evaluators/sif_corridor.hpp"
#include "route_json.hpp"
#include "sora_section.hpp"

namespace riskplan::cli {
namespace {

namespace fs = std::filesystem;

struct EvaluateArgs {
  std::string mission_file;
  EvaluatorArgs evaluator;
  std::vector<std::string> trajectories;
  std::string csv_file;
  std::string png_file;
  int png_pixels = 1000;
  std::optional<std::string> format;    // --format: of the --png figures (default: by extension)
  std::optional<Limit> max_risk_per_h;  // --max-risk: limit on fatalities per flight hour
  double lost_mass_tolerance = 1e-3;    // --lost-mass-tolerance: warn above (0.1%)
  std::optional<double> max_lost_mass;  // --max-lost-mass: exit code 1 above
  CommonOptions common;
};

struct Evaluated {
  const NamedTrajectory* trajectory = nullptr;
  CorridorEvaluation evaluation;      // pieces only for the corridor methods
  std::vector<PofSeries> pof_series;  // POF against time per event (pof only)
  // A trajectory from the start of a re-planned mission continues its flown_before: the flight
  // an authority judges is both (api::whole_flight).
  std::optional<api::WholeFlight> whole_flight;
};

std::vector<const NamedTrajectory*> selected(const Mission& m, const EvaluateArgs& args) {
  std::vector<const NamedTrajectory*> out;
  if (args.trajectories.empty()) {
    for (const NamedTrajectory& t : m.trajectories)
      out.push_back(&t);
    if (out.empty())
      throw InputError(m.file.string() + ": the mission has no named trajectories to evaluate");
    return out;
  }
  for (const std::string& name : args.trajectories) {
    const NamedTrajectory* t = m.find_trajectory(name);
    if (!t) {
      std::string names;
      for (const NamedTrajectory& n : m.trajectories)
        names += (names.empty() ? "" : ", ") + n.name;
      throw InputError(m.file.string() + ": no trajectory named '" + name + "' (the mission has: " +
                       (names.empty() ? std::string("none") : names) + ")");
    }
    out.push_back(t);
  }
  return out;
}

// The largest share of impact probability off the map: over the primitives (events weighted by
// their rates) and over the events (time-weighted along the trajectory). What
// --lost-mass-tolerance warns about and --max-lost-mass limits.
double worst_lost_mass(const RiskResult& r) {
  double worst = r.lost_mass;
  for (const PrimitiveRisk& p : r.primitives)
    worst = std::max(worst, p.lost_mass);
  for (const auto& [name, value] : r.lost_mass_by_event)
    worst = std::max(worst, value);
  return worst;
}

// One stderr line per trajectory whose lost mass is above the tolerance, naming the worst
// primitive and every event above it.
void warn_lost_mass(const Evaluated& e, double tolerance) {
  const RiskResult& r = e.evaluation.result;
  if (!(worst_lost_mass(r) > tolerance))
    return;
  const PrimitiveRisk* worst = nullptr;
  for (const PrimitiveRisk& p : r.primitives) {
    if (!worst || p.lost_mass > worst->lost_mass)
      worst = &p;
  }
  std::string events;
  for (const auto& [name, value] : r.lost_mass_by_event) {
    if (value > tolerance)
      events += (events.empty() ? "" : ", ") + name + " " + format_number(100.0 * value) + "%";
  }
  std::cerr << "mission-planner: warning: trajectory " << e.trajectory->name << ": "
            << format_number(100.0 * r.lost_mass)
            << "% of the impact probability falls off the map";
  if (worst)
    std::cerr << " (primitive " << worst->index << ": " << format_number(100.0 * worst->lost_mass)
              << "%)";
  if (!events.empty())
    std::cerr << "; by event: " << events;
  std::cerr << "; above --lost-mass-tolerance " << format_number(100.0 * tolerance)
            << "%: risk there is not counted\n";
}

nlohmann::json result_json(const Evaluated& e) {
  const RiskResult& r = e.evaluation.result;
  nlohmann::json primitives = nlohmann::json::array();
  for (const PrimitiveRisk& p : r.primitives) {
    primitives.push_back(
        {{"index", p.index},
         {"fatalities_per_mission", number_or_null(p.fatalities_per_mission)},
         {"fatalities_per_flight_hour", number_or_null(p.fatalities_per_flight_hour)},
         {"duration_s", p.duration_s},
         {"lost_mass", number_or_null(p.lost_mass)}});
  }
  nlohmann::json lost_by_event = nlohmann::json::object();
  for (const auto& [name, value] : r.lost_mass_by_event)
    lost_by_event[name] = number_or_null(value);
  nlohmann::json out = {
      {"name", e.trajectory->name},
      {"fatalities_per_mission", number_or_null(r.fatalities_per_mission)},
      {"fatalities_per_flight_hour", number_or_null(r.fatalities_per_flight_hour)},
      {"duration_s", r.duration_s},
      {"lost_mass", number_or_null(r.lost_mass)},
      {"lost_mass_by_event", lost_by_event},
      {"lost_mass_worst", number_or_null(worst_lost_mass(r))},
      {"report", r.report},
      {"primitives", primitives},
      {"whole_flight",
       e.whole_flight ? whole_flight_json(*e.whole_flight) : nlohmann::json(nullptr)}};
  // Evaluators that split by descent event (pof, map): fatalities per flight hour per event.
  if (!r.events_per_flight_hour.empty()) {
    nlohmann::json events = nlohmann::json::object();
    for (const auto& [name, value] : r.events_per_flight_hour)
      events[name] = number_or_null(value);
    out["events"] = events;
  }
  return out;
}

std::string method_title(const std::string& method) {
  if (method == "dla")
    return "DLA corridor risk (000)";
  if (method == "sif")
    return "SIF corridor risk (000)";
  if (method == "pof")
    return "probability of fatality along the path (004)";
  if (method == "map")
    return "risk map of 001 integrated along the track";
  return method + " risk";
}

void print_human(const Mission& m, const std::string& method, const std::vector<Evaluated>& all) {
  std::cout << "Mission " << m.name << " (" << m.file.string() << "): " << method_title(method)
            << "\n";
  for (const Evaluated& e : all) {
    const RiskResult& r = e.evaluation.result;
    std::cout << "\nTrajectory " << e.trajectory->name << ": " << format_number(r.duration_s)
              << " s, " << format_number(r.fatalities_per_flight_hour)
              << " fatalities per flight hour, " << format_number(r.fatalities_per_mission)
              << " per mission\n"
              << "   #    dt s  fatalities/mission  fatalities/h\n";
    for (const PrimitiveRisk& p : r.primitives) {
      std::cout << std::setw(4) << p.index << std::setw(8) << format_number(p.duration_s)
                << std::setw(20) << format_number(p.fatalities_per_mission) << std::setw(14)
                << format_number(p.fatalities_per_flight_hour) << "\n";
    }
    std::cout << "  " << r.report << "\n";
    if (e.whole_flight)
      std::cout << "  " << whole_flight_text(*e.whole_flight) << "\n";
  }
}

std::string csv_text(const std::string& method, const std::vector<Evaluated>& all) {
  CsvWriter csv({"trajectory", "method", "primitive", "duration_s", "fatalities_per_mission",
                 "fatalities_per_flight_hour"});
  for (const Evaluated& e : all) {
    const RiskResult& r = e.evaluation.result;
    for (const PrimitiveRisk& p : r.primitives) {
      csv.text(e.trajectory->name).text(method).integer(static_cast<long long>(p.index));
      csv.number(p.duration_s).number(p.fatalities_per_mission);
      csv.number(p.fatalities_per_flight_hour).end_row();
    }
    csv.text(e.trajectory->name).text(method).text("total").number(r.duration_s);
    csv.number(r.fatalities_per_mission).number(r.fatalities_per_flight_hour).end_row();
    if (const auto& w = e.whole_flight) {
      csv.text(e.trajectory->name).text(method).text("whole_flight").number(w->duration_s);
      csv.number(w->fatalities_per_mission).number(w->fatalities_per_flight_hour()).end_row();
    }
  }
  return csv.str();
}

// The route chart files beside the map: <stem>_route_<trajectory><ext>.
fs::path route_chart_file(const fs::path& map_file, const std::string& trajectory,
                          plot::Format format) {
  std::string safe;
  for (char c : trajectory)
    safe += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return map_file.parent_path() /
         (map_file.stem().string() + "_route_" + safe + figure_extension(format));
}

// The map: population under the trajectories coloured by their per-primitive risk, no-fly
// zones, obstacles the routes could reach, start and goal.
plot::MapFigure evaluate_map(const Mission& m, const std::string& method,
                             const std::vector<Evaluated>& all, int pixels) {
  plot::MapFigure fig(m.layers.geometry(), std::max(64, pixels));
  fig.set_title(figure_title(m, method_title(method)));
  // The population the routes fly over; the corridors of 000 are a few metres wide, thinner
  // than the tracks at map scale, so the risk shows on the tracks themselves.
  fig.set_subtitle(
      "cells: population (people per m²); tracks: fatalities per flight hour of "
      "each primitive");
  plot::ColourScale s = plot::scale_for(m.layers.population_ppm2.values(), "people per m²",
                                        plot::ColourScale::Palette::grey);
  fig.add_raster(m.layers.population_ppm2, s);
  std::vector<double> track_values;
  for (const Evaluated& e : all)
    for (const PrimitiveRisk& p : e.evaluation.result.primitives)
      track_values.push_back(p.fatalities_per_flight_hour);
  plot::ColourScale track = plot::scale_for(track_values, "track: fatalities per flight hour",
                                            plot::ColourScale::Palette::viridis);
  track.marks.push_back({kTargetLevelPerHour, "TLS 1e-6"});
  for (const Evaluated& e : all) {
    std::vector<double> values;
    for (const PrimitiveRisk& p : e.evaluation.result.primitives)
      values.push_back(p.fatalities_per_flight_hour);
    add_trajectory(fig, *e.trajectory, values, track, m.layers.geometry().cell_m);
  }
  // Obstacles that reach the lowest altitude flown (above the reference) are the ones that
  // matter here; lower buildings would bury the map.
  double lowest = INFINITY;
  for (const Evaluated& e : all)
    for (std::size_t k = 0; k <= e.trajectory->trajectory.size(); ++k)
      lowest = std::min(lowest, -e.trajectory->trajectory.primitive_start(k).position_ned_m.z());
  add_mission_context(fig, m, std::isfinite(lowest) ? std::optional(lowest) : std::nullopt);
  return fig;
}

// The corridors are kept for the PNG; other evaluators give the result alone.
// The path POF with a progress bar (drawn only on a terminal, after the first second).
PathPofResult evaluate_pof(const PathPofEvaluator& pof, const NamedTrajectory& t,
                           const RiskScene& scene, const CommonOptions& common) {
  std::optional<Progress> bar;
  std::size_t shown = 0;
  const PofProgress progress = [&](std::size_t done, std::size_t total) {
    if (!bar)
      bar.emplace("pof " + t.name, total, common);
    bar->advance(done - shown);
    shown = done;
  };
  return pof.evaluate_detailed(t.trajectory, scene, progress);
}

Evaluated evaluate_one(const RiskEvaluator& evaluator, const NamedTrajectory& named,
                       const RiskScene& scene, const CommonOptions& common) {
  const Trajectory& trajectory = named.trajectory;
  if (const auto* pof = dynamic_cast<const PathPofEvaluator*>(&evaluator)) {
    PathPofResult r = evaluate_pof(*pof, named, scene, common);
    return Evaluated{&named, CorridorEvaluation{std::move(r.result), {}}, std::move(r.series),
                     std::nullopt};
  }
  if (const auto* dla = dynamic_cast<const DlaCorridorEvaluator*>(&evaluator))
    return Evaluated{&named, dla->evaluate_with_corridors(trajectory, scene), {}, std::nullopt};
  if (const auto* sif = dynamic_cast<const SifCorridorEvaluator*>(&evaluator))
    return Evaluated{&named, sif->evaluate_with_corridors(trajectory, scene), {}, std::nullopt};
  return Evaluated{
      &named, CorridorEvaluation{evaluator.evaluate(trajectory, scene), {}}, {}, std::nullopt};
}

// Both files or neither: staged, and committed only when both are written; never onto an input.
void write_outputs(const EvaluateArgs& args, const Mission& mission,
                   const std::vector<Evaluated>& all) {
  if (args.csv_file.empty() && args.png_file.empty())
    return;
  args.common.stage("writing the outputs");
  OutputSet outputs(inputs_of(mission, args.common));
  if (!args.csv_file.empty())
    outputs.stage_text(args.csv_file, csv_text(args.evaluator.method, all));
  if (!args.png_file.empty()) {
    const plot::Format format = figure_format(args.png_file, args.format);
    const plot::MapFigure map = evaluate_map(mission, args.evaluator.method, all, args.png_pixels);
    outputs.stage_with(args.png_file, [&](const fs::path& temp) { map.save(temp, format); });
    for (const Evaluated& e : all) {
      const plot::LineChart chart = route_risk_chart(mission, args.evaluator.method, *e.trajectory,
                                                     e.evaluation.result, e.pof_series);
      outputs.stage_with(route_chart_file(args.png_file, e.trajectory->name, format),
                         [&](const fs::path& temp) { chart.save(temp, format, 1000, 560); });
    }
  }
  outputs.commit();
}

// Refuses --csv/--png onto an input before any work is done (staging checks again).
void check_outputs(const EvaluateArgs& args, const Mission& mission) {
  const OutputSet outputs(inputs_of(mission, args.common));
  for (const std::string& f : {args.csv_file, args.png_file}) {
    if (!f.empty())
      outputs.require_not_input(f);
  }
  if (!args.png_file.empty()) {
    for (const NamedTrajectory* t : selected(mission, args))
      outputs.require_not_input(
          route_chart_file(args.png_file, t->name, figure_format(args.png_file, args.format)));
  }
}

int run_evaluate(EvaluateArgs& args) {
  args.common.stage("loading the mission");
  const Mission mission = load_mission(args.mission_file);
  check_outputs(args, mission);
  const RiskScene scene = scene_for(mission, args.common);
  const auto chosen = selected(mission, args);
  args.common.stage("building the " + args.evaluator.method + " evaluator");
  const auto evaluator = make_evaluator(args.evaluator, mission, scene, args.common);
  std::optional<double> flown;
  if (mission.flown_before) {
    args.common.stage("evaluating the flight before the mission's start (flown_before, " +
                      args.evaluator.method + ")");
    flown = api::flown_before_risk(mission, *evaluator, scene);
  }
  std::vector<Evaluated> all;
  for (const NamedTrajectory* t : chosen) {
    const std::string stage =
        "evaluating trajectory " + t->name + " (" + args.evaluator.method + ")";
    args.common.stage(stage);
    all.push_back(evaluate_one(*evaluator, *t, scene, args.common));
    const RiskResult& r = all.back().evaluation.result;
    require_finite_result(r.fatalities_per_flight_hour, "fatalities per flight hour", stage);
    require_finite_result(r.fatalities_per_mission, "fatalities per mission", stage);
    if (flown)
      all.back().whole_flight = api::whole_flight(mission, t->trajectory, r, *flown);
  }
  write_outputs(args, mission, all);
  // With --max-risk, a trajectory above the limit is a result outside limits (exit code 1); a
  // non-finite risk was refused above, so the gate never opens on NaN.
  const auto above_limit = [&](const Evaluated& e) {
    return args.max_risk_per_h &&
           !within_limit(e.evaluation.result.fatalities_per_flight_hour, *args.max_risk_per_h,
                         "--max-risk", "evaluating trajectory " + e.trajectory->name);
  };
  // A lost mass that is not a number fails the --max-lost-mass gate too.
  const auto above_lost = [&](const Evaluated& e) {
    return args.max_lost_mass && !(worst_lost_mass(e.evaluation.result) <= *args.max_lost_mass);
  };
  bool within = true;
  bool within_lost = true;
  for (const Evaluated& e : all) {
    within = within && !above_limit(e);
    within_lost = within_lost && !above_lost(e);
    if (!args.common.quiet)
      warn_lost_mass(e, args.lost_mass_tolerance);
  }
  if (args.common.json) {
    nlohmann::json trajectories = nlohmann::json::array();
    for (const Evaluated& e : all) {
      trajectories.push_back(result_json(e));
      // SORA 2.5 ground risk class of the trajectory; a vehicle the classification cannot
      // handle gets the reason instead of failing the evaluation.
      try {
        trajectories.back()["sora"] = sora_json(assess_sora(mission, *e.trajectory));
      } catch (const InputError& error) {
        trajectories.back()["sora"] = {{"error", error.what()}};
      }
      if (args.max_risk_per_h)
        trajectories.back()["within_max_risk"] = !above_limit(e);
      if (args.max_lost_mass)
        trajectories.back()["within_max_lost_mass"] = !above_lost(e);
    }
    nlohmann::json out = {{"method", args.evaluator.method},
                          {"mission", mission.name},
                          {"trajectories", trajectories}};
    // A re-planned mission's flight before its start, by the same method; null otherwise.
    out["flown_before"] = flown ? nlohmann::json{{"duration_s", mission.flown_before->duration_s()},
                                                 {"fatalities_per_mission", number_or_null(*flown)}}
                                : nlohmann::json(nullptr);
    if (args.max_risk_per_h) {
      out["max_risk_per_flight_hour"] = args.max_risk_per_h->value;
      out["within_max_risk"] = within;
    }
    out["lost_mass_tolerance"] = args.lost_mass_tolerance;
    if (args.max_lost_mass) {
      out["max_lost_mass"] = *args.max_lost_mass;
      out["within_max_lost_mass"] = within_lost;
    }
    print_json(out);
  } else if (!args.common.quiet) {
    print_human(mission, args.evaluator.method, all);
    for (const Evaluated& e : all) {
      if (above_limit(e)) {
        std::cout << "\n! trajectory " << e.trajectory->name << ": "
                  << format_number(e.evaluation.result.fatalities_per_flight_hour)
                  << " fatalities per flight hour is above --max-risk " << args.max_risk_per_h->text
                  << "\n";
      }
      if (above_lost(e)) {
        std::cout << "\n! trajectory " << e.trajectory->name << ": "
                  << format_number(100.0 * worst_lost_mass(e.evaluation.result))
                  << "% of the impact probability off the map is above --max-lost-mass "
                  << format_number(100.0 * *args.max_lost_mass) << "%\n";
      }
    }
  }
  return within && within_lost ? kOk : kOutsideLimits;
}

}  // namespace

void register_evaluate_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "evaluate",
      "Risk of the mission's trajectories, per primitive and in total, by the DLA or "
      "SIF corridor of Avanzini & Martinez or the path POF of la Cour-Harbo (exit 0 ok, 1 above "
      "--max-risk or --max-lost-mass, 2 bad input)");
  cmd->add_option("mission", args->mission_file, "Mission file (riskplan-mission/1 YAML)")
      ->required();
  cmd->add_option("--trajectory", args->trajectories,
                  "Evaluate only this named trajectory (repeatable; default: all)");
  cmd->add_option("--csv", args->csv_file, "Also write per-primitive risk to this CSV file");
  cmd->add_option("--png", args->png_file,
                  "Also draw the risk map of the trajectories (corridor risk per cell, or "
                  "population, under the tracks coloured by per-primitive risk) to this file, "
                  "and the risk along each route to <stem>_route_<trajectory> beside it (PNG, "
                  "or SVG / PDF by extension or --format)");
  add_format_option(*cmd, args->format);
  add_whole_option(*cmd, "--png-size", args->png_pixels, "Longer side of the PNG [pixels]", 16,
                   8000)
      ->capture_default_str();
  add_evaluator_options(*cmd, args->evaluator);
  add_limit_option(
      *cmd, "--max-risk", args->max_risk_per_h,
      "Limit on fatalities per flight hour (e.g. 1e-6): exit code 1 when a trajectory is above")
      ->check(in_range(ranges::risk_per_h));
  add_number_option(*cmd, "--lost-mass-tolerance", args->lost_mass_tolerance,
                    "Warn on stderr when more than this share of a primitive's or an event's "
                    "impact probability falls off the map (risk there is not counted)",
                    Domain::non_negative)
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  add_number_option(*cmd, "--max-lost-mass", args->max_lost_mass,
                    "Exit code 1 when more than this share of a primitive's or an event's impact "
                    "probability falls off the map (e.g. 0.001)",
                    Domain::non_negative)
      ->check(CLI::Range(0.0, 1.0));
  add_common_options(*cmd, args->common);
  cmd->footer(
      "Example:\n  mission-planner evaluate missions/examples/coastal_town.yaml "
      "--method sif --trajectory C --png c.png\n  mission-planner evaluate "
      "missions/examples/kolding_aalborg.yaml --method pof --json");
  cmd->callback([args, &exit_code] {
    exit_code = run_guarded(args->common, [&] { return run_evaluate(*args); });
  });
}

}  // namespace riskplan::cli
