#pragma once
// A mission: where, with what vehicle, over which map, in which wind, with which failure rates,
// from where to where, and optionally named trajectories to compare. Loaded from the versioned
// YAML format `riskplan-mission/1` (see missions/README.md for every key).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "riskplan/core/failure_rates.hpp"
#include "riskplan/core/geo_frame.hpp"
#include "riskplan/core/layers.hpp"
#include "riskplan/core/random.hpp"
#include "riskplan/core/vehicle.hpp"
#include "riskplan/core/wind.hpp"
#include "riskplan/primitives/trajectory.hpp"

namespace riskplan {

/// Where a layer came from, so a mission can be saved again as it was written.
struct LayerSource {
  std::string layer;           ///< population | sheltering | obstacles | terrain | no_fly
  std::filesystem::path file;  ///< absolute path
  std::string units;  ///< population: "people_per_m2" | "people_per_hectare" | "people_per_cell"
  std::optional<std::string> value_field;  ///< vector obstacles: attribute with the height [m]
  std::optional<double> nodata_fill;
  /// terrain: what the file's heights are measured from: "reference" (above the reference
  /// point, as Layers keeps them), "ellipsoid" (above the WGS84 ellipsoid) or "egm96" (above
  /// mean sea level, the EGM96 geoid: most DEMs). The loader converts the last two to heights
  /// above the reference point, cell by cell (h - reference.alt_m, H + N - reference.alt_m).
  std::string vertical_datum = "reference";
  /// terrain with vertical_datum "egm96": the geoid grid (absolute path); absent: Debian's
  /// proj-data grid (kDefaultGeoidFile).
  std::optional<std::filesystem::path> geoid_file;
  /// True when the file declared a CRS other than the mission frame's and was reprojected onto
  /// the mission grid with GDAL.
  bool reprojected = false;
  /// Reprojected population: people in the whole source raster, and those of them that lie
  /// outside the map (source minus the people the map holds).
  std::optional<double> source_people;
  std::optional<double> people_outside_map;
  /// True when loading left the cells unread (LayerLoading::by_window): LayerWindowReader
  /// (layer_windows.hpp) reads them window by window.
  bool by_window = false;
  bool operator==(const LayerSource&) const = default;
};

/// A pose with tolerances for a goal.
struct GoalSpec {
  Pose pose;
  double position_tolerance_m = 25.0;
  std::optional<double> heading_tolerance_rad;  ///< absent: any heading
  double altitude_tolerance_m = 5.0;
  bool operator==(const GoalSpec&) const = default;
};

/// A trajectory to evaluate or compare, as given in the file.
struct NamedTrajectory {
  std::string name;
  Trajectory trajectory;
  /// How it was written: "primitives" or "waypoints" (with their NED coordinates kept for saving).
  std::string source = "primitives";
  std::vector<Vec3> waypoints_ned_m;
  WaypointOptions waypoint_options;
};

/// Altitude limits above ground level [m].
struct AltitudeLimits {
  double min_agl_m = 0.0;
  double max_agl_m = 120.0;
  bool operator==(const AltitudeLimits&) const = default;
};

/// Settings of the risk map of 001 (`risk_map:` key): the flight conditions every cell is
/// scored for (001 section 4: heading uniform, speed and altitude distributed).
struct RiskMapSpec {
  /// Flight altitude above the reference point [m]; absent: the start altitude, fixed.
  std::optional<Distribution> altitude_m;
  /// Airspeed at the failure [m/s]; absent: N(cruise, 0.1 cruise) for fixed wings and
  /// U(0, max_speed) for rotorcraft (001 4).
  std::optional<Distribution> airspeed_mps;
  /// Map cell side [m]; 0: the population layer's cell.
  double cell_m = 0.0;
  /// Risk level the summary counts cells under [fatalities per flight hour] (001: 1e-6).
  double threshold_per_h = 1e-6;
  bool operator==(const RiskMapSpec&) const = default;
};

/// Settings of the planner (`planning:` key): the lattice and the weight of flight time.
struct PlanningSpec {
  /// Airspeeds of the primitive library [m/s]; empty: the vehicle's cruise speed.
  std::vector<double> airspeeds_mps;
  /// Altitude layers above the reference point [m]; empty: the start altitude only.
  std::vector<double> altitude_layers_m;
  unsigned headings = 16;          ///< lattice headings: 4, 8 or 16
  double lattice_spacing_m = 0.0;  ///< lattice position step [m]; 0: chosen by the planner
  /// Weight of flight time in the cost risk + lambda * time [fatalities per second of flight];
  /// 0 = minimum risk.
  double lambda_per_s = 0.0;
  /// Risk budget: fastest route whose risk stays under it; at most one of the two is set.
  std::optional<double> risk_budget_per_mission;
  std::optional<double> risk_budget_per_h;
  /// Smallest clearance above terrain and obstacles along the track [m].
  double terrain_clearance_m = 0.0;
  /// Number of airspeeds the lattice spreads evenly over the band when airspeeds_mps is empty,
  /// >= 1.
  unsigned airspeed_count = 3;
  // Flyability limits (issue 11 part 5; optimizer/flight_limits.hpp says how each is applied).
  double min_airspeed_mps = 0.0;          ///< lowest airspeed [m/s]; 0: from the vehicle
  double max_airspeed_mps = 0.0;          ///< highest airspeed [m/s]; 0: from the vehicle
  double power_reserve_fraction = 0.2;    ///< power kept in reserve, share of max_power_w, [0, 1)
  double max_bank_deg = 30.0;             ///< fixed wings [deg], in (0, 90)
  double max_roll_rate_deg_s = 30.0;      ///< bounds the bank change between primitives, > 0
  double max_accel_mps2 = 1.5;            ///< bounds the airspeed change between primitives, > 0
  double min_primitive_s = 2.0;           ///< shortest primitive [s], > 0
  double max_lost_mass_fraction = 0.001;  ///< impact mass allowed off the map per primitive, [0, 1]
  bool operator==(const PlanningSpec&) const = default;
};

/// A loaded, validated mission.
struct Mission {
  std::string name;
  std::filesystem::path file;  ///< the file it was loaded from (absolute), empty if built in code
  GeoPoint reference;
  GeoFrame frame;
  std::string vehicle_source;  ///< catalogue name when taken from the catalogue, else empty
  Vehicle vehicle;
  /// The layers' cells; with LayerLoading::by_window only those of the layers read whole (see
  /// LayerLoading), the rest through LayerWindowReader.
  Layers layers;
  std::vector<LayerSource> layer_sources;
  /// The map grid when loading left the population's cells unread (LayerLoading::by_window);
  /// unset when `layers.population_ppm2` holds them. map_geometry() gives the grid either way.
  std::optional<GridGeometry> unread_map_geometry;
  /// `layers.crs: local` was given: rasters without a CRS are metres east/north of the reference.
  bool layers_crs_local = true;
  /// What loading found suspicious but not wrong (e.g. a no-fly polygon covering no cell); the
  /// CLI prints them on stderr and in JSON `warnings`.
  std::vector<std::string> warnings;
  Wind wind;
  FailureRates failure_rates;
  Pose start;
  std::optional<GoalSpec> goal;
  std::vector<NamedTrajectory> trajectories;
  /// The part of the flight flown before `start` (`flown_before:`, which `plan --from-state ...
  /// --out` writes; absent: the flight begins at `start`). It ends at `start`. A per-mission risk
  /// budget covers it and the planned route together (api::plan gives the route what it left),
  /// and `plan` reports the whole flight; it is no route to compare.
  std::optional<Trajectory> flown_before;
  AltitudeLimits altitude_limits;
  RiskMapSpec risk_map;
  PlanningSpec planning;
  std::uint64_t seed = 1;
  /// `memory.max_gb`: the memory budget of runs on this mission [GB]; absent: the machine's
  /// default (MemoryBudget::machine_default). --max-memory-gb overrides it.
  std::optional<double> max_memory_gb;

