// risk_map(mission): the ground risk map of 001 as `mission-planner map` computes it, with its
// grids as numpy arrays, their GDAL geotransform and the mission frame's CRS.

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "interruptible.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/risk/harm/impact_kernel.hpp"

namespace riskplan::python {
namespace {

/// A map with the CRS of the mission it was computed for.
struct MapResult {
  RiskMap map;
  std::string crs_wkt;
};

py::dict stats(const MapStats& s) {
  py::dict d;
  d["min"] = s.min;
  d["max"] = s.max;
  d["mean"] = s.mean;
  return d;
}

// The JSON summary of `mission-planner map --json` (events, final, counts), without files.
py::dict summary(const RiskMap& map) {
  const RiskMapSummary& s = map.summary;
  py::dict events, lost;
  for (std::size_t e = 0; e < 4; ++e) {
    const std::string name(to_string(kMapEvents[e]));
    events[name.c_str()] = stats(s.events[e]);
    lost[name.c_str()] = s.mean_lost_mass[e];
  }
  py::dict final = stats(s.final);
  final["share_below_threshold"] = s.share_below_threshold;
  py::dict d;
  d["cells"] = s.cells;
  d["events"] = events;
  d["final"] = final;
  d["threshold_per_h"] = s.threshold_per_h;
  d["flyable_cells"] = s.flyable_cells;
  d["no_fly_cells"] = s.no_fly_cells;
  d["obstacle_cells"] = s.obstacle_cells;
  d["lost_mass"] = lost;
  return d;
}

py::dict event_grids(const RiskMap& map, Grid<double> EventMap::*field) {
  py::dict d;
  for (const EventMap& e : map.events)
    d[std::string(to_string(e.event)).c_str()] = grid_to_numpy(e.*field);
  return d;
}

}  // namespace

void bind_maps(py::module_& m) {
  py::class_<MapResult>(m, "RiskMap",
                        "The ground risk map of 001 [fatalities per flight hour per cell]: numpy "
                        "arrays of rows x cols, row 0 at the north edge, georeferenced by "
                        "`geotransform` (GDAL order) in `crs` (WKT of the mission frame), as "
                        "mission-planner map writes them to GeoTIFF.")
      .def_property_readonly(
          "final_per_h", [](const MapResult& r) { return grid_to_numpy(r.map.final_per_h); },
          "001 eq 12: risk per flight hour, -1 where flight is forbidden")
      .def_property_readonly(
          "total_per_h", [](const MapResult& r) { return grid_to_numpy(r.map.total_per_h); },
          "001 eq 13 on every cell (no -1 marks)")
      .def_property_readonly(
          "blocked", [](const MapResult& r) { return grid_to_numpy(r.map.blocked); },
          "1 where 001 eq 12 forbids flight (no-fly, obstacle), else 0")
      .def_property_readonly(
          "events", [](const MapResult& r) { return event_grids(r.map, &EventMap::risk_per_h); },
          "dict event -> risk per flight hour of that event (ballistic, glide, parachute, "
          "flyaway)")
      .def_property_readonly(
          "p_impact", [](const MapResult& r) { return event_grids(r.map, &EventMap::p_impact); },
          "dict event -> 001 eq 7 impact probability")
      .def_property_readonly(
          "p_fatality",
          [](const MapResult& r) { return event_grids(r.map, &EventMap::p_fatality); },
          "dict event -> 001 eq 8 fatality probability")
      .def_property_readonly(
          "population_ppm2",
          [](const MapResult& r) { return grid_to_numpy(r.map.layers.population_ppm2); },
          "the population resampled to the map cell [people/m^2]")
      .def_property_readonly(
          "geotransform", [](const MapResult& r) { return geotransform(r.map.geometry); },
          "(west_m, cell_m, 0, north_m, 0, -cell_m) in the mission frame")
      .def_readonly("crs", &MapResult::crs_wkt, "WKT of the mission frame")
      .def_property_readonly(
          "extent",
          [](const MapResult& r) {
            const GridGeometry& g = r.map.geometry;
            return py::make_tuple(g.west_m, g.east_m(), g.south_m(), g.north_m);
          },
          "(west_m, east_m, south_m, north_m): matplotlib imshow's extent")
      .def_property_readonly("cell_m", [](const MapResult& r) { return r.map.geometry.cell_m; })
      .def_property_readonly(
          "flight_altitude_m", [](const MapResult& r) { return r.map.flight_altitude_m; },
          "the h of 001 eq 12 [m above the reference]")
      .def_property_readonly(
          "summary", [](const MapResult& r) { return summary(r.map); },
          "001 Table 4: min, max, mean per event and final, cell counts")
      .def_property_readonly("seconds", [](const MapResult& r) { return r.map.seconds; })
      .def("__repr__", [](const MapResult& r) {
        return "<riskplan.RiskMap " + r.map.geometry.describe() + " at " +
               short_number(r.map.flight_altitude_m) + " m, final max " +
               short_number(r.map.summary.final.max) + " fatalities per flight hour>";
      });

  m.def(
      "risk_map",
      [](const Mission& mission, std::optional<double> cell_m, unsigned threads,
         const py::object& progress) {
        EvaluatorSettings s;
        s.threads = threads;
        return run_interruptible(
            [&](Tracker& tracker) {
              const RiskMapOptions options = risk_map_options(mission, cell_m, thread_count(s));
              const RiskMapProgress report = [&](std::size_t done, std::size_t total) {
                tracker.advance(done, total);
              };
              return MapResult{compute_risk_map(mission.layers, mission.vehicle, mission.wind,
                                                mission.failure_rates, options, report),
                               mission.frame.crs_wkt()};
            },
            progress);
      },
      py::arg("mission"), py::kw_only(), py::arg("cell_m") = py::none(), py::arg("threads") = 0,
      py::arg("progress") = py::none(),
      "The risk map of 001 for the mission's vehicle, wind, rates and layers, at its risk_map "
      "settings (cell_m [m] overrides the cell, as map --cell-m). threads=0: one per core (the "
      "result does not depend on it). Releases the GIL; progress(done, total) is called as the "
      "four event maps finish, and Ctrl-C (KeyboardInterrupt) stops it after the events in "
      "flight.");
}

}  // namespace riskplan::python
