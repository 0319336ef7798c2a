#pragma once
// The high-level riskplan API for ground-station software: load a mission (or build one in
// code), evaluate its trajectories by a named method and read the per-primitive risk (plan.hpp
// plans a minimum-risk trajectory). Everything takes and returns plain structs; nothing reads or
// writes files except load().
//
// Threads: every function is safe to call from several threads at once on different missions,
// and on the same mission as long as no thread modifies it (each call builds its own
// evaluator; evaluators and missions are only read). Results do not depend on the thread.
//
// Example:
//   const riskplan::Mission m = riskplan::api::load("missions/examples/coastal_town.yaml");
//   for (const auto& t : riskplan::api::evaluate_all(m, {.method = "sif"}))
//     for (const riskplan::PrimitiveRisk& p : t.result.primitives)
//       std::cout << t.trajectory << " " << p.index << " " << p.fatalities_per_flight_hour;

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "riskplan/core/failure_rates.hpp"
#include "riskplan/core/geo_frame.hpp"
#include "riskplan/core/grid.hpp"
#include "riskplan/core/vehicle.hpp"
#include "riskplan/core/wind.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan/primitives/trajectory.hpp"
#include "riskplan/risk/evaluators/dla_corridor.hpp"
#include "riskplan/risk/evaluators/evaluator.hpp"
#include "riskplan/risk/evaluators/map_evaluator.hpp"
#include "riskplan/risk/evaluators/path_pof.hpp"
#include "riskplan/risk/evaluators/risk_map.hpp"
#include "riskplan/risk/evaluators/sif_corridor.hpp"
#include "riskplan/risk/evaluators/sif_table.hpp"

namespace riskplan::api {

/// Loads and validates a mission file (riskplan-mission/1, missions/README.md). Throws
/// FileError / InputError naming the file, line and key.
Mission load(const std::filesystem::path& file);

/// A mission described in code: the same content as a mission file, with layers as grids.
struct MissionSpec {
  std::string name = "mission";
  GeoPoint reference;        ///< origin of the local NED frame (WGS84)
  std::string vehicle_name;  ///< a catalogue vehicle (vehicle_catalogue.hpp); empty: `vehicle`
  Vehicle vehicle;           ///< used when vehicle_name is empty
  Layers layers;             ///< population required; all layers on one geometry
  Wind wind;
  FailureRates failure_rates;  ///< events per flight hour
  Pose start;                  ///< start pose (NED, heading clockwise from north)
  AltitudeLimits altitude_limits;
  std::uint64_t seed = 1;  ///< seed of every random draw of evaluations of this mission
};

/// A validated mission from a spec (no trajectories yet; no layer sources, so save_mission
/// refuses it until the rasters are written). Throws InputError naming the field for an
/// unknown vehicle, an invalid vehicle, layers, wind or rates, or a start off the map.
Mission build_mission(const MissionSpec& spec);

/// Adds a trajectory given by primitives. Throws InputError naming the trajectory for a name
/// already taken or empty, an empty trajectory, or a ground track that leaves the map (sampled
/// every quarter cell and at every primitive end).
void add_trajectory(Mission& mission, const std::string& name, const Trajectory& trajectory);

/// Adds a fly-by route through waypoints (north, east, down) [m] (trajectory_from_waypoints).
/// Throws InputError as add_trajectory and trajectory_from_waypoints.
void add_waypoint_route(Mission& mission, const std::string& name,
                        const std::vector<Vec3>& waypoints_ned_m, const WaypointOptions& options);

/// The names evaluate() accepts: "dla", "sif" (000 corridors), "pof" (004 path POF), "map"
/// (the 001 risk map integrated along the track).
std::vector<std::string> methods();

/// How to evaluate. Only the options of the chosen method are used.
struct EvaluationOptions {
  std::string method = "dla";  ///< one of methods()
  CorridorOptions corridor;    ///< dla, and the corridor part of sif
  SifOptions sif;              ///< sif (its `corridor` field is replaced by `corridor`)
  /// sif: a precomputed table (sif_table.hpp; build it once with SifTable::build and share it);
  /// absent: a fresh Monte Carlo for every distinct state (slower, same expectation).
  std::shared_ptr<const SifTable> sif_table;
  PathPofOptions pof;  ///< pof
  /// map: options of the risk map; absent: from the mission's risk_map settings (altitude: the
  /// start altitude, fixed, unless the mission gives a distribution).
  std::optional<RiskMapOptions> risk_map;
  MapEvaluatorOptions map;            ///< map: sampling along the track
  std::optional<std::uint64_t> seed;  ///< overrides the mission's seed