  /// The map grid, the population layer's (001 section 4), whether its cells were read or not.
  const GridGeometry& map_geometry() const;
  /// True when some layer's cells were left unread at load (LayerLoading::by_window).
  bool has_unread_layers() const;
  /// Trajectory by name; nullptr when absent (non-owning view into this mission).
  const NamedTrajectory* find_trajectory(const std::string& name) const;
  /// The entry of layer_sources for layer `name` ("population", "terrain", ...), nullptr when
  /// the mission has no such layer.
  const LayerSource* layer_source(std::string_view name) const;
  /// `name` when no trajectory has it, else the first of "name (2)", "name (3)", ... that none
  /// has: a name to add a trajectory under, since a mission file refuses duplicates.
  std::string unused_trajectory_name(const std::string& name) const;
  /// Every file loading it read: `file` (when set) and each layer file, with a shapefile's
  /// companions (.shx, .dbf, .prj, .cpg) that exist. Outputs are checked against these
  /// (core/file_io.hpp OutputSet) so a run never overwrites its own input.
  std::vector<std::filesystem::path> input_files() const;
};

/// How load_mission reads the layers' cells.
enum class LayerLoading {
  whole,  ///< every layer into Mission::layers
  /// GeoTIFF layers in the mission frame and vector layers are checked (header, grid,
  /// features) but their cells are left for LayerWindowReader, so a region's map never holds
  /// a whole layer; other layers (ASCII grids, CSV, rasters reprojected with GDAL) are read whole
  /// as with `whole`. Their cells' ranges are then checked window by window as they are read.
  by_window,
};

/// How strict loading is, and how it reads the layers.
struct MissionLoadOptions {
  /// Also refuse, as bad input, trajectories that the vehicle cannot fly or that leave the
  /// altitude limits. Off by default: `check_mission` (mission_check.hpp) reports those as a
  /// verdict, which is what `mission-planner check` prints and turns into exit code 1.
  bool require_feasible = false;
  LayerLoading layers = LayerLoading::whole;
};

/// The largest mission file load_mission reads [bytes]: far above any real mission (the examples
/// are a few kB; a 10000-waypoint route is about 1 MB), far below a file that would exhaust memory.
inline constexpr std::uint64_t kMaxMissionFileBytes = 64ULL << 20;

/// Loads and validates a mission file (a regular file of at most kMaxMissionFileBytes; devices,
/// FIFOs and larger files are refused with FileError before anything is read). Throws FileError /
/// InputError whose message starts with
/// "<file>:<line>:<column>: " and names the key for: unknown keys, missing keys, wrong types,
/// NaN/inf, negative speeds or durations, unknown vehicle, missing or unreadable layer files,
/// rasters with mismatched georeference, a start or goal off the map or outside the altitude
/// limits, a trajectory that leaves the map (and, with require_feasible, one that cannot be
/// flown or leaves the altitude limits).
Mission load_mission(const std::filesystem::path& file, const MissionLoadOptions& options = {});

/// Parses a mission from YAML text; relative layer paths are resolved against `base_dir` and
/// messages name `display_name` as the file.
Mission parse_mission(const std::string& yaml_text, const std::filesystem::path& base_dir,
                      const std::string& display_name = "<string>",
                      const MissionLoadOptions& options = {});

/// Writes the mission in `riskplan-mission/1` format; layer paths are written relative to the
/// output file's folder. load_mission(saved) gives an equal mission.
void save_mission(const Mission& mission, const std::filesystem::path& file);

/// YAML text of a mission (paths relative to `base_dir`).
std::string mission_to_yaml(const Mission& mission, const std::filesystem::path& base_dir);

}  // namespace riskplan
