#include "riskplan/risk/evaluators/path_pof.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <tuple>
#include <utility>

#include "riskplan/core/atmosphere.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/core/parallel.hpp"
#include "riskplan/risk/descent/ballistic.hpp"
#include "riskplan/risk/descent/descent.hpp"
#include "riskplan/risk/descent/flyaway.hpp"
#include "riskplan/risk/descent/uncertainty.hpp"
#include "riskplan/risk/descent/wind_model.hpp"
#include "riskplan/risk/harm/fatality.hpp"

namespace riskplan {
namespace {

constexpr std::array<DescentEvent, 4> kEvents{DescentEvent::ballistic, DescentEvent::glide,
                                              DescentEvent::parachute, DescentEvent::flyaway};
constexpr double kSecondsPerHour = 3600.0;

std::string short_number(double value) {
  std::ostringstream out;
  out.precision(3);
  out << value;
  return out.str();
}

std::string event_name(DescentEvent e) {
  return std::string(to_string(e));
}

void pof_require_positive(double value, const std::string& field) {
  if (!(std::isfinite(value) && value > 0.0))
    throw InputError("path POF: " + field + " must be > 0, got " + format_exact(value));
}

double rate_per_h(const FailureRates& rates, DescentEvent e) {
  const double r = failure_rate_per_h(rates, e);
  if (!(std::isfinite(r) && r >= 0.0)) {
    throw InputError("path POF: failure rate of the " + event_name(e) +
                     " event must be >= 0 per flight hour, got " + format_exact(r));
  }
  return r;
}

// One path sample: the state at the midpoint of a stretch and the flight time it stands for.
struct PathSample {
  State state;
  double duration_s = 0.0;
  double altitude_agl_m = 0.0;
};

std::vector<PathSample> sample_path(const Trajectory& trajectory, const Layers& layers,
                                    double spacing_m) {
  std::vector<PathSample> out;
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    const Primitive& p = trajectory.primitives()[k];
    const double dt = p.duration_s;
    const State s0 = trajectory.primitive_start(k);
    const double length = std::abs(trajectory.primitive_start(k + 1).distance_m - s0.distance_m);
    const double pieces = std::max(1.0, std::ceil(length / spacing_m - 1e-9));
    if (pieces > 1e7)
      throw InputError("path POF: more than 10^7 samples on primitive " + std::to_string(k));
    const auto n = static_cast<std::size_t>(pieces);
    for (std::size_t i = 0; i < n; ++i) {
      PathSample s;
      s.duration_s = dt / static_cast<double>(n);
      s.state = trajectory.state_in_primitive(k, (static_cast<double>(i) + 0.5) * s.duration_s);
      const auto terrain = layers.terrain_at(s.state.position_ne());
      if (!terrain) {
        throw InputError(
            "path POF: the trajectory leaves the map at t = " + format_exact(s.state.time_s) +
            " s (north " + format_exact(s.state.position_ne().x()) + " m, east " +
            format_exact(s.state.position_ne().y()) + " m)");
      }
      s.altitude_agl_m = s.state.altitude_m() - *terrain;
      if (s.altitude_agl_m < -1e-6) {
        throw InputError("path POF: the trajectory is " + format_exact(-s.altitude_agl_m) +
                         " m below the terrain at t = " + format_exact(s.state.time_s) + " s");
      }
      s.altitude_agl_m = std::max(0.0, s.altitude_agl_m);
      out.push_back(s);
    }
  }
  return out;
}

// Exposed people per m^2 at an event's resolution, and the factor still to apply.
struct ExposedPopulation {
  Grid<double> density;
  double factor = 1.0;
};

ExposedPopulation exposed_population(const Layers& layers, const PofEventOptions& e,
                                     PofSheltering sheltering) {
  ExposedPopulation out;
  const Grid<double>* source = &layers.population_ppm2;
  Grid<double> sheltered;
  if (sheltering == PofSheltering::layer && layers.sheltering) {
    sheltered = layers.population_ppm2;
    const auto& s = layers.sheltering->values();
    auto& v = sheltered.values();
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!(s[i] >= 0.0 && s[i] <= 10.0)) {
        throw InputError("path POF: sheltering layer value " + format_exact(s[i]) +
                         " outside [0, 10] in cell " + std::to_string(i));
      }
      v[i] *= 1.0 - s[i] / 10.0;
    }
    source = &sheltered;
  } else {
    out.factor = e.exposure_factor;
  }
  const double cell = source->geometry().cell_m;
  out.density = e.population_cell_m > cell * (1.0 + 1e-9)
                    ? resample_density(*source, e.population_cell_m)
                    : *source;
  return out;
}

