#include "riskplan/api/study.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <set>
#include <sstream>

#include "riskplan/api/api.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/core/parallel.hpp"
#include "riskplan/missions/mission_check.hpp"
#include "riskplan/missions/vehicle_catalogue.hpp"

namespace riskplan::api {
namespace {

constexpr std::size_t kMaxValuesPerParameter = 1000;

// How messages name the mission: its file, as the CLI does, or its name when built in code.
std::string where(const Mission& m) {
  return m.file.empty() ? "mission '" + m.name + "'" : m.file.string();
}

double parse_value(const std::string& text, const std::string& whole) {
  const auto v = parse_finite_number(text);
  if (!v)
    throw InputError("--vary '" + whole + "': '" + text + "' is not a finite number");
  return *v;
}

void check_name(const std::string& name, const std::string& whole) {
  if (name != "altitude_m" && name != "airspeed_mps" && name != "wind_speed_mps")
    throw InputError("--vary '" + whole + "': unknown parameter '" + name +
                     "' (known: altitude_m, airspeed_mps, wind_speed_mps)");
}

void check_values(const StudyAxis& axis, const std::string& whole) {
  if (axis.values.empty())
    throw InputError("--vary '" + whole + "': no values");
  if (axis.values.size() > kMaxValuesPerParameter)
    throw InputError("--vary '" + whole + "': more than " + std::to_string(kMaxValuesPerParameter) +
                     " values");
  for (double v : axis.values) {
    if (!std::isfinite(v))
      throw InputError("--vary '" + whole + "': '" + format_exact(v) + "' is not a finite number");
    const bool ok = axis.name == "wind_speed_mps" ? v >= 0.0 : v > 0.0;
    if (!ok)
      throw InputError("--vary '" + whole + "': " + axis.name + " must be " +
                       (axis.name == "wind_speed_mps" ? ">= 0" : "> 0") + ", got " +
                       format_exact(v));
  }
}

Trajectory with_start_altitude(const Trajectory& t, double altitude_m) {
  Pose start = t.start();
  start.position_ned_m.z() = -altitude_m;
  return Trajectory(start, t.primitives());
}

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

/// The study as laid out: axes, scenarios and the jobs (scenario x grid point).
struct Layout {
  const StudyRequest* request = nullptr;
  const EvaluatorFactory* factory = nullptr;
  std::optional<std::size_t> wind_axis;
  std::vector<std::size_t> grid_axes;  // axes that change the trajectory (altitude, airspeed)
  std::vector<Scenario> scenarios;
  std::vector<const NamedTrajectory*> trajectories;
  std::size_t grid_points = 1;
};

std::vector<const NamedTrajectory*> chosen_trajectories(const Mission& m,
                                                        const std::vector<std::string>& names) {
  std::vector<const NamedTrajectory*> out;
  for (const NamedTrajectory& t : m.trajectories)
    if (names.empty() || std::ranges::find(names, t.name) != names.end())
      out.push_back(&t);
  for (const std::string& n : names)
    if (!m.find_trajectory(n))
      throw InputError(where(m) + ": --trajectory: no trajectory named '" + n + "'");
  if (out.empty())
    throw InputError(where(m) + ": the mission has no named trajectories to study");
  return out;
}

Layout make_layout(const Mission& base, const StudyRequest& request,
                   const EvaluatorFactory& factory) {
  Layout l;
  l.request = &request;
  l.factory = &factory;
  l.trajectories = chosen_trajectories(base, request.trajectories);
  for (std::size_t a = 0; a < request.axes.size(); ++a) {
    if (request.axes[a].name == "wind_speed_mps")
      l.wind_axis = a;
    else
      l.grid_axes.push_back(a);
  }
  for (std::size_t a : l.grid_axes)
    l.grid_points *= request.axes[a].values.size();
  std::vector<std::string> vehicles = request.vehicles;
  const bool from_mission = vehicles.empty();
  if (from_mission)
    vehicles.push_back(base.vehicle_source.empty() ? "mission vehicle" : base.vehicle_source);
  std::vector<std::optional<double>> winds{std::nullopt};
  if (l.wind_axis)
    winds.assign(request.axes[*l.wind_axis].values.begin(),
                 request.axes[*l.wind_axis].values.end());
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
      l.scenarios.push_back(std::move(s));
    }
  }
  return l;
}

// The risk map depends on the studied altitude and airspeed; the other evaluators take those
// from the trajectory and are built once per vehicle and wind.
bool depends_on_flight_conditions(const std::string& method) {
  return method == "map";
}

