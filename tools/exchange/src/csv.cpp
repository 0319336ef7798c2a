// CSV exports: one row per primitive, or one row per sample along the track.

#include <sstream>

#include "exchange_support.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan::exchange {
namespace {

// Quotes a text field when it holds a separator, a quote or a line break (RFC 4180).
std::string field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos)
    return text;
  std::string out = "\"";
  for (char ch : text)
    out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

}  // namespace

std::string to_primitive_csv(const TrackExport& track) {
  track.validate();
  std::ostringstream out;
  out << "trajectory,primitive,start_time_s,duration_s,airspeed_mps,climb_rate_mps,"
         "turn_rate_deg_s,end_north_m,end_east_m,end_altitude_m,end_lat_deg,end_lon_deg,"
         "end_alt_m,method,fatalities_per_mission,fatalities_per_flight_hour\n";
  const auto points = route_points(track);
  const std::string name = field(track.trajectory_name);
  for (std::size_t k = 0; k < track.trajectory.size(); ++k) {
    const Primitive& p = track.trajectory.primitives()[k];
    const State end = track.trajectory.primitive_start(k + 1);
    const GeoPoint& g = points[k + 1].position;
    out << name << "," << k << "," << format_exact(track.trajectory.primitive_start_time_s(k))
        << "," << format_exact(p.duration_s) << "," << format_exact(p.airspeed_mps) << ","
        << format_exact(p.climb_rate_mps) << "," << format_exact(detail::degrees(p.turn_rate_radps))
        << "," << format_exact(end.position_ned_m.x()) << ","
        << format_exact(end.position_ned_m.y()) << "," << format_exact(end.altitude_m()) << ","
        << format_exact(g.lat_deg) << "," << format_exact(g.lon_deg) << "," << format_exact(g.alt_m)
        << ",";
    if (track.risk) {
      const PrimitiveRisk& r = track.risk->primitives[k];
      out << field(track.risk->method) << "," << format_exact(r.fatalities_per_mission) << ","
          << format_exact(r.fatalities_per_flight_hour);
    } else {
      out << ",,";
    }
    out << "\n";
  }
  return out.str();
}

std::string to_sample_csv(const TrackExport& track) {
  track.validate();
  std::ostringstream out;
  out << "trajectory,time_s,distance_m,north_m,east_m,altitude_m,lat_deg,lon_deg,alt_m,"
         "heading_deg,airspeed_mps,climb_rate_mps,primitive\n";
  const std::string name = field(track.trajectory_name);
  for (const State& s : track_samples(track)) {
    const GeoPoint g = track.frame.to_geo(s.position_ned_m);
    out << name << "," << format_exact(s.time_s) << "," << format_exact(s.distance_m) << ","
        << format_exact(s.position_ned_m.x()) << "," << format_exact(s.position_ned_m.y()) << ","
        << format_exact(s.altitude_m()) << "," << format_exact(g.lat_deg) << ","
        << format_exact(g.lon_deg) << "," << format_exact(g.alt_m) << ","
        << format_exact(detail::degrees(s.heading_rad)) << "," << format_exact(s.airspeed_mps)
        << "," << format_exact(s.climb_rate_mps) << "," << s.primitive_index << "\n";
  }
  return out.str();
}

}  // namespace riskplan::exchange
