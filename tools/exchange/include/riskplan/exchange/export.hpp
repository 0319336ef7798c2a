#pragma once
// Exports of one trajectory for ground stations and GIS tools: GeoJSON, KML, CSV (per primitive
// and per sample), QGroundControl .plan and the MAVLink text waypoint format `QGC WPL 110`.
// Every writer returns the file's text; write_export / write_all_exports put it into files
// (tools only: the algorithm modules read and write no files).
//
// Altitudes: local positions go through GeoFrame (GeographicLib LocalCartesian), so a point's
// exported altitude is its height above the WGS84 ellipsoid when the mission reference's alt_m
// is one. The .plan and QGC WPL files give waypoint heights relative to the home position,
// whose altitude is the reference's alt_m (MAV_FRAME_GLOBAL_RELATIVE_ALT); the files treat that
// datum as mean sea level (the geoid separation is not applied).

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "riskplan/core/file_io.hpp"
#include "riskplan/core/geo_frame.hpp"
#include "riskplan/core/grid.hpp"
#include "riskplan/core/vehicle.hpp"
#include "riskplan/exchange/geofence.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan/primitives/trajectory.hpp"
#include "riskplan/risk/corridor_geometry.hpp"
#include "riskplan/risk/evaluator.hpp"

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

  /// Throws InputError naming the field: an empty trajectory, a risk result whose primitive
  /// count differs from the trajectory's, a non-finite risk, a sample step <= 0 or non-finite,
  /// a negative cruise speed.
  void validate() const;
};

/// The export of a mission's trajectory: name, frame, vehicle, no-fly layer (when the mission
/// has one) and the optional risk.
TrackExport track_export_for(const Mission& mission, const NamedTrajectory& trajectory,
                             std::optional<RiskResult> risk = std::nullopt);

/// A waypoint of the exported route: the trajectory's start, then the end of every primitive.
struct RoutePoint {
  GeoPoint position;          ///< WGS84 (alt: see the file comment) [deg, deg, m]
  double altitude_m = 0.0;    ///< height above the reference point, h = -z [m]
  double airspeed_mps = 0.0;  ///< airspeed of the primitive flown to this point (the first
                              ///< primitive's for the start) [m/s]
  std::size_t primitive = 0;  ///< that primitive's index
  double time_s = 0.0;        ///< time of arrival [s]
};

/// The route of an export: start plus one point per primitive end. Throws InputError for an
/// empty trajectory.
std::vector<RoutePoint> route_points(const TrackExport& track);

/// States along the track at most `sample_step_m` of ground track apart, including every
/// primitive's start and end (hover primitives give their start and end only).
std::vector<State> track_samples(const TrackExport& track);

/// GeoJSON FeatureCollection (RFC 7946, [lon, lat, alt]): a "route" LineString through
/// route_points (what read_route imports), a "track" LineString sampled along the flight, one
/// "primitive" LineString per primitive with its parameters and risk as properties, and
/// "corridor", "risk_map_cell" and "no_fly" polygons when given. Throws InputError as validate().
std::string to_geojson(const TrackExport& track);

/// KML 2.2 document: the track as a LineString placemark (altitudeMode absolute) and one point
/// placemark per route point with its primitive's risk in ExtendedData. Throws as validate().
std::string to_kml(const TrackExport& track);

/// CSV with a header and one row per primitive: parameters, end point and risk (empty risk
/// columns without a risk result). Throws as validate().
std::string to_primitive_csv(const TrackExport& track);

/// CSV with a header and one row per track sample (track_samples): time, distance, local and
/// WGS84 position, heading, airspeed and the primitive. Throws as validate().
std::string to_sample_csv(const TrackExport& track);

/// Settings of the QGroundControl exports.
struct QgcOptions {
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
/// MAV_FRAME_GLOBAL) with the same items as to_qgc_plan. Throws as validate().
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
