#include <algorithm>
#include <cmath>
#include <numbers>

#include "exchange_support.hpp"
#include "riskplan/core/enum_names.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/file_io.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan::exchange {
namespace {

constexpr EnumName<ExportFormat> kFormats[] = {{ExportFormat::geojson, "geojson"},
                                               {ExportFormat::kml, "kml"},
                                               {ExportFormat::csv, "csv"},
                                               {ExportFormat::plan, "plan"},
                                               {ExportFormat::waypoints, "waypoints"}};
constexpr EnumName<AltitudeFrame> kAltitudeFrames[] = {{AltitudeFrame::relative, "relative"},
                                                       {AltitudeFrame::amsl, "amsl"},
                                                       {AltitudeFrame::terrain, "terrain"}};

void check_risk(const TrackExport& t) {
  const RiskResult& r = *t.risk;
  if (r.primitives.size() != t.trajectory.size()) {
    throw InputError("export of '" + t.trajectory_name + "': the risk result has " +
                     std::to_string(r.primitives.size()) + " primitives, the trajectory " +
                     std::to_string(t.trajectory.size()));
  }
  require_finite(r.fatalities_per_mission, "export risk fatalities_per_mission");
  require_finite(r.fatalities_per_flight_hour, "export risk fatalities_per_flight_hour");
  for (const PrimitiveRisk& p : r.primitives) {
    const std::string where = "export risk of primitive " + std::to_string(p.index);
    require_finite(p.fatalities_per_mission, where + " fatalities_per_mission");
    require_finite(p.fatalities_per_flight_hour, where + " fatalities_per_flight_hour");
  }
}

}  // namespace

void TrackExport::validate() const {
  if (trajectory.empty())
    throw InputError("export of '" + trajectory_name + "': the trajectory has no primitives");
  require_positive(sample_step_m, "export sample_step_m");
  require_positive(tolerance_m, "export tolerance_m");
  require_non_negative(cruise_speed_mps, "export cruise_speed_mps");
  if (risk)
    check_risk(*this);
  if (risk_map_per_h) {
    for (double v : risk_map_per_h->values())
      require_finite(v, "export risk map cell");
  }
  for (const CorridorPiece& piece : corridors)
    require_finite(piece.fatalities_per_density_area, "export corridor weight");
}

TrackExport track_export_for(const Mission& mission, const NamedTrajectory& trajectory,
                             std::optional<RiskResult> risk) {
  TrackExport t;
  t.mission_name = mission.name;
  t.trajectory_name = trajectory.name;
  t.trajectory = trajectory.trajectory;
  t.frame = mission.frame;
  t.vehicle_type = mission.vehicle.type;
  t.cruise_speed_mps = mission.vehicle.cruise_speed_mps;
  t.risk = std::move(risk);
  t.no_fly = mission.layers.no_fly;
  t.terrain_height_m = mission.layers.terrain_height_m;
  if (mission.flown_before && trajectory.trajectory.starts_at(mission.start))
    t.take_off_ned_m = mission.flown_before->start().position_ned_m;
  return t;
}

ExportRoute route_of(const TrackExport& track) {
  if (track.trajectory.empty())
    throw InputError("export of '" + track.trajectory_name + "': the trajectory has no primitives");
  return export_route(track.trajectory, track.frame, track.tolerance_m);
}

std::vector<RoutePoint> route_points(const TrackExport& track) {
  return route_of(track).points;
}

double terrain_at(const TrackExport& track, const Vec2& point_ne) {
  if (!track.terrain_height_m)
    return 0.0;
  const auto cell = track.terrain_height_m->geometry().cell_of(point_ne);
  if (!cell) {
    throw InputError("export of '" + track.trajectory_name + "': the point north " +
                     format_exact(point_ne.x()) + " m, east " + format_exact(point_ne.y()) +
                     " m is off the terrain layer (" +
                     track.terrain_height_m->geometry().describe() + ")");
  }
  return (*track.terrain_height_m)(cell->row, cell->col);
}

std::vector<State> track_samples(const TrackExport& track) {
  const Trajectory& traj = track.trajectory;
  std::vector<State> out;
  for (std::size_t k = 0; k < traj.size(); ++k) {
    const Primitive& p = traj.primitives()[k];
    const double ground_m = std::sqrt(std::max(0.0, p.airspeed_mps * p.airspeed_mps -
                                                        p.climb_rate_mps * p.climb_rate_mps)) *
                            p.duration_s;
    const auto pieces = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::ceil(ground_m / track.sample_step_m)));
    for (std::size_t i = 0; i < pieces; ++i)
      out.push_back(traj.state_in_primitive(
          k, p.duration_s * static_cast<double>(i) / static_cast<double>(pieces)));
  }
  out.push_back(traj.end());
  return out;
}

