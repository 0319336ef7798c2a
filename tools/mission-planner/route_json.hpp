#pragma once
// Route violations (missions/route_check.hpp) as JSON, the same in `check` and `plan`.

#include <vector>

#include <nlohmann/json.hpp>

#include "riskplan/missions/route_check.hpp"

namespace riskplan::cli {

/// {kind, primitive, time_s, end_time_s, north_m, east_m, altitude_m, zone, message}.
nlohmann::json violation_json(const RouteViolation& violation);

/// A JSON array of violation_json.
nlohmann::json violations_json(const std::vector<RouteViolation>& violations);

}  // namespace riskplan::cli
