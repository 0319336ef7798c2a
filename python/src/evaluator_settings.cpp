// The evaluator keyword arguments of evaluate, plan and study, and the evaluator they name, built
// as tools/mission-planner/evaluator_setup.cpp builds it so that results equal the CLI's.

#include <cmath>
#include <thread>

#include "bindings.hpp"
#include "interruptible.hpp"
#include "riskplan/api/api.hpp"
#include "riskplan/api/evaluator_settings.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/risk/evaluators/dla_corridor.hpp"
#include "riskplan/risk/evaluators/map_evaluator.hpp"
#include "riskplan/risk/evaluators/path_pof.hpp"
#include "riskplan/risk/evaluators/risk_map.hpp"
#include "riskplan/risk/evaluators/sif_table.hpp"

namespace riskplan::python {

const char* const kEvaluatorKwargsDoc =
    R"(Evaluator keyword arguments (mission-planner's flags, same defaults):
  fall="parabolic" | "ballistic"      corridors: fall after the failure (000 parabola, 003 drag)
  failure_rate="ballistic" | "total"  corridors: p_F is the ballistic rate or all four events'
  sheltering="linear" | "none" | "fatality_001"   sheltering layer model
  sigma_h=2.0 [m], sigma_v=1.0 [m/s], sigma_hdot=0.5 [m/s], sigma_s=2.0 [m], sigma_vs=0.5 [m/s]
                                      SIF navigation errors (one standard deviation)
  samples=2000                        SIF Monte Carlo draws per state
  tail="spread" | "drop", weighting="conserving" | "printed_000"   SIF options
  pof_spacing, pof_cell, pof_population_cell: dict event -> metres (004 Table 4 defaults)
  seed=None (the mission's seed), threads=0 (one per core; results do not depend on it))";

namespace {

std::map<std::string, double> event_values(const py::handle& value, const std::string& key) {
  std::map<std::string, double> out;
  if (value.is_none())
    return out;
  if (!py::isinstance<py::dict>(value))
    throw py::type_error(key + " must be a dict event -> metres, e.g. {\"ballistic\": 25}");
  for (const auto& [k, v] : value.cast<py::dict>())
    out[py::str(k).cast<std::string>()] = v.cast<double>();
  return out;
}

// The settings by name as the api's (python's pof_* dicts as api::PofEventValue).
api::EvaluatorSettings api_settings(const EvaluatorSettings& s) {
  const auto values = [](const std::map<std::string, double>& items) {
    std::vector<api::PofEventValue> out;
    for (const auto& [name, value] : items)
      out.push_back({name, value, name + "=" + std::to_string(value)});
    return out;
  };
  api::EvaluatorSettings a;
  a.method = s.method;
  a.fall = s.fall;
  a.failure_rate = s.failure_rate;
  a.sheltering = s.sheltering;
  a.sif = s.sif;
  a.tail = s.tail;
  a.weighting = s.weighting;
  a.pof_spacing = values(s.pof_spacing);
  a.pof_kernel_cell = values(s.pof_cell);
  a.pof_population_cell = values(s.pof_population_cell);
  a.keep_cells = s.keep_cells;
  a.threads = thread_count(s);
  return a;
}

}  // namespace

void read_evaluator_kwargs(const py::kwargs& kwargs, EvaluatorSettings& s) {
  for (const auto& [key_handle, value] : kwargs) {
    const std::string key = py::str(key_handle);
    if (key == "fall")
      s.fall = value.cast<std::string>();
    else if (key == "failure_rate")
      s.failure_rate = value.cast<std::string>();
    else if (key == "sheltering")
      s.sheltering = value.cast<std::string>();
    else if (key == "sigma_h")
      s.sif.sigma_altitude_m = value.cast<double>();
    else if (key == "sigma_v")
      s.sif.sigma_airspeed_mps = value.cast<double>();
    else if (key == "sigma_hdot")
      s.sif.sigma_climb_rate_mps = value.cast<double>();
    else if (key == "sigma_s")
      s.sif.sigma_cross_track_m = value.cast<double>();
    else if (key == "sigma_vs")
      s.sif.sigma_cross_speed_mps = value.cast<double>();
    else if (key == "samples")
      s.sif.samples = value.cast<std::size_t>();
    else if (key == "tail")
      s.tail = value.cast<std::string>();
    else if (key == "weighting")
      s.weighting = value.cast<std::string>();
    else if (key == "pof_spacing")
      s.pof_spacing = event_values(value, key);
    else if (key == "pof_cell")
      s.pof_cell = event_values(value, key);
    else if (key == "pof_population_cell")
      s.pof_population_cell = event_values(value, key);
    else
      throw py::type_error("unexpected keyword argument '" + key +
                           "' (evaluator options: fall, failure_rate, sheltering, sigma_h, "
                           "sigma_v, sigma_hdot, sigma_s, sigma_vs, samples, tail, weighting, "
                           "pof_spacing, pof_cell, pof_population_cell)");
  }
}

RiskMapOptions risk_map_options(const Mission& mission, std::optional<double> cell_m,
                                unsigned threads) {
  return api::risk_map_options(mission, cell_m, "cell_m", threads, api::memory_budget(mission));
}

unsigned thread_count(const EvaluatorSettings& s) {
  if (s.threads > 0)
    return s.threads;
  return std::max(1u, std::thread::hardware_concurrency());
}

RiskScene scene_for(const Mission& mission, const EvaluatorSettings& s) {
  return api::scene_of(mission, s.seed);
}

std::unique_ptr<RiskEvaluator> make_evaluator(const EvaluatorSettings& s, const Mission& mission,
                                              const RiskScene& scene) {
  if (s.method == "dla")
    return std::make_unique<DlaCorridorEvaluator>(api::corridor_options(api_settings(s)));
  if (s.method == "sif") {
    const SifOptions o = api::sif_options(api_settings(s));
    auto table = std::make_shared<const SifTable>(SifTable::build(sif_table_spec(o, scene)));
    return std::make_unique<SifCorridorEvaluator>(o, std::move(table));
  }
  if (s.method == "pof")
    return std::make_unique<PathPofEvaluator>(api::pof_options(api_settings(s)));
  if (s.method == "map") {
    const RiskMap map =
        compute_risk_map(scene.layers, scene.vehicle, scene.wind, scene.failure_rates,
                         risk_map_options(mission, std::nullopt, thread_count(s)));
    return std::make_unique<RiskMapEvaluator>(map);
  }
  std::string names;
  for (const std::string& n : api::methods())
    names += (names.empty() ? "" : ", ") + n;
  throw InputError("method: unknown evaluator '" + s.method + "' (known: " + names + ")");
}

}  // namespace riskplan::python
