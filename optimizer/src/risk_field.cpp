#include "riskplan/optimizer/risk_field.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Felzenszwalb-Huttenlocher 1D squared distance transform: d[q] = min_p (q - p)^2 + f[p]. Cells
// without a target hold kFar, a finite stand-in for infinity that keeps the parabola
// intersections finite; results above kFar / 2 mean "no target on this line".
constexpr double kFar = 1e20;

void distance_transform_1d(const std::vector<double>& f, std::vector<double>& d) {
  const std::size_t n = f.size();
  std::vector<std::size_t> v(n);
  std::vector<double> z(n + 1);
  std::size_t k = 0;
  v[0] = 0;
  z[0] = -kInf;
  z[1] = kInf;
  for (std::size_t q = 1; q < n; ++q) {
    const auto qd = static_cast<double>(q);
    double s = 0.0;
    while (true) {
      const auto vk = static_cast<double>(v[k]);
      s = ((f[q] + qd * qd) - (f[v[k]] + vk * vk)) / (2.0 * qd - 2.0 * vk);
      if (s > z[k])  // z[0] = -inf ends the loop at k = 0
        break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  k = 0;
  for (std::size_t q = 0; q < n; ++q) {
    const auto qd = static_cast<double>(q);
    while (z[k + 1] < qd)
      ++k;
    const auto vk = static_cast<double>(v[k]);
    d[q] = (qd - vk) * (qd - vk) + f[v[k]];
  }
}

// Euclidean distance [cells] from each cell centre to the nearest centre where `target` holds.
std::vector<double> distance_to(const std::vector<bool>& target, std::size_t rows,
                                std::size_t cols) {
  std::vector<double> g(rows * cols);
  std::vector<double> f(std::max(rows, cols));
  std::vector<double> d(std::max(rows, cols));
  for (std::size_t c = 0; c < cols; ++c) {
    f.resize(rows);
    d.resize(rows);
    for (std::size_t r = 0; r < rows; ++r)
      f[r] = target[r * cols + c] ? 0.0 : kFar;
    distance_transform_1d(f, d);
    for (std::size_t r = 0; r < rows; ++r)
      g[r * cols + c] = d[r];
  }
  for (std::size_t r = 0; r < rows; ++r) {
    f.assign(g.begin() + static_cast<std::ptrdiff_t>(r * cols),
             g.begin() + static_cast<std::ptrdiff_t>((r + 1) * cols));
    d.resize(cols);
    distance_transform_1d(f, d);
    for (std::size_t c = 0; c < cols; ++c)
      g[r * cols + c] = d[c] > 0.5 * kFar ? kInf : std::sqrt(d[c]);
  }
  return g;
}

// Signed distance to the edge of the blocked region [m], from centre-to-centre distances less
// half a cell (the edge lies half a cell from the nearest centre across it).
Grid<double> blocked_distance(const GridGeometry& geometry, const std::vector<bool>& blocked) {
  const double diagonal = std::hypot(geometry.cell_m * static_cast<double>(geometry.rows),
                                     geometry.cell_m * static_cast<double>(geometry.cols));
  Grid<double> out(geometry, diagonal);
  if (std::none_of(blocked.begin(), blocked.end(), [](bool b) { return b; }))
    return out;
  std::vector<bool> free(blocked.size());
  for (std::size_t i = 0; i < blocked.size(); ++i)
    free[i] = !blocked[i];
  const auto to_blocked = distance_to(blocked, geometry.rows, geometry.cols);
  const auto to_free = distance_to(free, geometry.rows, geometry.cols);
  for (std::size_t i = 0; i < blocked.size(); ++i) {
    const double cells = blocked[i] ? -to_free[i] : to_blocked[i];
    // A map that is all blocked has no free cell: the distance is minus the diagonal.
    const double metres =
        std::isfinite(cells) ? (cells - std::copysign(0.5, cells)) * geometry.cell_m : -diagonal;
    out.values()[i] = metres;
  }
  return out;
}

double catmull_rom(double p0, double p1, double p2, double p3, double t) {
  return p1 + 0.5 * t *
                  (p2 - p0 +
                   t * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3 + t * (3.0 * (p1 - p2) + p3 - p0)));
}

void require_point(const Vec2& p) {
  if (!p.allFinite()) {
    throw InputError("risk field: point (" + format_exact(p.x()) + ", " + format_exact(p.y()) +
                     ") is not finite");
  }
}

}  // namespace

