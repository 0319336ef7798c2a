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

#include <algorithm>
#include <cmath>
#include <deque>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "commands.hpp"
#include "evaluator_setup.hpp"
#include "figures.hpp"
#include "progress.hpp"
#include "riskplan/core/csv_writer.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/file_io.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/core/parallel.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan/missions/mission_check.hpp"
#include "riskplan/missions/vehicle_catalogue.hpp"
#include "riskplan/plot/figure.hpp"

namespace riskplan::cli {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kMaxValuesPerParameter = 1000;
constexpr double kTargetPerHour = 1e-6;  // 001 section 5.2: equivalent level of safety

/// One varied parameter and its values.
struct Axis {
  std::string name;  ///< altitude_m | airspeed_mps | wind_speed_mps
  std::vector<double> values;
};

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

/// One output row: a combination, a trajectory, a method and an event ("total" or one of the
/// descent events the evaluator splits into).
struct Row {
  std::string vehicle;
  std::vector<double> parameters;  ///< in the order of the axes
  std::string trajectory;
  std::string method;
  std::string event = "total";
  double fatalities_per_mission = NAN;
  double fatalities_per_flight_hour = NAN;
  double duration_s = NAN;
  bool feasible = false;
  std::string infeasible_reason;
  std::string error;  ///< why it could not be evaluated; empty when it was
};

double parse_value(const std::string& text, const std::string& whole) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v))
    throw InputError("--vary '" + whole + "': '" + text + "' is not a finite number");
  return v;
}

void check_domain(const Axis& axis, const std::string& whole) {
  for (double v : axis.values) {
    const bool ok = axis.name == "wind_speed_mps" ? v >= 0.0 : v > 0.0;
    if (!ok)
      throw InputError("--vary '" + whole + "': " + axis.name + " must be " +
                       (axis.name == "wind_speed_mps" ? ">= 0" : "> 0") + ", got " +
                       format_number(v));
  }
}

/// Parses "NAME=LO:HI:STEP" (LO, LO + STEP, ... up to HI within 1e-9 of a step) or
/// "NAME=V1,V2,...". Throws InputError naming the text for an unknown name, a malformed or
/// non-finite number, STEP <= 0, HI < LO, more than 1000 values, or a value outside the
/// parameter's domain (altitude and airspeed > 0, wind speed >= 0).
Axis parse_vary(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError("--vary '" + text + "': expected NAME=LO:HI:STEP or NAME=V1,V2,...");
  Axis axis;
  axis.name = text.substr(0, eq);
  if (axis.name != "altitude_m" && axis.name != "airspeed_mps" && axis.name != "wind_speed_mps")
    throw InputError("--vary '" + text + "': unknown parameter '" + axis.name +
                     "' (known: altitude_m, airspeed_mps, wind_speed_mps)");
  const std::string spec = text.substr(eq + 1);
  std::vector<std::string> parts;
  const char sep = spec.find(':') != std::string::npos ? ':' : ',';
  std::stringstream in(spec);
  for (std::string part; std::getline(in, part, sep);)
    parts.push_back(part);
  if (spec.empty() || spec.back() == sep)
    parts.push_back("");
  if (sep == ':') {
    if (parts.size() != 3)
      throw InputError("--vary '" + text + "': a range is LO:HI:STEP, got '" + spec + "'");
    const double lo = parse_value(parts[0], text), hi = parse_value(parts[1], text),
                 step = parse_value(parts[2], text);
    if (step <= 0.0 || hi < lo)
      throw InputError("--vary '" + text + "': needs STEP > 0 and HI >= LO");
    const double n = std::floor((hi - lo) / step + 1e-9);
    if (n + 1 > kMaxValuesPerParameter)
      throw InputError("--vary '" + text + "': more than " +
                       std::to_string(kMaxValuesPerParameter) + " values");
    for (int k = 0; k <= static_cast<int>(n); ++k)
      axis.values.push_back(lo + k * step);
  } else {
    for (const std::string& p : parts)
      axis.values.push_back(parse_value(p, text));
    if (axis.values.size() > kMaxValuesPerParameter)
      throw InputError("--vary '" + text + "': more than " +
                       std::to_string(kMaxValuesPerParameter) + " values");
  }
  check_domain(axis, text);
  return axis;
}

