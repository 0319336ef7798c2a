// study(mission, vary=...): risk of the mission's trajectories over a grid of one or two
// parameters and a list of catalogue vehicles, row for row what `mission-planner study` computes
// (tools/mission-planner/study_command.cpp, whose rules this follows: altitude_m shifts the start
// altitude keeping climb rates, airspeed_mps flies the same track at another speed, wind_speed_mps
// sets the mean wind; the risk map follows the studied flight conditions; one seed for every
// combination). Returned as a dict of numpy columns, or a pandas DataFrame when pandas imports.

#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "bindings.hpp"
#include "riskplan/api/api.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/missions/mission_check.hpp"
#include "riskplan/missions/vehicle_catalogue.hpp"

namespace riskplan::python {
namespace {

constexpr std::size_t kMaxValuesPerParameter = 1000;

struct Axis {
  std::string name;  // altitude_m | airspeed_mps | wind_speed_mps
  std::vector<double> values;
};

struct Row {
  std::string vehicle;
  std::vector<double> parameters;
  std::string trajectory;
  std::string method;
  std::string event = "total";
  double fatalities_per_mission = NAN;
  double fatalities_per_flight_hour = NAN;
  double duration_s = NAN;
  bool feasible = false;
  std::string infeasible_reason;
  std::string error;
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

void check_name(const std::string& name, const std::string& whole) {
  if (name != "altitude_m" && name != "airspeed_mps" && name != "wind_speed_mps")
    throw InputError("--vary '" + whole + "': unknown parameter '" + name +
                     "' (known: altitude_m, airspeed_mps, wind_speed_mps)");
}

void check_domain(const Axis& axis, const std::string& whole) {
  if (axis.values.empty())
    throw InputError("--vary '" + whole + "': no values");
  if (axis.values.size() > kMaxValuesPerParameter)
    throw InputError("--vary '" + whole + "': more than " + std::to_string(kMaxValuesPerParameter) +
                     " values");
  for (double v : axis.values) {
    const bool ok = axis.name == "wind_speed_mps" ? v >= 0.0 : v > 0.0;
    if (!ok)
      throw InputError("--vary '" + whole + "': " + axis.name + " must be " +
                       (axis.name == "wind_speed_mps" ? ">= 0" : "> 0") + ", got " +
                       short_number(v));
  }
}

// "NAME=LO:HI:STEP" or "NAME=V1,V2,..." exactly as study --vary reads it.
Axis parse_vary(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError("--vary '" + text + "': expected NAME=LO:HI:STEP or NAME=V1,V2,...");
  Axis axis;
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
  check_domain(axis, text);
  return axis;
}

// vary: a dict name -> values, or CLI strings (one string or a list of them).
std::vector<Axis> axes_from(const py::object& vary) {
  std::vector<Axis> axes;
  if (py::isinstance<py::dict>(vary)) {
    for (const auto& [k, v] : vary.cast<py::dict>()) {
      Axis a;
      a.name = py::str(k).cast<std::string>();
      check_name(a.name, a.name);
      if (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v))
        a.values.push_back(v.cast<double>());
      else
        a.values = v.cast<std::vector<double>>();
      for (double x : a.values)
        if (!std::isfinite(x))
          throw InputError("--vary '" + a.name + "': '" + format_exact(x) +
                           "' is not a finite number");
      check_domain(a, a.name);
      axes.push_back(std::move(a));
    }
  } else if (py::isinstance<py::str>(vary)) {
    axes.push_back(parse_vary(vary.cast<std::string>()));
  } else {
    for (const std::string& s : vary.cast<std::vector<std::string>>())
      axes.push_back(parse_vary(s));
  }
  if (axes.empty() || axes.size() > 2)
    throw InputError("study needs one or two --vary NAME=LO:HI:STEP options, got " +
                     std::to_string(axes.size()));
  if (axes.size() == 2 && axes[0].name == axes[1].name)
    throw InputError("--vary '" + axes[1].name + "': " + axes[1].name + " is varied twice");
  return axes;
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

struct Scenario {
  std::string vehicle_name;
  std::optional<double> wind_speed_mps;
  std::unique_ptr<Mission> mission;
  std::vector<std::unique_ptr<RiskEvaluator>> evaluators;
  std::vector<std::string> evaluator_errors;
};

struct Study {
  std::vector<Axis> axes;
  std::optional<std::size_t> wind_axis;
  std::vector<std::size_t> grid_axes;
  std::vector<Scenario> scenarios;
  std::vector<const NamedTrajectory*> trajectories;
  std::size_t grid_points = 1;
  std::vector<std::string> methods;
  EvaluatorSettings settings;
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
  const auto known = api::methods();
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

void make_scenarios(Study& st, const Mission& base, const std::vector<std::string>& names) {
  for (std::size_t a = 0; a < st.axes.size(); ++a) {
    if (st.axes[a].name == "wind_speed_mps")
      st.wind_axis = a;
    else
      st.grid_axes.push_back(a);
  }
  for (std::size_t a : st.grid_axes)
    st.grid_points *= st.axes[a].values.size();
  std::vector<std::string> vehicles = names;
  const bool from_mission = vehicles.empty();
  if (from_mission)
    vehicles.push_back(base.vehicle_source.empty() ? "mission vehicle" : base.vehicle_source);
  std::vector<std::optional<double>> winds{std::nullopt};
  if (st.wind_axis)
    winds.assign(st.axes[*st.wind_axis].values.begin(), st.axes[*st.wind_axis].values.end());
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
      st.scenarios.push_back(std::move(s));
    }
  }
}

EvaluatorSettings one_thread(const EvaluatorSettings& s, const std::string& method) {
  EvaluatorSettings out = s;
  out.method = method;
  out.threads = 1;  // the study's pool already runs one combination per core
  return out;
}

void build_evaluators(Study& st) {
  for (Scenario& s : st.scenarios) {
    const RiskScene scene = scene_for(*s.mission, st.settings);
    for (const std::string& method : st.methods) {
      s.evaluators.push_back(nullptr);
      s.evaluator_errors.emplace_back();
      if (method == "map")
        continue;  // depends on the flight conditions: built per grid point
      try {
        s.evaluators.back() = make_evaluator(one_thread(st.settings, method), *s.mission, scene);
      } catch (const Error& err) {
        s.evaluator_errors.back() = err.what();
      }
    }
  }
}

std::vector<std::pair<std::size_t, double>> grid_values(const Study& st, std::size_t point) {
  std::vector<std::pair<std::size_t, double>> out(st.grid_axes.size());
  for (std::size_t i = st.grid_axes.size(); i-- > 0;) {
    const Axis& axis = st.axes[st.grid_axes[i]];
    out[i] = {st.grid_axes[i], axis.values[point % axis.values.size()]};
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

Mission at_flight_conditions(const Mission& m,
                             const std::vector<std::pair<std::size_t, double>>& values,
                             const Study& st) {
  Mission out = m;
  for (const auto& [axis, value] : values) {
    if (st.axes[axis].name == "altitude_m") {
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

std::vector<Row> run_job(const Study& st, std::size_t scenario, std::size_t point) {
  const Scenario& s = st.scenarios[scenario];
  const auto values = grid_values(st, point);
  std::vector<std::unique_ptr<RiskEvaluator>> owned;
  std::vector<const RiskEvaluator*> evaluators;
  std::vector<std::string> errors = s.evaluator_errors;
  for (std::size_t m = 0; m < st.methods.size(); ++m) {
    evaluators.push_back(s.evaluators[m].get());
    if (st.methods[m] != "map")
      continue;
    try {
      const Mission local = at_flight_conditions(*s.mission, values, st);
      owned.push_back(make_evaluator(one_thread(st.settings, st.methods[m]), local,
                                     scene_for(local, st.settings)));
      evaluators.back() = owned.back().get();
    } catch (const Error& err) {
      errors[m] = err.what();
    }
  }
  const RiskScene scene = scene_for(*s.mission, st.settings);
  std::vector<Row> rows;
  for (const NamedTrajectory* source : st.trajectories) {
    Row base;
    base.vehicle = s.vehicle_name;
    base.parameters.assign(st.axes.size(), NAN);
    if (st.wind_axis)
      base.parameters[*st.wind_axis] = *s.wind_speed_mps;
    base.trajectory = source->name;
    NamedTrajectory varied = *source;
    try {
      for (const auto& [axis, value] : values) {
        base.parameters[axis] = value;
        varied.trajectory = st.axes[axis].name == "altitude_m"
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
    for (std::size_t m = 0; m < st.methods.size(); ++m) {
      Row row = base;
      row.method = st.methods[m];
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

// Every job on a pool of threads, each writing its own slot: rows in job order whatever the
// thread count.
std::vector<Row> run_jobs(const Study& st) {
  std::vector<std::pair<std::size_t, std::size_t>> jobs;
  for (std::size_t s = 0; s < st.scenarios.size(); ++s)
    for (std::size_t g = 0; g < st.grid_points; ++g)
      jobs.push_back({s, g});
  std::vector<std::vector<Row>> slots(jobs.size());
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < jobs.size();) {
      try {
        slots[i] = run_job(st, jobs[i].first, jobs[i].second);
      } catch (...) {
        std::lock_guard lock(failure_mutex);
        if (!failure)
          failure = std::current_exception();
        next = jobs.size();
      }
    }
  };
  const std::size_t n = std::min<std::size_t>(thread_count(st.settings), jobs.size());
  std::vector<std::thread> pool;
  for (std::size_t k = 1; k < n; ++k)
    pool.emplace_back(work);
  work();
  for (std::thread& t : pool)
    t.join();
  if (failure)
    std::rethrow_exception(failure);
  std::vector<Row> rows;
  for (auto& slot : slots)
    rows.insert(rows.end(), std::make_move_iterator(slot.begin()),
                std::make_move_iterator(slot.end()));
  for (Row& r : rows) {
    if (r.error.empty() &&
        (!std::isfinite(r.fatalities_per_flight_hour) || !std::isfinite(r.fatalities_per_mission)))
      r.error = "the risk came out " + format_exact(r.fatalities_per_flight_hour) +
                " per flight hour, not a finite number";
  }
  return rows;
}

py::array strings(const std::vector<Row>& rows, std::string Row::*field) {
  py::list out;
  for (const Row& r : rows)
    out.append(r.*field);
  return py::array(py::module_::import("numpy").attr("array")(out, "object"));
}

py::object columns(const Study& st, const std::vector<Row>& rows, const py::object& as_frame) {
  py::dict d;
  d["vehicle"] = strings(rows, &Row::vehicle);
  for (std::size_t a = 0; a < st.axes.size(); ++a) {
    std::vector<double> v;
    for (const Row& r : rows)
      v.push_back(r.parameters[a]);
    d[st.axes[a].name.c_str()] = to_numpy(std::move(v));
  }
  d["trajectory"] = strings(rows, &Row::trajectory);
  d["method"] = strings(rows, &Row::method);
  d["event"] = strings(rows, &Row::event);
  for (auto [name, field] :
       {std::pair{"fatalities_per_flight_hour", &Row::fatalities_per_flight_hour},
        std::pair{"fatalities_per_mission", &Row::fatalities_per_mission},
        std::pair{"duration_s", &Row::duration_s}}) {
    std::vector<double> v;
    for (const Row& r : rows)
      v.push_back(r.error.empty() ? r.*field : NAN);
    d[name] = to_numpy(std::move(v));
  }
  py::array_t<bool> feasible(static_cast<py::ssize_t>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i)
    feasible.mutable_data()[i] = rows[i].feasible;
  d["feasible"] = feasible;
  d["infeasible_reason"] = strings(rows, &Row::infeasible_reason);
  d["error"] = strings(rows, &Row::error);
  const bool want_frame = as_frame.is_none() ? true : as_frame.cast<bool>();
  if (!want_frame)
    return py::object(d);
  try {
    return py::module_::import("pandas").attr("DataFrame")(d);
  } catch (const py::error_already_set& e) {
    if (!e.matches(PyExc_ImportError) || !as_frame.is_none())
      throw;
    return py::object(d);
  }
}

}  // namespace

void bind_study(py::module_& m) {
  const std::string doc =
      std::string(
          "study(mission, vary, vehicles=None, methods=(\"dla\",), trajectory=None, *, "
          "seed=None, threads=0, dataframe=None, **options) -> dict of numpy columns | "
          "pandas.DataFrame\n\n"
          "Risk of the mission's trajectories over one or two varied parameters and a list of "
          "catalogue vehicles: the rows of mission-planner study. vary is a dict "
          "{name: values} or study's strings (\"altitude_m=30:120:10\", "
          "\"airspeed_mps=15,20,25\"), names altitude_m [m] (start altitude, climb rates kept), "
          "airspeed_mps [m/s] (the same track flown at that speed) and wind_speed_mps [m/s] "
          "(mean wind). Columns: vehicle, the varied names, trajectory, method, event (total or "
          "a descent event), fatalities_per_flight_hour, fatalities_per_mission, duration_s "
          "(NaN where not evaluated), feasible, infeasible_reason, error. dataframe=None: a "
          "DataFrame when pandas imports, else the dict; True / False force one. Releases the "
          "GIL while it computes.\n\n") +
      kEvaluatorKwargsDoc;
  m.def(
      "study",
      [](const Mission& mission, const py::object& vary, const py::object& vehicles,
         const py::object& methods, const py::object& trajectory, std::optional<std::uint64_t> seed,
         unsigned threads, const py::object& dataframe, const py::kwargs& kwargs) {
        Study st;
        st.settings.seed = seed;
        st.settings.threads = threads;
        read_evaluator_kwargs(kwargs, st.settings);
        st.axes = axes_from(vary);
        st.methods = py::isinstance<py::str>(methods)
                         ? std::vector<std::string>{methods.cast<std::string>()}
                         : methods.cast<std::vector<std::string>>();
        check_methods(st.methods);
        std::vector<std::string> names;
        if (py::isinstance<py::str>(trajectory))
          names.push_back(trajectory.cast<std::string>());
        else if (!trajectory.is_none())
          names = trajectory.cast<std::vector<std::string>>();
        st.trajectories = chosen_trajectories(mission, names);
        std::vector<std::string> vehicle_names;
        if (py::isinstance<py::str>(vehicles))
          vehicle_names.push_back(vehicles.cast<std::string>());
        else if (!vehicles.is_none())
          vehicle_names = vehicles.cast<std::vector<std::string>>();
        std::vector<Row> rows;
        {
          py::gil_scoped_release release;
          make_scenarios(st, mission, vehicle_names);
          build_evaluators(st);
          rows = run_jobs(st);
        }
        return columns(st, rows, dataframe);
      },
      py::arg("mission"), py::arg("vary"), py::arg("vehicles") = py::none(),
      py::arg("methods") = std::vector<std::string>{"dla"}, py::arg("trajectory") = py::none(),
      py::kw_only(), py::arg("seed") = py::none(), py::arg("threads") = 0,
      py::arg("dataframe") = py::none(), doc.c_str());
}

}  // namespace riskplan::python
