#pragma once
// Parameter studies through the high-level API: the risk of a mission's trajectories over a grid
// of one or two parameters and a list of catalogue vehicles, row for row what
// `mission-planner study` computes, with progress and cancellation (progress.hpp).
//
// What each parameter changes:
//  - altitude_m: the start altitude of every trajectory [m above the reference point]; climb
//    rates are kept, so the altitude profile shifts by the same amount.
//  - airspeed_mps: every primitive's airspeed V; climb and turn rates scale by k = V_new / V and
//    durations by 1 / k: the same track and altitude profile flown faster or slower (hover
//    primitives are kept).
//  - wind_speed_mps: the mission's mean wind speed.
// The risk map of 001 ("map") is computed for the studied flight conditions: its altitude
// distribution moved to the studied altitude, its airspeed N(V, 0.1 V) (fixed wing) or U(0, V)
// (rotorcraft). Every combination uses the same seed (common random numbers), and rows come out
// in the same order with the same values whatever the thread count.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "riskplan/api/progress.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan/risk/evaluators/evaluator.hpp"

namespace riskplan::api {

/// One varied parameter and its values.
struct StudyAxis {
  std::string name;  ///< altitude_m [m] | airspeed_mps [m/s] | wind_speed_mps [m/s]
  std::vector<double> values;

  /// Throws InputError naming the axis for an unknown name, no values or more than 1000, or a
  /// value outside the parameter's domain (altitude and airspeed > 0, wind speed >= 0, finite).
  void validate() const;
};

/// Parses "NAME=LO:HI:STEP" (LO, LO + STEP, ... up to HI within 1e-9 of a step) or
/// "NAME=V1,V2,..." as study --vary does. Throws InputError naming the text.
StudyAxis parse_study_axis(const std::string& text);

/// What to study.
struct StudyRequest {
  std::vector<StudyAxis> axes;              ///< one or two, different names
  std::vector<std::string> vehicles;        ///< catalogue vehicles; empty: the mission's
  std::vector<std::string> methods{"dla"};  ///< evaluation methods (methods()), each once
  std::vector<std::string> trajectories;    ///< names; empty: all of the mission's
  std::optional<std::uint64_t> seed;        ///< overrides the mission's seed
  unsigned threads = 1;                     ///< worker threads, >= 1 (results do not depend on it)
  /// A share of a distributed study (e.g. one MPI rank of `ranks`): only the combinations c with
  /// c mod ranks == rank are evaluated, and only their rows returned (StudyRow::combination says
  /// where each belongs). ranks >= 1, rank < ranks; 0 of 1 (the default) is the whole study.
  std::size_t rank = 0;
  std::size_t ranks = 1;

  /// Throws InputError naming the field (axes, methods, threads, rank).
  void validate() const;
};

/// One output row: a combination, a trajectory, a method and an event ("total" or a descent
/// event the evaluator splits into).
struct StudyRow {
  /// The combination (vehicle, wind, grid point) in study order, from 0: rows sorted stably by it
  /// are the whole study's rows in order, whichever shares computed them.
  std::size_t combination = 0;
  std::string vehicle;             ///< catalogue name, or the mission's ("mission vehicle")
  std::vector<double> parameters;  ///< in the order of the axes
  std::string trajectory;
  std::string method;
  std::string event = "total";
  double fatalities_per_mission = 0.0;      ///< meaningful when error is empty
  double fatalities_per_flight_hour = 0.0;  ///< meaningful when error is empty
  double duration_s = 0.0;                  ///< meaningful when error is empty
  bool feasible = false;
  std::string infeasible_reason;
  std::string error;  ///< why it could not be evaluated; empty when it was
};

/// Builds the evaluator of a method for a mission and its scene (called once per vehicle and
/// wind, and per grid point for "map"; from worker threads for "map", so it must be thread-safe).
using EvaluatorFactory = std::function<std::unique_ptr<RiskEvaluator>(
    const std::string& method, const Mission& mission, const RiskScene& scene)>;

/// api::make_evaluator with the method's default options and one thread (the SIF without a
/// precomputed table).
EvaluatorFactory default_evaluator_factory();

/// The rows of the study, in the order of mission-planner study: vehicle, wind, grid point (first
/// axis slowest), trajectory, method, event. An evaluation that fails (a model out of its range,
/// a non-finite risk) is a row with `error` set, not an exception. Throws InputError for an
/// invalid request, an unknown vehicle or trajectory name; Cancelled (or what a hook threw) when
/// `progress` stops it.
std::vector<StudyRow> study(const Mission& mission, const StudyRequest& request,
                            const EvaluatorFactory& factory = default_evaluator_factory(),
                            const Progress& progress = {});

}  // namespace riskplan::api