// Built on the calling thread, one scenario at a time; a method that cannot be built for a
// vehicle is reported in that scenario's rows.
// Whether this share of the study (StudyRequest::rank) evaluates a combination of scenario `s`.
bool has_own_combination(const Layout& l, std::size_t s) {
  for (std::size_t g = 0; g < l.grid_points; ++g) {
    if ((s * l.grid_points + g) % l.request->ranks == l.request->rank)
      return true;
  }
  return false;
}

void build_evaluators(Layout& l) {
  for (std::size_t k = 0; k < l.scenarios.size(); ++k) {
    Scenario& s = l.scenarios[k];
    const RiskScene scene = scene_of(*s.mission, l.request->seed);
    const bool own = has_own_combination(l, k);
    for (const std::string& method : l.request->methods) {
      s.evaluators.push_back(nullptr);
      s.evaluator_errors.emplace_back();
      if (depends_on_flight_conditions(method) || !own)
        continue;  // built per grid point, in the job; or never used by this share
      try {
        s.evaluators.back() = (*l.factory)(method, *s.mission, scene);
      } catch (const Error& err) {
        s.evaluator_errors.back() = err.what();
      }
    }
  }
}

// Values of the grid axes at a grid point (the first grid axis varies slowest).
std::vector<std::pair<std::size_t, double>> grid_values(const Layout& l, std::size_t point) {
  std::vector<std::pair<std::size_t, double>> out(l.grid_axes.size());
  for (std::size_t i = l.grid_axes.size(); i-- > 0;) {
    const StudyAxis& axis = l.request->axes[l.grid_axes[i]];
    out[i] = {l.grid_axes[i], axis.values[point % axis.values.size()]};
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

// The mission's risk-map settings at a grid point (001 section 4).
Mission at_flight_conditions(const Mission& m,
                             const std::vector<std::pair<std::size_t, double>>& values,
                             const Layout& l) {
  Mission out = m;
  for (const auto& [axis, value] : values) {
    if (l.request->axes[axis].name == "altitude_m") {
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

// Rows of one evaluation: the total and one per descent event the evaluator splits into.
void evaluate_into(const RiskEvaluator& evaluator, const NamedTrajectory& varied,
                   const RiskScene& scene, StudyRow row, std::vector<StudyRow>& rows) {
  try {
    const RiskResult r = evaluator.evaluate(varied.trajectory, scene);
    row.duration_s = r.duration_s;
    row.fatalities_per_mission = r.fatalities_per_mission;
    row.fatalities_per_flight_hour = r.fatalities_per_flight_hour;
    rows.push_back(row);
    for (const auto& [event, per_h] : r.events_per_flight_hour) {
      StudyRow e = row;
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
std::vector<StudyRow> run_job(const Layout& l, std::size_t scenario, std::size_t point) {
  const StudyRequest& request = *l.request;
  const Scenario& s = l.scenarios[scenario];
  const auto values = grid_values(l, point);
  std::vector<std::unique_ptr<RiskEvaluator>> owned;
  std::vector<const RiskEvaluator*> evaluators;
  std::vector<std::string> errors = s.evaluator_errors;
  for (std::size_t m = 0; m < request.methods.size(); ++m) {
    evaluators.push_back(s.evaluators[m].get());
    if (!depends_on_flight_conditions(request.methods[m]))
      continue;
    try {
      const Mission local = at_flight_conditions(*s.mission, values, l);
      owned.push_back((*l.factory)(request.methods[m], local, scene_of(local, request.seed)));
      evaluators.back() = owned.back().get();
    } catch (const Error& err) {
      errors[m] = err.what();
    }
  }
  const RiskScene scene = scene_of(*s.mission, request.seed);
  std::vector<StudyRow> rows;
  for (const NamedTrajectory* source : l.trajectories) {
    StudyRow base;
    base.vehicle = s.vehicle_name;
    base.parameters.assign(request.axes.size(), 0.0);
    if (l.wind_axis)
      base.parameters[*l.wind_axis] = *s.wind_speed_mps;
    for (const auto& [axis, value] : values)
      base.parameters[axis] = value;
    base.trajectory = source->name;
    NamedTrajectory varied = *source;
    try {
      for (const auto& [axis, value] : values) {
        varied.trajectory = request.axes[axis].name == "altitude_m"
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
    for (std::size_t m = 0; m < request.methods.size(); ++m) {
      StudyRow row = base;
      row.method = request.methods[m];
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

// Every job on `threads` workers, each writing its own slot (rows in job order whatever the
// thread count). The calling thread only watches: it reports progress and polls for
// cancellation, so both stay responsive however long a job takes.
std::vector<StudyRow> run_jobs(const Layout& l, const Progress& progress) {
  // This share's combinations: (index in study order, scenario, grid point).
  struct Job {
    std::size_t combination, scenario, grid_point;
  };
  std::vector<Job> jobs;
  for (std::size_t s = 0, c = 0; s < l.scenarios.size(); ++s) {
    for (std::size_t g = 0; g < l.grid_points; ++g, ++c) {
      if (c % l.request->ranks == l.request->rank)
        jobs.push_back({c, s, g});
    }
  }
  std::vector<std::vector<StudyRow>> slots(jobs.size());
  // A request to stop before anything started stops it before any job.
  if (progress.cancel_requested && progress.cancel_requested())
    throw Cancelled("study cancelled before it started (0 of " + std::to_string(jobs.size()) +
                    " combinations)");
  std::size_t reported = 0;
  ParallelWatch watch;
  watch.interval_s = progress.poll_interval_s;
  watch.poll = [&](std::size_t done, std::size_t total) {
    if (progress.report && done != reported)
      progress.report(done, total);
    reported = done;
    return !(progress.cancel_requested && progress.cancel_requested());
  };
  // A riskplan::Error is a row of its own (run_job); anything else, or what a hook throws,
  // stops the study and is rethrown here.
  const bool completed = parallel_for(
      jobs.size(), l.request->threads,
      [&](std::size_t i) {
        slots[i] = run_job(l, jobs[i].scenario, jobs[i].grid_point);
        for (StudyRow& row : slots[i])
          row.combination = jobs[i].combination;
      },
      watch);
  if (!completed)
    throw Cancelled("study cancelled after " + std::to_string(reported) + " of " +
                    std::to_string(jobs.size()) + " combinations");
  std::vector<StudyRow> rows;
  for (auto& slot : slots)
    rows.insert(rows.end(), std::make_move_iterator(slot.begin()),
                std::make_move_iterator(slot.end()));
  // A risk that came out NaN or infinite is a row that was not evaluated, never a number.
  for (StudyRow& r : rows) {
    if (r.error.empty() &&
        (!std::isfinite(r.fatalities_per_flight_hour) || !std::isfinite(r.fatalities_per_mission)))
      r.error = "the risk came out " + format_exact(r.fatalities_per_flight_hour) +
                " per flight hour, not a finite number";
    if (!r.error.empty())
      r.fatalities_per_flight_hour = r.fatalities_per_mission = r.duration_s = 0.0;
  }
  return rows;
}

}  // namespace

void StudyAxis::validate() const {
  check_name(name, name);
  check_values(*this, name);
}

StudyAxis parse_study_axis(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError("--vary '" + text + "': expected NAME=LO:HI:STEP or NAME=V1,V2,...");
  StudyAxis axis;
  axis.name = text.substr(0, eq);
  check_name(axis.name, text);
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
  }
  check_values(axis, text);
  return axis;
}

void StudyRequest::validate() const {
  if (axes.empty() || axes.size() > 2)
    throw InputError("study needs one or two --vary NAME=LO:HI:STEP options, got " +
                     std::to_string(axes.size()));
  for (const StudyAxis& a : axes)
    a.validate();
  if (axes.size() == 2 && axes[0].name == axes[1].name)
    throw InputError("--vary '" + axes[1].name + "': " + axes[1].name + " is varied twice");
  std::set<std::string> seen;
  const auto names = api::methods();
  for (const std::string& m : methods) {
    if (std::ranges::find(names, m) == names.end()) {
      std::string list;
      for (const std::string& n : names)
        list += (list.empty() ? "" : ", ") + n;
      throw InputError("--method: unknown evaluator '" + m + "' (known: " + list + ")");
    }
    if (!seen.insert(m).second)
      throw InputError("--method: '" + m + "' is given twice");
  }
  if (methods.empty())
    throw InputError("--method: give at least one evaluator");
  if (threads < 1)
    throw InputError("study threads must be >= 1, got 0");
  if (ranks < 1 || rank >= ranks)
    throw InputError("study rank " + std::to_string(rank) + " of " + std::to_string(ranks) +
                     ": needs ranks >= 1 and rank < ranks");
}

EvaluatorFactory default_evaluator_factory() {
  return [](const std::string& method, const Mission& mission, const RiskScene&) {
    EvaluationOptions o;
    o.method = method;
    o.pof.threads = 1;
    RiskMapOptions map = risk_map_options(mission);
    map.threads = 1;
    o.risk_map = map;
    return make_evaluator(mission, o);
  };
}

std::vector<StudyRow> study(const Mission& mission, const StudyRequest& request,
                            const EvaluatorFactory& factory, const Progress& progress) {
  request.validate();
  if (!(progress.poll_interval_s > 0.0))
    throw InputError("progress poll_interval_s must be > 0, got " +
                     format_exact(progress.poll_interval_s));
  Layout layout = make_layout(mission, request, factory);
  build_evaluators(layout);
  return run_jobs(layout, progress);
}

}  // namespace riskplan::api
