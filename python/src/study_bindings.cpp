// study(mission, vary=...): api::study (api/study.hpp), the rows of `mission-planner study`, with
// the evaluators built as the CLI builds them (evaluator_settings.cpp). Returned as a dict of numpy
// columns, or a pandas DataFrame when pandas imports. A progress callback and Ctrl-C
// (KeyboardInterrupt) are served while the study runs without the GIL.

#include <pybind11/stl.h>

#include <cmath>
#include <optional>

#include "bindings.hpp"
#include "riskplan/api/study.hpp"
#include "riskplan/core/error.hpp"

namespace riskplan::python {
namespace {

// vary: a dict name -> values, or study's strings (one string or a list of them).
std::vector<api::StudyAxis> axes_from(const py::object& vary) {
  std::vector<api::StudyAxis> axes;
  if (py::isinstance<py::dict>(vary)) {
    for (const auto& [k, v] : vary.cast<py::dict>()) {
      api::StudyAxis a;
      a.name = py::str(k).cast<std::string>();
      if (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v))
        a.values.push_back(v.cast<double>());
      else
        a.values = v.cast<std::vector<double>>();
      a.validate();
      axes.push_back(std::move(a));
    }
  } else if (py::isinstance<py::str>(vary)) {
    axes.push_back(api::parse_study_axis(vary.cast<std::string>()));
  } else {
    for (const std::string& s : vary.cast<std::vector<std::string>>())
      axes.push_back(api::parse_study_axis(s));
  }
  return axes;
}

std::vector<std::string> names_from(const py::object& o) {
  if (o.is_none())
    return {};
  if (py::isinstance<py::str>(o))
    return {o.cast<std::string>()};
  return o.cast<std::vector<std::string>>();
}

py::array strings(const std::vector<api::StudyRow>& rows, std::string api::StudyRow::*field) {
  py::list out;
  for (const api::StudyRow& r : rows)
    out.append(r.*field);
  return py::array(py::module_::import("numpy").attr("array")(out, "object"));
}

py::object columns(const api::StudyRequest& request, const std::vector<api::StudyRow>& rows,
                   const py::object& as_frame) {
  py::dict d;
  d["vehicle"] = strings(rows, &api::StudyRow::vehicle);
  for (std::size_t a = 0; a < request.axes.size(); ++a) {
    std::vector<double> v;
    for (const api::StudyRow& r : rows)
      v.push_back(r.parameters[a]);
    d[request.axes[a].name.c_str()] = to_numpy(std::move(v));
  }
  d["trajectory"] = strings(rows, &api::StudyRow::trajectory);
  d["method"] = strings(rows, &api::StudyRow::method);
  d["event"] = strings(rows, &api::StudyRow::event);
  for (auto [name, field] :
       {std::pair{"fatalities_per_flight_hour", &api::StudyRow::fatalities_per_flight_hour},
        std::pair{"fatalities_per_mission", &api::StudyRow::fatalities_per_mission},
        std::pair{"duration_s", &api::StudyRow::duration_s}}) {
    std::vector<double> v;
    for (const api::StudyRow& r : rows)
      v.push_back(r.error.empty() ? r.*field : NAN);  // NaN: not evaluated (see `error`)
    d[name] = to_numpy(std::move(v));
  }
  py::array_t<bool> feasible(static_cast<py::ssize_t>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i)
    feasible.mutable_data()[i] = rows[i].feasible;
  d["feasible"] = feasible;
  d["infeasible_reason"] = strings(rows, &api::StudyRow::infeasible_reason);
  d["error"] = strings(rows, &api::StudyRow::error);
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
          "seed=None, threads=0, dataframe=None, progress=None, **options) -> dict of numpy "
          "columns | pandas.DataFrame\n\n"
          "Risk of the mission's trajectories over one or two varied parameters and a list of "
          "catalogue vehicles: the rows of mission-planner study (api::study). vary is a dict "
          "{name: values} or study's strings (\"altitude_m=30:120:10\", "
          "\"airspeed_mps=15,20,25\"), names altitude_m [m] (start altitude, climb rates kept), "
          "airspeed_mps [m/s] (the same track flown at that speed) and wind_speed_mps [m/s] "
          "(mean wind). Columns: vehicle, the varied names, trajectory, method, event (total or "
          "a descent event), fatalities_per_flight_hour, fatalities_per_mission, duration_s "
          "(NaN where not evaluated), feasible, infeasible_reason, error. dataframe=None: a "
          "DataFrame when pandas imports, else the dict; True / False force one. progress: "
          "called as progress(done, total) as combinations finish. The GIL is released while it "
          "computes; Ctrl-C (KeyboardInterrupt) or an exception from progress stops it after "
          "the combinations in flight.\n\n") +
      kEvaluatorKwargsDoc;
  m.def(
      "study",
      [](const Mission& mission, const py::object& vary, const py::object& vehicles,
         const py::object& methods, const py::object& trajectory, std::optional<std::uint64_t> seed,
         unsigned threads, const py::object& dataframe, const py::object& progress,
         const py::kwargs& kwargs) {
        EvaluatorSettings settings;
        settings.seed = seed;
        settings.threads = threads;
        read_evaluator_kwargs(kwargs, settings);
        api::StudyRequest request;
        request.axes = axes_from(vary);
        request.methods = names_from(methods);
        request.trajectories = names_from(trajectory);
        request.vehicles = names_from(vehicles);
        request.seed = seed;
        request.threads = thread_count(settings);
        // Each evaluator on one thread: the study's pool already runs one combination per core.
        const api::EvaluatorFactory factory = [settings](const std::string& method,
                                                         const Mission& mission_of,
                                                         const RiskScene& scene) {
          EvaluatorSettings s = settings;
          s.method = method;
          s.threads = 1;
          return make_evaluator(s, mission_of, scene);
        };
        // The hooks run on this thread with the GIL taken back; a Python exception (the
        // KeyboardInterrupt of Ctrl-C, or one from `progress`) stops the study and is re-raised.
        std::optional<py::error_already_set> raised;
        api::Progress hooks;
        if (!progress.is_none()) {
          hooks.report = [&progress, &raised](std::size_t done, std::size_t total) {
            py::gil_scoped_acquire gil;
            try {
              progress(done, total);
            } catch (py::error_already_set& e) {
              raised.emplace(std::move(e));
              throw api::Cancelled("progress callback raised");
            }
          };
        }
        hooks.cancel_requested = [&raised] {
          py::gil_scoped_acquire gil;
          if (PyErr_CheckSignals() != 0) {
            raised.emplace();  // takes the pending KeyboardInterrupt
            return true;
          }
          return false;
        };
        std::vector<api::StudyRow> rows;
        try {
          py::gil_scoped_release release;
          rows = api::study(mission, request, factory, hooks);
        } catch (const api::Cancelled&) {
          if (raised)
            throw std::move(*raised);
          throw;
        }
        return columns(request, rows, dataframe);
      },
      py::arg("mission"), py::arg("vary"), py::arg("vehicles") = py::none(),
      py::arg("methods") = std::vector<std::string>{"dla"}, py::arg("trajectory") = py::none(),
      py::kw_only(), py::arg("seed") = py::none(), py::arg("threads") = 0,
      py::arg("dataframe") = py::none(), py::arg("progress") = py::none(), doc.c_str());
}

}  // namespace riskplan::python