  /// Throws InputError naming the method (listing the known ones) or the invalid field.
  void validate() const;
};

/// Risk map options from the mission's `risk_map:` section (missions/README.md): without an
/// altitude distribution the start altitude, fixed; one thread (callers parallelise across
/// missions).
RiskMapOptions risk_map_options(const Mission& mission);

/// The scene of a mission (references into it: the mission must outlive the scene).
RiskScene scene_of(const Mission& mission, std::optional<std::uint64_t> seed = std::nullopt);

/// The evaluator of the options for a mission (for "map" the risk map is computed here, once),
/// to evaluate many trajectories of the same mission. Immutable and thread-safe. Throws
/// InputError as EvaluationOptions::validate and the evaluator's constructor.
std::unique_ptr<RiskEvaluator> make_evaluator(const Mission& mission,
                                              const EvaluationOptions& options);

/// Risk of a trajectory over the mission's map: per primitive (RiskResult::primitives, 000's
/// Gamma_j per mission and per hour) and in total. Throws InputError as make_evaluator and the
/// evaluator (e.g. a trajectory that leaves the map).
RiskResult evaluate(const Mission& mission, const Trajectory& trajectory,
                    const EvaluationOptions& options = {});

/// Risk of the mission's trajectory `name`. Throws InputError listing the names when there is
/// none of that name.
RiskResult evaluate(const Mission& mission, const std::string& name,
                    const EvaluationOptions& options = {});

/// The whole flight of a trajectory that continues the mission's flight: Mission::flown_before
/// (the flight before the mission's start, which a re-plan saves) and then the trajectory, each
/// scored by the same evaluator. A per-mission budget of a re-planned flight covers this sum.
struct WholeFlight {
  double flown_s = 0.0;                       ///< flown_before's duration [s]
  double flown_fatalities_per_mission = 0.0;  ///< flown_before's risk [fatalities]
  double fatalities_per_mission = 0.0;        ///< flown part + trajectory [fatalities]
  double duration_s = 0.0;                    ///< flown part + trajectory [s]
  /// The whole flight's average rate [fatalities per flight hour]; 0 for a flight of no duration.
  double fatalities_per_flight_hour() const;
};

/// The whole flight of a part flown before a route (flown_s [s], its risk
/// flown_fatalities_per_mission [fatalities]) and the route whose risk is `route`, by the same
/// evaluator. Throws InputError for a non-finite or negative flown duration or risk.
WholeFlight join_flights(double flown_s, double flown_fatalities_per_mission,
                         const RiskResult& route);

/// The whole flight of a trajectory whose risk is `result`, when it continues the mission's
/// flight: the mission has flown_before and the trajectory starts at the mission's start
/// (Trajectory::starts_at); else nullopt. `flown_fatalities_per_mission` is flown_before's risk by
/// the evaluator that gave `result` (flown_before_risk). Throws InputError for a non-finite or
/// negative flown risk.
std::optional<WholeFlight> whole_flight(const Mission& mission, const Trajectory& trajectory,
                                        const RiskResult& result,
                                        double flown_fatalities_per_mission);

/// The risk of the mission's flown_before by `evaluator` [fatalities per mission], nullopt for a
/// mission without one. Throws InputError as the evaluator (a footprint off the map) and for a
/// non-finite result.
std::optional<double> flown_before_risk(const Mission& mission, const RiskEvaluator& evaluator,
                                        const RiskScene& scene);

/// One trajectory's result.
struct TrajectoryRisk {
  std::string trajectory;
  RiskResult result;
  /// The flight it continues and it, for a trajectory from the start of a mission with
  /// flown_before (whole_flight()); nullopt otherwise.
  std::optional<WholeFlight> whole_flight{};
};

/// Every named trajectory of the mission, in order, with one evaluator, and the whole flight of
/// those that continue the mission's flown_before. Throws InputError when the mission has none.
std::vector<TrajectoryRisk> evaluate_all(const Mission& mission,
                                         const EvaluationOptions& options = {});

}  // namespace riskplan::api