// A kernel cell (or sub-point) relative to the event: where, how likely, how lethal.
struct KernelPoint {
  Vec2 offset_ne;
  double probability = 0.0;
  double lethal = 0.0;  // probability x P(fatal | hit)
};

struct CompactKernel {
  std::vector<KernelPoint> points;
  double lost_mass = 0.0;  // outside the kernel's own extent (and rejected inputs)
};

struct EventModel {
  DescentEvent event = DescentEvent::ballistic;
  std::unique_ptr<DescentModel> model;
  std::unique_ptr<FatalityModel> fatality;
  DescentUncertainty base;  // the vehicle's uncertain parameters
  WindModel wind;
  KernelOptions kernel;
  double speed_std = 0.0;     // spread of the airspeed at failure around the path's [m/s]
  double vertical_std = 0.0;  // spread of the vertical speed around the path's [m/s]
};

std::unique_ptr<FatalityModel> make_fatality(PofFatality f, double impact_area_m2) {
  switch (f) {
    case PofFatality::blunt_criterion: {
      BluntCriterionParams p;
      p.impact_area_m2 = impact_area_m2;
      return std::make_unique<BluntCriterionFatality>(p);
    }
    case PofFatality::awke:
      return std::make_unique<AwkeFatality>();
    case PofFatality::certain:
      return nullptr;
  }
  return nullptr;
}

double fatal_probability(const FatalityModel* model, double energy_j) {
  return model ? model->probability(std::max(0.0, energy_j), 0.0) : 1.0;
}

double impact_area_of(const Vehicle& v, DescentEvent e) {
  const double a = e == DescentEvent::ballistic ? v.descent.impact_area_ballistic_m2
                                                : v.descent.impact_area_glide_m2;
  return a;
}

EventModel make_event_model(DescentEvent e, const PathPofOptions& o, const RiskScene& scene,
                            double rho) {
  const Vehicle& v = scene.vehicle;
  const DescentParams& d = v.descent;
  const PofEventOptions& eo = o.event(e);
  EventModel m;
  m.event = e;
  const std::string who = "path POF, " + event_name(e) + " event: vehicle '" + v.name + "' ";
  if (eo.fatality == PofFatality::blunt_criterion && !(impact_area_of(v, e) > 0.0))
    throw InputError(who + "needs a positive impact area for the blunt criterion");
  m.fatality = make_fatality(eo.fatality, impact_area_of(v, e));
  m.wind = WindModel::from_wind(scene.wind);
  m.kernel = KernelOptions::for_event(e);
  m.kernel.cell_m = eo.kernel_cell_m;
  m.kernel.nodes_per_dimension = eo.kernel_nodes;
  m.kernel.frame = ImpactFrame::air;
  m.base.drag_coef = d.ballistic_drag_coef;
  m.base.glide_ratio = d.glide_ratio;
  m.base.parachute_drag_coef = d.parachute_drag_coef;
  m.speed_std = d.initial_speed_mps.stddev();
  m.vertical_std = d.initial_vertical_speed_mps.stddev();
  switch (e) {
    case DescentEvent::ballistic:
      m.model = std::make_unique<BallisticDescent>(
          BallisticParams{v.mass_kg, d.frontal_area_m2, rho, kStandardGravity_mps2});
      break;
    case DescentEvent::glide:
    case DescentEvent::flyaway:
      if (!(d.glide_speed_mps > 0.0))
        throw InputError(who + "needs descent.glide_speed_mps > 0");
      m.model = std::make_unique<GlideDescent>(GlideParams{v.mass_kg, d.glide_speed_mps});
      break;
    case DescentEvent::parachute:
      if (!(d.parachute_area_m2 > 0.0))
        throw InputError(who + "has no parachute (descent.parachute_area_m2 = 0)");
      m.model = std::make_unique<ParachuteDescent>(
          ParachuteParams{v.mass_kg, d.frontal_area_m2, d.parachute_area_m2,
                          d.parachute_deploy_delay_s, rho, kStandardGravity_mps2});
      break;
  }
  return m;
}

