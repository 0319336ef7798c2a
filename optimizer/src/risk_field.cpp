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

// d/dt of catmull_rom: the interpolant is p1 + t (A + t (B + t C)) / 2.
double catmull_rom_slope(double p0, double p1, double p2, double p3, double t) {
  const double a = p2 - p0;
  const double b = 2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3;
  const double c = 3.0 * (p1 - p2) + p3 - p0;
  return 0.5 * (a + t * (2.0 * b + 3.0 * t * c));
}

// d2/dt2 of catmull_rom.
double catmull_rom_curvature(double p0, double p1, double p2, double p3, double t) {
  const double b = 2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3;
  const double c = 3.0 * (p1 - p2) + p3 - p0;
  return b + 3.0 * t * c;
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
  if (!(lost_mass_fraction > 0.0 && lost_mass_fraction < 1.0))
    throw InputError("risk field lost_mass_fraction must be in (0, 1), got " +
                     format_exact(lost_mass_fraction));
}

double FlightScaling::factor(double airspeed_mps, double altitude_m) const {
  double unused_v = 0.0;
  double unused_h = 0.0;
  return factor(airspeed_mps, altitude_m, unused_v, unused_h);
}

double FlightScaling::factor(double airspeed_mps, double altitude_m, double& d_airspeed_per_mps,
                             double& d_altitude_per_m) const {
  d_airspeed_per_mps = 0.0;
  d_altitude_per_m = 0.0;
  if (airspeed_ref_mps <= 0.0)
    return 1.0;
  const double v = std::max(airspeed_mps, 0.1 * airspeed_ref_mps) / airspeed_ref_mps;
  const double h = std::max(altitude_m, 0.1 * altitude_ref_m) / altitude_ref_m;
  const double fv = std::pow(v, airspeed_exponent);
  const double fh = std::pow(h, altitude_exponent);
  // d/dV of (V / V_ref)^a is a (V / V_ref)^a / V where V is not held at its 10% floor.
  if (airspeed_mps > 0.1 * airspeed_ref_mps)
    d_airspeed_per_mps = airspeed_exponent * fv * fh / airspeed_mps;
  if (altitude_m > 0.1 * altitude_ref_m)
    d_altitude_per_m = altitude_exponent * fv * fh / altitude_m;
  return fv * fh;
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
  return sample_bicubic(grid, point_ne, nullptr);
}

double sample_bicubic(const Grid<double>& grid, const Vec2& point_ne, Vec2* gradient_ne) {
  return sample_bicubic(grid, point_ne, gradient_ne, nullptr);
}