/// The trajectory with its start altitude set to `altitude_m` (climb rates kept).
Trajectory with_start_altitude(const Trajectory& t, double altitude_m) {
  Pose start = t.start();
  start.position_ned_m.z() = -altitude_m;
  return Trajectory(start, t.primitives());
}

/// The trajectory flown at `airspeed_mps`: rates scaled by k = V_new / V and durations by 1 / k,
/// so the ground track and the altitude profile stay the same; hover primitives are kept.
Trajectory with_airspeed(const Trajectory& t, double airspeed_mps) {
  std::vector<Primitive> out = t.primitives();
  for (Primitive& p : out) {
    if (p.airspeed_mps <= 0.0)
      continue;
    const double k = airspeed_mps / p.airspeed_mps;
    p.airspeed_mps = airspeed_mps;
    p.climb_rate_mps *= k;
    p.turn_rate_radps *= k;
    p.duration_s /= k;
  }
  return Trajectory(t.start(), std::move(out));
}

/// A vehicle and wind: what the evaluators are built for.
struct Scenario {
  std::string vehicle_name;
  std::optional<double> wind_speed_mps;
  std::unique_ptr<Mission> mission;  // stable address: scenes and evaluators refer to it
  std::vector<std::unique_ptr<RiskEvaluator>> evaluators;  // one per method
  std::vector<std::string> evaluator_errors;               // when a method cannot be built
};

/// The study as laid out: axes, scenarios and the jobs (scenario x grid point x trajectory).
struct Plan {
  std::vector<Axis> axes;
  std::optional<std::size_t> wind_axis;
  std::vector<std::size_t> grid_axes;  // axes that change the trajectory (altitude, airspeed)
  std::vector<Scenario> scenarios;
  std::vector<const NamedTrajectory*> trajectories;
  std::size_t grid_points = 1;
};

struct Job {
  std::size_t scenario = 0;
  std::size_t grid_point = 0;  // index into the product of the grid axes
};

std::vector<const NamedTrajectory*> chosen_trajectories(const Mission& m,
                                                        const std::vector<std::string>& names) {
  std::vector<const NamedTrajectory*> out;
  for (const NamedTrajectory& t : m.trajectories)
    if (names.empty() || std::ranges::find(names, t.name) != names.end())
      out.push_back(&t);
  for (const std::string& n : names)
    if (!m.find_trajectory(n))
      throw InputError(m.file.string() + ": --trajectory: no trajectory named '" + n + "'");
  if (out.empty())
    throw InputError(m.file.string() + ": the mission has no named trajectories to study");
  return out;
}

void check_methods(const std::vector<std::string>& methods) {
  const auto known = evaluator_methods();
  std::set<std::string> seen;
  for (const std::string& m : methods) {
    if (std::ranges::find(known, m) == known.end()) {
      std::string names;
      for (const std::string& n : known)
        names += (names.empty() ? "" : ", ") + n;
      throw InputError("--method: unknown evaluator '" + m + "' (known: " + names + ")");
    }
    if (!seen.insert(m).second)
      throw InputError("--method: '" + m + "' is given twice");
  }
  if (methods.empty())
    throw InputError("--method: give at least one evaluator");
}

std::vector<Axis> parse_axes(const std::vector<std::string>& vary) {
  if (vary.empty() || vary.size() > 2)
    throw InputError("study needs one or two --vary NAME=LO:HI:STEP options, got " +
                     std::to_string(vary.size()));
  std::vector<Axis> axes;
  for (const std::string& v : vary) {
    axes.push_back(parse_vary(v));
    if (axes.size() == 2 && axes[0].name == axes[1].name)
      throw InputError("--vary '" + v + "': " + axes[1].name + " is varied twice");
  }
  return axes;
}