// Kernel cache key: the quantised state, with the inputs a model ignores set to zero.
using StateKey = std::tuple<long, long, long, long>;

long quantise(double value, double step) {
  return std::lround(value / step);
}

StateKey key_of(const PathSample& s, const EventModel& m, const PofCacheSteps& c) {
  const std::uint32_t uses = m.model->uses();
  const double airspeed = std::hypot(s.state.velocity_ned_mps.x(), s.state.velocity_ned_mps.y());
  return {quantise(s.altitude_agl_m, c.altitude_m),
          (uses & kUsesAirspeed) ? quantise(airspeed, c.airspeed_mps) : 0,
          quantise(s.state.heading_rad, c.heading_rad),
          (uses & kUsesVerticalSpeed) ? quantise(s.state.climb_rate_mps, c.climb_rate_mps) : 0};
}

CompactKernel build_compact(const EventModel& m, const StateKey& key, const PofCacheSteps& c,
                            double population_cell_m) {
  DescentUncertainty u = m.base;
  u.altitude_m =
      Distribution::fixed(std::max(0.0, static_cast<double>(std::get<0>(key)) * c.altitude_m));
  const double v = std::max(0.0, static_cast<double>(std::get<1>(key)) * c.airspeed_mps);
  u.airspeed_mps =
      m.speed_std > 0.0 ? Distribution::normal(v, m.speed_std) : Distribution::fixed(v);
  const double down = -static_cast<double>(std::get<3>(key)) * c.climb_rate_mps;
  u.vertical_speed_mps =
      m.vertical_std > 0.0 ? Distribution::normal(down, m.vertical_std) : Distribution::fixed(down);
  u.heading_rad = Distribution::fixed(static_cast<double>(std::get<2>(key)) * c.heading_rad);
  const ImpactKernel k = build_kernel(*m.model, u, m.wind, m.kernel);
  CompactKernel out;
  out.lost_mass = 1.0 - k.mass();
  const GridGeometry& g = k.geometry();
  // A kernel cell coarser than the population is split into sub-points (see the file comment).
  const auto split =
      static_cast<std::size_t>(std::max(1.0, std::ceil(g.cell_m / population_cell_m - 1e-9)));
  const double sub = g.cell_m / static_cast<double>(split);
  const double share = 1.0 / static_cast<double>(split * split);
  for (std::size_t r = 0; r < g.rows; ++r) {
    for (std::size_t col = 0; col < g.cols; ++col) {
      const double p = k.probability()(r, col);
      if (p <= 0.0)
        continue;
      const double lethal = p * fatal_probability(m.fatality.get(), k.mean_energy_j()(r, col));
      const Vec2 centre = g.cell_center({r, col});
      for (std::size_t i = 0; i < split; ++i) {
        for (std::size_t j = 0; j < split; ++j) {
          const Vec2 at(centre.x() + 0.5 * g.cell_m - (static_cast<double>(i) + 0.5) * sub,
                        centre.y() - 0.5 * g.cell_m + (static_cast<double>(j) + 0.5) * sub);
          out.points.push_back({at, p * share, lethal * share});
        }
      }
    }
  }
  return out;
}

// 004 eq 7 without S A_person, and the kernel probability off the map.
struct Correlation {
  double lethal_people = 0.0;  // sum PDF x P(fatal) x D
  double off_map = 0.0;
  std::vector<std::pair<std::size_t, double>> cells;  // (cell, its lethal_people) if asked
};

