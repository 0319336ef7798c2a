#pragma once
// What an edge of the lattice costs and whether it may be flown at all.
//
// Hard constraints (TrackConstraints): the ground track of a move must stay inside the map, out
// of no-fly cells, and at least the terrain clearance above terrain + obstacles in every cell it
// passes over. They are checked on the cells the track crosses (precomputed per move relative to
// its start cell, from samples every cell/20 plus the side cells of diagonal steps, so a track
// that clips a cell corner still counts that cell).
//
// Risk models (EdgeCostModel), both "stencils": per move a list of cells relative to the start
// cell and weights, so that an edge costs one dot product:
//  - StencilCostModel, for evaluators that are linear in population density (DLA, SIF, POF
//    corridors): each move is evaluated once through the RiskEvaluator interface on a probe
//    scene (density 1 person/m^2, no sheltering, flat terrain, same cell size and sub-cell
//    offset as the lattice), and the per-cell contributions PrimitiveRisk::cells become the
//    weights [fatalities per mission per person/m^2]. An edge then costs
//    sum_i w_i rho_i (1 - p_S,i) over the real map (000: Gamma_j = p_F sum A_c t_e rho, linear
//    in rho; p_S = S/10 for ShelteringModel::linear), which equals the evaluator's own risk of
//    that move when the map has no terrain layer (the footprint depends on the height above
//    ground, taken here as the layer altitude). An edge whose footprint weight falls off the
//    map by more than max_lost_mass_fraction of its total (the evaluators' lost mass, weighted
//    by lethal area and exposure time) is forbidden: the evaluators count that exposure as
//    lost, so such edges would look cheaper than they are and a planner would hug the border
//    (issue 11 part 3: unknown is not safe). The POF flyaway reaches beyond any map: it is
//    charged per second of flight instead (flyaway_risk) and its lost mass only reported.
//  - MapCostModel, for a risk map (001 section 5: the minimum-risk path on the map): the map's
//    value [fatalities per flight hour if an event starts in the cell] integrated over the time
//    the move spends over each cell (midpoint rule at cell/20 steps; hover time goes to its
//    cell). Cells marked < 0 (001 eqs 12-13: no-fly or obstacle) make the edge invalid.

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "riskplan/core/grid.hpp"
#include "riskplan/core/layers.hpp"
#include "riskplan/optimizer/lattice.hpp"
#include "riskplan/risk/evaluators/corridor_geometry.hpp"
#include "riskplan/risk/evaluators/evaluator.hpp"

namespace riskplan {

/// A cell relative to a move's start cell (rows grow southward) and its weight.
struct StencilCell {
  int d_row = 0;
  int d_col = 0;
  double weight = 0.0;
};

/// A cell the ground track of a move passes over and the lowest altitude above the reference
/// point [m] the move has there.
struct TrackCell {
  int d_row = 0;
  int d_col = 0;
  double min_altitude_m = 0.0;  ///< lowest altitude of the track in the cell [m]
  double max_altitude_m = 0.0;  ///< highest altitude of the track in the cell [m]
};

/// The mission's altitude limits above ground (missions' altitude_limits), which every track
/// cell must keep above that cell's terrain. The defaults hold no limit.
struct AglLimits {
  double min_agl_m = 0.0;                                      ///< [m], >= 0
  double max_agl_m = std::numeric_limits<double>::infinity();  ///< [m], > min_agl_m

  /// Throws InputError naming the field.
  void validate() const;
};

/// The hard constraints of a lattice over map layers. Holds references to the lattice and the
/// layers, which must outlive it. Immutable; const methods are thread-safe.
class TrackConstraints {
 public:
  /// Precomputes each move's track cells, the lowest allowed altitude per map cell (the higher
  /// of terrain + obstacle + clearance and terrain + agl.min_agl_m; +infinity in no-fly cells)
  /// and the highest (terrain + agl.max_agl_m). Throws InputError for invalid layers, a geometry
  /// different from the lattice's map, a negative/non-finite clearance or invalid limits.
  TrackConstraints(const Lattice& lattice, const Layers& layers, double terrain_clearance_m = 0.0,
                   const AglLimits& agl = {});

