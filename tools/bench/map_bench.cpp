// map_bench: the risk map of 001 for the city example (missions/examples/city_center.yaml) at
// 10 m cells (405 x 352), four events with wind, Talon. Goal: under 2 s, and at least 50x faster
// than the direct per-cell computation. The direct computation would take minutes, so it is
// timed on an evenly spread sample of cells and extrapolated (the kernels, built once for both
// methods, are timed separately and not extrapolated); the output says so.
//
// Usage: map_bench [mission.yaml] [repeats] [direct sample cells] [write.tif] [compare.tif]
// (defaults: the city example, 3, 48). write.tif receives the total map (eq 13) as a Float64
// GeoTIFF, bitwise; compare.tif is such a map from another build (e.g. main before a speed-up),
// and the largest relative difference of the two maps is printed.
//
// Measured on main before issue 17's speed-ups (b7cb6f7, same machine, same mission), printed as
// the "before" figure: fft 0.306 s median of 5 on a quiet machine (0.485 s while another build
// ran), kernels 0.154 s (glide 0.089 s, flyaway 0.037 s). Run main's map_bench with write.tif
// and this one with compare.tif for the same-run comparison of the maps.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "riskplan/core/raster_io.hpp"
#include "riskplan/missions/mission.hpp"
#include "riskplan/risk/evaluators/risk_map.hpp"

#include "bench_main.hpp"

namespace {

using namespace riskplan;

double seconds(const std::function<void()>& run) {
  const auto t0 = std::chrono::steady_clock::now();
  run();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median_s(int repeats, const std::function<void()>& run) {
  std::vector<double> s;
  for (int i = 0; i < repeats; ++i)
    s.push_back(seconds(run));
  std::nth_element(s.begin(), s.begin() + s.size() / 2, s.end());
  return s[s.size() / 2];
}

RiskMapOptions options_of(const Mission& m) {
  RiskMapOptions o;
  if (m.risk_map.altitude_m)
    o.altitude_m = *m.risk_map.altitude_m;
  o.airspeed_mps = m.risk_map.airspeed_mps;
  o.cell_m = 10.0;
  o.threshold_per_h = m.risk_map.threshold_per_h;
  return o;
}

}  // namespace

static int run(int argc, char** argv) {
  const std::filesystem::path file = argc > 1 ? std::filesystem::path(argv[1])
                                              : std::filesystem::path(__FILE__).parent_path() /
                                                    "../../missions/examples/city_center.yaml";
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
  const std::size_t sample =
      argc > 3 ? static_cast<std::size_t>(std::max(1, std::atoi(argv[3]))) : 48;
  const Mission m = load_mission(file);
  const RiskMapOptions o = options_of(m);

  double sink = 0.0;
  RiskMap map;
  const std::clock_t cpu0 = std::clock();
  const double fft_s = median_s(repeats, [&] {
    map = compute_risk_map(m.layers, m.vehicle, m.wind, m.failure_rates, o);
    sink += map.summary.final.mean;
  });
  const double fft_cpu_s =
      static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC / static_cast<double>(repeats);
  const GridGeometry& g = map.geometry;

  // Kernels alone (shared by both methods).
  const double kernel_s = median_s(repeats, [&] {
    for (DescentEvent e : kMapEvents) {
      const auto k = risk_map_kernel(e, m.vehicle, m.wind, o, g);
      sink += k ? k->mass() : 0.0;
    }
  });

  for (DescentEvent e : kMapEvents) {
    std::size_t rows = 0, cols = 0;
    const double s = seconds([&] {
      const auto k = risk_map_kernel(e, m.vehicle, m.wind, o, g);
      if (k)
        rows = k->geometry().rows, cols = k->geometry().cols;
    });
    std::printf("map_bench kernel %-9s %4zu x %4zu cells: %.3f s\n",
                std::string(to_string(e)).c_str(), rows, cols, s);
  }

  std::vector<CellIndex> cells;
  for (std::size_t i = 0; i < sample; ++i) {
    const std::size_t flat = (2 * i + 1) * g.size() / (2 * sample);
    cells.push_back({flat / g.cols, flat % g.cols});
  }
  RiskMap direct;
  const double direct_sample_s = seconds([&] {
    direct = compute_risk_map_direct(m.layers, m.vehicle, m.wind, m.failure_rates, o, cells);
  });
  const double per_cell_s =
      std::max(0.0, direct_sample_s - kernel_s) / static_cast<double>(cells.size());
  const double direct_s = kernel_s + per_cell_s * static_cast<double>(g.size());

  // The sample cells agree between the two methods (a check that the timing compares like with
  // like, printed, not asserted).
  double worst = 0.0;
  for (const CellIndex& c : cells) {
    const double a = map.total_per_h[c], b = direct.total_per_h[c];
    if (b > 0.0)
      worst = std::max(worst, std::abs(a - b) / b);
  }

  std::printf(
      "map_bench city_center Talon 4 events with wind, %zu x %zu cells of %.0f m: fft %.3f s "
      "(median of %d; %.3f s cpu per run on %u threads; kernels %.3f s) | direct %.1f s "
      "(extrapolated from %zu cells: %.2f ms per "
      "cell + kernels) | ratio %.0fx | largest relative difference on the sample %.1e | goal < 2 s "
      "and >= 50x%s\n",
      g.cols, g.rows, g.cell_m, fft_s, repeats, fft_cpu_s, std::thread::hardware_concurrency(),
      kernel_s, direct_s, cells.size(), 1e3 * per_cell_s, direct_s / fft_s, worst,
      sink > 0.0 ? "" : " (empty map?)");
  std::printf(
      "map_bench before/after (issue 17): main b7cb6f7 0.306 s quiet / 0.485 s loaded, kernels "
      "0.154 s -> this build %.3f s, kernels %.3f s | goal < 0.3 s\n",
      fft_s, kernel_s);
  if (argc > 4)
    write_raster(argv[4], map.total_per_h);
  if (argc > 5) {
    const Grid<double> other = read_raster(argv[5]);
    double largest = 0.0, peak = 0.0;
    for (std::size_t i = 0; i < other.size(); ++i)
      peak = std::max(peak, std::abs(other.values()[i]));
    for (std::size_t i = 0; i < other.size(); ++i) {
      const double a = map.total_per_h.values()[i], b = other.values()[i];
      // Cells far below the map's peak carry FFT round-off of the peak's size (absolute ~1e-15
      // of it), so the relative difference is taken against max(|b|, 1e-9 x peak).
      largest = std::max(largest, std::abs(a - b) / std::max(std::abs(b), 1e-9 * peak));
    }
    std::printf("map_bench total map against %s: largest relative difference %.2e\n", argv[5],
                largest);
  }
  return 0;
}

int main(int argc, char** argv) {
  return riskplan::bench::guarded_main("map_bench", [&] { return run(argc, argv); });
}