Correlation correlate(const CompactKernel& k, const Vec2& event_ne, const Grid<double>& density,
                      bool keep_cells = false) {
  const GridGeometry& g = density.geometry();
  const double inv = 1.0 / g.cell_m;
  Correlation c;
  c.off_map = k.lost_mass;
  const auto& values = density.values();
  for (const KernelPoint& p : k.points) {
    const double row = std::floor((g.north_m - (event_ne.x() + p.offset_ne.x())) * inv);
    const double col = std::floor((event_ne.y() + p.offset_ne.y() - g.west_m) * inv);
    if (row < 0.0 || col < 0.0 || row >= static_cast<double>(g.rows) ||
        col >= static_cast<double>(g.cols)) {
      c.off_map += p.probability;
      continue;
    }
    const std::size_t cell = static_cast<std::size_t>(row) * g.cols + static_cast<std::size_t>(col);
    c.lethal_people += p.lethal * values[cell];
    if (keep_cells)
      c.cells.emplace_back(cell, p.lethal * values[cell]);
  }
  return c;
}

// Flyaway: eq 5 integrated over the population cells on the map.
Correlation correlate_flyaway(const FlyawayDensity& f, double p_fatal, const Vec2& event_ne,
                              const Grid<double>& density, double kernel_cell_m) {
  const GridGeometry& g = density.geometry();
  const auto n = static_cast<std::size_t>(std::max(1.0, std::round(g.cell_m / kernel_cell_m)));
  const double sub = g.cell_m / static_cast<double>(n);
  const double area = sub * sub;
  double on_map = 0.0, people = 0.0;
  for (std::size_t r = 0; r < g.rows; ++r) {
    for (std::size_t col = 0; col < g.cols; ++col) {
      const Vec2 nw(g.north_m - static_cast<double>(r) * g.cell_m,
                    g.west_m + static_cast<double>(col) * g.cell_m);
      double mass = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < n; ++j) {
          const Vec2 q(nw.x() - (static_cast<double>(i) + 0.5) * sub - event_ne.x(),
                       nw.y() + (static_cast<double>(j) + 0.5) * sub - event_ne.y());
          mass += f.density(q) * area;
        }
      }
      on_map += mass;
      people += mass * density(r, col);
    }
  }
  Correlation c;
  c.lethal_people = p_fatal * people;
  // The midpoint rule may overshoot a mass of 1 by its quadrature error (< 1e-3 at 20 points per
  // cell, tests/risk/evaluators/path_pof_test.cpp): that is no mass off the map.
  c.off_map = std::clamp(1.0 - on_map, 0.0, 1.0);
  return c;
}

FlyawayParams flyaway_params(const PathPofOptions& o, const RiskScene& scene, const EventModel& m,
                             double elapsed_s) {
  const Vehicle& v = scene.vehicle;
  FlyawayParams p;
  p.cruise_speed_mps = v.cruise_speed_mps;
  p.beta = o.flyaway_beta;
  p.sigma_va_m = o.flyaway_sigma_va_m;
  p.wind_ne = m.wind.mean_velocity_ne();
  p.mass_kg = v.mass_kg;
  const double gamma = v.descent.glide_ratio.mean();
  const double vg = v.descent.glide_speed_mps;
  p.impact_speed_mps = vg * std::sqrt(1.0 + 1.0 / (gamma * gamma));
  p.impact_angle_rad = std::atan(1.0 / gamma);
  if (o.flyaway_max_range_m > 0.0) {
    p.max_range_m = o.flyaway_max_range_m;
  } else {
    if (!(v.endurance_s > 0.0)) {
      throw InputError("path POF, flyaway event: vehicle '" + v.name +
                       "' has no endurance_s; set the flyaway range (flyaway_max_range_m)");
    }
    const double left = v.endurance_s - elapsed_s;
    if (!(left > 0.0)) {
      throw InputError("path POF, flyaway event: at t = " + format_exact(elapsed_s) +
                       " s the vehicle '" + v.name + "' has flown beyond its endurance of " +
                       format_exact(v.endurance_s) + " s");
    }
    p.max_range_m = v.cruise_speed_mps * left;
  }
  return p;
}

