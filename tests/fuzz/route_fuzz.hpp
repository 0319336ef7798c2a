#pragma once
// Shared by the route-importer fuzz targets (plan_route, wpl_route, geojson_route): parse the
// input with one importer, then convert the accepted route into a mission trajectory as
// `mission-planner import` does, with the route's first waypoint as the datum.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "fuzz_support.hpp"
#include "riskplan/exchange/import.hpp"

namespace riskplan::fuzz {

/// Runs `parse(text, "fuzz")` on the input and imports the route it returns.
template <typename Parse>
int import_route(const std::uint8_t* data, std::size_t size, Parse parse) {
  return run_refusing([&] {
    const auto route = parse(text_of(data, size), "fuzz");
    const auto& first = route.waypoints.front();
    const exchange::RouteDatum datum{GeoFrame(GeoPoint{first.lat_deg, first.lon_deg, first.alt_m}),
                                     nullptr, std::nullopt};
    WaypointOptions options;
    options.airspeed_mps = route.airspeed_mps.value_or(15.0);
    exchange::route_to_trajectory(route, datum, "fuzzed", options);
  });
}

}  // namespace riskplan::fuzz
