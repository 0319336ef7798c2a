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

}  // namespace riskplan::cli