void RiskFieldOptions::validate() const {
  require_non_negative(smoothing_sigma_m, "risk field smoothing_sigma_m");
  require_positive(calibration_density_ppm2, "risk field calibration_density_ppm2");
}

Grid<double> gaussian_smooth(const Grid<double>& grid, double sigma_m) {
  require_non_negative(sigma_m, "gaussian_smooth sigma_m");
  for (std::size_t i = 0; i < grid.size(); ++i)
    require_finite(grid.values()[i], "gaussian_smooth value of cell " + std::to_string(i));
  if (sigma_m == 0.0)
    return grid;
  const double sigma_cells = sigma_m / grid.geometry().cell_m;
  const auto radius = static_cast<std::ptrdiff_t>(std::ceil(3.0 * sigma_cells));
  std::vector<double> kernel(static_cast<std::size_t>(2 * radius + 1));
  for (std::ptrdiff_t i = -radius; i <= radius; ++i) {
    const double x = static_cast<double>(i) / sigma_cells;
    kernel[static_cast<std::size_t>(i + radius)] = std::exp(-0.5 * x * x);
  }
  const auto rows = static_cast<std::ptrdiff_t>(grid.rows());
  const auto cols = static_cast<std::ptrdiff_t>(grid.cols());
  // One pass along rows (step 1) or columns (step cols), renormalising at the border.
  auto pass = [&](const std::vector<double>& in, bool along_cols) {
    std::vector<double> out(in.size());
    const std::ptrdiff_t n = along_cols ? cols : rows;
    const std::ptrdiff_t lines = along_cols ? rows : cols;
    for (std::ptrdiff_t line = 0; line < lines; ++line) {
      for (std::ptrdiff_t i = 0; i < n; ++i) {
        double sum = 0.0;
        double weight = 0.0;
        for (std::ptrdiff_t j = std::max<std::ptrdiff_t>(0, i - radius);
             j <= std::min(n - 1, i + radius); ++j) {
          const double w = kernel[static_cast<std::size_t>(j - i + radius)];
          const std::ptrdiff_t idx = along_cols ? line * cols + j : j * cols + line;
          sum += w * in[static_cast<std::size_t>(idx)];
          weight += w;
        }
        const std::ptrdiff_t idx = along_cols ? line * cols + i : i * cols + line;
        out[static_cast<std::size_t>(idx)] = sum / weight;
      }
    }
    return out;
  };
  return Grid<double>(grid.geometry(), pass(pass(grid.values(), true), false));
}

double sample_bicubic(const Grid<double>& grid, const Vec2& point_ne) {
  require_point(point_ne);
  if (grid.empty())
    throw InputError("sample_bicubic: empty grid");
  const GridGeometry& g = grid.geometry();
  // Fractional row/column of the point relative to the first centre, clamped to the centres.
  const double fr =
      std::clamp((g.north_m - point_ne.x()) / g.cell_m - 0.5, 0.0, static_cast<double>(g.rows - 1));
  const double fc =
      std::clamp((point_ne.y() - g.west_m) / g.cell_m - 0.5, 0.0, static_cast<double>(g.cols - 1));
  const auto r1 =
      std::min(static_cast<std::ptrdiff_t>(fr), static_cast<std::ptrdiff_t>(g.rows) - 1);
  const auto c1 =
      std::min(static_cast<std::ptrdiff_t>(fc), static_cast<std::ptrdiff_t>(g.cols) - 1);
  const double tr = fr - static_cast<double>(r1);
  const double tc = fc - static_cast<double>(c1);
  auto at = [&](std::ptrdiff_t r, std::ptrdiff_t c) {
    r = std::clamp<std::ptrdiff_t>(r, 0, static_cast<std::ptrdiff_t>(g.rows) - 1);
    c = std::clamp<std::ptrdiff_t>(c, 0, static_cast<std::ptrdiff_t>(g.cols) - 1);
    return grid(static_cast<std::size_t>(r), static_cast<std::size_t>(c));
  };
  std::array<double, 4> col_values{};
  for (std::ptrdiff_t i = 0; i < 4; ++i) {
    const std::ptrdiff_t r = r1 - 1 + i;
    col_values[static_cast<std::size_t>(i)] =
        catmull_rom(at(r, c1 - 1), at(r, c1), at(r, c1 + 1), at(r, c1 + 2), tc);
  }
  return catmull_rom(col_values[0], col_values[1], col_values[2], col_values[3], tr);
}

