#pragma once
// The ground risk map of 001: for every cell, the fatalities per flight hour caused by flying
// over it, summed over the four descent events (eq 13), with -1 where flight is forbidden (no-fly
// or obstacles at the flight altitude, eq 12).
//
// Every cell is an event point with the same flight conditions (001 3: heading uniform, speed
// N(mu, sigma) for fixed wings and U(0, v_max) for multirotors, altitude distributed), so each
// event's impact kernel relative to the event point is the same everywhere. The expectations of
// eqs 7, 9 and 10 at all cells are then correlations of the layers with the kernel (and with
// kernel x exposed area, kernel x energy), computed by FFT (fft_convolution.hpp); eq 8 and the
// event's rate follow per cell. compute_risk_map_direct evaluates the same quantities cell by cell
// with casualty_expectation_001 (impact_probability.hpp), as a reference.
//
// Units: the map holds probabilities per cell (kernel) times densities per m^2 times areas in
// m^2, so its values do not depend on the cell size (no division by the cell area).
// Terrain is taken as flat for the descent (altitudes are above the ground); the terrain layer,
// when present, only raises the obstacles compared with the flight altitude in eq 12.

#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "riskplan/core/failure_rates.hpp"
#include "riskplan/core/grid.hpp"
#include "riskplan/core/layers.hpp"
#include "riskplan/core/memory_budget.hpp"
#include "riskplan/core/random.hpp"
#include "riskplan/core/vehicle.hpp"
#include "riskplan/core/wind.hpp"
#include "riskplan/risk/harm/fatality.hpp"
#include "riskplan/risk/harm/impact_kernel.hpp"
#include "riskplan/risk/harm/lethal_area.hpp"

namespace riskplan {

/// The four events in the order of 001 eq 13 (ballistic, glide, parachute, flyaway).
inline constexpr std::array<DescentEvent, 4> kMapEvents{
    DescentEvent::ballistic, DescentEvent::glide, DescentEvent::parachute, DescentEvent::flyaway};

/// The airspeed at failure a risk map assumes when none is given (001 3): N(cruise, 0.1 cruise)
/// for a fixed wing, U(0, max_speed) for a rotorcraft [m/s].
Distribution default_map_airspeed(const Vehicle& vehicle);

/// How a risk map is computed.
struct RiskMapOptions {
  /// Flight altitude above the ground [m] (001 Fig. 17: N(50, 5)); its mean is the h of eq 12.
  Distribution altitude_m = Distribution::normal(50.0, 5.0);
  /// Horizontal airspeed at failure [m/s]; absent: default_map_airspeed(vehicle).
  std::optional<Distribution> airspeed_mps;
  /// Map cell side [m], > 0; 0: the population layer's cell. Layers are resampled to it
  /// (population and sheltering area-weighted, which conserves people; obstacle height and
  /// no-fly by the largest value of the cells overlapped).
  double cell_m = 0.0;
  /// Risk level the summary counts flyable cells under [fatalities per flight hour] (001: 1e-6).
  double threshold_per_h = 1e-6;
  PersonSize person;                      ///< r_p, h_p of 001 eq 6
  ShelteredEnergyParams fatality;         ///< alpha, beta of 001 eq 8
  double sheltering_without_layer = 2.5;  ///< S where there is no sheltering layer (001 2.4)
  /// Flyaway (001 3.4, 004 eqs 3-5): R_max [m] and sigma_va [m]; absent: R_max is half the
  /// vehicle's range at cruise (endurance x cruise speed / 2, the mean range left when a failure
  /// is equally likely at any time of a full flight; an assumption, 001 gives no value) and
  /// sigma_va = R_max / 10 (assumption). beta = 0.5: both parts equally likely (001 3.4).
  std::optional<double> flyaway_max_range_m;
  std::optional<double> flyaway_sigma_va_m;
  double flyaway_beta = 0.5;
  double air_density_kgpm3 = 1.225;  ///< > 0
  double gravity_mps2 = 9.80665;     ///< > 0
  /// Quadrature of the descent inputs (KernelOptions fields of the same name).
  std::size_t nodes_per_dimension = 12;
  std::size_t max_descent_evaluations = 4096;
  /// Spacing of the heading, wind and drop-time nodes in impact displacement [map cells], > 0
  /// (KernelOptions::node_spacing_cells; one cell is enough for a map, whose kernels are
  /// deposited bilinearly on its own cells).
  double node_spacing_cells = 1.0;
  std::size_t flyaway_subsamples = 2;  ///< density samples per cell side for the flyaway kernel
  std::size_t max_kernel_cells = 16'000'000;  ///< larger kernels are refused
  /// Events computed in parallel (0: one thread per core). The result does not depend on it.
  unsigned threads = 0;
  /// Memory the map may take: its grids and FFTs are counted before any is allocated, and a map
  /// that would need more is refused with ResourceError naming `cell_m_source` and cell_m.
  MemoryBudget memory = MemoryBudget::machine_default();
  /// How the user set the cell, for that message (e.g. "--cell-m", "risk_map.cell_m").
  std::string cell_m_source = "risk_map.cell_m";

