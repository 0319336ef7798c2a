// libFuzzer target: the route importer parse_geojson_route, then the conversion of an accepted
// route into a mission trajectory (as `mission-planner import` does).

#include "route_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return riskplan::fuzz::import_route(data, size, [](const std::string& text, const char* source) {
    return riskplan::exchange::parse_geojson_route(text, source);
  });
}
