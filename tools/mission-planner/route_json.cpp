#include "route_json.hpp"

#include <string>

#include "cli_common.hpp"

namespace riskplan::cli {

nlohmann::json violation_json(const RouteViolation& v) {
  return {{"kind", std::string(to_string(v.kind))},
          {"primitive", v.primitive_index},
          {"time_s", number_or_null(v.time_s)},
          {"end_time_s", number_or_null(v.end_time_s)},
          {"north_m", number_or_null(v.north_m)},
          {"east_m", number_or_null(v.east_m)},
          {"altitude_m", number_or_null(v.altitude_m)},
          {"zone", v.zone},
          {"message", v.message}};
}

nlohmann::json violations_json(const std::vector<RouteViolation>& violations) {
  nlohmann::json out = nlohmann::json::array();
  for (const RouteViolation& v : violations)
    out.push_back(violation_json(v));
  return out;
}

nlohmann::json whole_flight_json(const api::WholeFlight& whole) {
  return {{"flown_s", whole.flown_s},
          {"flown_fatalities_per_mission", number_or_null(whole.flown_fatalities_per_mission)},
          {"fatalities_per_mission", number_or_null(whole.fatalities_per_mission)},
          {"duration_s", whole.duration_s},
          {"fatalities_per_flight_hour", whole.duration_s > 0.0
                                             ? number_or_null(whole.fatalities_per_flight_hour())
                                             : nlohmann::json(nullptr)}};
}

std::string whole_flight_text(const api::WholeFlight& whole) {
  std::string out = "whole flight: " + format_number(whole.fatalities_per_mission) +
                    " fatalities per mission over " + format_number(whole.duration_s) + " s";
  if (whole.duration_s > 0.0)
    out += ", " + format_number(whole.fatalities_per_flight_hour()) + " per flight hour";
  return out + " (the " + format_number(whole.flown_s) +
         " s flown: " + format_number(whole.flown_fatalities_per_mission) + ", and this route)";
}

}  // namespace riskplan::cli
