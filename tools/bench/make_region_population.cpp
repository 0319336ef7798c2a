// make_region_population: a synthetic regional population GeoTIFF for the tiled risk map
// (issue 17): SIDE_KM x SIDE_KM at CELL_M cells, written tile by tile (never held whole), people
// per square metre in the local frame of a reference point in Denmark (55.5 N, 9.5 E).
//
// Usage: make_region_population OUT.tif [side_km = 100] [cell_m = 10] [seed = 17]
//
// The scene (densities in people per km^2, as census grids show them):
//  - rural background 10-40 /km^2 (farmland with scattered houses), smooth noise;
//  - towns: one per ~60 km^2 with Pareto-distributed populations (exponent 1.1, 1 500 to
//    250 000 people), each a Gaussian of centre density 1 500-9 000 /km^2 (larger towns denser)
//    whose integral is the town's population;
//  - roads: every town joined to its two nearest neighbours by a straight road whose ribbon holds
//    ~250 /km^2 at the road falling off over 60 m (houses along roads).
// Deterministic for a seed. Not committed as data: the benchmark makes it
// (tools/bench/region_bench.sh).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "riskplan/core/file_io.hpp"
#include "riskplan/core/geo_frame.hpp"
#include "riskplan/core/random.hpp"
#include "riskplan/core/raster_io.hpp"

#include "bench_main.hpp"