// Calls the progress callback from any thread, one call at a time.
class ProgressSink {
 public:
  ProgressSink(const PofProgress& progress, std::size_t total)
      : progress_(progress), total_(total) {}
  void advance(std::size_t items) {
    const std::size_t done = done_ += items;
    if (progress_) {
      const std::lock_guard<std::mutex> lock(mutex_);
      progress_(done, total_);
    }
  }

 private:
  const PofProgress& progress_;
  std::size_t total_;
  std::atomic<std::size_t> done_{0};
  std::mutex mutex_;
};

// One event's samples and the kernels they need.
struct EventPlan {
  DescentEvent event = DescentEvent::ballistic;
  double rate_per_h = 0.0;
  std::vector<PathSample> samples;
  std::optional<EventModel> model;     // only when the rate is > 0
  std::vector<StateKey> kernel_keys;   // distinct keys, in first-use order
  std::vector<std::size_t> kernel_of;  // per sample, index into kernel_keys
  std::size_t work() const { return kernel_keys.size() + samples.size(); }
};

EventPlan plan_event(DescentEvent e, const PathPofOptions& o, const Trajectory& trajectory,
                     const RiskScene& scene, double rho) {
  EventPlan plan;
  plan.event = e;
  plan.rate_per_h = rate_per_h(scene.failure_rates, e);
  try {
    plan.samples = sample_path(trajectory, scene.layers, o.event(e).sample_spacing_m);
  } catch (const InputError& err) {
    throw InputError("path POF, " + std::string(to_string(e)) + " samples every " +
                     format_exact(o.event(e).sample_spacing_m) + " m (--pof-spacing " +
                     std::string(to_string(e)) + "=M): " + err.what());
  }
  if (plan.rate_per_h == 0.0)
    return plan;
  plan.model.emplace(make_event_model(e, o, scene, rho));
  if (e == DescentEvent::flyaway)
    return plan;
  std::map<StateKey, std::size_t> index;
  for (const PathSample& s : plan.samples) {
    const StateKey key = key_of(s, *plan.model, o.cache);
    const auto [it, added] = index.emplace(key, plan.kernel_keys.size());
    if (added)
      plan.kernel_keys.push_back(key);
    plan.kernel_of.push_back(it->second);
  }
  return plan;
}

struct EventRun {
  PofEventTotal total;
  PofSeries series;
  std::vector<double> per_primitive;                 // fatalities per mission
  std::vector<double> lost_per_primitive;            // time-weighted impact probability off the map
  std::vector<std::map<std::size_t, double>> cells;  // per primitive, when keep_cells
  GridGeometry cell_grid;                            // the grid `cells` index
};

// Adds a contribution on `from` (a population grid, possibly coarser than the layers) to the
// cells of `to` whose centres it covers, in equal shares (the layer cells it averages).
void add_to_layer_cells(std::map<std::size_t, double>& out, const GridGeometry& from,
                        std::size_t cell, double f, const GridGeometry& to) {
  if (from.same_as(to)) {
    out[cell] += f;
    return;
  }
  const std::size_t r = cell / from.cols, c = cell % from.cols;
  const double north = from.north_m - static_cast<double>(r) * from.cell_m;
  const double west = from.west_m + static_cast<double>(c) * from.cell_m;
  const auto r0 = static_cast<long>(std::ceil((to.north_m - north) / to.cell_m - 0.5));
  const auto r1 =
      static_cast<long>(std::ceil((to.north_m - north + from.cell_m) / to.cell_m - 0.5));
  const auto c0 = static_cast<long>(std::ceil((west - to.west_m) / to.cell_m - 0.5));
  const auto c1 = static_cast<long>(std::ceil((west + from.cell_m - to.west_m) / to.cell_m - 0.5));
  std::vector<std::size_t> hit;
  for (long i = std::max(0L, r0); i < std::min<long>(r1, static_cast<long>(to.rows)); ++i) {
    for (long j = std::max(0L, c0); j < std::min<long>(c1, static_cast<long>(to.cols)); ++j)
      hit.push_back(static_cast<std::size_t>(i) * to.cols + static_cast<std::size_t>(j));
  }
  for (std::size_t h : hit)
    out[h] += f / static_cast<double>(hit.size());
}

