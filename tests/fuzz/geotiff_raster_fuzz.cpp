// libFuzzer target: read_raster on a .tif file (the input's bytes), NODATA refused and filled,
// and read_raster_window on the south-east quarter of its geometry.

#include "fuzz_support.hpp"
#include "riskplan/core/raster_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = riskplan::fuzz::scratch_file(data, size, ".tif");
  riskplan::fuzz::run_refusing(
      [&] { riskplan::read_raster(path, {}, riskplan::fuzz::fuzz_budget()); });
  riskplan::fuzz::run_refusing([&] {
    riskplan::read_raster(path, riskplan::RasterReadOptions{0.0}, riskplan::fuzz::fuzz_budget());
  });
  return riskplan::fuzz::run_refusing([&] {
    const riskplan::GridGeometry g = riskplan::read_raster_geometry(path);
    const riskplan::RasterWindow quarter{g.rows / 2, g.cols / 2, g.rows - g.rows / 2,
                                         g.cols - g.cols / 2};
    riskplan::read_raster_window(path, quarter, riskplan::RasterReadOptions{0.0},
                                 riskplan::fuzz::fuzz_budget());
  });
}