  /// Throws InputError naming the field.
  void validate() const;
};

/// Memory a risk map of `layers` at `cell_m` (0: the layers' cell) needs, estimated before its
/// kernels are known [bytes]: the measured peak per map cell (grids, kernels, FFTs) with
/// `parallel_events` (1..4) events in flight. Never overflows (double).
double risk_map_bytes(const GridGeometry& layers, double cell_m, unsigned parallel_events);

/// One event's map and the per-cell expectations it was made of.
struct EventMap {
  DescentEvent event = DescentEvent::ballistic;
  double rate_per_h = 0.0;  ///< the event's failure rate [events per flight hour]
  /// rate x P_impact x P_fatality [fatalities per flight hour] (001 eq 2).
  Grid<double> risk_per_h;
  Grid<double> p_impact;             ///< eq 7: sum PDF D A_exp [-]
  Grid<double> expected_energy_j;    ///< eq 9 over the kernel mass on the map [J]
  Grid<double> expected_sheltering;  ///< eq 10 over the kernel mass on the map [-]
  Grid<double> p_fatality;           ///< eq 8 at those expectations [-]
  /// Probability of an impact outside the map [-]: beyond the kernel's extent or off the layers.
  Grid<double> lost_mass;
  double kernel_mass = 0.0;  ///< kernel probability inside its extent
  std::size_t kernel_rows = 0, kernel_cols = 0;
  bool modelled = true;  ///< false when the vehicle cannot have the event (no parachute): zeros
};

/// Min, max and mean of a map over the flyable cells.
struct MapStats {
  double min = 0.0;
  double max = 0.0;
  double mean = 0.0;
};

/// The summary of 001 Table 4 over the flyable cells (-1 cells excluded and counted).
struct RiskMapSummary {
  std::size_t cells = 0;           ///< all cells of the map
  std::size_t flyable_cells = 0;   ///< cells not marked -1
  std::size_t no_fly_cells = 0;    ///< in a no-fly zone
  std::size_t obstacle_cells = 0;  ///< obstacle at or above the flight altitude (not no-fly)
  std::array<MapStats, 4> events;  ///< in kMapEvents order
  MapStats final;
  double threshold_per_h = 0.0;
  double share_below_threshold = 0.0;      ///< of flyable cells with risk < threshold
  std::array<double, 4> mean_lost_mass{};  ///< per event, mean over the flyable cells
};

/// A computed risk map.
struct RiskMap {
  GridGeometry geometry;
  Layers layers;                   ///< the layers resampled to the map cell
  double flight_altitude_m = 0.0;  ///< h of eq 12
  std::array<EventMap, 4> events;  ///< in kMapEvents order
  Grid<double> total_per_h;        ///< eq 13 on every cell (no -1 marks) [fatalities per h]
  Grid<double> blocked;            ///< 1 where eq 12 forbids flight, else 0
  Grid<double> final_per_h;        ///< eq 12: -1 where blocked, else total_per_h
  RiskMapSummary summary;
  double seconds = 0.0;  ///< wall time of the computation

  /// The event map of `event`.
  const EventMap& event(DescentEvent event) const;
};

/// Progress of a long computation: called with (work items done, total), possibly from worker
/// threads, one call at a time.
using RiskMapProgress = std::function<void(std::size_t done, std::size_t total)>;

/// The risk map of 001 by FFT correlation. Throws InputError for invalid layers, vehicle, wind,
/// rates or options (naming the field), or a kernel larger than max_kernel_cells.
RiskMap compute_risk_map(const Layers& layers, const Vehicle& vehicle, const Wind& wind,
                         const FailureRates& rates, const RiskMapOptions& options,
                         const RiskMapProgress& progress = {});

/// The same map with the kernel placed at every cell in turn (casualty_expectation_001): the
/// reference for tests and the benchmark's baseline. O(cells x kernel cells). With `cells` set,
/// only those cells are computed (the others hold 0), for timing a sample.
RiskMap compute_risk_map_direct(const Layers& layers, const Vehicle& vehicle, const Wind& wind,
                                const FailureRates& rates, const RiskMapOptions& options,
                                const std::optional<std::vector<CellIndex>>& cells = std::nullopt,
                                const RiskMapProgress& progress = {});

/// The impact kernel of one event as the risk map uses it, on the cells of `map` (a flyaway
/// kernel spans the offsets that reach the map from any of its cells). std::nullopt for the
/// parachute of a vehicle without one. Throws as compute_risk_map.
std::optional<ImpactKernel> risk_map_kernel(DescentEvent event, const Vehicle& vehicle,
                                            const Wind& wind, const RiskMapOptions& options,
                                            const GridGeometry& map);

/// The summary of 001 Table 4 from event maps, the blocked mask and a threshold
/// (RiskMapSummaryAccumulator over the whole map). Throws InputError for a threshold not > 0.
RiskMapSummary summarize_risk_map(const RiskMap& map, double threshold_per_h);

// ---------------------------------------------------------------------------------------------
// Tiled maps: regions whose grids and FFTs do not fit in memory at once.

/// A window of map cells (grid.hpp's GridWindow; window_geometry gives its geometry).
using MapWindow = GridWindow;

/// The layers of a tiled map, read by window (the risk module reads no files: `read` is the
/// caller's, e.g. core's read_raster_window). The layers are on the map cell: no resampling.
struct RiskMapLayerSource {
  GridGeometry geometry;  ///< the whole map; its cell is the map cell
  /// Layers of the map on `window` (their geometry must be the window's, with the same optional
  /// layers present for every window). May throw; what it throws propagates.
  std::function<Layers(const MapWindow& window)> read;