double sample_bicubic(const Grid<double>& grid, const Vec2& point_ne, Vec2* gradient_ne,
                      Eigen::Matrix2d* hessian_ne) {
  require_point(point_ne);
  if (grid.empty())
    throw InputError("sample_bicubic: empty grid");
  const GridGeometry& g = grid.geometry();
  // Fractional row/column of the point relative to the first centre, clamped to the centres.
  const double row_max = static_cast<double>(g.rows - 1);
  const double col_max = static_cast<double>(g.cols - 1);
  const double raw_r = (g.north_m - point_ne.x()) / g.cell_m - 0.5;
  const double raw_c = (point_ne.y() - g.west_m) / g.cell_m - 0.5;
  const double fr = std::clamp(raw_r, 0.0, row_max);
  const double fc = std::clamp(raw_c, 0.0, col_max);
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
  std::array<double, 4> col_slopes{};      // d/dtc of each row's interpolant
  std::array<double, 4> col_curvatures{};  // d2/dtc2 of each row's interpolant
  const bool slopes = gradient_ne != nullptr || hessian_ne != nullptr;
  for (std::ptrdiff_t i = 0; i < 4; ++i) {
    const std::ptrdiff_t r = r1 - 1 + i;
    const double p0 = at(r, c1 - 1);
    const double p1 = at(r, c1);
    const double p2 = at(r, c1 + 1);
    const double p3 = at(r, c1 + 2);
    col_values[static_cast<std::size_t>(i)] = catmull_rom(p0, p1, p2, p3, tc);
    if (slopes)
      col_slopes[static_cast<std::size_t>(i)] = catmull_rom_slope(p0, p1, p2, p3, tc);
    if (hessian_ne)
      col_curvatures[static_cast<std::size_t>(i)] = catmull_rom_curvature(p0, p1, p2, p3, tc);
  }
  const double value = catmull_rom(col_values[0], col_values[1], col_values[2], col_values[3], tr);
  if (gradient_ne) {
    // Row index grows southwards (north = -cell_m per row), column index eastwards; a
    // coordinate clamped to the outermost centres does not move the value.
    const double d_tr =
        catmull_rom_slope(col_values[0], col_values[1], col_values[2], col_values[3], tr);
    const double d_tc = catmull_rom(col_slopes[0], col_slopes[1], col_slopes[2], col_slopes[3], tr);
    const bool r_free = raw_r > 0.0 && raw_r < row_max;
    const bool c_free = raw_c > 0.0 && raw_c < col_max;
    *gradient_ne = Vec2(r_free ? -d_tr / g.cell_m : 0.0, c_free ? d_tc / g.cell_m : 0.0);
  }
  if (hessian_ne) {
    // The same change of variables twice: d/dnorth = -d/dtr / cell_m, d/deast = d/dtc / cell_m.
    const double d_rr =
        catmull_rom_curvature(col_values[0], col_values[1], col_values[2], col_values[3], tr);
    const double d_rc =
        catmull_rom_slope(col_slopes[0], col_slopes[1], col_slopes[2], col_slopes[3], tr);
    const double d_cc =
        catmull_rom(col_curvatures[0], col_curvatures[1], col_curvatures[2], col_curvatures[3], tr);
    const bool r_free = raw_r > 0.0 && raw_r < row_max;
    const bool c_free = raw_c > 0.0 && raw_c < col_max;
    const double cell2 = g.cell_m * g.cell_m;
    const double nn = r_free ? d_rr / cell2 : 0.0;
    const double ne = r_free && c_free ? -d_rc / cell2 : 0.0;
    const double ee = c_free ? d_cc / cell2 : 0.0;
    *hessian_ne << nn, ne, ne, ee;
  }
  return value;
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

namespace {

struct Calibration {
  RiskResult result;
  Vec2 track_from;  // the probe's track, for the footprint's offset and reach
  Vec2 track_to;
};

// A straight level flight north through the middle half of the map's height and its central
// column, over a uniform-density copy of the map.
// `zero_sheltering`: the field applies the map's sheltering layer itself (linear), so the
// calibration map holds S = 0 for an evaluator that would otherwise use its own factor where
// there is no layer (the path POF's 004 Table 4 exposure factors), which would count it twice.
Calibration calibrate(const RiskEvaluator& evaluator, const RiskScene& scene,
                      const CalibrationFlight& flight, double density_ppm2, bool zero_sheltering) {
  const GridGeometry& g = scene.layers.geometry();
  Layers uniform;
  uniform.population_ppm2 = Grid<double>(g, density_ppm2);
  if (zero_sheltering)
    uniform.sheltering = Grid<double>(g, 0.0);
  const double height_m = g.cell_m * static_cast<double>(g.rows);
  const double east_m = 0.5 * (g.west_m + g.east_m());
  const Pose start{Vec3(g.south_m() + 0.25 * height_m, east_m, -flight.altitude_m), 0.0};
  const Trajectory probe(
      start, {Primitive{flight.airspeed_mps, 0.0, 0.0, 0.5 * height_m / flight.airspeed_mps}});
  const RiskScene calibration{
      uniform,   scene.vehicle, scene.wind, scene.failure_rates, scene.reference_alt_msl_m,
      scene.seed};
  Calibration out;
  out.track_from = start.position_ned_m.head<2>();
  out.track_to = probe.end().position_ne();
  try {
    out.result = evaluator.evaluate(probe, calibration);
  } catch (const InputError& e) {
    throw InputError("risk field: the " + evaluator.name() + " calibration flight (straight at " +
                     format_exact(flight.airspeed_mps) + " m/s and " +
                     format_exact(flight.altitude_m) + " m, half the map's height of " +
                     g.describe() + ") could not be scored: " + e.what());
  }
  if (!(out.result.fatalities_per_flight_hour > 0.0)) {
    // A zero failure rate is the usual cause: then every route scores zero by this method.
    const FailureRates& f = scene.failure_rates;
    throw InputError("risk field: the " + evaluator.name() +
                     " calibration flight scores no risk over a uniform population of " +
                     format_exact(density_ppm2) +
                     " people per m^2, so there is no risk to plan against (the usual cause: "
                     "the failure rates this method counts are zero; the mission's "
                     "failure_rates_per_h are ballistic " +
                     format_exact(f.ballistic_per_h) + ", glide " + format_exact(f.glide_per_h) +
                     ", parachute " + format_exact(f.parachute_per_h) + ", flyaway " +
                     format_exact(f.flyaway_per_h) + ")");
  }
  return out;
}

// Footprint centre ahead of the vehicle, cross-track spread and reach (all [m]) from the per-cell
// contributions of a northbound calibration flight.
struct Footprint {
  double offset_ahead_m = 0.0;
  double cross_sigma_m = 0.0;
  double reach_m = 0.0;
};

Footprint footprint_of(const Calibration& c, const GridGeometry& g, double lost_fraction) {
  Footprint out;
  std::vector<std::pair<double, double>> by_distance;  // (distance to the track, weight)
  double total = 0.0;
  double north = 0.0;
  double cross2 = 0.0;
  for (const PrimitiveRisk& p : c.result.primitives) {
    for (const CellContribution& cell : p.cells) {
      const Vec2 centre = g.cell_center(cell.cell);
      const double w = cell.fatalities_per_mission;
      const double dn = std::max(
          {centre.x() - c.track_to.x(), c.track_from.x() - centre.x(), 0.0});  // beyond the ends
      const double de = centre.y() - c.track_from.y();
      total += w;
      north += w * centre.x();
      cross2 += w * de * de;
      by_distance.emplace_back(std::hypot(dn, de), w);
    }
  }
  if (total <= 0.0)
    return out;  // an evaluator without per-cell contributions: no offset, reach 0
  out.offset_ahead_m = north / total - 0.5 * (c.track_from.x() + c.track_to.x());
  out.cross_sigma_m = std::sqrt(cross2 / total);
  std::sort(by_distance.begin(), by_distance.end());
  double beyond = total;
  for (const auto& [d, w] : by_distance) {
    if (beyond <= lost_fraction * total)
      break;
    out.reach_m = d;  // to the cell's centre, as the lattice's footprint-inside-the-map test
    beyond -= w;
  }
  return out;
}

}  // namespace

RiskField RiskField::for_linear_evaluator(const RiskEvaluator& evaluator, const RiskScene& scene,
                                          const CalibrationFlight& flight,
                                          const RiskFieldOptions& options) {
  options.validate();
  require_positive(flight.altitude_m, "calibration flight altitude_m");
  require_positive(flight.airspeed_mps, "calibration flight airspeed_mps");
  scene.layers.validate();
  const GridGeometry& g = scene.layers.geometry();
  const double rho = options.calibration_density_ppm2;
  const ShelteringModel sheltering = evaluator.sheltering_model();
  if (sheltering == ShelteringModel::fatality_001)
    throw InputError("risk field: evaluator '" + evaluator.name() +
                     "' applies sheltering fatality_001, which is not a per-cell density factor");
  const bool zero_sheltering =
      sheltering == ShelteringModel::linear && scene.layers.sheltering.has_value();
  const Calibration base = calibrate(evaluator, scene, flight, rho, zero_sheltering);
  const Calibration faster = calibrate(
      evaluator, scene, {flight.altitude_m, 1.25 * flight.airspeed_mps}, rho, zero_sheltering);
  const Calibration higher = calibrate(
      evaluator, scene, {1.5 * flight.altitude_m, flight.airspeed_mps}, rho, zero_sheltering);
  const double c0 = base.result.fatalities_per_flight_hour;
  FlightScaling scaling;
  scaling.airspeed_ref_mps = flight.airspeed_mps;
  scaling.altitude_ref_m = flight.altitude_m;
  scaling.airspeed_exponent =
      std::log(faster.result.fatalities_per_flight_hour / c0) / std::log(1.25);
  scaling.altitude_exponent =
      std::log(higher.result.fatalities_per_flight_hour / c0) / std::log(1.5);
  const Footprint fp = footprint_of(base, g, options.lost_mass_fraction);
  scaling.offset_ahead_m = fp.offset_ahead_m;
  scaling.footprint_reach_m = fp.reach_m;
  const double per_density = c0 / rho;
  Grid<double> rate(g, 0.0);
  const auto& pop = scene.layers.population_ppm2.values();
  for (std::size_t i = 0; i < rate.size(); ++i) {
    double shelter = 1.0;
    if (sheltering == ShelteringModel::linear && scene.layers.sheltering)
      shelter = 1.0 - scene.layers.sheltering->values()[i] / 10.0;
    rate.values()[i] = per_density * pop[i] * shelter;
  }
  RiskFieldOptions smoothing = options;
  if (smoothing.smoothing_sigma_m == 0.0)
    smoothing.smoothing_sigma_m = std::max(g.cell_m, fp.cross_sigma_m);
  RiskField field(rate, scene.layers.no_fly, smoothing);
  field.scaling_ = scaling;
  return field;
}

double RiskField::rate_per_h(const Vec2& point_ne) const {
  return sample_bicubic(rate_, point_ne);
}

double RiskField::rate_per_h(const Vec2& point_ne, Vec2& gradient_per_h_m) const {
  return sample_bicubic(rate_, point_ne, &gradient_per_h_m);
}

double RiskField::rate_per_h(const Vec2& point_ne, Vec2& gradient_per_h_m,
                             Eigen::Matrix2d& hessian_per_h_m2) const {
  return sample_bicubic(rate_, point_ne, &gradient_per_h_m, &hessian_per_h_m2);
}

double RiskField::clearance_m(const Vec2& point_ne) const {
  return std::min(sample_bicubic(distance_, point_ne), border_distance_m(point_ne));
}

double RiskField::clearance_m(const Vec2& point_ne, Vec2& gradient) const {
  Vec2 border_gradient;
  const double blocked = sample_bicubic(distance_, point_ne, &gradient);
  const double border = border_distance_m(point_ne, border_gradient);
  if (border < blocked)
    gradient = border_gradient;
  return std::min(blocked, border);
}

double RiskField::clearance_m(const Vec2& point_ne, Vec2& gradient,
                              Eigen::Matrix2d& hessian) const {
  Vec2 border_gradient;
  const double blocked = sample_bicubic(distance_, point_ne, &gradient, &hessian);
  const double border = border_distance_m(point_ne, border_gradient);
  if (border < blocked) {
    gradient = border_gradient;
    hessian.setZero();  // the border distance is linear on each side
  }
  return std::min(blocked, border);
}

double RiskField::border_distance_m(const Vec2& point_ne) const {
  require_point(point_ne);
  const GridGeometry& g = geometry();
  return std::min({g.north_m - point_ne.x(), point_ne.x() - g.south_m(), point_ne.y() - g.west_m,
                   g.east_m() - point_ne.y()});
}

double RiskField::border_distance_m(const Vec2& point_ne, Vec2& gradient) const {
  require_point(point_ne);
  const GridGeometry& g = geometry();
  const std::array<double, 4> to = {g.north_m - point_ne.x(), point_ne.x() - g.south_m(),
                                    point_ne.y() - g.west_m, g.east_m() - point_ne.y()};
  const std::array<Vec2, 4> slope = {Vec2(-1.0, 0.0), Vec2(1.0, 0.0), Vec2(0.0, 1.0),
                                     Vec2(0.0, -1.0)};
  std::size_t nearest = 0;  // the first of equal distances, as std::min picks it
  for (std::size_t i = 1; i < 4; ++i) {
    if (to[i] < to[nearest])
      nearest = i;
  }
  gradient = slope[nearest];
  return to[nearest];
}

}  // namespace riskplan
