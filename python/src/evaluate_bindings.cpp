// evaluate(mission, method=...): one result per trajectory, as `mission-planner evaluate` computes
// it, with the per-primitive figures as numpy arrays.

#include <pybind11/stl.h>

#include <algorithm>

#include "bindings.hpp"
#include "interruptible.hpp"
#include "riskplan/api/api.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/risk/evaluators/path_pof.hpp"

namespace riskplan::python {
namespace {

// How messages name the mission: its file, as the CLI does, or its name when built in code.
std::string where(const Mission& m) {
  return m.file.empty() ? "mission '" + m.name + "'" : m.file.string();
}

// The trajectories to evaluate: all (None), one name or a list, as evaluate --trajectory picks
// them (same messages).
std::vector<const NamedTrajectory*> selected(const Mission& m, const py::object& which) {
  std::vector<std::string> names;
  if (py::isinstance<py::str>(which))
    names.push_back(which.cast<std::string>());
  else if (!which.is_none())
    names = which.cast<std::vector<std::string>>();
  std::vector<const NamedTrajectory*> out;
  if (names.empty()) {
    for (const NamedTrajectory& t : m.trajectories)
      out.push_back(&t);
    if (out.empty())
      throw InputError(where(m) + ": the mission has no named trajectories to evaluate");
    return out;
  }
  for (const std::string& name : names) {
    const NamedTrajectory* t = m.find_trajectory(name);
    if (!t) {
      std::string all;
      for (const NamedTrajectory& n : m.trajectories)
        all += (all.empty() ? "" : ", ") + n.name;
      throw InputError(where(m) + ": no trajectory named '" + name +
                       "' (the mission has: " + (all.empty() ? std::string("none") : all) + ")");
    }
    out.push_back(t);
  }
  return out;
}

template <typename F>
py::array_t<double> per_primitive(const RiskResult& r, F field) {
  std::vector<double> v;
  v.reserve(r.primitives.size());
  for (const PrimitiveRisk& p : r.primitives)
    v.push_back(field(p));
  return to_numpy(std::move(v));
}

double worst_lost_mass(const RiskResult& r) {
  double worst = r.lost_mass;
  for (const PrimitiveRisk& p : r.primitives)
    worst = std::max(worst, p.lost_mass);
  for (const auto& [name, value] : r.lost_mass_by_event)
    worst = std::max(worst, value);
  return worst;
}

}  // namespace

void bind_evaluate(py::module_& m) {
  py::class_<api::TrajectoryRisk>(
      m, "RiskResult",
      "Risk of one trajectory: totals, per descent event and per primitive (numpy arrays in "
      "primitive order). The same numbers as mission-planner evaluate --json.")
      .def_readonly("name", &api::TrajectoryRisk::trajectory, "trajectory name")
      .def_property_readonly("method", [](const api::TrajectoryRisk& t) { return t.result.method; })
      .def_property_readonly(
          "fatalities_per_mission",
          [](const api::TrajectoryRisk& t) { return t.result.fatalities_per_mission; },
          "expected fatalities of one flight of the trajectory")
      .def_property_readonly(
          "fatalities_per_flight_hour",
          [](const api::TrajectoryRisk& t) { return t.result.fatalities_per_flight_hour; },
          "expected fatalities per flight hour")
      .def_property_readonly("duration_s",
                             [](const api::TrajectoryRisk& t) { return t.result.duration_s; })
      .def_property_readonly(
          "lost_mass", [](const api::TrajectoryRisk& t) { return t.result.lost_mass; },
          "share of the impact probability that fell off the map (not counted as risk)")
      .def_property_readonly(
          "lost_mass_worst", [](const api::TrajectoryRisk& t) { return worst_lost_mass(t.result); },
          "largest lost mass over the primitives and events (what --max-lost-mass limits)")
      .def_property_readonly(
          "lost_mass_by_event",
          [](const api::TrajectoryRisk& t) { return t.result.lost_mass_by_event; })
      .def_property_readonly(
          "events_per_flight_hour",
          [](const api::TrajectoryRisk& t) { return t.result.events_per_flight_hour; },
          "fatalities per flight hour per descent event (pof, map; empty for the corridors)")
      .def_property_readonly("report", [](const api::TrajectoryRisk& t) { return t.result.report; })
      .def_property_readonly(
          "whole_flight",
          [](const api::TrajectoryRisk& t) -> py::object {
            if (!t.whole_flight)
              return py::none();
            const api::WholeFlight& w = *t.whole_flight;
            py::dict d;
            d["flown_s"] = w.flown_s;
            d["flown_fatalities_per_mission"] = w.flown_fatalities_per_mission;
            d["fatalities_per_mission"] = w.fatalities_per_mission;
            d["duration_s"] = w.duration_s;
            d["fatalities_per_flight_hour"] =
                w.duration_s > 0.0 ? py::object(py::float_(w.fatalities_per_flight_hour()))
                                   : py::none();
            return d;
          },
          "for a trajectory from the start of a mission with flown_before (a saved re-plan): "
          "a dict of the whole flight, flown part and trajectory (flown_s, "
          "flown_fatalities_per_mission, fatalities_per_mission, duration_s, "
          "fatalities_per_flight_hour), as evaluate --json; else None")
      .def_property_readonly(
          "primitive_fatalities_per_mission",
          [](const api::TrajectoryRisk& t) {
            return per_primitive(t.result,
                                 [](const PrimitiveRisk& p) { return p.fatalities_per_mission; });
          },
          "numpy array: fatalities per mission of each primitive")
      .def_property_readonly(
          "primitive_fatalities_per_flight_hour",
          [](const api::TrajectoryRisk& t) {
            return per_primitive(
                t.result, [](const PrimitiveRisk& p) { return p.fatalities_per_flight_hour; });
          },
          "numpy array: fatalities per flight hour of each primitive")
      .def_property_readonly(
          "primitive_duration_s",
          [](const api::TrajectoryRisk& t) {
            return per_primitive(t.result, [](const PrimitiveRisk& p) { return p.duration_s; });
          },
          "numpy array: duration of each primitive [s]")
      .def_property_readonly(
          "primitive_lost_mass",
          [](const api::TrajectoryRisk& t) {
            return per_primitive(t.result, [](const PrimitiveRisk& p) { return p.lost_mass; });
          },
          "numpy array: lost mass of each primitive")
      .def_property_readonly(
          "cells",
          [](const api::TrajectoryRisk& t) {
            std::vector<double> primitive, row, col, risk;
            for (const PrimitiveRisk& p : t.result.primitives) {
              for (const CellContribution& c : p.cells) {
                primitive.push_back(static_cast<double>(p.index));
                row.push_back(static_cast<double>(c.cell.row));
                col.push_back(static_cast<double>(c.cell.col));
                risk.push_back(c.fatalities_per_mission);
              }
            }
            const auto as_int = [](std::vector<double> v) {
              return to_numpy(std::move(v)).attr("astype")("int64");
            };
            py::dict d;
            d["primitive"] = as_int(std::move(primitive));
            d["row"] = as_int(std::move(row));
            d["col"] = as_int(std::move(col));
            d["fatalities_per_mission"] = to_numpy(std::move(risk));
            return d;
          },
          "Where the risk comes from: a dict of numpy arrays primitive, row, col (cells of the "
          "mission's layers; the POF's own population grid) and fatalities_per_mission, one entry "
          "per (primitive, cell). Filled by dla and sif; empty for pof and map.")
      .def("__repr__", [](const api::TrajectoryRisk& t) {
        return "<riskplan.RiskResult trajectory '" + t.trajectory + "' (" + t.result.method +
               "): " + short_number(t.result.fatalities_per_flight_hour) +
               " fatalities per flight hour, " + short_number(t.result.fatalities_per_mission) +
               " per mission, " + std::to_string(t.result.primitives.size()) + " primitives>";
      });

  m.def("methods", &api::methods, "The evaluation methods: dla, sif, pof, map.");

  const std::string doc = std::string(
                              "evaluate(mission, method=\"dla\", trajectory=None, *, seed=None, "
                              "threads=0, **options) -> list of RiskResult\n\n"
                              "Risk of the mission's named trajectories (all, one name or a "
                              "list), in mission order, by the DLA or SIF corridor of 000, the "
                              "path POF of 004 or the risk map of 001 (the same numbers as "
                              "mission-planner evaluate). Raises InputError as the CLI does. "
                              "The GIL is released while it computes; progress(done, total) is "
                              "called as work items finish (pof: kernels and path samples, "
                              "counted from 0 again for each trajectory; "
                              "map: event maps; corridors: trajectories), and Ctrl-C "
                              "(KeyboardInterrupt) stops it at the next item.\n\n") +
                          kEvaluatorKwargsDoc;
  m.def(
      "evaluate",
      [](const Mission& mission, const std::string& method, const py::object& trajectory,
         std::optional<std::uint64_t> seed, unsigned threads, const py::object& progress,
         const py::kwargs& kwargs) {
        EvaluatorSettings s;
        s.method = method;
        s.seed = seed;
        s.threads = threads;
        read_evaluator_kwargs(kwargs, s);
        const auto chosen = selected(mission, trajectory);
        return run_interruptible(
            [&](Tracker& tracker) {
              s.tracker = &tracker;
              const RiskScene scene = scene_for(mission, s);
              const auto evaluator = make_evaluator(s, mission, scene);
              const std::optional<double> flown =
                  api::flown_before_risk(mission, *evaluator, scene);
              std::vector<api::TrajectoryRisk> out;
              for (std::size_t k = 0; k < chosen.size(); ++k) {
                const NamedTrajectory& t = *chosen[k];
                if (const auto* pof = dynamic_cast<const PathPofEvaluator*>(evaluator.get())) {
                  // As evaluate_command.cpp: the detailed evaluation, whose progress is shown.
                  const PofProgress report = [&](std::size_t done, std::size_t total) {
                    tracker.advance(done, total);
                  };
                  out.push_back({t.name, pof->evaluate_detailed(t.trajectory, scene, report).result,
                                 std::nullopt});
                } else {
                  out.push_back({t.name, evaluator->evaluate(t.trajectory, scene), std::nullopt});
                  tracker.advance(k + 1, chosen.size());
                }
                if (flown)
                  out.back().whole_flight =
                      api::whole_flight(mission, t.trajectory, out.back().result, *flown);
              }
              return out;
            },
            progress);
      },
      py::arg("mission"), py::arg("method") = "dla", py::arg("trajectory") = py::none(),
      py::kw_only(), py::arg("seed") = py::none(), py::arg("threads") = 0,
      py::arg("progress") = py::none(), doc.c_str());
}

}  // namespace riskplan::python
