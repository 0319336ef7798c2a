#pragma once
// Route violations (missions/route_check.hpp) as JSON, the same in `check` and `plan`; and a
// re-planned flight's whole-flight figures, the same in `plan` and `evaluate`.

#include <vector>

#include <nlohmann/json.hpp>

#include "riskplan/api/api.hpp"
#include "riskplan/missions/route_check.hpp"

namespace riskplan::cli {

/// {kind, primitive, time_s, end_time_s, north_m, east_m, altitude_m, zone, message}.
nlohmann::json violation_json(const RouteViolation& violation);

/// A JSON array of violation_json.
nlohmann::json violations_json(const std::vector<RouteViolation>& violations);

/// {flown_s, flown_fatalities_per_mission, fatalities_per_mission, duration_s,
/// fatalities_per_flight_hour (null for a flight of no duration)}.
nlohmann::json whole_flight_json(const api::WholeFlight& whole);

/// "whole flight: R fatalities per mission over D s, H per flight hour (the F s flown: RF, and
/// this route)", without a line end.
std::string whole_flight_text(const api::WholeFlight& whole);

}  // namespace riskplan::cli