std::string_view to_string(ExportFormat format) {
  return enum_name(format, kFormats);
}

ExportFormat parse_export_format(std::string_view text) {
  return parse_enum(text, kFormats, "export format");
}

std::string_view to_string(AltitudeFrame frame) {
  return enum_name(frame, kAltitudeFrames);
}

AltitudeFrame parse_altitude_frame(std::string_view text) {
  return parse_enum(text, kAltitudeFrames, "altitude frame");
}

int mav_frame(AltitudeFrame frame) {
  switch (frame) {
    case AltitudeFrame::relative:
      return detail::kFrameRelative;
    case AltitudeFrame::amsl:
      return detail::kFrameGlobal;
    case AltitudeFrame::terrain:
      return detail::kFrameTerrain;
  }
  return detail::kFrameRelative;
}

std::string_view file_extension(ExportFormat format) {
  switch (format) {
    case ExportFormat::geojson:
      return ".geojson";
    case ExportFormat::kml:
      return ".kml";
    case ExportFormat::csv:
      return ".csv";
    case ExportFormat::plan:
      return ".plan";
    case ExportFormat::waypoints:
      return ".waypoints";
  }
  return "";
}

void write_text_file(const std::filesystem::path& file, const std::string& text) {
  if (file.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(file.parent_path(), ec);
    if (ec)
      throw FileError(file.string() + ": cannot create the folder: " + ec.message());
  }
  write_file_atomically(file, text);
}

std::vector<std::filesystem::path> stage_export(const TrackExport& track, ExportFormat format,
                                                const std::filesystem::path& file,
                                                OutputSet& outputs, const QgcOptions& options) {
  if (file.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(file.parent_path(), ec);
    if (ec)
      throw FileError(file.string() + ": cannot create the folder: " + ec.message());
  }
  switch (format) {
    case ExportFormat::geojson:
      outputs.stage_text(file, to_geojson(track));
      break;
    case ExportFormat::kml:
      outputs.stage_text(file, to_kml(track));
      break;
    case ExportFormat::csv: {
      const std::filesystem::path samples =
          file.parent_path() / (file.stem().string() + "-samples.csv");
      outputs.stage_text(file, to_primitive_csv(track));
      outputs.stage_text(samples, to_sample_csv(track));
      return {file, samples};
    }
    case ExportFormat::plan:
      outputs.stage_text(file, to_qgc_plan(track, options));
      break;
    case ExportFormat::waypoints:
      outputs.stage_text(file, to_qgc_wpl(track, options));
      break;
  }
  return {file};
}

std::vector<std::filesystem::path> write_export(const TrackExport& track, ExportFormat format,
                                                const std::filesystem::path& file,
                                                const QgcOptions& options) {
  OutputSet outputs;
  auto files = stage_export(track, format, file, outputs, options);
  outputs.commit();
  return files;
}

std::vector<std::filesystem::path> write_all_exports(const TrackExport& track,
                                                     const std::filesystem::path& folder,
                                                     const QgcOptions& options) {
  track.validate();
  std::vector<std::filesystem::path> written;
  OutputSet outputs;
  for (const auto& row : kFormats) {
    const auto file = folder / (track.trajectory_name + std::string(file_extension(row.value)));
    for (auto& f : stage_export(track, row.value, file, outputs, options))
      written.push_back(std::move(f));
  }
  outputs.commit();
  return written;
}

namespace detail {

std::size_t line_of_offset(const std::string& text, std::size_t offset) {
  std::size_t line = 1;
  for (std::size_t i = 0; i < std::min(offset, text.size()); ++i)
    line += text[i] == '\n' ? 1 : 0;
  return line;
}

std::vector<GeoPoint> exterior_ring(const std::vector<Vec2>& ring_ne, const GeoFrame& frame) {
  std::vector<GeoPoint> out;
  for (const Vec2& p : ring_ne)
    out.push_back(frame.to_geo(Vec3(p.x(), p.y(), 0.0)));
  if (out.empty())
    return out;
  out.push_back(out.front());
  double area2 = 0.0;  // shoelace in (lon, lat): positive counter-clockwise
  for (std::size_t i = 0; i + 1 < out.size(); ++i)
    area2 += out[i].lon_deg * out[i + 1].lat_deg - out[i + 1].lon_deg * out[i].lat_deg;
  if (area2 < 0.0)
    std::reverse(out.begin(), out.end());
  return out;
}

double degrees(double radians) {
  return radians * 180.0 / std::numbers::pi;
}

}  // namespace detail

}  // namespace riskplan::exchange
