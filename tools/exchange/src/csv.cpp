// CSV exports: one row per primitive, or one row per sample along the track. Built with the one
// RFC 4180 writer of core (riskplan/core/csv_writer.hpp), so a trajectory or method name holding
// a comma, quote or line break stays in its column.

#include "exchange_support.hpp"
#include "riskplan/core/csv_writer.hpp"

namespace riskplan::exchange {

std::string to_primitive_csv(const TrackExport& track) {
  track.validate();
  CsvWriter csv({"trajectory", "primitive", "start_time_s", "duration_s", "airspeed_mps",
                 "climb_rate_mps", "turn_rate_deg_s", "end_north_m", "end_east_m", "end_altitude_m",
                 "end_lat_deg", "end_lon_deg", "end_alt_m", "method", "fatalities_per_mission",
                 "fatalities_per_flight_hour"});
  const auto points = route_points(track);
  for (std::size_t k = 0; k < track.trajectory.size(); ++k) {
    const Primitive& p = track.trajectory.primitives()[k];
    const State end = track.trajectory.primitive_start(k + 1);
    const GeoPoint& g = points[k + 1].position;
    csv.text(track.trajectory_name).integer(static_cast<long long>(k));
    csv.number(track.trajectory.primitive_start_time_s(k)).number(p.duration_s);
    csv.number(p.airspeed_mps).number(p.climb_rate_mps).number(detail::degrees(p.turn_rate_radps));
    csv.number(end.position_ned_m.x()).number(end.position_ned_m.y()).number(end.altitude_m());
    csv.number(g.lat_deg).number(g.lon_deg).number(g.alt_m);
    if (track.risk) {
      const PrimitiveRisk& r = track.risk->primitives[k];
      csv.text(track.risk->method).number(r.fatalities_per_mission);
      csv.number(r.fatalities_per_flight_hour);
    } else {
      csv.text("").text("").text("");
    }
    csv.end_row();
  }
  return csv.str();
}

std::string to_sample_csv(const TrackExport& track) {
  track.validate();
  CsvWriter csv({"trajectory", "time_s", "distance_m", "north_m", "east_m", "altitude_m", "lat_deg",
                 "lon_deg", "alt_m", "heading_deg", "airspeed_mps", "climb_rate_mps", "primitive"});
  for (const State& s : track_samples(track)) {
    const GeoPoint g = track.frame.to_geo(s.position_ned_m);
    csv.text(track.trajectory_name).number(s.time_s).number(s.distance_m);
    csv.number(s.position_ned_m.x()).number(s.position_ned_m.y()).number(s.altitude_m());
    csv.number(g.lat_deg).number(g.lon_deg).number(g.alt_m);
    csv.number(detail::degrees(s.heading_rad)).number(s.airspeed_mps).number(s.climb_rate_mps);
    csv.integer(static_cast<long long>(s.primitive_index)).end_row();
  }
  return csv.str();
}

}  // namespace riskplan::exchange
