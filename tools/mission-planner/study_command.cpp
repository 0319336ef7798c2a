// `mission-planner study MISSION --vary NAME=LO:HI:STEP [--vary ...] [--vehicle NAME ...]
// [--method dla,sif,...] [--out DIR] [--json]`: risk of the mission's trajectories over a grid of
// one or two parameters and a list of catalogue vehicles. One CSV row per combination, trajectory,
// method and event; PNG line charts of risk against the first varied parameter per method and
// event, with the 1e-6 per flight hour line of 001 section 5.2.
//
// What each parameter changes:
//  - altitude_m: the start altitude of every trajectory [m above the reference point]; climb
//    rates are kept, so the whole altitude profile shifts by the same amount.
//  - airspeed_mps: every primitive's airspeed V. Climb rate and turn rate are scaled by the same
//    factor k = V_new / V and the duration by 1 / k, so the flight path angle, the ground track,
//    the altitude profile and the turn radii stay the same: the same route, flown faster or
//    slower. Hover primitives (V = 0) have no track to keep and are left as they are.
//  - wind_speed_mps: the mission's mean wind speed (direction and spread unchanged).
// The risk map of 001 (--method map) is computed for the studied flight conditions: its altitude
// distribution moved to the studied altitude, its airspeed N(V, 0.1 V) (fixed wing) or U(0, V)
// (rotorcraft) for a studied airspeed V (001 section 4).
// Every combination uses the same seed (--seed, else the mission's), whatever the thread count:
// common random numbers, so neighbouring values differ by the parameter and not by sampling
// noise, and the results are identical on 1 or N threads.
// The rows come from api::study (riskplan/api/study.hpp), with the CLI's evaluator options; this
// file turns them into the CSV, the charts, the JSON and the text.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "evaluator_setup.hpp"
#include "figures.hpp"
#include "mpi_session.hpp"
#include "progress.hpp"
#include "riskplan/api/study.hpp"
#include "riskplan/core/csv_writer.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/file_io.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan/plot/figure.hpp"

