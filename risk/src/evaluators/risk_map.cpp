#include "riskplan/risk/evaluators/risk_map.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/core/parallel.hpp"
#include "riskplan/risk/descent/ballistic.hpp"
#include "riskplan/risk/descent/descent.hpp"
#include "riskplan/risk/descent/flyaway.hpp"
#include "riskplan/risk/descent/uncertainty.hpp"
#include "riskplan/risk/descent/wind_model.hpp"
#include "riskplan/risk/harm/fft_convolution.hpp"
#include "riskplan/risk/harm/impact_probability.hpp"

namespace riskplan {

Distribution default_map_airspeed(const Vehicle& vehicle) {
  if (vehicle.type == VehicleType::rotorcraft)
    return Distribution::uniform(0.0, vehicle.rotorcraft.max_speed_mps);
  return Distribution::normal(vehicle.cruise_speed_mps, 0.1 * vehicle.cruise_speed_mps);
}

void RiskMapOptions::validate() const {
  altitude_m.validate("risk map altitude_m");
  if (!(altitude_m.mean() > 0.0))
    throw InputError("risk map altitude_m must have a mean > 0, got " + altitude_m.to_string());
  if (airspeed_mps) {
    airspeed_mps->validate("risk map airspeed_mps");
    if (airspeed_mps->mean() < 0.0) {
      throw InputError("risk map airspeed_mps must have a mean >= 0, got " +
                       airspeed_mps->to_string());
    }
  }
  require_non_negative(cell_m, "risk map cell_m");
  require_positive(threshold_per_h, "risk map threshold_per_h");
  person.validate();
  fatality.validate();
  if (!(sheltering_without_layer >= 0.0 && sheltering_without_layer <= 10.0)) {
    throw InputError("risk map sheltering_without_layer must be in [0, 10], got " +
                     format_exact(sheltering_without_layer));
  }
  if (flyaway_max_range_m)
    require_positive(*flyaway_max_range_m, "risk map flyaway_max_range_m");
  if (flyaway_sigma_va_m)
    require_positive(*flyaway_sigma_va_m, "risk map flyaway_sigma_va_m");
  if (!(flyaway_beta >= 0.0 && flyaway_beta <= 1.0))
    throw InputError("risk map flyaway_beta must be in [0, 1], got " + format_exact(flyaway_beta));
  require_positive(air_density_kgpm3, "risk map air_density_kgpm3");
  require_positive(gravity_mps2, "risk map gravity_mps2");
  if (nodes_per_dimension < 1)
    throw InputError("risk map nodes_per_dimension must be >= 1");
  if (max_descent_evaluations < 1)
    throw InputError("risk map max_descent_evaluations must be >= 1");
  if (flyaway_subsamples < 1)
    throw InputError("risk map flyaway_subsamples must be >= 1");
  if (max_kernel_cells < 1)
    throw InputError("risk map max_kernel_cells must be >= 1");
  require_positive(node_spacing_cells, "risk map node_spacing_cells");
}

const EventMap& RiskMap::event(DescentEvent e) const {
  for (const EventMap& m : events) {
    if (m.event == e)
      return m;
  }
  throw InputError("risk map has no event " + std::string(to_string(e)));
}

namespace {

void validate_rates(const FailureRates& r) {
  require_non_negative(r.ballistic_per_h, "failure rate ballistic_per_h");
  require_non_negative(r.glide_per_h, "failure rate glide_per_h");
  require_non_negative(r.parachute_per_h, "failure rate parachute_per_h");
  require_non_negative(r.flyaway_per_h, "failure rate flyaway_per_h");
}

// ---------------------------------------------------------------------------------------------
// Layers on the map cell.

/// Largest value of the source cells each target cell overlaps with a positive area (0 where it
/// overlaps none): a tall building or a no-fly cell anywhere in a map cell marks the map cell.
Grid<double> resample_max(const Grid<double>& src, const GridGeometry& target) {
  Grid<double> out(target, 0.0);
  const GridGeometry& s = src.geometry();
  const double eps = 1e-9 * std::min(s.cell_m, target.cell_m);
  const auto range = [&](double lo, double hi, double origin, std::size_t n, bool down) {
    // Target indices whose cells overlap (lo, hi) along one axis.
    const double a = (down ? origin - hi : lo - origin) / target.cell_m;
    const double b = (down ? origin - lo : hi - origin) / target.cell_m;
    const long first = std::max(0L, static_cast<long>(std::floor(a + eps / target.cell_m)));
    const long last = std::min(static_cast<long>(n) - 1,
                               static_cast<long>(std::ceil(b - eps / target.cell_m)) - 1);
    return std::pair<long, long>(first, last);
  };
  for (std::size_t r = 0; r < s.rows; ++r) {
    const double top = s.north_m - static_cast<double>(r) * s.cell_m;
    const auto [r0, r1] = range(top - s.cell_m, top, target.north_m, target.rows, true);
    for (std::size_t c = 0; c < s.cols; ++c) {
      const double v = src(r, c);
      if (v == 0.0)
        continue;
      const double left = s.west_m + static_cast<double>(c) * s.cell_m;
      const auto [c0, c1] = range(left, left + s.cell_m, target.west_m, target.cols, false);
      for (long i = r0; i <= r1; ++i) {
        for (long j = c0; j <= c1; ++j) {
          double& o = out(static_cast<std::size_t>(i), static_cast<std::size_t>(j));
          o = std::max(o, v);
        }
      }
    }
  }
  return out;
}

/// Area-weighted mean over the covered part of each target cell (for factors such as S, where
/// the uncovered part is unknown rather than zero).
Grid<double> resample_mean(const Grid<double>& src, const GridGeometry& target) {
  Grid<double> sum = resample_density(src, target);
  const Grid<double> cover = resample_density(Grid<double>(src.geometry(), 1.0), target);
  for (std::size_t i = 0; i < sum.size(); ++i) {
    const double c = cover.values()[i];
    sum.values()[i] = c > 0.0 ? sum.values()[i] / c : 0.0;
  }
  return sum;
}

struct MapLayers {
  Layers layers;
  Grid<double> no_fly, obstacle;  // 0/1 masks of eq 12's two conditions
};

MapLayers map_layers(const Layers& in, double cell_m, double flight_altitude_m) {
  in.validate();
  const GridGeometry& src = in.geometry();
  const double cell = cell_m > 0.0 ? cell_m : src.cell_m;
  const bool same = std::abs(cell - src.cell_m) <= 1e-9 * src.cell_m;
  MapLayers out;
  out.layers.population_ppm2 =
      same ? in.population_ppm2 : resample_density(in.population_ppm2, cell);
  const GridGeometry g = out.layers.population_ppm2.geometry();
  if (in.sheltering)
    out.layers.sheltering = same ? *in.sheltering : resample_mean(*in.sheltering, g);
  if (in.terrain_height_m)
    out.layers.terrain_height_m =
        same ? *in.terrain_height_m : resample_mean(*in.terrain_height_m, g);
  if (in.obstacle_height_m)
    out.layers.obstacle_height_m =
        same ? *in.obstacle_height_m : resample_max(*in.obstacle_height_m, g);
  if (in.no_fly)
    out.layers.no_fly = same ? *in.no_fly : resample_max(*in.no_fly, g);
  // Eq 12 on the source cells, then carried to the map cells by "any overlapped cell".
  Grid<double> no_fly(src, 0.0), obstacle(src, 0.0);
  for (std::size_t i = 0; i < src.size(); ++i) {
    if (in.no_fly && in.no_fly->values()[i] > 0.5)
      no_fly.values()[i] = 1.0;
    const double top = (in.obstacle_height_m ? in.obstacle_height_m->values()[i] : 0.0) +
                       (in.terrain_height_m ? in.terrain_height_m->values()[i] : 0.0);
    if (in.obstacle_height_m && top >= flight_altitude_m)
      obstacle.values()[i] = 1.0;
  }
  out.no_fly = same ? no_fly : resample_max(no_fly, g);
  out.obstacle = same ? obstacle : resample_max(obstacle, g);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Kernels.

DescentUncertainty map_uncertainty(const Vehicle& v, const RiskMapOptions& o) {
  DescentUncertainty u;
  u.altitude_m = o.altitude_m;
  u.airspeed_mps = o.airspeed_mps.value_or(default_map_airspeed(v));
  u.vertical_speed_mps = v.descent.initial_vertical_speed_mps;
  u.heading_rad = Distribution::uniform(0.0, 2.0 * kPi);  // 001 3: any direction
  u.drag_coef = v.descent.ballistic_drag_coef;
  u.glide_ratio = v.descent.glide_ratio;
  u.parachute_drag_coef = v.descent.parachute_drag_coef;
  return u;
}

KernelOptions kernel_options(const RiskMapOptions& o, double cell_m) {
  KernelOptions k;
  k.cell_m = cell_m;
  k.nodes_per_dimension = o.nodes_per_dimension;
  k.max_descent_evaluations = o.max_descent_evaluations;
  k.max_cells = o.max_kernel_cells;
  k.node_spacing_cells = o.node_spacing_cells;
  k.frame = ImpactFrame::ground;  // 001 3.5-3.7: the wind adds to the impact velocity
  return k;
}

/// The flyaway density integrated over map cells (s x s midpoints) in the box of offsets that can
/// reach the map from any of its cells, clipped to the density's support. The density is
/// normalised analytically (flyaway.hpp), so the mass outside the box is 1 minus the sum.
ImpactKernel flyaway_kernel(const Vehicle& v, const Wind& wind, const RiskMapOptions& o,
                            double cell, const GridGeometry& map) {
  FlyawayParams p;
  p.max_range_m = o.flyaway_max_range_m.value_or(0.5 * v.endurance_s * v.cruise_speed_mps);
  if (!(p.max_range_m > 0.0)) {
    throw InputError("vehicle '" + v.name +
                     "' has no endurance_s: give the risk map flyaway_max_range_m");
  }
  p.sigma_va_m = o.flyaway_sigma_va_m.value_or(0.1 * p.max_range_m);
  p.cruise_speed_mps = v.cruise_speed_mps;
  p.beta = o.flyaway_beta;
  p.wind_ne = WindModel::from_wind(wind).mean_velocity_ne();
  p.mass_kg = v.mass_kg;
  // 001 3.4: the flyaway ends in an uncontrolled glide at the mean glide ratio.
  const double ratio = v.descent.glide_ratio.mean();
  p.impact_speed_mps = v.descent.glide_speed_mps * std::hypot(1.0, 1.0 / ratio);
  p.impact_angle_rad = std::atan2(1.0, ratio);
  const FlyawayDensity density(p);
  const long reach = static_cast<long>(
      std::ceil(std::max(density.max_linear_radius_m(), 10.0 * p.sigma_va_m) / cell));
  const long rows = std::min(static_cast<long>(map.rows) - 1, reach);
  const long cols = std::min(static_cast<long>(map.cols) - 1, reach);
  GridGeometry g;
  g.cell_m = cell;
  g.rows = static_cast<std::size_t>(2 * rows + 1);
  g.cols = static_cast<std::size_t>(2 * cols + 1);
  g.north_m = (static_cast<double>(rows) + 0.5) * cell;
  g.west_m = -(static_cast<double>(cols) + 0.5) * cell;
  if (static_cast<double>(g.rows) * static_cast<double>(g.cols) >
      static_cast<double>(o.max_kernel_cells)) {
    throw InputError("flyaway kernel of " + g.describe() + " exceeds max_kernel_cells " +
                     std::to_string(o.max_kernel_cells) + "; use a larger map cell");
  }
  Grid<double> prob(g, 0.0), energy(g, 0.0), angle(g, 0.0), horizontal(g, 0.0), vertical(g, 0.0);
  const std::size_t s = o.flyaway_subsamples;
  const double sub = cell / static_cast<double>(s);
  const double e = 0.5 * p.mass_kg * p.impact_speed_mps * p.impact_speed_mps;
  // The near part is a product of a north and an east Gaussian, so its sum over a cell's s x s
  // sub-cells is the product of two sums of s terms: the same midpoint rule as evaluating
  // density() at every sub-cell (equal up to the rounding of exp(a) exp(b) against exp(a + b),
  // ~1e-16 relative), without an exp per sub-cell. The sub-cell north of row r, i and east of
  // column c, j are the row's and column's coordinate sums (cell_center's arithmetic).
  const double s2 = p.sigma_va_m * p.sigma_va_m;
  const auto gauss = [&](double x) { return std::exp(-0.5 * x * x / s2); };
  std::vector<double> north(g.rows * s), east(g.cols * s), near_row(g.rows), near_col(g.cols);
  for (std::size_t r = 0; r < g.rows; ++r) {
    const double centre = g.cell_center({r, 0}).x();
    near_row[r] = 0.0;
    for (std::size_t i = 0; i < s; ++i) {
      north[r * s + i] = centre + 0.5 * cell - (static_cast<double>(i) + 0.5) * sub;
      near_row[r] += gauss(north[r * s + i]);
    }
  }
  for (std::size_t c = 0; c < g.cols; ++c) {
    const double centre = g.cell_center({0, c}).y();
    near_col[c] = 0.0;
    for (std::size_t j = 0; j < s; ++j) {
      east[c * s + j] = centre - 0.5 * cell + (static_cast<double>(j) + 0.5) * sub;
      near_col[c] += gauss(east[c * s + j]);
    }
  }
  const double linear_scale = (1.0 - p.beta) / density.linear_part_integral();
  const double near_scale = p.beta / (2.0 * kPi * s2);
  const double horizontal_mps = p.impact_speed_mps * std::cos(p.impact_angle_rad);
  const double vertical_mps = p.impact_speed_mps * std::sin(p.impact_angle_rad);
  double total = 0.0;
  for (std::size_t r = 0; r < g.rows; ++r) {
    for (std::size_t c = 0; c < g.cols; ++c) {
      double linear = 0.0;
      for (std::size_t i = 0; i < s; ++i) {
        for (std::size_t j = 0; j < s; ++j)
          linear += density.linear_part(Vec2(north[r * s + i], east[c * s + j]));
      }
      const double m = (linear_scale * linear + near_scale * near_row[r] * near_col[c]) * sub * sub;
      if (!(m > 0.0))
        continue;
      prob(r, c) = m;
      energy(r, c) = e;
      angle(r, c) = p.impact_angle_rad;
      horizontal(r, c) = horizontal_mps;
      vertical(r, c) = vertical_mps;
      total += m;
    }
  }
  // The midpoint rule can overshoot the exact unit mass by its quadrature error when the box
  // holds the whole support; the lost mass is then zero, not negative.
  const double lost = std::clamp(1.0 - total, 0.0, 1.0);
  return ImpactKernel(std::move(prob), std::move(energy), std::move(angle), std::move(horizontal),
                      std::move(vertical), lost, 0.0);
}

std::optional<ImpactKernel> map_kernel_on(DescentEvent event, const Vehicle& v, const Wind& wind,
                                          const RiskMapOptions& o, const GridGeometry& map) {
  o.validate();
  v.validate();
  wind.validate();
  const double cell = map.cell_m;
  const DescentUncertainty u = map_uncertainty(v, o);
  const WindModel w = WindModel::from_wind(wind);
  const KernelOptions k = kernel_options(o, cell);
  const double m = v.mass_kg;
  switch (event) {
    case DescentEvent::ballistic: {
      const BallisticDescent model(
          {m, v.descent.frontal_area_m2, o.air_density_kgpm3, o.gravity_mps2});
      return build_kernel(model, u, w, k);
    }
    case DescentEvent::glide: {
      const GlideDescent model({m, v.descent.glide_speed_mps});
      return build_kernel(model, u, w, k);
    }
    case DescentEvent::parachute: {
      if (!(v.descent.parachute_area_m2 > 0.0))
        return std::nullopt;
      const ParachuteDescent model({m, v.descent.frontal_area_m2, v.descent.parachute_area_m2,
                                    v.descent.parachute_deploy_delay_s, o.air_density_kgpm3,
                                    o.gravity_mps2});
      return build_kernel(model, u, w, k);
    }
    case DescentEvent::flyaway:
      return flyaway_kernel(v, wind, o, cell, map);
  }
  return std::nullopt;
}

EventMap empty_event(DescentEvent e, double rate, const GridGeometry& g) {
  EventMap m;
  m.event = e;
  m.rate_per_h = rate;
  m.risk_per_h = m.p_impact = m.expected_energy_j = m.expected_sheltering = m.p_fatality =
      m.lost_mass = Grid<double>(g, 0.0);
  return m;
}

/// Per-cell eq 8 and eq 2 from the expectation sums of one cell.
struct CellSums {
  double p_impact = 0.0;    // sum PDF D A_exp
  double on_map = 0.0;      // sum PDF over cells on the map
  double energy = 0.0;      // sum PDF E over cells on the map
  double sheltering = 0.0;  // sum PDF S over cells on the map
};

void finish_cell(EventMap& m, std::size_t i, const CellSums& s, double kernel_mass,
                 double kernel_lost, const FatalityModel& fatality) {
  // Sums come from an FFT whose absolute round-off is ~1e-15 of the kernel mass: a cell whose
  // on-map mass is below 1e-12 of it has no kernel on the map, and the non-negative sums are
  // not allowed to turn negative by that round-off.
  const double p_impact = std::max(0.0, s.p_impact);
  double energy = 0.0, sheltering = 0.0, pf = 0.0;
  if (s.on_map > 1e-12 * kernel_mass) {
    energy = std::max(0.0, s.energy / s.on_map);
    sheltering = std::clamp(s.sheltering / s.on_map, 0.0, 10.0);
    pf = fatality.probability(energy, sheltering);
  }
  m.p_impact.values()[i] = p_impact;
  m.expected_energy_j.values()[i] = energy;
  m.expected_sheltering.values()[i] = sheltering;
  m.p_fatality.values()[i] = pf;
  m.risk_per_h.values()[i] = m.rate_per_h * p_impact * pf;
  m.lost_mass.values()[i] =
      std::clamp(kernel_lost + std::max(0.0, kernel_mass - std::max(0.0, s.on_map)), 0.0, 1.0);
}

/// True when a kernel field is the same on every cell with probability (flyaway's energy and
/// angle): its weighted correlation is then the constant times the plain one.
std::optional<double> constant_field(const ImpactKernel& k, const Grid<double>& field) {
  std::optional<double> value;
  for (std::size_t i = 0; i < field.size(); ++i) {
    if (!(k.probability().values()[i] > 0.0))
      continue;
    if (!value)
      value = field.values()[i];
    else if (field.values()[i] != *value)
      return std::nullopt;
  }
  return value;
}

/// Summed-area table of a kernel field: the sum over any rectangle of kernel cells in O(1).
/// The indicator layer of "on the map" correlated with a kernel is such a rectangle sum (the
/// kernel cells that land on the map), so it needs no transform and carries no FFT round-off.
class KernelRectangleSums {
 public:
  KernelRectangleSums(const Grid<double>& k, const std::function<double(std::size_t)>& value)
      : cols_(k.cols() + 1), sums_((k.rows() + 1) * (k.cols() + 1), 0.0) {
    for (std::size_t a = 0; a < k.rows(); ++a) {
      for (std::size_t b = 0; b < k.cols(); ++b) {
        sums_[(a + 1) * cols_ + b + 1] = value(a * k.cols() + b) + sums_[a * cols_ + b + 1] +
                                         sums_[(a + 1) * cols_ + b] - sums_[a * cols_ + b];
      }
    }
  }
  /// Sum over kernel rows [a0, a1) and columns [b0, b1).
  double sum(std::size_t a0, std::size_t a1, std::size_t b0, std::size_t b1) const {
    if (a0 >= a1 || b0 >= b1)
      return 0.0;
    return sums_[a1 * cols_ + b1] - sums_[a0 * cols_ + b1] - sums_[a1 * cols_ + b0] +
           sums_[a0 * cols_ + b0];
  }

 private:
  std::size_t cols_;
  std::vector<double> sums_;
};

/// Kernel index range [first, last) that lands on [0, n) from map index i with offset o.
std::pair<std::size_t, std::size_t> on_map_range(long i, long o, long kernel_n, long n) {
  const long first = std::clamp(-i - o, 0L, kernel_n);
  const long last = std::clamp(n - i - o, 0L, kernel_n);
  return {static_cast<std::size_t>(first), static_cast<std::size_t>(std::max(first, last))};
}

/// The layer spectra of one layer window and transform size, shared by the events whose
/// kernels need that size (fft_size_for): the density and sheltering layers are transformed once
/// per size, not once per event. Computed by the first event that asks, under `once`; const
/// afterwards.
struct SharedSpectra {
  GridGeometry geometry;
  FftSize size;
  std::once_flag once;
  std::unique_ptr<FftCorrelator> correlator;
  FftCorrelator::Spectrum density;
  std::optional<FftCorrelator::Spectrum> sheltering;
};

/// SharedSpectra by layer geometry and transform size, handed out under a lock.
class SpectraCache {
 public:
  const SharedSpectra& get(const Layers& layers, const FftSize& size) {
    SharedSpectra* entry = nullptr;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (const auto& e : entries_) {
        if (e->size.rows == size.rows && e->size.cols == size.cols &&
            e->geometry.same_as(layers.geometry()))
          entry = e.get();
      }
      if (!entry) {
        entries_.push_back(std::make_unique<SharedSpectra>());
        entry = entries_.back().get();
        entry->geometry = layers.geometry();
        entry->size = size;
      }
    }
    std::call_once(entry->once, [&] {
      entry->correlator = std::make_unique<FftCorrelator>(layers.geometry(), size);
      entry->density = entry->correlator->layer_spectrum(layers.population_ppm2);
      if (layers.sheltering)
        entry->sheltering = entry->correlator->layer_spectrum(*layers.sheltering);
    });
    return *entry;
  }

 private:
  std::mutex mutex_;
  std::vector<std::unique_ptr<SharedSpectra>> entries_;
};

/// One event's maps on the output window `out` of a map of `map` geometry, from `local`: the
/// layers on a window `at` of the map that holds `out` and every map cell the kernel reaches from
/// it (its halo). The correlations run on the local window (its cells beyond are zero, as the
/// map's are beyond the map); the on-map masses are rectangle sums over the whole map. With the
/// whole map as both windows this is the untiled map; any other choice gives the same sums up to
/// FFT round-off (overlap-save).
void fft_event(EventMap& m, const ImpactKernel& k, const Layers& local, const GridWindow& at,
               const GridWindow& out, const GridGeometry& map, const ExposedAreaModel& area,
               const FatalityModel& fatality, const RiskMapOptions& o, SpectraCache& cache) {
  const GridGeometry& g = local.geometry();
  const SharedSpectra& shared = cache.get(local, fft_size_for(g, k.geometry()));
  const FftCorrelator& corr = *shared.correlator;
  const Grid<double>& p = k.probability();
  const auto& pv = p.values();
  const auto angle_const = constant_field(k, k.mean_angle_rad());
  const auto spectrum_p = corr.kernel_spectrum(p);
  const auto& density = shared.density;
  // eq 7: sum PDF D A_exp(theta); a constant angle factors out.
  Grid<double> p_impact(g, 0.0);
  double area_factor = 1.0;
  if (angle_const) {
    p_impact = corr.correlate(density, spectrum_p);
    area_factor = area.area_m2(*angle_const);
  } else {
    Grid<double> pa(p.geometry(), 0.0);
    for (std::size_t i = 0; i < pa.size(); ++i) {
      if (pv[i] > 0.0)
        pa.values()[i] = pv[i] * area.area_m2(k.mean_angle_rad().values()[i]);
    }
    p_impact = corr.correlate(density, corr.kernel_spectrum(pa));
  }
  // eq 10 numerator: sum PDF S over the map.
  std::optional<Grid<double>> shelter;
  if (shared.sheltering)
    shelter = corr.correlate(*shared.sheltering, spectrum_p);
  // On-map mass and eq 9's numerator as rectangle sums of the kernel.
  const KernelRectangleSums mass_sums(p, [&](std::size_t i) { return pv[i]; });
  const KernelRectangleSums energy_sums(
      p, [&](std::size_t i) { return pv[i] > 0.0 ? pv[i] * k.mean_energy_j().values()[i] : 0.0; });
  const KernelOffsets off = kernel_offsets(k.geometry(), g.cell_m);
  const long kr = static_cast<long>(p.rows()), kc = static_cast<long>(p.cols());
  const double mass = k.mass();
  for (std::size_t r = 0; r < out.rows; ++r) {
    const std::size_t map_r = out.row + r;
    const auto [a0, a1] =
        on_map_range(static_cast<long>(map_r), off.first_row, kr, static_cast<long>(map.rows));
    for (std::size_t c = 0; c < out.cols; ++c) {
      const std::size_t map_c = out.col + c;
      const auto [b0, b1] =
          on_map_range(static_cast<long>(map_c), off.first_col, kc, static_cast<long>(map.cols));
      const std::size_t local_i = (map_r - at.row) * g.cols + (map_c - at.col);
      CellSums s;
      s.p_impact = area_factor * p_impact.values()[local_i];
      s.on_map = mass_sums.sum(a0, a1, b0, b1);
      s.energy = energy_sums.sum(a0, a1, b0, b1);
      s.sheltering = shelter ? shelter->values()[local_i] : o.sheltering_without_layer * s.on_map;
      finish_cell(m, r * out.cols + c, s, mass, k.lost_mass(), fatality);
    }
  }
}

void direct_event(EventMap& m, const ImpactKernel& k, const Layers& layers,
                  const ExposedAreaModel& area, const FatalityModel& fatality,
                  const RiskMapOptions& o, const std::vector<CellIndex>& cells,
                  const std::function<void()>& tick) {
  const GridGeometry& g = layers.geometry();
  for (const CellIndex& c : cells) {
    const CasualtyExpectation001 e = casualty_expectation_001(k, g.cell_center(c), layers, area,
                                                              fatality, o.sheltering_without_layer);
    const std::size_t i = c.row * g.cols + c.col;
    m.p_impact.values()[i] = e.p_impact;
    m.expected_energy_j.values()[i] = e.expected_energy_j;
    m.expected_sheltering.values()[i] = e.expected_sheltering;
    m.p_fatality.values()[i] = e.p_fatality;
    m.risk_per_h.values()[i] = m.rate_per_h * e.p_casualty;
    m.lost_mass.values()[i] = std::clamp(k.lost_mass() + e.mass_off_map, 0.0, 1.0);
    if (tick)
      tick();
  }
}

void update_stats(MapStats& s, double v, std::size_t n) {
  if (n == 0) {
    s.min = s.max = v;
  } else {
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
  }
  s.mean += v;
}

/// Runs job(0..n-1) on up to `threads` threads (0: one per core), the largest jobs first
/// (flyaway, glide, parachute, ballistic: the order of their kernel sizes), through the
/// project's one parallel loop (core/parallel.hpp).
void run_parallel(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& job) {
  constexpr std::size_t kLargestFirst[] = {3, 1, 2, 0};
  parallel_for(n, threads, [&](std::size_t i) { job(n == 4 ? kLargestFirst[i] : i); });
}

enum class Method { fft, direct };

// Map grids held at once per map cell: 5 resampled layers, the no-fly and obstacle masks, 7 per
// event (risk, p_impact, energy, sheltering, p_fatality, lost mass, one temporary) and the total,
// blocked and final maps, as doubles: the floor below which no map can be computed.
constexpr double kMapGridsPerCell = 5 + 2 + 7 * 4 + 3;
// One event's FFT correlation per padded cell: two real buffers and up to four half spectra
// (kernel, density, kernel x area, sheltering) of complex doubles, i.e. 2 x 8 + 4 x 8 bytes.
constexpr double kFftBytesPerPaddedCell = 48.0;
// Peak memory per map cell of a whole map, measured (peak resident size of `mission-planner map`
// on coastal_town at 2, 1 and 0.5 m cells: 597 MB for 250000 cells, 2.18 GB for 1e6, 6.4 GB for
// 4e6, i.e. 2.4, 2.2 and 1.6 kB per cell). More than the grids above, because the flyaway kernel
// spans twice the map in each direction (4 map sizes, 9 padded) and kernels shrink in metres but
// not in cells with the map cell. 2.6 kB is the largest measured value plus 8%.
constexpr double kMeasuredBytesPerMapCell = 2600.0;

// The event's kernel; a kernel too large for max_kernel_cells is refused naming the cell's source.
std::optional<ImpactKernel> kernel_named(DescentEvent event, const Vehicle& v, const Wind& wind,
                                         const RiskMapOptions& o, const GridGeometry& g) {
  try {
    return map_kernel_on(event, v, wind, o, g);
  } catch (const InputError& e) {
    throw InputError(o.cell_m_source + " = " + format_exact(g.cell_m) + ": the " +
                     std::string(to_string(event)) +
                     " kernel (its extent follows the wind and "
                     "the altitude): " +
                     e.what());
  }
}

unsigned parallel_events(unsigned threads) {
  return std::min(resolve_threads(threads), 4u);
}

std::string cell_text(const RiskMapOptions& o, const GridGeometry& src) {
  return format_exact(o.cell_m > 0.0 ? o.cell_m : src.cell_m) +
         (o.cell_m > 0.0 ? std::string() : " (the population layer's cell)");
}

// The event's FFT with its actual kernel, all events at once, against the budget.
void require_fft_memory(const RiskMapOptions& o, const GridGeometry& g, const GridGeometry& kernel,
                        DescentEvent event) {
  const double padded =
      (double(g.rows) + double(kernel.rows)) * (double(g.cols) + double(kernel.cols));
  const double bytes = double(g.size()) * kMapGridsPerCell * 8.0 +
                       double(parallel_events(o.threads)) * kFftBytesPerPaddedCell * padded;
  o.memory.require(bytes,
                   o.cell_m_source + " with the " + std::string(to_string(event)) + " kernel of " +
                       std::to_string(kernel.rows) + " x " + std::to_string(kernel.cols) + " cells",
                   format_exact(g.cell_m));
}

RiskMap compute(const Layers& in, const Vehicle& v, const Wind& wind, const FailureRates& rates,
                const RiskMapOptions& o, Method method,
                const std::optional<std::vector<CellIndex>>& only,
                const RiskMapProgress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  o.validate();
  v.validate();
  wind.validate();
  validate_rates(rates);
  in.validate();
  o.memory.require(risk_map_bytes(in.geometry(), o.cell_m, parallel_events(o.threads)),
                   o.cell_m_source, cell_text(o, in.geometry()));
  RiskMap map;
  map.flight_altitude_m = o.altitude_m.mean();
  MapLayers ml = map_layers(in, o.cell_m, map.flight_altitude_m);
  map.layers = std::move(ml.layers);
  map.geometry = map.layers.geometry();
  const GridGeometry& g = map.geometry;
  std::vector<CellIndex> cells;
  if (method == Method::direct) {
    if (only) {
      for (const CellIndex& c : *only) {
        if (c.row >= g.rows || c.col >= g.cols) {
          throw InputError("risk map cell (" + std::to_string(c.row) + ", " +
                           std::to_string(c.col) + ") is outside " + g.describe());
        }
      }
      cells = *only;
    } else {
      for (std::size_t r = 0; r < g.rows; ++r)
        for (std::size_t c = 0; c < g.cols; ++c)
          cells.push_back({r, c});
    }
  }
  const ExposedArea001 area(v.descent.characteristic_radius_m, o.person);
  const Fatality001 fatality(o.fatality);
  const std::size_t total = method == Method::fft ? kMapEvents.size() : 4 * cells.size();
  std::size_t done = 0;
  std::mutex progress_mutex;
  const auto advance = [&](std::size_t items) {
    std::lock_guard<std::mutex> lock(progress_mutex);
    done += items;
    if (progress)
      progress(done, total);
  };
  SpectraCache spectra;
  const auto run_event = [&](std::size_t e) {
    const DescentEvent event = kMapEvents[e];
    EventMap& m = map.events[e];
    m = empty_event(event, failure_rate_per_h(rates, event), g);
    const auto kernel = kernel_named(event, v, wind, o, g);
    if (!kernel) {
      m.modelled = false;
      advance(method == Method::fft ? 1 : cells.size());
      return;
    }
    if (method == Method::fft)
      require_fft_memory(o, g, kernel->geometry(), event);
    m.kernel_mass = kernel->mass();
    m.kernel_rows = kernel->geometry().rows;
    m.kernel_cols = kernel->geometry().cols;
    if (method == Method::fft) {
      const GridWindow whole = whole_window(g);
      fft_event(m, *kernel, map.layers, whole, whole, g, area, fatality, o, spectra);
      advance(1);
    } else {
      direct_event(m, *kernel, map.layers, area, fatality, o, cells, [&] { advance(1); });
    }
  };
  run_parallel(kMapEvents.size(), o.threads, run_event);
  map.total_per_h = Grid<double>(g, 0.0);
  map.blocked = Grid<double>(g, 0.0);
  map.final_per_h = Grid<double>(g, 0.0);
  for (std::size_t i = 0; i < g.size(); ++i) {
    double sum = 0.0;
    for (const EventMap& m : map.events)
      sum += m.risk_per_h.values()[i];  // eq 13
    map.total_per_h.values()[i] = sum;
    const bool blocked = ml.no_fly.values()[i] > 0.5 || ml.obstacle.values()[i] > 0.5;
    map.blocked.values()[i] = blocked ? 1.0 : 0.0;
    map.final_per_h.values()[i] = blocked ? -1.0 : sum;  // eq 12
  }
  map.summary = summarize_risk_map(map, o.threshold_per_h);
  map.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return map;
}

// ---------------------------------------------------------------------------------------------
// Tiled maps.

/// The map cells a kernel reaches from a window, with the window itself, clipped to the map.
GridWindow reach_window(const GridWindow& out, const KernelOffsets& o, std::size_t kr,
                        std::size_t kc, const GridGeometry& map) {
  const auto axis = [](std::size_t first, std::size_t count, long offset, std::size_t k,
                       std::size_t n, std::size_t& lo, std::size_t& len) {
    const long a = std::min(static_cast<long>(first), static_cast<long>(first) + offset);
    const long b =
        std::max(static_cast<long>(first + count) - 1,
                 static_cast<long>(first + count) - 1 + offset + static_cast<long>(k) - 1);
    const long l = std::clamp(a, 0L, static_cast<long>(n) - 1);
    const long h = std::clamp(b, 0L, static_cast<long>(n) - 1);
    lo = static_cast<std::size_t>(l);
    len = static_cast<std::size_t>(h - l + 1);
  };
  GridWindow w;
  axis(out.row, out.rows, o.first_row, kr, map.rows, w.row, w.rows);
  axis(out.col, out.cols, o.first_col, kc, map.cols, w.col, w.cols);
  return w;
}

GridWindow union_window(const GridWindow& a, const GridWindow& b) {
  GridWindow w;
  w.row = std::min(a.row, b.row);
  w.col = std::min(a.col, b.col);
  w.rows = std::max(a.row + a.rows, b.row + b.rows) - w.row;
  w.cols = std::max(a.col + a.cols, b.col + b.cols) - w.col;
  return w;
}

}  // namespace

RiskMapSummaryAccumulator::RiskMapSummaryAccumulator(double threshold) {
  require_positive(threshold, "risk map threshold_per_h");
  s_.threshold_per_h = threshold;
}

void RiskMapSummaryAccumulator::add_cell(bool blocked, bool no_fly,
                                         const std::array<double, 4>& risk_per_h,
                                         const std::array<double, 4>& lost_mass,
                                         double total_per_h) {
  ++s_.cells;
  if (blocked) {
    if (no_fly)
      ++s_.no_fly_cells;
    else
      ++s_.obstacle_cells;
    return;
  }
  for (std::size_t e = 0; e < 4; ++e) {
    update_stats(s_.events[e], risk_per_h[e], s_.flyable_cells);
    s_.mean_lost_mass[e] += lost_mass[e];
  }
  update_stats(s_.final, total_per_h, s_.flyable_cells);
  if (total_per_h < s_.threshold_per_h)
    ++below_;
  ++s_.flyable_cells;
}

void RiskMapSummaryAccumulator::add(const RiskMapTile& t) {
  for (std::size_t i = 0; i < t.final_per_h.size(); ++i) {
    std::array<double, 4> risk{}, lost{};
    for (std::size_t e = 0; e < 4; ++e) {
      risk[e] = t.risk_per_h[e].values()[i];
      lost[e] = t.lost_mass[e].values()[i];
    }
    const bool blocked = t.final_per_h.values()[i] < 0.0;  // eq 12's -1
    add_cell(blocked, t.no_fly.values()[i] > 0.5, risk, lost, t.total_per_h.values()[i]);
  }
}

void RiskMapSummaryAccumulator::add(const RiskMap& map) {
  for (std::size_t i = 0; i < map.geometry.size(); ++i) {
    std::array<double, 4> risk{}, lost{};
    for (std::size_t e = 0; e < 4; ++e) {
      risk[e] = map.events[e].risk_per_h.values()[i];
      lost[e] = map.events[e].lost_mass.values()[i];
    }
    add_cell(map.blocked.values()[i] > 0.5,
             map.layers.no_fly && map.layers.no_fly->values()[i] > 0.5, risk, lost,
             map.total_per_h.values()[i]);
  }
}

RiskMapSummary RiskMapSummaryAccumulator::summary() const {
  RiskMapSummary s = s_;
  if (s.flyable_cells > 0) {
    const double n = static_cast<double>(s.flyable_cells);
    for (std::size_t e = 0; e < 4; ++e) {
      s.events[e].mean /= n;
      s.mean_lost_mass[e] /= n;
    }
    s.final.mean /= n;
    s.share_below_threshold = static_cast<double>(below_) / n;
  }
  return s;
}

void RiskMapLayerSource::validate() const {
  geometry.validate();
  if (!read)
    throw InputError("tiled risk map: the layer source has no reader");
}

double tiled_risk_map_bytes(std::size_t tile_cells, const std::array<std::size_t, 4>& halo,
                            unsigned parallel) {
  const double t = static_cast<double>(tile_cells);
  const double h_max = static_cast<double>(*std::max_element(halo.begin(), halo.end()));
  // The layer window read: 5 layers (population, sheltering, obstacles, terrain, no-fly).
  const double window = (t + 2.0 * h_max) * (t + 2.0 * h_max) * 5.0 * 8.0;
  // Per event in flight: its layer slice (2 layers) and two local correlations on (t + 2h)^2,
  // the FFT buffers on the circular size (at most t + 3h per axis), 7 output grids on t^2.
  std::vector<double> per_event;
  for (std::size_t e = 0; e < 4; ++e) {
    const double h = static_cast<double>(halo[e]);
    const double local = (t + 2.0 * h) * (t + 2.0 * h);
    per_event.push_back(local * 4.0 * 8.0 + (t + 3.0 * h) * (t + 3.0 * h) * kFftBytesPerPaddedCell +
                        t * t * 7.0 * 8.0);
  }
  std::sort(per_event.rbegin(), per_event.rend());
  double events = 0.0;
  for (std::size_t e = 0; e < std::clamp(parallel, 1u, 4u); ++e)
    events += per_event[e];
  // The tile handed to the sink (4 events, total, final) and its blocked mask.
  return window + events + t * t * 7.0 * 8.0;
}

TiledRiskMap compute_risk_map_tiled(const RiskMapLayerSource& source, const Vehicle& v,
                                    const Wind& wind, const FailureRates& rates,
                                    const RiskMapOptions& o, std::size_t tile_cells,
                                    const RiskMapTileSink& sink,
                                    const std::string& tile_cells_source,
                                    const RiskMapProgress& progress,
                                    const RiskMapTileFilter& filter) {
  const auto t0 = std::chrono::steady_clock::now();
  o.validate();
  v.validate();
  wind.validate();
  validate_rates(rates);
  source.validate();
  const GridGeometry& g = source.geometry;
  if (o.cell_m > 0.0 && !(std::abs(o.cell_m - g.cell_m) <= 1e-9 * g.cell_m)) {
    throw InputError(o.cell_m_source + " = " + format_exact(o.cell_m) +
                     ": a tiled map is computed on the layers' cell of " + format_exact(g.cell_m) +
                     " m (resample the layers first)");
  }
  TiledRiskMap result;
  result.geometry = g;
  result.flight_altitude_m = o.altitude_m.mean();
  const double h = result.flight_altitude_m;
  // Kernels once for the whole map (the flyaway kernel's box follows the whole map).
  std::array<std::optional<ImpactKernel>, 4> kernels;
  std::array<KernelOffsets, 4> offsets{};
  run_parallel(kMapEvents.size(), o.threads,
               [&](std::size_t e) { kernels[e] = kernel_named(kMapEvents[e], v, wind, o, g); });
  for (std::size_t e = 0; e < 4; ++e) {
    result.modelled[e] = kernels[e].has_value();
    if (!kernels[e])
      continue;
    const GridGeometry& k = kernels[e]->geometry();
    offsets[e] = kernel_offsets(k, g.cell_m);
    result.kernel_rows[e] = k.rows;
    result.kernel_cols[e] = k.cols;
    const long far_r = std::max(std::abs(offsets[e].first_row),
                                std::abs(offsets[e].first_row + static_cast<long>(k.rows) - 1));
    const long far_c = std::max(std::abs(offsets[e].first_col),
                                std::abs(offsets[e].first_col + static_cast<long>(k.cols) - 1));
    result.halo_cells[e] = static_cast<std::size_t>(std::max(far_r, far_c));
  }
  const unsigned parallel = parallel_events(o.threads);
  const std::size_t whole_side = std::max(g.rows, g.cols);
  if (tile_cells == 0) {
    tile_cells = whole_side;
    while (tiled_risk_map_bytes(tile_cells, result.halo_cells, parallel) >
               static_cast<double>(o.memory.bytes) &&
           tile_cells > 256) {
      tile_cells = tile_cells > 512 ? (tile_cells - 1) / 256 * 256 : 256;
      if (tile_cells == whole_side)
        tile_cells -= 256;
    }
  }
  tile_cells = std::min(tile_cells, whole_side);
  result.tile_cells = tile_cells;
  result.estimated_bytes = tiled_risk_map_bytes(tile_cells, result.halo_cells, parallel);
  o.memory.require(
      result.estimated_bytes,
      tile_cells_source + " (tiles with halos of up to " +
          std::to_string(*std::max_element(result.halo_cells.begin(), result.halo_cells.end())) +
          " cells for the kernels)",
      std::to_string(tile_cells));
  const ExposedArea001 area(v.descent.characteristic_radius_m, o.person);
  const Fatality001 fatality(o.fatality);
  const std::size_t tile_rows = (g.rows + tile_cells - 1) / tile_cells;
  const std::size_t tile_cols = (g.cols + tile_cells - 1) / tile_cells;
  result.tiles = tile_rows * tile_cols;
  RiskMapSummaryAccumulator summary(o.threshold_per_h);
  std::size_t done = 0;
  for (std::size_t tr = 0; tr < tile_rows; ++tr) {
    for (std::size_t tc = 0; tc < tile_cols; ++tc) {
      if (filter && !filter(tr * tile_cols + tc))
        continue;
      GridWindow out;
      out.row = tr * tile_cells;
      out.col = tc * tile_cells;
      out.rows = std::min(tile_cells, g.rows - out.row);
      out.cols = std::min(tile_cells, g.cols - out.col);
      // Each event's halo window, and their union, read once.
      std::array<GridWindow, 4> at;
      GridWindow all = out;
      for (std::size_t e = 0; e < 4; ++e) {
        if (!kernels[e])
          continue;
        at[e] = reach_window(out, offsets[e], kernels[e]->geometry().rows,
                             kernels[e]->geometry().cols, g);
        all = union_window(all, at[e]);
      }
      const Layers read = source.read(all);
      if (!read.geometry().same_as(window_geometry(g, all))) {
        throw InputError("tiled risk map: the layer source returned " + read.geometry().describe() +
                         " for the window " + window_geometry(g, all).describe());
      }
      read.validate();
      const GridGeometry tile_geometry = window_geometry(g, out);
      std::array<EventMap, 4> maps;
      SpectraCache spectra;
      run_parallel(kMapEvents.size(), o.threads, [&](std::size_t e) {
        const DescentEvent event = kMapEvents[e];
        maps[e] = empty_event(event, failure_rate_per_h(rates, event), tile_geometry);
        if (!kernels[e]) {
          maps[e].modelled = false;
          return;
        }
        const bool same = at[e] == all;
        // at[e] lies inside `all`: its window of the cells read.
        const GridWindow in_read{at[e].row - all.row, at[e].col - all.col, at[e].rows, at[e].cols};
        const Layers local = same ? Layers() : slice(read, in_read);
        fft_event(maps[e], *kernels[e], same ? read : local, at[e], out, g, area, fatality, o,
                  spectra);
      });
      RiskMapTile tile;
      tile.window = out;
      tile.total_per_h = Grid<double>(tile_geometry, 0.0);
      tile.final_per_h = Grid<double>(tile_geometry, 0.0);
      tile.no_fly = Grid<double>(tile_geometry, 0.0);
      for (std::size_t r = 0; r < out.rows; ++r) {
        for (std::size_t c = 0; c < out.cols; ++c) {
          const std::size_t i = r * out.cols + c;
          const std::size_t j = (out.row + r - all.row) * all.cols + (out.col + c - all.col);
          double sum = 0.0;
          for (std::size_t e = 0; e < 4; ++e)
            sum += maps[e].risk_per_h.values()[i];  // eq 13
          // Eq 12 on the map cells (map_layers with the layers on the map cell).
          const bool no_fly = read.no_fly && read.no_fly->values()[j] > 0.5;
          const double top = (read.obstacle_height_m ? read.obstacle_height_m->values()[j] : 0.0) +
                             (read.terrain_height_m ? read.terrain_height_m->values()[j] : 0.0);
          const bool obstacle = read.obstacle_height_m && top >= h;
          const bool blocked = no_fly || obstacle;
          tile.total_per_h.values()[i] = sum;
          tile.final_per_h.values()[i] = blocked ? -1.0 : sum;
          tile.no_fly.values()[i] = no_fly ? 1.0 : 0.0;
        }
      }
      for (std::size_t e = 0; e < 4; ++e) {
        tile.risk_per_h[e] = std::move(maps[e].risk_per_h);
        tile.lost_mass[e] = std::move(maps[e].lost_mass);
      }
      summary.add(tile);
      if (sink)
        sink(tile);
      ++done;
      if (progress)
        progress(done, result.tiles);
    }
  }
  result.summary = summary.summary();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

namespace {}  // namespace

double risk_map_bytes(const GridGeometry& layers, double cell_m, unsigned parallel) {
  const double cell = cell_m > 0.0 ? cell_m : layers.cell_m;
  const double rows = std::ceil(layers.cell_m * double(layers.rows) / cell);
  const double cols = std::ceil(layers.cell_m * double(layers.cols) / cell);
  // Resampling also holds one source-rows x map-cols pass per layer.
  const double resample = double(layers.rows) * cols * 8.0;
  const double cells = rows * cols;
  // The measured peak holds up to 4 events in flight; fewer threads need less FFT memory.
  const double fft_saved =
      double(4u - std::clamp(parallel, 1u, 4u)) * kFftBytesPerPaddedCell * cells;
  return cells * kMeasuredBytesPerMapCell - fft_saved + resample;
}

std::optional<ImpactKernel> risk_map_kernel(DescentEvent event, const Vehicle& vehicle,
                                            const Wind& wind, const RiskMapOptions& options,
                                            const GridGeometry& map) {
  map.validate();
  return map_kernel_on(event, vehicle, wind, options, map);
}

RiskMapSummary summarize_risk_map(const RiskMap& map, double threshold_per_h) {
  RiskMapSummaryAccumulator summary(threshold_per_h);
  summary.add(map);
  return summary.summary();
}

RiskMap compute_risk_map(const Layers& layers, const Vehicle& vehicle, const Wind& wind,
                         const FailureRates& rates, const RiskMapOptions& options,
                         const RiskMapProgress& progress) {
  return compute(layers, vehicle, wind, rates, options, Method::fft, std::nullopt, progress);
}

RiskMap compute_risk_map_direct(const Layers& layers, const Vehicle& vehicle, const Wind& wind,
                                const FailureRates& rates, const RiskMapOptions& options,
                                const std::optional<std::vector<CellIndex>>& cells,
                                const RiskMapProgress& progress) {
  return compute(layers, vehicle, wind, rates, options, Method::direct, cells, progress);
}

}  // namespace riskplan