Plan make_plan(const Mission& base, const StudyArgs& args) {
  Plan plan;
  plan.axes = parse_axes(args.vary);
  check_methods(args.methods);
  plan.trajectories = chosen_trajectories(base, args.trajectories);
  for (std::size_t a = 0; a < plan.axes.size(); ++a) {
    if (plan.axes[a].name == "wind_speed_mps")
      plan.wind_axis = a;
    else
      plan.grid_axes.push_back(a);
  }
  for (std::size_t a : plan.grid_axes)
    plan.grid_points *= plan.axes[a].values.size();
  std::vector<std::string> vehicles = args.vehicles;
  const bool from_mission = vehicles.empty();
  if (from_mission)
    vehicles.push_back(base.vehicle_source.empty() ? "mission vehicle" : base.vehicle_source);
  std::vector<std::optional<double>> winds{std::nullopt};
  if (plan.wind_axis)
    winds.assign(plan.axes[*plan.wind_axis].values.begin(),
                 plan.axes[*plan.wind_axis].values.end());
  for (const std::string& name : vehicles) {
    const Vehicle vehicle = from_mission ? base.vehicle : catalogue_vehicle(name);
    for (const auto& wind : winds) {
      Scenario s;
      s.vehicle_name = name;
      s.wind_speed_mps = wind;
      s.mission = std::make_unique<Mission>(base);
      s.mission->vehicle = vehicle;
      if (!from_mission)
        s.mission->vehicle_source = name;
      if (wind)
        s.mission->wind.speed_mps = *wind;
      plan.scenarios.push_back(std::move(s));
    }
  }
  return plan;
}

// The options every evaluator is built with: one thread each, as the study's pool already runs
// one combination per core.
CommonOptions evaluator_common(const StudyArgs& args) {
  CommonOptions c = args.common;
  c.threads = 1;
  return c;
}

// The risk map of 001 is computed for the flight conditions (missions/README.md `risk_map:`),
// so it depends on the studied altitude and airspeed; the other evaluators take those from the
// trajectory and are built once per vehicle and wind.
bool depends_on_flight_conditions(const std::string& method) {
  return method == "map";
}

// Built one scenario at a time on the calling thread: the SIF table is computed (or read from its
// cache) here once, not by every worker. A method that cannot be built for a vehicle (e.g. a
// model outside its range) is reported in that scenario's rows rather than ending the study.
void build_evaluators(Plan& plan, const StudyArgs& args) {
  for (Scenario& s : plan.scenarios) {
    const RiskScene scene = scene_for(*s.mission, args.common);
    for (const std::string& method : args.methods) {
      s.evaluators.push_back(nullptr);
      s.evaluator_errors.emplace_back();
      if (depends_on_flight_conditions(method))
        continue;  // built per grid point, in the job
      EvaluatorArgs e = args.evaluator;
      e.method = method;
      try {
        s.evaluators.back() = make_evaluator(e, *s.mission, scene, evaluator_common(args));
      } catch (const Error& err) {
        s.evaluator_errors.back() = err.what();
      }
    }
  }
}

// Values of the grid axes at a grid point (the first grid axis varies slowest).
std::vector<std::pair<std::size_t, double>> grid_values(const Plan& plan, std::size_t point) {
  std::vector<std::pair<std::size_t, double>> out(plan.grid_axes.size());
  for (std::size_t i = plan.grid_axes.size(); i-- > 0;) {
    const Axis& axis = plan.axes[plan.grid_axes[i]];
    out[i] = {plan.grid_axes[i], axis.values[point % axis.values.size()]};
    point /= axis.values.size();
  }
  return out;
}

Distribution with_mean(const Distribution& d, double mean) {
  switch (d.kind) {
    case Distribution::Kind::fixed:
      return Distribution::fixed(mean);
    case Distribution::Kind::normal:
      return Distribution::normal(mean, d.b);
    case Distribution::Kind::uniform:
      break;
  }
  return Distribution::uniform(d.a + mean - d.mean(), d.b + mean - d.mean());
}