EventRun run_event(const EventPlan& plan, const PathPofOptions& o, const RiskScene& scene,
                   std::size_t primitives, ProgressSink& progress) {
  const DescentEvent e = plan.event;
  EventRun run;
  run.total.event = e;
  run.series.event = e;
  run.per_primitive.assign(primitives, 0.0);
  std::vector<double> lost_time_k(primitives, 0.0), time_k(primitives, 0.0);
  run.cells.assign(primitives, {});
  run.total.samples = plan.samples.size();
  std::vector<Correlation> results(plan.samples.size());
  if (plan.model) {
    const PofEventOptions& eo = o.event(e);
    const EventModel& model = *plan.model;
    const ExposedPopulation exposed = exposed_population(scene.layers, eo, o.sheltering);
    run.cell_grid = exposed.density.geometry();
    std::vector<CompactKernel> kernels(plan.kernel_keys.size());
    parallel_for(kernels.size(), o.threads, [&](std::size_t i) {
      kernels[i] = build_compact(model, plan.kernel_keys[i], o.cache, eo.population_cell_m);
      progress.advance(1);
    });
    double flyaway_fatal = 0.0;
    if (e == DescentEvent::flyaway) {
      const FlyawayParams p = flyaway_params(o, scene, model, 0.0);
      flyaway_fatal = fatal_probability(model.fatality.get(),
                                        0.5 * p.mass_kg * p.impact_speed_mps * p.impact_speed_mps);
    }
    parallel_for(plan.samples.size(), o.threads, [&](std::size_t i) {
      const PathSample& s = plan.samples[i];
      if (e == DescentEvent::flyaway) {
        const FlyawayDensity density(flyaway_params(o, scene, model, s.state.time_s));
        results[i] = correlate_flyaway(density, flyaway_fatal, s.state.position_ne(),
                                       exposed.density, eo.kernel_cell_m);
      } else {
        results[i] = correlate(kernels[plan.kernel_of[i]], s.state.position_ne(), exposed.density,
                               o.keep_cells);
      }
      results[i].lethal_people *= exposed.factor * eo.person_area_m2;
      for (auto& cell : results[i].cells)
        cell.second *= exposed.factor * eo.person_area_m2;
      progress.advance(1);
    });
  } else {
    progress.advance(plan.work());
  }
  run.total.kernels_built = plan.kernel_keys.size();
  double lost_time = 0.0, fatal_time = 0.0, time = 0.0;
  for (std::size_t i = 0; i < plan.samples.size(); ++i) {
    const PathSample& s = plan.samples[i];
    const Correlation& c = results[i];
    // Eq 1 with eq 7's expected number of people killed per event (a probability while < 1).
    const double per_h = plan.rate_per_h * c.lethal_people;
    run.per_primitive[s.state.primitive_index] += per_h * s.duration_s / kSecondsPerHour;
    for (const auto& [cell, lethal] : c.cells) {
      run.cells[s.state.primitive_index][cell] +=
          plan.rate_per_h * lethal * s.duration_s / kSecondsPerHour;
    }
    fatal_time += per_h * s.duration_s;
    lost_time += c.off_map * s.duration_s;
    time += s.duration_s;
    lost_time_k[s.state.primitive_index] += c.off_map * s.duration_s;
    time_k[s.state.primitive_index] += s.duration_s;
    if (o.keep_series) {
      run.series.time_s.push_back(s.state.time_s);
      run.series.duration_s.push_back(s.duration_s);
      run.series.fatalities_per_flight_hour.push_back(per_h);
      run.series.lost_mass.push_back(c.off_map);
    }
  }
  run.total.fatalities_per_mission = fatal_time / kSecondsPerHour;
  run.total.fatalities_per_flight_hour = time > 0.0 ? fatal_time / time : 0.0;
  run.total.lost_mass = time > 0.0 ? lost_time / time : 0.0;
  run.lost_per_primitive.assign(primitives, 0.0);
  for (std::size_t k = 0; k < primitives; ++k)
    run.lost_per_primitive[k] = time_k[k] > 0.0 ? lost_time_k[k] / time_k[k] : 0.0;
  return run;
}