  /// True when the move from `state` keeps its whole track inside the map, out of no-fly cells,
  /// at least the clearance above terrain + obstacles and within the AGL limits of every cell it
  /// crosses. The state must be in the lattice.
  bool allowed(const LatticeState& state, std::size_t move) const;
  /// Why the move is not allowed (the first blocking cell and constraint), std::nullopt when it
  /// is allowed.
  std::optional<std::string> blocked_reason(const LatticeState& state, std::size_t move) const;
  /// Why the primitives `relative`, flown from the point of `from` (as
  /// EdgeCostModel::path_risk), cannot be flown; std::nullopt when they can.
  std::optional<std::string> path_blocked(const LatticeState& from,
                                          const Trajectory& relative) const;
  /// Why a state's own point cannot be flown through (off map, no-fly, below the clearance),
  /// std::nullopt when it can.
  std::optional<std::string> point_blocked(const LatticeState& state) const;
  /// Why a point [m north, east of the map's frame] at `altitude_m` (above the reference) cannot
  /// be flown through, as the state overload; "off the map" for a point outside it.
  std::optional<std::string> point_blocked(const Vec2& point_ne, double altitude_m) const;
  /// The track cells of a move (relative to its start cell).
  const std::vector<TrackCell>& track_cells(std::size_t move) const;
  double terrain_clearance_m() const { return clearance_m_; }
  /// Lowest allowed altitude above the reference point per map cell, row-major [m]: terrain +
  /// obstacle + clearance, +infinity in no-fly cells. A move is allowed when every track cell
  /// lies on the map and its min_altitude_m is not below this (what allowed() checks).
  const std::vector<double>& floor_m() const { return floor_m_; }
  /// Highest allowed altitude above the reference point per map cell, row-major [m]: terrain +
  /// max_agl_m (+infinity without a limit). A move is allowed only when no track cell's
  /// max_altitude_m is above it.
  const std::vector<double>& ceiling_m() const { return ceiling_m_; }