  /// Throws InputError for an invalid geometry or a missing reader.
  void validate() const;
};

/// One computed tile: the output window's maps (geometry: the window's).
struct RiskMapTile {
  MapWindow window;
  std::array<Grid<double>, 4> risk_per_h;  ///< per event, kMapEvents order (001 eq 2)
  Grid<double> total_per_h;                ///< eq 13
  Grid<double> final_per_h;                ///< eq 12: -1 where blocked
  std::array<Grid<double>, 4> lost_mass;   ///< per event: impact probability off the map [-]
  Grid<double> no_fly;                     ///< 1 on no-fly cells (blocked cells that are not
                                           ///< no-fly are obstacle cells), else 0
};

/// The summary of 001 Table 4 accumulated tile by tile: the counts, extremes and means (summed
/// in the order the cells are added) without a whole map. summarize_risk_map is this over the
/// whole map's cells in row-major order.
class RiskMapSummaryAccumulator {
 public:
  /// Throws InputError for a threshold that is not > 0.
  explicit RiskMapSummaryAccumulator(double threshold_per_h);
  /// Adds every cell of a tile (row-major).
  void add(const RiskMapTile& tile);
  /// Adds every cell of a whole map (row-major; its blocked mask marks eq 12's cells).
  void add(const RiskMap& map);
  /// The summary of the cells added so far.
  RiskMapSummary summary() const;

 private:
  /// Adds one cell: blocked by eq 12 (no-fly or obstacle), else its events' risk and lost mass
  /// (kMapEvents order) and its eq 13 total.
  void add_cell(bool blocked, bool no_fly, const std::array<double, 4>& risk_per_h,
                const std::array<double, 4>& lost_mass, double total_per_h);

  RiskMapSummary s_;
  std::size_t below_ = 0;
};

/// Receives each tile as it is computed, in row-major tile order, from the calling thread.
using RiskMapTileSink = std::function<void(const RiskMapTile& tile)>;
/// Chooses the tiles to compute by their row-major index (e.g. one MPI rank's share).
using RiskMapTileFilter = std::function<bool(std::size_t tile_index)>;

/// What a tiled map computed, besides its tiles.
struct TiledRiskMap {
  GridGeometry geometry;
  double flight_altitude_m = 0.0;
  RiskMapSummary summary;
  std::size_t tile_cells = 0;  ///< tile side [cells]
  std::size_t tiles = 0;
  /// Per event (kMapEvents order): kernel size and the halo the tiles read around them [cells].
  std::array<std::size_t, 4> kernel_rows{}, kernel_cols{}, halo_cells{};
  std::array<bool, 4> modelled{};
  double estimated_bytes = 0.0;  ///< the memory estimate the tile side was held to
  double seconds = 0.0;
};

/// Memory one tile of `tile_cells` per side needs with these kernels' halos [bytes]: the layer
/// window read (tile + largest halo), each event's FFTs on its own window, the tile's grids.
double tiled_risk_map_bytes(std::size_t tile_cells, const std::array<std::size_t, 4>& halo_cells,
                            unsigned parallel_events);

/// The risk map of compute_risk_map computed tile by tile (overlap-save): each tile's layer
/// window reaches as far beyond the tile as the kernels do (every map cell an event's kernel
/// reaches from the tile), so each tile's values equal the untiled map's up to FFT round-off
/// (~1e-15 of the map's largest values), whatever the tile size. Kernels are built once for the
/// whole map. `tile_cells` is the tile side; 0 chooses the largest multiple of 256 (or the whole
/// map) whose tiled_risk_map_bytes fits options.memory. options.cell_m must be 0 or the source's
/// cell. Throws as compute_risk_map, InputError for a source whose windows come back on another
/// geometry, ResourceError (naming `tile_cells_source`) when even the smallest tile exceeds the
/// budget. Results do not depend on options.threads. With `filter`, only the tiles it accepts
/// are computed, handed to the sink and summarised (a tile's values do not depend on which
/// others are computed, so shares computed apart and summarised in tile order give the
/// single-process result bit for bit).
TiledRiskMap compute_risk_map_tiled(const RiskMapLayerSource& source, const Vehicle& vehicle,
                                    const Wind& wind, const FailureRates& rates,
                                    const RiskMapOptions& options, std::size_t tile_cells,
                                    const RiskMapTileSink& sink,
                                    const std::string& tile_cells_source = "--tile-cells",
                                    const RiskMapProgress& progress = {},
                                    const RiskMapTileFilter& filter = {});

}  // namespace riskplan