std::string report_of(const PathPofResult& r) {
  std::ostringstream out;
  out << "path POF (004): joint " << short_number(r.result.fatalities_per_flight_hour)
      << " fatalities per flight hour (";
  for (std::size_t i = 0; i < kEvents.size(); ++i) {
    const PofEventTotal& t = r.events[i];
    out << (i ? ", " : "") << event_name(t.event) << " "
        << short_number(t.fatalities_per_flight_hour);
  }
  out << "); impact probability off the map:";
  for (std::size_t i = 0; i < kEvents.size(); ++i)
    out << (i ? "," : "") << " " << event_name(r.events[i].event) << " "
        << short_number(r.events[i].lost_mass);
  return out.str();
}

}  // namespace

std::string_view to_string(PofFatality model) {
  switch (model) {
    case PofFatality::blunt_criterion:
      return "blunt_criterion";
    case PofFatality::awke:
      return "awke";
    case PofFatality::certain:
      return "certain";
  }
  return "?";
}

PofFatality parse_pof_fatality(std::string_view text) {
  for (PofFatality f : {PofFatality::blunt_criterion, PofFatality::awke, PofFatality::certain}) {
    if (text == to_string(f))
      return f;
  }
  throw InputError("unknown fatality model '" + std::string(text) +
                   "' (known: blunt_criterion, awke, certain)");
}

void PofEventOptions::validate(DescentEvent event) const {
  const std::string p = event_name(event) + ".";
  pof_require_positive(sample_spacing_m, p + "sample_spacing_m");
  pof_require_positive(kernel_cell_m, p + "kernel_cell_m");
  pof_require_positive(population_cell_m, p + "population_cell_m");
  pof_require_positive(person_area_m2, p + "person_area_m2");
  if (kernel_nodes < 1)
    throw InputError("path POF: " + p + "kernel_nodes must be >= 1, got 0");
  if (!(exposure_factor >= 0.0 && exposure_factor <= 1.0)) {
    throw InputError("path POF: " + p + "exposure_factor must be in [0, 1], got " +
                     format_exact(exposure_factor));
  }
}

void PofCacheSteps::validate() const {
  pof_require_positive(altitude_m, "cache.altitude_m");
  pof_require_positive(airspeed_mps, "cache.airspeed_mps");
  pof_require_positive(heading_rad, "cache.heading_rad");
  pof_require_positive(climb_rate_mps, "cache.climb_rate_mps");
}

std::array<PofEventOptions, 4> PathPofOptions::table4() {
  std::array<PofEventOptions, 4> out{};
  const std::array<double, 4> spacing{25.0, 100.0, 50.0, 1000.0};
  const std::array<double, 4> area{0.3, 0.6, 0.3, 0.6};
  const std::array<double, 4> exposure{0.3, 0.3, 0.6, 0.3};
  const std::array<std::size_t, 4> nodes{6, 8, 3, 1};
  for (std::size_t i = 0; i < 4; ++i) {
    out[i].sample_spacing_m = spacing[i];
    out[i].kernel_cell_m = table4_kernel_cell_m(kEvents[i]);
    out[i].population_cell_m = table4_population_cell_m(kEvents[i]);
    out[i].person_area_m2 = area[i];
    out[i].exposure_factor = exposure[i];
    out[i].kernel_nodes = nodes[i];
    out[i].fatality =
        kEvents[i] == DescentEvent::parachute ? PofFatality::awke : PofFatality::blunt_criterion;
  }
  return out;
}

void PathPofOptions::validate() const {
  for (DescentEvent e : kEvents)
    event(e).validate(e);
  cache.validate();
  if (!(flyaway_beta >= 0.0 && flyaway_beta <= 1.0))
    throw InputError("path POF: flyaway_beta must be in [0, 1], got " + format_exact(flyaway_beta));
  pof_require_positive(flyaway_sigma_va_m, "flyaway_sigma_va_m");
  if (threads < 1)
    throw InputError("path POF: threads must be >= 1, got 0");
  if (!(std::isfinite(flyaway_max_range_m) && flyaway_max_range_m >= 0.0))
    throw InputError("path POF: flyaway_max_range_m must be >= 0, got " +
                     format_exact(flyaway_max_range_m));
  if (!(std::isfinite(air_density_kgpm3) && air_density_kgpm3 >= 0.0))
    throw InputError("path POF: air_density_kgpm3 must be >= 0, got " +
                     format_exact(air_density_kgpm3));
}

