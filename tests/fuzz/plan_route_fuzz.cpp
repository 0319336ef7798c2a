// libFuzzer target: the route importer parse_qgc_plan, then the conversion of an accepted route
// into a mission trajectory (as `mission-planner import` does).

#include "fuzz_support.hpp"
#include "riskplan/exchange/import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return riskplan::fuzz::run_refusing([&] {
    const auto route =
        riskplan::exchange::parse_qgc_plan(riskplan::fuzz::text_of(data, size), "fuzz");
    const auto& first = route.waypoints.front();
    const riskplan::exchange::RouteDatum datum{
        riskplan::GeoFrame(riskplan::GeoPoint{first.lat_deg, first.lon_deg, first.alt_m}), nullptr,
        std::nullopt};
    riskplan::WaypointOptions options;
    options.airspeed_mps = route.airspeed_mps.value_or(15.0);
    riskplan::exchange::route_to_trajectory(route, datum, "fuzzed", options);
  });
}