namespace riskplan::cli {
namespace {

namespace fs = std::filesystem;

constexpr double kTargetPerHour = 1e-6;  // 001 section 5.2: equivalent level of safety

struct StudyArgs {
  std::string mission_file;
  std::vector<std::string> vary;
  std::vector<std::string> vehicles;
  std::vector<std::string> methods{"dla"};
  std::vector<std::string> trajectories;
  std::string out_dir;
  int png_width = 900;
  int png_height = 600;
  std::optional<std::string> format;  // --format of the charts: png (default), svg or pdf
  EvaluatorArgs evaluator;
  CommonOptions common;
};

using Axis = api::StudyAxis;
using Row = api::StudyRow;

/// The study's shape, for the outputs: its axes, vehicles and trajectories.
struct Plan {
  std::vector<Axis> axes;
  std::vector<std::string> vehicles;      ///< as the rows name them
  std::vector<std::string> trajectories;  ///< the studied ones, in mission order
  std::size_t grid_points = 1;            ///< product of the non-wind axes' sizes
  std::size_t combinations = 1;           ///< vehicles x winds x grid points
};

// The request api::study runs (the same rows as before the CLI used it: the api's code was the
// CLI's), and the shape the outputs need.
api::StudyRequest request_of(const StudyArgs& args) {
  if (args.vary.empty() || args.vary.size() > 2)
    throw InputError("study needs one or two --vary NAME=LO:HI:STEP options, got " +
                     std::to_string(args.vary.size()));
  api::StudyRequest r;
  for (const std::string& v : args.vary)
    r.axes.push_back(api::parse_study_axis(v));
  r.vehicles = args.vehicles;
  r.methods = args.methods;
  r.trajectories = args.trajectories;
  r.seed = args.common.seed;
  r.threads = args.common.thread_count();
  r.validate();
  return r;
}

Plan plan_of(const Mission& mission, const api::StudyRequest& r) {
  Plan plan;
  plan.axes = r.axes;
  plan.vehicles = r.vehicles;
  if (plan.vehicles.empty())
    plan.vehicles.push_back(mission.vehicle_source.empty() ? "mission vehicle"
                                                           : mission.vehicle_source);
  for (const NamedTrajectory& t : mission.trajectories)
    if (r.trajectories.empty() || std::ranges::find(r.trajectories, t.name) != r.trajectories.end())
      plan.trajectories.push_back(t.name);
  std::size_t winds = 1;
  for (const Axis& a : plan.axes)
    (a.name == "wind_speed_mps" ? winds : plan.grid_points) *= a.values.size();
  plan.combinations = plan.vehicles.size() * winds * plan.grid_points;
  return plan;
}

// The evaluators of the study with the CLI's evaluator options (--fall, --sheltering, the SIF
// table cache, ...), one thread each: api::study already runs one combination per thread.
api::EvaluatorFactory cli_factory(const StudyArgs& args) {
  return [&args](const std::string& method, const Mission& mission, const RiskScene& scene) {
    EvaluatorArgs e = args.evaluator;
    e.method = method;
    CommonOptions one = args.common;
    one.threads = 1;
    return make_evaluator(e, mission, scene, one);
  };
}

// The rows, with a progress bar; a row that was not evaluated keeps no numbers (NaN: empty in
// the CSV, null in the JSON), not the api's zeros.
std::vector<Row> run_rows(const Mission& mission, const api::StudyRequest& request,
                          const Plan& plan, const StudyArgs& args) {
  // This process's share of the combinations (all of them but under mpirun); only rank 0 shows
  // its bar.
  std::size_t own = 0;
  for (std::size_t c = 0; c < plan.combinations; ++c)
    own += c % request.ranks == request.rank ? 1 : 0;
  CommonOptions common = args.common;
  common.quiet = common.quiet || request.rank != 0;
  Progress bar("study", own, common);
  std::size_t shown = 0;
  api::Progress progress;
  progress.report = [&](std::size_t done, std::size_t) {
    bar.advance(done - shown);
    shown = done;
  };
  std::vector<Row> rows = api::study(mission, request, cli_factory(args), progress);
  bar.finish();
  for (Row& r : rows) {
    if (!r.error.empty())
      r.fatalities_per_mission = r.fatalities_per_flight_hour = r.duration_s = NAN;
  }
  return rows;
}

std::string csv_text(const Plan& plan, const std::vector<Row>& rows) {
  std::vector<std::string> header{"vehicle"};
  for (const Axis& a : plan.axes)
    header.push_back(a.name);
  for (const char* name :
       {"trajectory", "method", "event", "fatalities_per_flight_hour", "fatalities_per_mission",
        "duration_s", "feasible", "infeasible_reason", "error"})
    header.emplace_back(name);
  CsvWriter csv(header);
  for (const Row& r : rows) {
    csv.text(r.vehicle);
    for (double p : r.parameters)
      csv.number(p);
    csv.text(r.trajectory).text(r.method).text(r.event);
    csv.number(r.fatalities_per_flight_hour).number(r.fatalities_per_mission).number(r.duration_s);
    csv.boolean(r.feasible).text(r.infeasible_reason).text(r.error).end_row();
  }
  return csv.str();
}

std::string file_safe(const std::string& text) {
  std::string out;
  for (char c : text)
    out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return out;
}

// One chart per method and event: risk per flight hour against the first axis, one line per
// vehicle, trajectory and value of the second axis; above six lines, small multiples (one
// panel per vehicle and trajectory, the second axis' values as its lines). Infeasible points
// are crossed and their reasons listed under the chart. Returns the files written.
std::vector<fs::path> write_charts(const fs::path& dir, const Mission& mission, const Plan& plan,
                                   const std::vector<Row>& rows, const StudyArgs& args,
                                   OutputSet& outputs) {
  std::map<std::pair<std::string, std::string>, std::map<std::string, plot::Series>> charts;
  std::map<std::pair<std::string, std::string>, std::vector<std::string>> reasons;
  // A line's name holds only what differs between the lines.
  const bool several_vehicles = plan.vehicles.size() > 1;
  const bool several_routes = plan.trajectories.size() > 1;
  const bool second_axis = plan.axes.size() == 2 && plan.axes[1].values.size() > 1;
  for (const Row& r : rows) {
    std::string name, panel;
    auto add = [](std::string& to, const std::string& part) {
      to += (to.empty() ? "" : ", ") + part;
    };
    if (several_vehicles)
      add(panel, r.vehicle);
    if (several_routes)
      add(panel, "trajectory " + r.trajectory);
    name = panel;
    if (second_axis)
      add(name, plan.axes[1].name + " " + plot::format_tick(r.parameters[1]));
    if (name.empty())
      name = r.trajectory;
    const auto key = std::make_pair(r.method, r.event);
    plot::Series& s = charts[key][name];
    s.name = name;
    // In small multiples the panel names the vehicle and trajectory, the line the second axis.
    s.panel = second_axis ? panel : std::string();
    s.x.push_back(r.parameters[0]);
    s.y.push_back(r.fatalities_per_flight_hour);
    s.flagged.push_back(!r.feasible && r.error.empty());
    if (!r.feasible && r.error.empty() && !r.infeasible_reason.empty()) {
      auto& list = reasons[key];
      if (std::ranges::find(list, r.infeasible_reason) == list.end())
        list.push_back(r.infeasible_reason);
    }
  }
  const plot::Format format = figure_format(dir / "x.png", args.format);
  std::vector<fs::path> files;
  for (auto& [key, series] : charts) {
    plot::LineChart chart;
    chart.title = mission.name + ": " + key.first + " risk, " + key.second;
    chart.x_label = plan.axes[0].name;
    chart.y_label = "fatalities per flight hour";
    chart.flag_label = "infeasible (reasons below)";
    bool positive = false, finite = false;
    for (auto& [name, s] : series) {
      for (double y : s.y) {
        positive = positive || (std::isfinite(y) && y > 0.0);
        finite = finite || std::isfinite(y);
      }
      chart.series.push_back(std::move(s));
    }
    if (chart.small_multiples()) {
      // Each panel's lines: the second axis' values, named without the panel's part.
      for (plot::Series& s : chart.series)
        if (!s.panel.empty() && s.name.size() > s.panel.size() + 2)
          s.name = s.name.substr(s.panel.size() + 2);
    }
    for (const std::string& why : reasons[key])
      chart.notes.push_back("infeasible: " + why);
    if (chart.notes.size() > 4) {
      const std::size_t more = chart.notes.size() - 3;
      chart.notes.resize(3);
      chart.notes.push_back("... and " + std::to_string(more) + " more reasons in study.csv");
    }
    if (!finite) {
      if (!args.common.quiet)
        std::cerr << "mission-planner: no " << key.first << " " << key.second
                  << " value could be evaluated; no chart drawn\n";
      continue;
    }
    chart.log_y = positive;  // a log axis needs a positive value; all zero: linear
    if (positive)
      chart.reference_lines.push_back({kTargetPerHour, "TLS 1e-6 per flight hour"});
    const fs::path file = dir / ("risk_" + file_safe(key.first) + "_" + file_safe(key.second) +
                                 figure_extension(format));
    outputs.stage_with(file, [&](const fs::path& temp) {
      chart.save(temp, format, args.png_width, args.png_height);
    });
    files.push_back(file);
  }
  return files;
}

// A row not evaluated (its error says why) has no figures: null, as its CSV fields are empty. An
// evaluated row's figures stay numbers, so a NaN there is refused by print_json.
nlohmann::json row_json(const Plan& plan, const Row& r) {
  const auto figure = [&](double v) {
    return r.error.empty() ? number_or_null(v) : nlohmann::json(nullptr);
  };
  nlohmann::json j = {{"vehicle", r.vehicle},
                      {"trajectory", r.trajectory},
                      {"method", r.method},
                      {"event", r.event},
                      {"fatalities_per_flight_hour", figure(r.fatalities_per_flight_hour)},
                      {"fatalities_per_mission", figure(r.fatalities_per_mission)},
                      {"duration_s", figure(r.duration_s)},
                      {"feasible", r.feasible},
                      {"infeasible_reason", r.infeasible_reason},
                      {"error", r.error}};
  for (std::size_t a = 0; a < plan.axes.size(); ++a)
    j[plan.axes[a].name] = r.parameters[a];
  return j;
}

void print_human(const Mission& mission, const Plan& plan, const std::vector<Row>& rows,
                 const std::vector<fs::path>& files) {
  std::cout << "Study of mission " << mission.name << " (" << mission.file.string()
            << "): " << plan.combinations << " combinations x " << plan.trajectories.size()
            << " trajectories\n\n";
  std::cout << std::left << std::setw(16) << "vehicle";
  for (const Axis& a : plan.axes)
    std::cout << std::setw(16) << a.name;
  // Names longer than the column would run into the method's.
  int name_width = 12;
  for (const Row& r : rows)
    name_width = std::max(name_width, static_cast<int>(r.trajectory.size()) + 2);
  std::cout << std::setw(name_width) << "trajectory" << std::setw(8) << "method" << std::setw(12)
            << "event" << std::setw(14) << "per hour" << std::setw(14) << "per mission"
            << "feasible\n";
  for (const Row& r : rows) {
    std::cout << std::setw(16) << r.vehicle;
    for (double p : r.parameters)
      std::cout << std::setw(16) << format_number(p);
    std::cout << std::setw(name_width) << r.trajectory << std::setw(8) << r.method << std::setw(12)
              << r.event;
    if (r.error.empty())
      std::cout << std::setw(14) << format_number(r.fatalities_per_flight_hour) << std::setw(14)
                << format_number(r.fatalities_per_mission) << (r.feasible ? "yes" : "no");
    else
      std::cout << "not evaluated: " << r.error;
    std::cout << "\n";
  }
  for (const fs::path& f : files)
    std::cout << "wrote " << f.string() << "\n";
}

// study.csv and the charts, all or none, never onto an input.
std::vector<fs::path> write_outputs(const StudyArgs& args, const Mission& mission, const Plan& plan,
                                    const std::vector<Row>& rows) {
  args.common.stage("writing the outputs");
  const fs::path dir(args.out_dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw FileError(dir.string() + ": cannot create the output folder (" + ec.message() + ")");
  OutputSet outputs(inputs_of(mission, args.common));
  std::vector<fs::path> files{dir / "study.csv"};
  outputs.stage_text(files.back(), csv_text(plan, rows));
  const auto charts = write_charts(dir, mission, plan, rows, args, outputs);
  files.insert(files.end(), charts.begin(), charts.end());
  outputs.commit();
  return files;
}

// A risk that came out NaN or infinite is a row that was not evaluated, never a number.
int run_study(StudyArgs& args) {
  args.common.stage("loading the mission");
  const Mission mission = load_mission(args.mission_file);
  if (!args.out_dir.empty())
    OutputSet(inputs_of(mission, args.common))
        .require_not_input(fs::path(args.out_dir) / "study.csv");
  api::StudyRequest request = request_of(args);
  // Under mpirun, rank r evaluates the combinations c with c mod N = r, and rank 0 gathers the
  // rows in study order, writes and prints: the same outputs as one process, for any N.
  request.rank = static_cast<std::size_t>(mpi::rank());
  request.ranks = static_cast<std::size_t>(mpi::size());
  const Plan plan = plan_of(mission, request);
  args.common.stage("evaluating the study's combinations");
  const std::vector<Row> rows = mpi::gather_study_rows(run_rows(mission, request, plan, args));
  if (request.rank != 0)
    return kOk;
  std::vector<fs::path> files;
  if (!args.out_dir.empty())
    files = write_outputs(args, mission, plan, rows);
  const std::size_t failed = static_cast<std::size_t>(
      std::ranges::count_if(rows, [](const Row& r) { return !r.error.empty(); }));
  if (args.common.json) {
    nlohmann::json axes = nlohmann::json::array(), out_rows = nlohmann::json::array(),
                   out_files = nlohmann::json::array();
    for (const Axis& a : plan.axes)
      axes.push_back({{"name", a.name}, {"values", a.values}});
    for (const Row& r : rows)
      out_rows.push_back(row_json(plan, r));
    for (const fs::path& f : files)
      out_files.push_back(f.string());
    print_json({{"mission", mission.name},
                {"vary", axes},
                {"methods", args.methods},
                {"trajectories", plan.trajectories.size()},
                {"combinations", plan.combinations},
                {"rows", out_rows},
                {"rows_not_evaluated", failed},
                {"files", out_files}});
  } else if (!args.common.quiet) {
    print_human(mission, plan, rows, files);
  }
  // Exit 1 when some combination could not be evaluated (its rows say why).
  return failed == 0 ? kOk : kOutsideLimits;
}

}  // namespace

void register_study_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<StudyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "study",
      "Risk of the mission's trajectories over a grid of altitudes, airspeeds or wind speeds and "
      "a list of vehicles: CSV and line charts (exit 0 ok, 1 some combination not evaluated, "
      "2 bad input)");
  cmd->add_option("mission", args->mission_file, "Mission file (riskplan-mission/1 YAML)")
      ->required();
  cmd->add_option("--vary", args->vary,
                  "NAME=LO:HI:STEP or NAME=V1,V2,... with NAME altitude_m (start altitude, "
                  "climb rates kept), airspeed_mps (same track flown at this airspeed) or "
                  "wind_speed_mps (mean wind); once or twice")
      ->required();
  cmd->add_option("--vehicle", args->vehicles,
                  "Catalogue vehicle to study instead of the mission's (repeatable)");
  cmd->add_option("--trajectory", args->trajectories,
                  "Study only this named trajectory (repeatable; default: all)");
  cmd->add_option("--out", args->out_dir,
                  "Folder for study.csv and the charts risk_<method>_<event>.png");
  add_whole_option(*cmd, "--png-width", args->png_width, "Chart width [pixels]", 200, 8000)
      ->capture_default_str();
  add_whole_option(*cmd, "--png-height", args->png_height, "Chart height [pixels]", 150, 8000)
      ->capture_default_str();
  add_format_option(*cmd, args->format);
  add_evaluator_options(*cmd, args->evaluator);
  // The study takes several methods at once, so it replaces the single --method.
  cmd->remove_option(cmd->get_option("--method"));
  cmd->add_option("--method", args->methods,
                  "Evaluators, comma-separated or repeated (dla, sif, pof, map as built)")
      ->delimiter(',')
      ->capture_default_str();
  add_common_options(*cmd, args->common);
  cmd->footer(
      "Examples:\n  mission-planner study missions/examples/coastal_town.yaml "
      "--vary altitude_m=30:120:10 --method dla,sif --out study\n"
      "  mission-planner study missions/examples/coastal_town.yaml --vary altitude_m=30:120:30 "
      "--vary airspeed_mps=15,20,25 --vehicle Talon --vehicle Disco --json");
  cmd->callback([args, &exit_code] {
    exit_code = run_guarded(args->common, [&] { return run_study(*args); });
  });
}

}  // namespace riskplan::cli