PathPofEvaluator::PathPofEvaluator(const PathPofOptions& options) : options_(options) {
  options_.validate();
}

RiskResult PathPofEvaluator::evaluate(const Trajectory& trajectory, const RiskScene& scene) const {
  return evaluate_detailed(trajectory, scene).result;
}

PathPofResult PathPofEvaluator::evaluate_detailed(const Trajectory& trajectory,
                                                  const RiskScene& scene,
                                                  const PofProgress& progress) const {
  const auto t0 = std::chrono::steady_clock::now();
  if (trajectory.empty())
    throw InputError("path POF: the trajectory has no primitives");
  scene.wind.validate();
  const double rho = options_.air_density_kgpm3 > 0.0
                         ? options_.air_density_kgpm3
                         : isa_density_kgpm3(scene.reference_alt_msl_m);
  PathPofResult out;
  out.result.method = "pof";
  out.result.primitives.resize(trajectory.size());
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    out.result.primitives[k].index = k;
    out.result.primitives[k].duration_s = trajectory.primitives()[k].duration_s;
  }
  std::vector<EventPlan> plans;
  std::size_t work = 0;
  for (DescentEvent e : kEvents) {
    plans.push_back(plan_event(e, options_, trajectory, scene, rho));
    work += plans.back().work();
  }
  ProgressSink sink(progress, work);
  double rate_total = 0.0, lost_weighted = 0.0;
  std::vector<std::map<std::size_t, double>> cells(trajectory.size());
  for (std::size_t i = 0; i < kEvents.size(); ++i) {
    EventRun run = run_event(plans[i], options_, scene, trajectory.size(), sink);
    const double rate = rate_per_h(scene.failure_rates, kEvents[i]);
    for (std::size_t k = 0; k < trajectory.size(); ++k) {
      out.result.primitives[k].fatalities_per_mission += run.per_primitive[k];
      out.result.primitives[k].lost_mass += rate * run.lost_per_primitive[k];  // / rate_total
      for (const auto& [cell, f] : run.cells[k])
        add_to_layer_cells(cells[k], run.cell_grid, cell, f, scene.layers.geometry());
    }
    out.result.events_per_flight_hour[event_name(kEvents[i])] =
        run.total.fatalities_per_flight_hour;
    out.result.lost_mass_by_event[event_name(kEvents[i])] = run.total.lost_mass;
    rate_total += rate;
    lost_weighted += rate * run.total.lost_mass;
    out.events[i] = run.total;
    if (options_.keep_series)
      out.series.push_back(std::move(run.series));
  }
  const std::size_t cols = scene.layers.geometry().cols;
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    for (const auto& [cell, f] : cells[k])
      out.result.primitives[k].cells.push_back({CellIndex{cell / cols, cell % cols}, f});
  }
  out.result.duration_s = trajectory.duration_s();
  double per_mission = 0.0;
  for (PrimitiveRisk& p : out.result.primitives) {
    per_mission += p.fatalities_per_mission;
    p.lost_mass = rate_total > 0.0 ? p.lost_mass / rate_total : 0.0;
    p.fatalities_per_flight_hour =
        p.duration_s > 0.0 ? p.fatalities_per_mission / (p.duration_s / kSecondsPerHour) : 0.0;
  }
  out.result.fatalities_per_mission = per_mission;
  double joint = 0.0;
  for (const auto& [name, value] : out.result.events_per_flight_hour)
    joint += value;
  out.result.fatalities_per_flight_hour = joint;  // 004 3.4: the sum over the events
  out.result.lost_mass = rate_total > 0.0 ? lost_weighted / rate_total : 0.0;
  out.result.report = report_of(out);
  out.result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace riskplan