namespace {

using namespace riskplan;

struct Town {
  double north, east, sigma, peak;  // [m], [m], [m], [people/m^2]
};
struct Road {
  double n0, e0, n1, e1;  // [m]
};

double segment_distance(const Road& r, double n, double e) {
  const double dn = r.n1 - r.n0, de = r.e1 - r.e0;
  const double len2 = dn * dn + de * de;
  const double t =
      len2 > 0.0 ? std::clamp(((n - r.n0) * dn + (e - r.e0) * de) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(n - (r.n0 + t * dn), e - (r.e0 + t * de));
}

}  // namespace

static int run(int argc, char** argv) {
  // An option such as --help is not a file name (it would get a 0.5 GB GeoTIFF of that name).
  if (argc < 2 || argv[1][0] == '-') {
    std::fprintf(stderr, "usage: make_region_population OUT.tif [side_km] [cell_m] [seed]\n");
    return 2;
  }
  const std::filesystem::path out = argv[1];
  const double side_km = argc > 2 ? std::atof(argv[2]) : 100.0;
  const double cell = argc > 3 ? std::atof(argv[3]) : 10.0;
  const auto seed = static_cast<std::uint64_t>(argc > 4 ? std::atoll(argv[4]) : 17);
  if (!(side_km > 0.0) || !(cell > 0.0)) {
    std::fprintf(stderr, "side_km and cell_m must be > 0\n");
    return 2;
  }
  const double side = side_km * 1000.0;
  GridGeometry g;
  g.cell_m = cell;
  g.rows = g.cols = static_cast<std::size_t>(std::ceil(side / cell));
  g.north_m = 0.5 * side;
  g.west_m = -0.5 * side;
  Rng rng(seed);
  // Towns.
  std::vector<Town> towns;
  const auto n_towns = static_cast<std::size_t>(std::max(1.0, side_km * side_km / 60.0));
  double people = 0.0;
  for (std::size_t i = 0; i < n_towns; ++i) {
    const double u = rng.uniform();
    const double pop = std::min(250000.0, 1500.0 * std::pow(1.0 - u, -1.0 / 1.1));
    const double peak_km2 =
        1500.0 + 7500.0 * std::log10(pop / 1500.0) / std::log10(250000.0 / 1500.0);
    const double peak = peak_km2 * 1e-6;
    const double sigma = std::sqrt(pop / (2.0 * 3.141592653589793 * peak));
    towns.push_back(
        {g.north_m - rng.uniform() * side, g.west_m + rng.uniform() * side, sigma, peak});
    people += pop;
  }
  // Roads to the two nearest towns.
  std::vector<Road> roads;
  for (std::size_t i = 0; i < towns.size(); ++i) {
    std::vector<std::pair<double, std::size_t>> d;
    for (std::size_t j = 0; j < towns.size(); ++j) {
      if (j != i)
        d.push_back(
            {std::hypot(towns[i].north - towns[j].north, towns[i].east - towns[j].east), j});
    }
    std::sort(d.begin(), d.end());
    for (std::size_t k = 0; k < std::min<std::size_t>(2, d.size()); ++k) {
      const Town& b = towns[d[k].second];
      if (d[k].second > i || k == 0)
        roads.push_back({towns[i].north, towns[i].east, b.north, b.east});
    }
  }
  // Smooth background noise: a coarse random lattice (2 km) interpolated bilinearly.
  const double coarse = 2000.0;
  const auto nc = static_cast<std::size_t>(std::ceil(side / coarse)) + 2;
  std::vector<double> noise(nc * nc);
  for (double& v : noise)
    v = rng.uniform();
  const auto background = [&](double n, double e) {
    const double x = (e - g.west_m) / coarse, y = (g.north_m - n) / coarse;
    const auto i = static_cast<std::size_t>(y), j = static_cast<std::size_t>(x);
    const double fy = y - static_cast<double>(i), fx = x - static_cast<double>(j);
    const double v = (1 - fy) * ((1 - fx) * noise[i * nc + j] + fx * noise[i * nc + j + 1]) +
                     fy * ((1 - fx) * noise[(i + 1) * nc + j] + fx * noise[(i + 1) * nc + j + 1]);
    return (10.0 + 30.0 * v) * 1e-6;
  };
  OutputSet outputs;
  const std::filesystem::path temp = outputs.stage(out);
  {
    MapGeoTiffTileWriter writer(temp, g, {GeoFrame(GeoPoint{55.5, 9.5, 0.0}).crs_wkt(), {}});
    const std::size_t tile = 1024;
    for (std::size_t r0 = 0; r0 < g.rows; r0 += tile) {
      for (std::size_t c0 = 0; c0 < g.cols; c0 += tile) {
        const GridGeometry t =
            window_geometry(g, {r0, c0, std::min(tile, g.rows - r0), std::min(tile, g.cols - c0)});
        const double n_hi = t.north_m, n_lo = t.north_m - static_cast<double>(t.rows) * cell;
        const double e_lo = t.west_m, e_hi = t.west_m + static_cast<double>(t.cols) * cell;
        std::vector<const Town*> near_towns;
        for (const Town& w : towns) {
          const double reach = 5.0 * w.sigma;
          if (w.north + reach > n_lo && w.north - reach < n_hi && w.east + reach > e_lo &&
              w.east - reach < e_hi)
            near_towns.push_back(&w);
        }
        std::vector<const Road*> near_roads;
        for (const Road& r : roads) {
          const double reach = 600.0;
          if (std::max(r.n0, r.n1) + reach > n_lo && std::min(r.n0, r.n1) - reach < n_hi &&
              std::max(r.e0, r.e1) + reach > e_lo && std::min(r.e0, r.e1) - reach < e_hi)
            near_roads.push_back(&r);
        }
        Grid<double> values(t, 0.0);
        for (std::size_t r = 0; r < t.rows; ++r) {
          for (std::size_t c = 0; c < t.cols; ++c) {
            const Vec2 p = t.cell_center({r, c});
            double v = background(p.x(), p.y());
            for (const Town* w : near_towns) {
              const double d2 =
                  (p.x() - w->north) * (p.x() - w->north) + (p.y() - w->east) * (p.y() - w->east);
              if (d2 < 25.0 * w->sigma * w->sigma)
                v += w->peak * std::exp(-0.5 * d2 / (w->sigma * w->sigma));
            }
            for (const Road* road : near_roads) {
              const double d = segment_distance(*road, p.x(), p.y());
              if (d < 600.0)
                v += 250e-6 * std::exp(-d / 60.0);
            }
            values(r, c) = v;
          }
        }
        writer.write(values);
      }
    }
    writer.finish();
  }
  outputs.commit();
  std::printf(
      "make_region_population %s: %zu x %zu cells of %g m (%.0f km x %.0f km), %zu towns "
      "(%.0f people in towns), %zu roads\n",
      out.string().c_str(), g.cols, g.rows, cell, side_km, side_km, towns.size(), people,
      roads.size());
  return 0;
}

int main(int argc, char** argv) {
  return riskplan::bench::guarded_main("make_region_population", [&] { return run(argc, argv); });
}