 private:
  std::optional<std::string> cell_blocked(long row, long col, const TrackCell& track) const;
  const Lattice* lattice_;
  const Layers* layers_;
  double clearance_m_ = 0.0;
  AglLimits agl_;
  std::vector<double> floor_m_;    // lowest allowed altitude per map cell, row-major
  std::vector<double> ceiling_m_;  // highest allowed altitude per map cell, row-major
  std::vector<std::vector<TrackCell>> tracks_;
};

/// The linear form of an EdgeCostModel's risk (see EdgeCostModel::linear_form): what the planner
/// needs to cost an edge without a virtual call, and the heuristic to bound edges from below.
struct LinearStencilForm {
  /// The grid the stencils are dotted with (the effective density [people/m^2], or the risk map
  /// [fatalities per flight hour]); not owned, lives as long as the model.
  const Grid<double>* grid = nullptr;
  /// A stencil cell on the map holding a negative value forbids the edge (the risk map's marked
  /// cells); otherwise the grid holds no negative value.
  bool negative_forbids = false;
  /// Risk each move adds to the dot product [fatalities per mission] (the POF flyaway), >= 0.
  std::vector<double> fixed_risk;
  /// Per move, in [0, 1]: the largest share of its stencil weight that may lie off the map on an
  /// edge the model allows (1: no limit).
  std::vector<double> max_off_map_share;
};

/// Risk of lattice edges. Implementations are immutable; const methods are thread-safe.
class EdgeCostModel {
 public:
  virtual ~EdgeCostModel() = default;
  /// Short name ("stencil:dla", "map").
  virtual std::string name() const = 0;
  /// Expected fatalities per mission while flying `move` from `state` (a lattice state whose
  /// move is allowed by TrackConstraints); std::nullopt when the model itself forbids the edge
  /// (a risk-map cell marked < 0, a footprint beyond the map above the lost-mass tolerance).
  virtual std::optional<double> risk(const LatticeState& state, std::size_t move) const = 0;
  /// The same for any primitives `relative` flown from the point of `from` (the trajectory's
  /// start position is (0, 0) relative to that point, any heading, the altitude its own): the
  /// start and goal connectors. Slower than risk(): it costs the track afresh.
  virtual std::optional<double> path_risk(const LatticeState& from,
                                          const Trajectory& relative) const = 0;
  /// A lower bound, over every allowed edge, of risk / ground length [fatalities per mission
  /// per metre], >= 0: the heuristic's risk rate. Either the smallest map value times the
  /// smallest stencil weight per metre of any move, or (scan_min_risk) the smallest risk per
  /// metre of any move from any lattice point, found by costing every move at every point once
  /// (tighter, as a footprint averages over several cells, but that pass costs about as much as
  /// a long search: on the 5 km benchmark it left the expansions unchanged).
  virtual double min_risk_per_m() const = 0;
  /// The cells and weights of a move (relative to its start cell).
  virtual const std::vector<StencilCell>& stencil(std::size_t move) const = 0;
  /// The model as a stencil dot product: when every cell of the move's stencil lies on the map,
  /// risk(state, move) is exactly sum_i w_i grid(start cell + d_i) summed in stencil order, plus
  /// fixed_risk[move] (std::nullopt when negative_forbids and one of those cells is < 0); when
  /// some lie off the map, an edge the model allows costs the same sum over the cells on the map
  /// (or is forbidden). Both models here have one; a model without it returns std::nullopt (the
  /// planner then calls risk() and the relaxed heuristic is not available).
  virtual std::optional<LinearStencilForm> linear_form() const { return std::nullopt; }
};

/// The failure rates under which a footprint is held to max_lost_mass_fraction (the stencils are
/// probed with them): `rates` without the path POF's flyaway, whose impacts spread beyond any
/// map and are charged per second of flight instead; `rates` unchanged for other evaluators.
FailureRates off_map_tolerance_rates(const RiskEvaluator& evaluator, const FailureRates& rates);

/// What the stencil probes need of a scene besides its layers (the vehicle is not owned).
struct ProbeScene {
  const Vehicle* vehicle = nullptr;
  Wind wind;
  FailureRates failure_rates;
  double reference_alt_msl_m = 0.0;
  std::uint64_t seed = 1;
  /// Give the probe map a sheltering layer of zeros. Set when the real map has a sheltering
  /// layer that the stencils apply (linear): an evaluator that falls back to its own factor
  /// where a map has no sheltering layer (the path POF's 004 Table 4 exposure factors) must see
  /// S = 0 on the probe, or the factor is applied twice (once by the evaluator, once as 1 - S/10).
  bool zero_sheltering = false;
};

/// Options of the stencil model.
struct StencilCostOptions {
  /// Smallest margin of the probe map around a move's track [m], > 0; doubled (up to 6 times)
  /// while the evaluator reports lost mass.
  double probe_margin_m = 300.0;
  /// Find min_risk_per_m() by costing every move at every lattice point (see EdgeCostModel).
  bool scan_min_risk = false;
  /// Largest share of a move's footprint weight that may fall off the map, in [0, 1] (issue 11
  /// part 3: unknown is not safe); an edge above it is forbidden.
  double max_lost_mass_fraction = 0.001;
  void validate() const;  ///< Throws InputError naming the field.
};

/// Stencil costs from an evaluator linear in density (see the file comment). Holds references
/// to the lattice, the evaluator and the scene's vehicle, which must outlive it; copies the
/// rest of what it needs from the scene.
class StencilCostModel final : public EdgeCostModel {
 public:
  /// Probes every move of the library with `evaluator` (the scene gives the vehicle, failure
  /// rates, wind, reference altitude and seed; its layers give the density and sheltering the
  /// edges are costed on). Throws InputError for invalid options, a scene map different from
  /// the lattice's, an evaluator whose sheltering_model() is fatality_001 (the density factor
  /// 1 - S/10 of linear, or none, comes from the evaluator), one that reports no per-cell
  /// contributions, or an evaluation error (naming the move).
  StencilCostModel(const Lattice& lattice, const RiskEvaluator& evaluator, const RiskScene& scene,
                   const StencilCostOptions& options = {});
  std::string name() const override { return name_; }
  std::optional<double> risk(const LatticeState& state, std::size_t move) const override;
  std::optional<double> path_risk(const LatticeState& from,
                                  const Trajectory& relative) const override;
  double min_risk_per_m() const override { return min_risk_per_m_; }
  const std::vector<StencilCell>& stencil(std::size_t move) const override;
  std::optional<LinearStencilForm> linear_form() const override;
  /// The POF flyaway's risk of `duration_s` of flight at airspeed index `speed`, charged per
  /// second (its impact spreads beyond any probe map; 0 for other evaluators).
  double flyaway_risk(unsigned speed, double duration_s) const;
  /// rho (1 - p_S) per cell [people/m^2]: the density the stencils are dotted with.
  const Grid<double>& effective_density() const { return density_; }
  /// The evaluator's risk of each move on the probe scene at density 1 [fatalities per mission
  /// per person/m^2] (the sum of its stencil weights).
  double unit_risk(std::size_t move) const;