// The mission's risk-map settings at a grid point: the altitude distribution moved to the studied
// altitude (fixed when the mission gives none), and the airspeed in 001's form with the studied
// speed: N(V, 0.1 V) for fixed wings, U(0, V) for rotorcraft (001 section 4).
Mission at_flight_conditions(const Mission& m,
                             const std::vector<std::pair<std::size_t, double>>& values,
                             const Plan& plan) {
  Mission out = m;
  for (const auto& [axis, value] : values) {
    if (plan.axes[axis].name == "altitude_m") {
      out.risk_map.altitude_m =
          with_mean(m.risk_map.altitude_m.value_or(Distribution::fixed(value)), value);
      out.start.position_ned_m.z() = -value;
    } else {
      out.risk_map.airspeed_mps = m.vehicle.type == VehicleType::fixed_wing
                                      ? Distribution::normal(value, 0.1 * value)
                                      : Distribution::uniform(0.0, value);
    }
  }
  return out;
}

// The evaluators for one grid point: the scenario's, plus those that depend on the flight
// conditions built here (errors recorded per method).
std::vector<const RiskEvaluator*> point_evaluators(
    const Plan& plan, const StudyArgs& args, const Scenario& s,
    const std::vector<std::pair<std::size_t, double>>& values,
    std::vector<std::unique_ptr<RiskEvaluator>>& owned, std::vector<std::string>& errors) {
  std::vector<const RiskEvaluator*> out;
  errors = s.evaluator_errors;
  for (std::size_t m = 0; m < args.methods.size(); ++m) {
    out.push_back(s.evaluators[m].get());
    if (!depends_on_flight_conditions(args.methods[m]))
      continue;
    EvaluatorArgs e = args.evaluator;
    e.method = args.methods[m];
    try {
      const Mission local = at_flight_conditions(*s.mission, values, plan);
      owned.push_back(
          make_evaluator(e, local, scene_for(local, args.common), evaluator_common(args)));
      out.back() = owned.back().get();
    } catch (const Error& err) {
      errors[m] = err.what();
    }
  }
  return out;
}

// The base row of a trajectory at a grid point: the varied trajectory and its feasibility.
Row trajectory_row(const Plan& plan, const Scenario& s, const NamedTrajectory& source,
                   const std::vector<std::pair<std::size_t, double>>& values,
                   NamedTrajectory& varied) {
  Row base;
  base.vehicle = s.vehicle_name;
  base.parameters.assign(plan.axes.size(), NAN);
  if (plan.wind_axis)
    base.parameters[*plan.wind_axis] = *s.wind_speed_mps;
  base.trajectory = source.name;
  varied = source;
  try {
    for (const auto& [axis, value] : values) {
      base.parameters[axis] = value;
      varied.trajectory = plan.axes[axis].name == "altitude_m"
                              ? with_start_altitude(varied.trajectory, value)
                              : with_airspeed(varied.trajectory, value);
    }
    const TrajectoryCheck check = check_trajectory(*s.mission, varied);
    base.feasible = check.feasible;
    for (const std::string& r : check.reasons)
      base.infeasible_reason += (base.infeasible_reason.empty() ? "" : "; ") + r;
  } catch (const Error& e) {
    base.error = e.what();
  }
  return base;
}

// Rows of one evaluation: the total and one per descent event the evaluator splits into.
void evaluate_into(const RiskEvaluator& evaluator, const NamedTrajectory& varied,
                   const RiskScene& scene, Row row, std::vector<Row>& rows) {
  try {
    const RiskResult r = evaluator.evaluate(varied.trajectory, scene);
    row.duration_s = r.duration_s;
    row.fatalities_per_mission = r.fatalities_per_mission;
    row.fatalities_per_flight_hour = r.fatalities_per_flight_hour;
    rows.push_back(row);
    for (const auto& [event, per_h] : r.events_per_flight_hour) {
      Row e = row;
      e.event = event;
      e.fatalities_per_flight_hour = per_h;
      e.fatalities_per_mission = per_h * r.duration_s / 3600.0;
      rows.push_back(e);
    }
  } catch (const Error& e) {
    row.error = e.what();
    rows.push_back(row);
  }
}

