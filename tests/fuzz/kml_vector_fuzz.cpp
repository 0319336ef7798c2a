// libFuzzer target: read_polygons on a .kml file (the input's bytes), with and without a value
// field, in a frame near the seeds' coordinates.

#include "fuzz_support.hpp"
#include "riskplan/core/vector_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const riskplan::GeoFrame frame(riskplan::GeoPoint{55.0, 10.0, 0.0});
  const auto path = riskplan::fuzz::scratch_file(data, size, ".kml");
  riskplan::fuzz::run_refusing([&] { riskplan::read_polygons(path, frame); });
  return riskplan::fuzz::run_refusing(
      [&] { riskplan::read_polygons(path, frame, std::string("height_m")); });
}