 private:
  std::vector<StencilCell> probe(const Trajectory& relative, const std::string& what) const;
  const Lattice* lattice_;
  std::string name_;
  const RiskEvaluator* evaluator_;
  ProbeScene probe_scene_;
  StencilCostOptions options_;
  std::vector<double> flyaway_per_s_;  // per airspeed index; empty without a split flyaway
  Grid<double> density_;
  std::vector<std::vector<StencilCell>> stencils_;
  std::vector<double> unit_risk_;
  std::vector<std::array<int, 4>> reach_;  // stencil rows lo/hi, cols lo/hi per move
  double min_risk_per_m_ = 0.0;
};

/// Risk-map costs (see the file comment). Holds a reference to the lattice; copies the map.
class MapCostModel final : public EdgeCostModel {
 public:
  /// `risk_map_per_h` [fatalities per flight hour per cell, < 0 = forbidden] must have the
  /// lattice's map geometry. `scan_min_risk` as in StencilCostOptions. Throws InputError for
  /// another geometry or a non-finite value.
  MapCostModel(const Lattice& lattice, const Grid<double>& risk_map_per_h,
               bool scan_min_risk = false);
  std::string name() const override { return "map"; }
  std::optional<double> risk(const LatticeState& state, std::size_t move) const override;
  std::optional<double> path_risk(const LatticeState& from,
                                  const Trajectory& relative) const override;
  double min_risk_per_m() const override { return min_risk_per_m_; }
  /// Weights are hours over each cell [h].
  const std::vector<StencilCell>& stencil(std::size_t move) const override;
  std::optional<LinearStencilForm> linear_form() const override;

 private:
  const Lattice* lattice_;
  Grid<double> map_;
  std::vector<std::vector<StencilCell>> stencils_;
  double min_risk_per_m_ = 0.0;
};

/// The dot product sum_i w_i grid(start + d_i) over the cells inside the grid; std::nullopt when
/// a cell inside the grid holds a negative value and `negative_forbids` is set. Shared by the
/// models; exposed for tests.
std::optional<double> stencil_dot(const std::vector<StencilCell>& stencil, const Grid<double>& grid,
                                  long start_row, long start_col, bool negative_forbids);

}  // namespace riskplan
