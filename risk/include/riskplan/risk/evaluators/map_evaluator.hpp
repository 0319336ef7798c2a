#pragma once
// Scoring a trajectory on a precomputed risk map (001 5: the risk along a path is read from the
// map): risk per mission = sum over fine time samples of map value [fatalities per flight hour]
// x sample duration / 3600. The map held is the unmasked sum of the event maps (001 eq 13), so
// the -1 of eq 12 never enters a sum; samples over blocked cells are counted and reported.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "riskplan/core/grid.hpp"
#include "riskplan/risk/evaluators/evaluator.hpp"
#include "riskplan/risk/evaluators/risk_map.hpp"

namespace riskplan {

/// How a trajectory is sampled on the map.
struct MapEvaluatorOptions {
  /// Longest time between samples [s], > 0; the step is also at most a quarter of a cell of
  /// flight at the primitive's ground speed, so every crossed cell gets samples.
  double max_step_s = 0.5;
  /// Throws InputError naming the field.
  void validate() const;
};

/// RiskEvaluator "map": the integral of a risk map along the track. Immutable; evaluate() is
/// const and thread-safe.
class RiskMapEvaluator final : public RiskEvaluator {
 public:
  /// From a computed map (copies its total, event and blocked grids). Throws InputError for
  /// invalid options.
  explicit RiskMapEvaluator(const RiskMap& map, const MapEvaluatorOptions& options = {});
  /// From a total map [fatalities per flight hour] (no -1 cells: finite and >= 0) and an
  /// optional 0/1 blocked mask of the same geometry. Throws InputError naming the cell for a
  /// negative or non-finite value, or for a mask of another geometry.
  RiskMapEvaluator(Grid<double> total_per_h, std::optional<Grid<double>> blocked,
                   const MapEvaluatorOptions& options = {});

  std::string name() const override { return "map"; }
  /// Per primitive and total risk; events_per_flight_hour and the lost mass (the map's
  /// per-cell impact probability off the map, time-weighted along the track and weighted by the
  /// events' failure rates) when built from a RiskMap; built from a total only, the lost mass is
  /// not known and reported as 0. The scene is not used (the map was computed for one). Throws
  /// InputError when a sample leaves the map.
  RiskResult evaluate(const Trajectory& trajectory, const RiskScene& scene) const override;
  /// none: the map was computed with its own sheltering; the scene's layer is not read here.
  ShelteringModel sheltering_model() const override { return ShelteringModel::none; }
  /// The same without a scene.
  RiskResult evaluate(const Trajectory& trajectory) const;

  /// The map the evaluator integrates [fatalities per flight hour], for planners that read it.
  const Grid<double>& risk_per_h() const { return total_; }
  /// 1 where 001 eq 12 forbids flight (no-fly, obstacle at the flight altitude), else 0.
  const Grid<double>& blocked() const { return blocked_; }
  /// Map value at a point [fatalities per flight hour]; std::nullopt off the map.
  std::optional<double> risk_at(const Vec2& point_ne) const { return total_.value_at(point_ne); }

 private:
  Grid<double> total_;
  Grid<double> blocked_;
  std::vector<Grid<double>> events_;  // kMapEvents order; empty when built from a total only
  std::vector<Grid<double>> lost_;    // per event, as events_
  std::vector<double> rates_per_h_;   // per event, as events_
  MapEvaluatorOptions options_;
};

}  // namespace riskplan
