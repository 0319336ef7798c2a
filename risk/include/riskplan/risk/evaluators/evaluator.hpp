#pragma once
// The one interface every risk evaluator implements (DLA and SIF corridors, path POF, risk map)
// and the only one the optimisers see, so any evaluator can drive any optimiser (DESIGN.md).

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "riskplan/core/failure_rates.hpp"
#include "riskplan/core/grid.hpp"
#include "riskplan/core/layers.hpp"
#include "riskplan/core/vehicle.hpp"
#include "riskplan/core/wind.hpp"
#include "riskplan/primitives/trajectory.hpp"

namespace riskplan {

/// How the sheltering layer reduces the risk (000: p_I is reduced by the factor 1 - p_S, where
/// p_S is the fraction of the people sheltered).
enum class ShelteringModel {
  none,    ///< ignore the sheltering layer
  linear,  ///< p_S = S / 10 for the sheltering factor S in [0, 10] (0: open air, 10: all sheltered)
  /// 1 - p_S = 001 eq 8 (fatality.hpp: fatality_001) at the nominal impact energy and the cell's
  /// S, so that sheltering acts through the impact energy as in 001.
  fatality_001,
};

/// "none" / "linear" / "fatality_001".
std::string_view to_string(ShelteringModel model);
/// Inverse of to_string. Throws InputError naming the value.
ShelteringModel parse_sheltering_model(std::string_view text);

/// Everything an evaluation needs besides the trajectory. Holds references: the layers and the
/// vehicle must outlive the scene.
struct RiskScene {
  const Layers& layers;
  const Vehicle& vehicle;
  Wind wind;
  FailureRates failure_rates;
  double reference_alt_msl_m = 0.0;  ///< altitude of the local frame's origin above sea level [m]
  std::uint64_t seed = 1;            ///< for evaluators that sample
};

/// Expected fatalities that one grid cell contributes [fatalities per mission].
struct CellContribution {
  CellIndex cell;
  double fatalities_per_mission = 0.0;
};

/// Risk of one primitive (000: Gamma_j).
struct PrimitiveRisk {
  std::size_t index = 0;
  double duration_s = 0.0;
  double fatalities_per_mission = 0.0;      ///< expected fatalities while flying this primitive
  double fatalities_per_flight_hour = 0.0;  ///< the same, per hour of flying this primitive
  /// Share of this primitive's impact probability (corridors: of its exposure) that fell
  /// outside the map, in [0, 1]; over several events, weighted by their failure rates.
  double lost_mass = 0.0;
  std::vector<CellContribution> cells;  ///< where it comes from (for plots); may be empty
};

/// Result of evaluating a trajectory. Per hour = per mission / mission hours.
struct RiskResult {
  std::string method;  ///< "dla", "sif", "pof", "map"
  double duration_s = 0.0;
  double fatalities_per_mission = 0.0;
  double fatalities_per_flight_hour = 0.0;
  std::vector<PrimitiveRisk> primitives;
  /// Per descent event ("ballistic", "glide", "parachute", "flyaway") [fatalities per flight
  /// hour]; empty for evaluators that do not split by event.
  std::map<std::string, double> events_per_flight_hour;
  /// Impact probability that fell outside the map, in [0, 1] (reported, not risk): time-weighted
  /// along the trajectory and, over several events, weighted by their failure rates.
  double lost_mass = 0.0;
  /// lost_mass per descent event (the keys of events_per_flight_hour; the corridors' one event
  /// is "ballistic", or "all" when they treat every event as a ballistic fall).
  std::map<std::string, double> lost_mass_by_event;
  double seconds = 0.0;  ///< wall time of the evaluation
  std::string report;    ///< a short human summary
};

/// Scores a trajectory. Implementations are immutable after construction; evaluate() is const
/// and safe to call from several threads at once.
class RiskEvaluator {
 public:
  virtual ~RiskEvaluator() = default;
  /// Short method name as used on the command line ("dla", "sif", ...).
  virtual std::string name() const = 0;
  /// Risk of `trajectory` over `scene`. Throws InputError when the trajectory leaves the map or
  /// the scene is invalid for this method (the message says which).
  virtual RiskResult evaluate(const Trajectory& trajectory, const RiskScene& scene) const = 0;
  /// How evaluate() uses the scene's sheltering layer, seen as a factor on each cell's density:
  /// none (the layer is ignored), linear (1 - S/10 per cell) or fatality_001 (through the impact
  /// energy, so no factor of the cell alone). Surrogates that cost a route as a dot product with
  /// the density (optimizer's stencils and risk field) apply the same factor from this, so they
  /// include what the evaluator includes (issue 11 part 1). Default: none.
  virtual ShelteringModel sheltering_model() const { return ShelteringModel::none; }
};

}  // namespace riskplan