// One scenario at one grid point: every trajectory by every method.
std::vector<Row> run_job(const Plan& plan, const StudyArgs& args, const Job& job) {
  const Scenario& s = plan.scenarios[job.scenario];
  const auto values = grid_values(plan, job.grid_point);
  std::vector<std::unique_ptr<RiskEvaluator>> owned;
  std::vector<std::string> errors;
  const auto evaluators = point_evaluators(plan, args, s, values, owned, errors);
  const RiskScene scene = scene_for(*s.mission, args.common);
  std::vector<Row> rows;
  for (const NamedTrajectory* source : plan.trajectories) {
    NamedTrajectory varied;
    const Row base = trajectory_row(plan, s, *source, values, varied);
    for (std::size_t m = 0; m < args.methods.size(); ++m) {
      Row row = base;
      row.method = args.methods[m];
      if (row.error.empty() && !evaluators[m])
        row.error = errors[m];
      if (row.error.empty())
        evaluate_into(*evaluators[m], varied, scene, row, rows);
      else
        rows.push_back(row);
    }
  }
  return rows;
}

// Runs every job on a pool of threads; each job writes only its own slot, so the rows come out
// in job order whatever the thread count.
std::vector<Row> run_jobs(const Plan& plan, const StudyArgs& args) {
  std::vector<Job> jobs;
  for (std::size_t s = 0; s < plan.scenarios.size(); ++s)
    for (std::size_t g = 0; g < plan.grid_points; ++g)
      jobs.push_back({s, g});
  std::vector<std::vector<Row>> slots(jobs.size());
  Progress bar("study", jobs.size(), args.common);
  // A riskplan::Error is a row of its own (run_job); anything else stops the study and is
  // rethrown here, the lowest failing combination's (core/parallel.hpp).
  parallel_for(jobs.size(), args.common.thread_count(), [&](std::size_t i) {
    slots[i] = run_job(plan, args, jobs[i]);
    bar.advance();
  });
  bar.finish();
  std::vector<Row> rows;
  for (auto& slot : slots)
    rows.insert(rows.end(), std::make_move_iterator(slot.begin()),
                std::make_move_iterator(slot.end()));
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
  const bool several_vehicles =
      plan.scenarios.front().vehicle_name != plan.scenarios.back().vehicle_name;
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

nlohmann::json row_json(const Plan& plan, const Row& r) {
  nlohmann::json j = {{"vehicle", r.vehicle},
                      {"trajectory", r.trajectory},
                      {"method", r.method},
                      {"event", r.event},
                      {"fatalities_per_flight_hour", number_or_null(r.fatalities_per_flight_hour)},
                      {"fatalities_per_mission", number_or_null(r.fatalities_per_mission)},
                      {"duration_s", number_or_null(r.duration_s)},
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
            << "): " << plan.scenarios.size() * plan.grid_points << " combinations x "
            << plan.trajectories.size() << " trajectories\n\n";
  std::cout << std::left << std::setw(16) << "vehicle";
  for (const Axis& a : plan.axes)
    std::cout << std::setw(16) << a.name;
  std::cout << std::setw(12) << "trajectory" << std::setw(8) << "method" << std::setw(12) << "event"
            << std::setw(14) << "per hour" << std::setw(14) << "per mission"
            << "feasible\n";
  for (const Row& r : rows) {
    std::cout << std::setw(16) << r.vehicle;
    for (double p : r.parameters)
      std::cout << std::setw(16) << format_number(p);
    std::cout << std::setw(12) << r.trajectory << std::setw(8) << r.method << std::setw(12)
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
void refuse_non_finite(std::vector<Row>& rows) {
  for (Row& r : rows) {
    if (r.error.empty() &&
        (!std::isfinite(r.fatalities_per_flight_hour) || !std::isfinite(r.fatalities_per_mission)))
      r.error = "the risk came out " + format_exact(r.fatalities_per_flight_hour) +
                " per flight hour, not a finite number";
  }
}

int run_study(StudyArgs& args) {
  args.common.stage("loading the mission");
  const Mission mission = load_mission(args.mission_file);
  if (!args.out_dir.empty())
    OutputSet(inputs_of(mission, args.common))
        .require_not_input(fs::path(args.out_dir) / "study.csv");
  Plan plan = make_plan(mission, args);
  args.common.stage("building the evaluators");
  build_evaluators(plan, args);
  args.common.stage("evaluating the study's combinations");
  std::vector<Row> rows = run_jobs(plan, args);
  refuse_non_finite(rows);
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
                {"combinations", plan.scenarios.size() * plan.grid_points},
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
