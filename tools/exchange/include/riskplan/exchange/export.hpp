#pragma once
// Exports of one trajectory for ground stations and GIS tools: GeoJSON, KML, CSV (per primitive
// and per sample), QGroundControl .plan and the MAVLink text waypoint format `QGC WPL 110`.
// Every writer returns the file's text; write_export / write_all_exports put it into files
// (tools only: the algorithm modules read and write no files).
//
// Positions: every local position goes through the mission frame (GeoFrame: azimuthal
// equidistant north/east around the reference, height above the reference's ellipsoidal height;
// no tangent-plane z). Heights, per format:
// - GeoJSON and CSV: height above the WGS84 ellipsoid (RFC 7946 section 4).
// - KML: altitudeMode absolute, i.e. above mean sea level: ellipsoidal height minus the EGM96
//   undulation (geoid.hpp).
// - .plan and QGC WPL 110: the frame of QgcOptions::altitude_frame, stated in every item:
//   relative to home (MAV_FRAME_GLOBAL_RELATIVE_ALT = 3, the default), AMSL through EGM96
//   (MAV_FRAME_GLOBAL = 0) or above the mission's terrain layer (MAV_FRAME_GLOBAL_TERRAIN_ALT =
//   10). Home is the route's start on the ground: the terrain layer's height at the start, or
//   the reference height when the mission has no terrain layer; its altitude in the file
//   (plannedHomePosition, WPL line 0) is AMSL.
// The waypoints are those of export_route (route_geometry.hpp): turns become enough waypoints to
// stay within TrackExport::tolerance_m of the scored path.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "riskplan/core/file_io.hpp"
#include "riskplan/core/geo_frame.hpp"
#include "riskplan/core/grid.hpp"
#include "riskplan/core/vehicle.hpp"
#include "riskplan/exchange/geofence.hpp"
#include "riskplan/core/geoid.hpp"
#include "riskplan/exchange/route_geometry.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan/primitives/trajectory.hpp"
#include "riskplan/risk/evaluators/corridor_geometry.hpp"
#include "riskplan/risk/evaluators/evaluator.hpp"

namespace riskplan::exchange {

/// Everything an export of one trajectory may show. Only the trajectory and the frame are
/// required; the rest appears in the formats that can hold it when present.
struct TrackExport {
  std::string mission_name;
  std::string trajectory_name;
  Trajectory trajectory;
  GeoFrame frame;
  VehicleType vehicle_type = VehicleType::fixed_wing;  ///< .plan vehicleType
  double cruise_speed_mps = 0.0;  ///< .plan cruiseSpeed/hoverSpeed [m/s]; 0: the first airspeed
  /// Per-primitive risk (one PrimitiveRisk per primitive, in order) for the properties/columns.
  std::optional<RiskResult> risk;
  std::vector<CorridorPiece> corridors;  ///< GeoJSON polygons (000 Fig. 16)
  /// Risk map [fatalities per flight hour per cell; -1 marks cells not to be flown, 001 eq 13]:
  /// GeoJSON cell polygons.
  std::optional<Grid<double>> risk_map_per_h;
  /// No-fly mask (1 = no-fly): .plan geofence exclusion polygons and GeoJSON polygons.
  std::optional<Grid<double>> no_fly;
  GeofenceMode geofence = GeofenceMode::merged;
  double sample_step_m = 10.0;  ///< spacing of the sampled track (GeoJSON/KML/sample CSV) [m]
  /// Where the flight took off [m, NED] when the trajectory starts in the air, continuing it (a
  /// re-planned route: Mission::flown_before's start): home is on the ground there, so that
  /// heights relative to home are those above the vehicle's home, and the QGroundControl
  /// missions start with a waypoint, not a takeoff. Absent: the trajectory's start is the
  /// take-off.
  std::optional<Vec3> take_off_ned_m;
  /// Terrain height above the reference [m] on the map grid: the home altitude and the
  /// terrain-relative frame. Absent: flat ground at the reference height.
  std::optional<Grid<double>> terrain_height_m;
  /// EGM96 geoid for AMSL heights (KML, .plan, WPL); those formats refuse to write without it.
  std::shared_ptr<const Geoid> geoid;
  /// Largest cross-track distance of the exported legs from the scored path [m] (> 0).
  double tolerance_m = 1.0;

