// libFuzzer target: read_raster on a .asc file (the input's bytes), NODATA refused and filled.

#include "fuzz_support.hpp"
#include "riskplan/core/raster_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = riskplan::fuzz::scratch_file(data, size, ".asc");
  riskplan::fuzz::run_refusing(
      [&] { riskplan::read_raster(path, {}, riskplan::fuzz::fuzz_budget()); });
  return riskplan::fuzz::run_refusing([&] {
    riskplan::read_raster(path, riskplan::RasterReadOptions{0.0}, riskplan::fuzz::fuzz_budget());
  });
}
