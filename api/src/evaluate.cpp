#include <algorithm>
#include <cmath>

#include "riskplan/api/api.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan::api {
namespace {

std::string method_list() {
  std::string out;
  for (const std::string& m : methods())
    out += (out.empty() ? "" : ", ") + m;
  return out;
}

}  // namespace

RiskMapOptions risk_map_options(const Mission& m) {
  RiskMapOptions o;
  o.altitude_m = m.risk_map.altitude_m.value_or(Distribution::fixed(-m.start.position_ned_m.z()));
  o.airspeed_mps = m.risk_map.airspeed_mps;
  o.cell_m = m.risk_map.cell_m;
  o.threshold_per_h = m.risk_map.threshold_per_h;
  o.threads = 1;  // the caller's threads are the parallelism of this API
  return o;
}

std::vector<std::string> methods() {
  return {"dla", "sif", "pof", "map"};
}

void EvaluationOptions::validate() const {
  const auto known = methods();
  if (std::find(known.begin(), known.end(), method) == known.end())
    throw InputError("evaluation method '" + method + "' is unknown (known: " + method_list() +
                     ")");
  if (method == "dla" || method == "sif")
    corridor.validate();
  if (method == "sif") {
    SifOptions s = sif;
    s.corridor = corridor;
    s.validate();
  }
  if (method == "pof")
    pof.validate();
  if (method == "map") {
    map.validate();
    if (risk_map)
      risk_map->validate();
  }
}

RiskScene scene_of(const Mission& mission, std::optional<std::uint64_t> seed) {
  return RiskScene{mission.layers,        mission.vehicle,         mission.wind,
                   mission.failure_rates, mission.reference.alt_m, seed.value_or(mission.seed)};
}

std::unique_ptr<RiskEvaluator> make_evaluator(const Mission& mission,
                                              const EvaluationOptions& options) {
  options.validate();
  if (options.method == "dla")
    return std::make_unique<DlaCorridorEvaluator>(options.corridor);
  if (options.method == "sif") {
    SifOptions s = options.sif;
    s.corridor = options.corridor;
    return std::make_unique<SifCorridorEvaluator>(s, options.sif_table);
  }
  if (options.method == "pof")
    return std::make_unique<PathPofEvaluator>(options.pof);
  const RiskMapOptions map_options = options.risk_map.value_or(risk_map_options(mission));
  const RiskMap map = compute_risk_map(mission.layers, mission.vehicle, mission.wind,
                                       mission.failure_rates, map_options);
  return std::make_unique<RiskMapEvaluator>(map, options.map);
}

RiskResult evaluate(const Mission& mission, const Trajectory& trajectory,
                    const EvaluationOptions& options) {
  return make_evaluator(mission, options)->evaluate(trajectory, scene_of(mission, options.seed));
}

RiskResult evaluate(const Mission& mission, const std::string& name,
                    const EvaluationOptions& options) {
  const NamedTrajectory* t = mission.find_trajectory(name);
  if (!t) {
    std::string names;
    for (const NamedTrajectory& n : mission.trajectories)
      names += (names.empty() ? "" : ", ") + n.name;
    throw InputError("mission '" + mission.name + "': no trajectory named '" + name +
                     "' (it has: " + (names.empty() ? std::string("none") : names) + ")");
  }
  return evaluate(mission, t->trajectory, options);
}

std::vector<TrajectoryRisk> evaluate_all(const Mission& mission, const EvaluationOptions& options) {
  if (mission.trajectories.empty())
    throw InputError("mission '" + mission.name + "': no named trajectories to evaluate");
  const auto evaluator = make_evaluator(mission, options);
  const RiskScene scene = scene_of(mission, options.seed);
  const std::optional<double> flown = flown_before_risk(mission, *evaluator, scene);
  std::vector<TrajectoryRisk> out;
  for (const NamedTrajectory& t : mission.trajectories) {
    RiskResult r = evaluator->evaluate(t.trajectory, scene);
    std::optional<WholeFlight> whole;
    if (flown)
      whole = whole_flight(mission, t.trajectory, r, *flown);
    out.push_back({t.name, std::move(r), whole});
  }
  return out;
}

double WholeFlight::fatalities_per_flight_hour() const {
  return duration_s > 0.0 ? fatalities_per_mission * 3600.0 / duration_s : 0.0;
}

WholeFlight join_flights(double flown_s, double flown_fatalities_per_mission,
                         const RiskResult& route) {
  if (!(std::isfinite(flown_fatalities_per_mission) && flown_fatalities_per_mission >= 0.0))
    throw InputError("whole flight: the risk of the flight before the start, " +
                     format_exact(flown_fatalities_per_mission) +
                     ", is not a finite, non-negative number of fatalities");
  if (!(std::isfinite(flown_s) && flown_s >= 0.0))
    throw InputError("whole flight: the duration of the flight before the start, " +
                     format_exact(flown_s) + " s, is not a finite, non-negative time");
  WholeFlight w;
  w.flown_s = flown_s;
  w.flown_fatalities_per_mission = flown_fatalities_per_mission;
  w.fatalities_per_mission = flown_fatalities_per_mission + route.fatalities_per_mission;
  w.duration_s = flown_s + route.duration_s;
  return w;
}

std::optional<WholeFlight> whole_flight(const Mission& mission, const Trajectory& trajectory,
                                        const RiskResult& result,
                                        double flown_fatalities_per_mission) {
  const WholeFlight joined =
      join_flights(mission.flown_before ? mission.flown_before->duration_s() : 0.0,
                   flown_fatalities_per_mission, result);  // refuses a bad flown risk either way
  if (!mission.flown_before || !trajectory.starts_at(mission.start))
    return std::nullopt;
  return joined;
}

std::optional<double> flown_before_risk(const Mission& mission, const RiskEvaluator& evaluator,
                                        const RiskScene& scene) {
  if (!mission.flown_before)
    return std::nullopt;
  const double risk = evaluator.evaluate(*mission.flown_before, scene).fatalities_per_mission;
  if (!std::isfinite(risk))
    throw InputError("mission '" + mission.name + "': the " + evaluator.name() +
                     " risk of the flight before its start (flown_before) is " +
                     format_exact(risk) +
                     ", not a finite number (an input is outside the range the models handle)");
  return risk;
}

}  // namespace riskplan::api