  /// Throws InputError naming the field: an empty trajectory, a risk result whose primitive
  /// count differs from the trajectory's, a non-finite risk, a sample step or tolerance <= 0 or
  /// non-finite, a negative cruise speed.
  void validate() const;
};

/// The export of a mission's trajectory: name, frame, vehicle, no-fly and terrain layers (when
/// the mission has them) and the optional risk; no geoid (the caller loads it). A trajectory
/// that starts at the start of a mission with flown_before continues that flight: its
/// take_off_ned_m is flown_before's start.
TrackExport track_export_for(const Mission& mission, const NamedTrajectory& trajectory,
                             std::optional<RiskResult> risk = std::nullopt);

/// The waypoints of the export (export_route with the track's frame and tolerance). Throws
/// InputError for an empty trajectory or a bad tolerance.
ExportRoute route_of(const TrackExport& track);
/// route_of(track).points.
std::vector<RoutePoint> route_points(const TrackExport& track);

/// Height of the terrain layer above the reference at a local point [m] (0 without the layer).
/// Throws InputError naming the point when it is off the terrain grid.
double terrain_at(const TrackExport& track, const Vec2& point_ne);

/// States along the track at most `sample_step_m` of ground track apart, including every
/// primitive's start and end (hover primitives give their start and end only).
std::vector<State> track_samples(const TrackExport& track);

/// GeoJSON FeatureCollection (RFC 7946: [lon, lat, height above the ellipsoid], 7 decimals of a
/// degree, counter-clockwise exterior rings, `bbox` on the collection and every feature): a
/// "route" LineString through route_points (what read_route imports; its properties give
/// tolerance_m and max_deviation_m), a "track" LineString sampled along the flight, one
/// "primitive" LineString per primitive with its parameters and risk as properties, and
/// "corridor", "risk_map_cell" and "no_fly" polygons when given. Throws InputError as validate().
std::string to_geojson(const TrackExport& track);

/// KML 2.2 document: the route as a LineString placemark and one point placemark per route
/// point (altitudeMode absolute: AMSL through the geoid), the no-fly outlines and the corridor
/// pieces as ground polygons, all with typed attributes (Schema / SchemaData: the primitive's
/// risk, times, heights). Throws as validate(), and InputError without a geoid.
std::string to_kml(const TrackExport& track);

/// CSV with a header and one row per primitive: parameters, end point and risk (empty risk
/// columns without a risk result). Throws as validate().
std::string to_primitive_csv(const TrackExport& track);

/// CSV with a header and one row per track sample (track_samples): time, distance, local and
/// WGS84 position, heading, airspeed and the primitive. Throws as validate().
std::string to_sample_csv(const TrackExport& track);

/// The altitude frame of the QGroundControl exports.
enum class AltitudeFrame {
  relative,  ///< above home, MAV_FRAME_GLOBAL_RELATIVE_ALT (3)
  amsl,      ///< above mean sea level (EGM96), MAV_FRAME_GLOBAL (0)
  terrain,   ///< above the mission's terrain layer, MAV_FRAME_GLOBAL_TERRAIN_ALT (10)
};
/// "relative", "amsl", "terrain".
std::string_view to_string(AltitudeFrame frame);
/// Inverse of to_string. Throws InputError naming the value and the accepted names.
AltitudeFrame parse_altitude_frame(std::string_view text);
/// The MAV_FRAME number of a frame (3, 0, 10).
int mav_frame(AltitudeFrame frame);

/// Home of the QGroundControl exports: the take-off point on the ground (take_off_ned_m, else the
/// trajectory's start; the terrain layer's height there, else the reference height), alt_m above
/// the ellipsoid. Throws InputError when that point is off the terrain layer.
GeoPoint home_position(const TrackExport& track);
/// Home's altitude above mean sea level [m] (EGM96). Throws InputError without a geoid.
double home_amsl_m(const TrackExport& track);

/// Settings of the QGroundControl exports.
struct QgcOptions {
  AltitudeFrame altitude_frame = AltitudeFrame::relative;
  int firmware_type = 12;  ///< MAV_AUTOPILOT: 12 PX4, 3 ArduPilot
  /// Write MAV_CMD_NAV_TAKEOFF (22) at the start point (else a waypoint there).
  bool takeoff = true;
  void validate() const;  ///< Throws InputError for a negative firmware type.
};

/// QGroundControl .plan (JSON, fileType "Plan", version 1): mission version 2 with a takeoff at
/// the start, MAV_CMD_DO_CHANGE_SPEED (178) wherever the airspeed changes (and once at the
/// start), a MAV_CMD_NAV_WAYPOINT (16) at every primitive's end (hover primitives as a hold of
/// their duration), plannedHomePosition at the start over the reference altitude; geoFence with
/// one exclusion polygon per no-fly outline (geofence.hpp); empty rallyPoints. Throws as
/// validate().
std::string to_qgc_plan(const TrackExport& track, const QgcOptions& options = {});

/// The MAVLink plain-text mission `QGC WPL 110` (tab-separated; line 0 is the home position in
/// MAV_FRAME_GLOBAL, AMSL) with the same items as to_qgc_plan. Throws as to_qgc_plan.
std::string to_qgc_wpl(const TrackExport& track, const QgcOptions& options = {});

/// The export formats.
enum class ExportFormat { geojson, kml, csv, plan, waypoints };

/// "geojson", "kml", "csv", "plan", "waypoints".
std::string_view to_string(ExportFormat format);
/// Inverse of to_string. Throws InputError naming the value and the accepted names.
ExportFormat parse_export_format(std::string_view text);
/// The file extension of a format (".geojson", ".kml", ".csv", ".plan", ".waypoints").
std::string_view file_extension(ExportFormat format);

/// Writes text to a file atomically (creating its folder; core/file_io.hpp). Throws FileError
/// naming the file.
void write_text_file(const std::filesystem::path& file, const std::string& text);

/// Stages one format for `file` in `outputs` (nothing is replaced until outputs.commit()) and
/// returns the final paths: csv also stages the per-sample table as "<stem>-samples.csv".
/// Throws InputError when a path is an input of `outputs` (by device and inode), FileError /
/// InputError as write_export.
std::vector<std::filesystem::path> stage_export(const TrackExport& track, ExportFormat format,
                                                const std::filesystem::path& file,
                                                OutputSet& outputs, const QgcOptions& options = {});

/// Writes one format to `file` and returns the files written: csv also writes the per-sample
/// table next to it as "<stem>-samples.csv". Every file is written atomically and all or none.
/// Throws FileError / InputError.
std::vector<std::filesystem::path> write_export(const TrackExport& track, ExportFormat format,
                                                const std::filesystem::path& file,
                                                const QgcOptions& options = {});

/// Writes every format into `folder` as "<trajectory name>.<ext>" (plus the sample CSV) and
/// returns the files written. For `evaluate --out DIR` and `plan --out DIR`. Throws FileError /
/// InputError.
std::vector<std::filesystem::path> write_all_exports(const TrackExport& track,
                                                     const std::filesystem::path& folder,
                                                     const QgcOptions& options = {});

}  // namespace riskplan::exchange