RiskField::RiskField(const Grid<double>& rate_per_h, const std::optional<Grid<double>>& no_fly,
                     const RiskFieldOptions& options) {
  options.validate();
  const GridGeometry& geometry = rate_per_h.geometry();
  geometry.validate();
  if (no_fly && !no_fly->geometry().same_as(geometry)) {
    throw InputError("risk field: no-fly grid (" + no_fly->geometry().describe() +
                     ") does not match the rate grid (" + geometry.describe() + ")");
  }
  std::vector<bool> blocked(rate_per_h.size());
  double highest = 0.0;
  for (std::size_t i = 0; i < rate_per_h.size(); ++i) {
    const double v = rate_per_h.values()[i];
    require_finite(v, "risk field rate of cell " + std::to_string(i));
    blocked[i] = v < 0.0;
    if (no_fly) {
      const double nf = no_fly->values()[i];
      if (nf != 0.0 && nf != 1.0) {
        throw InputError("risk field: no-fly value of cell " + std::to_string(i) +
                         " must be 0 or 1, got " + format_exact(nf));
      }
      blocked[i] = blocked[i] || nf == 1.0;
    }
    if (v > highest)
      highest = v;
  }
  Grid<double> filled = rate_per_h;
  for (std::size_t i = 0; i < filled.size(); ++i) {
    if (filled.values()[i] < 0.0)
      filled.values()[i] = highest;
  }
  sigma_m_ = options.smoothing_sigma_m > 0.0 ? options.smoothing_sigma_m : 2.0 * geometry.cell_m;
  rate_ = gaussian_smooth(filled, sigma_m_);
  distance_ = blocked_distance(geometry, blocked);
}

RiskField RiskField::for_linear_evaluator(const RiskEvaluator& evaluator, const RiskScene& scene,
                                          const CalibrationFlight& flight,
                                          const RiskFieldOptions& options) {
  options.validate();
  require_positive(flight.altitude_m, "calibration flight altitude_m");
  require_positive(flight.airspeed_mps, "calibration flight airspeed_mps");
  scene.layers.validate();
  const GridGeometry& g = scene.layers.geometry();
  Layers uniform;
  uniform.population_ppm2 = Grid<double>(g, options.calibration_density_ppm2);
  // Fly the middle half of the map's height, north, through its central column.
  const double height_m = g.cell_m * static_cast<double>(g.rows);
  const double east_m = 0.5 * (g.west_m + g.east_m());
  const Pose start{Vec3(g.south_m() + 0.25 * height_m, east_m, -flight.altitude_m), 0.0};
  const Trajectory probe(
      start, {Primitive{flight.airspeed_mps, 0.0, 0.0, 0.5 * height_m / flight.airspeed_mps}});
  const RiskScene calibration{
      uniform,   scene.vehicle, scene.wind, scene.failure_rates, scene.reference_alt_msl_m,
      scene.seed};
  RiskResult result;
  try {
    result = evaluator.evaluate(probe, calibration);
  } catch (const InputError& e) {
    throw InputError("risk field: the " + evaluator.name() +
                     " calibration flight (straight, half the map's height of " + g.describe() +
                     ") could not be scored: " + e.what());
  }
  const double per_density = result.fatalities_per_flight_hour / options.calibration_density_ppm2;
  Grid<double> rate(g, 0.0);
  for (std::size_t i = 0; i < rate.size(); ++i)
    rate.values()[i] = per_density * scene.layers.population_ppm2.values()[i];
  return RiskField(rate, scene.layers.no_fly, options);
}

double RiskField::rate_per_h(const Vec2& point_ne) const {
  return sample_bicubic(rate_, point_ne);
}

double RiskField::clearance_m(const Vec2& point_ne) const {
  const double interior = sample_bicubic(distance_, point_ne);
  const GridGeometry& g = geometry();
  const double border = std::min({g.north_m - point_ne.x(), point_ne.x() - g.south_m(),
                                  point_ne.y() - g.west_m, g.east_m() - point_ne.y()});
  return std::min(interior, border);
}

}  // namespace riskplan
