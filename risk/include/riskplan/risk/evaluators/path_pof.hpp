#pragma once
// Probability of fatality (POF) along a flight path, 004 (sections 2-3): the path is sampled per
// descent event at its own spacing (004 Table 4); at each sample the event's impact kernel for
// that state (height above terrain, airspeed, heading, climb rate; wind from the scene) is placed
// at the event point and correlated with the population density at the event's resolution
// (004 eq 7, p = S A_person sum(PDF o D)), each kernel cell weighted by the event's fatality model
// at that cell's impact energy (004 2.7), times the event's rate (004 eq 1). Each sample stands
// for the flight time of its stretch of path, so per-event POF per flight hour is the
// time-weighted mean along the path and the joint POF their sum (004 3.4).
//
// Choices made here (004 leaves them open or they need adapting to a general trajectory):
//  - Samples sit at the midpoints of equal stretches of each primitive, ceil(length / spacing)
//    stretches (at least one; a hover is one stretch), so every second of flight is counted once
//    and risk is attributed to the primitive flown.
//  - Kernels are built at a quantised state (cache steps below) and reused within one evaluate()
//    call; the cache is local to the call, so concurrent calls share nothing mutable.
//  - The population is resampled, conserving people (core resample_density), to the event's
//    resolution when that is coarser than the layer; a finer resolution than the layer's keeps
//    the layer's cells (resampling would only repeat their values). Each kernel cell's
//    probability is assigned to the population cell holding its centre (kernel cells are finer
//    than population cells in 004 Table 4; a coarser kernel cell is split into sub-points).
//  - Sheltering: 004's S is the probability that a person is exposed (Table 4: 0.3 / 0.3 / 0.6 /
//    0.3). With PofSheltering::layer and a sheltering layer (001 scale S in [0, 10]) the exposed
//    fraction is 1 - S/10 per cell instead, applied before resampling.
//  - Impact energies are in the air frame (004 Fig. 4: parachute impacts at the drop speed).
//  - The state at failure is the path's (horizontal airspeed, vertical speed = -climb rate,
//    heading); the vehicle's descent distributions add their spread around it (their standard
//    deviations), with its drag, glide-ratio and parachute-drag distributions as they are.
//  - Eq 7 is used as the expected number of people hit per event (a probability while it is
//    small, as everywhere in 004); it is not capped at 1.
//  - Flyaway (004 2.2.4) has a closed-form density whose support (hundreds of km) is far larger
//    than any map, so instead of a kernel it is integrated directly over the population cells on
//    the map (midpoint rule with population_cell / kernel_cell points per side, at least one);
//    its range is the vehicle's cruise speed times the endurance left at the sample (004 3.3.4)
//    unless flyaway_max_range_m is set.
//  - Probability that falls outside the map is lost_mass: reported, never risk, never NaN.

#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "riskplan/risk/evaluators/evaluator.hpp"
#include "riskplan/risk/harm/impact_kernel.hpp"

namespace riskplan {

/// Fatality model of an event (004 2.7).
enum class PofFatality {
  blunt_criterion,  ///< 004 2.7.1, contact area from the vehicle's impact areas
  awke,             ///< 004 2.7.2 (Table 1 spline)
  certain,          ///< every hit person dies (an upper bound, and for tests)
};

/// "blunt_criterion" / "awke" / "certain".
std::string_view to_string(PofFatality model);
/// Inverse of to_string. Throws InputError naming the value.
PofFatality parse_pof_fatality(std::string_view text);

/// Where the exposed fraction of people comes from.
enum class PofSheltering {
  event_factor,  ///< 004 Table 4: the event's exposure_factor everywhere
  layer,         ///< 1 - S/10 from the sheltering layer when present, else the event factor
};

/// Settings of one event (defaults: 004 Table 4 via PathPofOptions::table4()).
struct PofEventOptions {
  double sample_spacing_m = 25.0;   ///< path sample spacing [m], > 0
  double kernel_cell_m = 5.0;       ///< impact PDF cell [m], > 0
  double population_cell_m = 25.0;  ///< population resolution [m], > 0
  double person_area_m2 = 0.3;      ///< A_person [m^2], > 0
  double exposure_factor = 0.3;     ///< 004's S: probability a person is exposed, in [0, 1]
  PofFatality fatality = PofFatality::blunt_criterion;
  /// Quadrature nodes per uncertain descent input (the kernel's cost grows with nodes^inputs:
  /// ballistic 3 inputs, glide 1, parachute 4), >= 1; unused by the flyaway.
  std::size_t kernel_nodes = 6;

  /// Throws InputError naming `event` and the field.
  void validate(DescentEvent event) const;
};

/// Quantisation of the state the kernel cache is keyed by; each kernel is built at the centre
/// of its bin.
struct PofCacheSteps {
  double altitude_m = 2.0;         ///< height above terrain [m], > 0
  double airspeed_mps = 0.5;       ///< [m/s], > 0
  double heading_rad = 0.0872665;  ///< 5 degrees, > 0
  double climb_rate_mps = 0.25;    ///< [m/s], > 0
  /// Throws InputError naming the field.
  void validate() const;
};

/// Options of the path POF evaluator.
struct PathPofOptions {
  /// Per event, indexed by DescentEvent (ballistic, glide, parachute, flyaway).
  std::array<PofEventOptions, 4> events = table4();
  PofCacheSteps cache;
  PofSheltering sheltering = PofSheltering::layer;
  double flyaway_beta = 0.01;          ///< 004 Table 3, [0, 1]
  double flyaway_sigma_va_m = 4000.0;  ///< 004 Table 3, > 0
  /// > 0: a fixed flyaway range [m]; 0: cruise speed x (endurance - elapsed time), which needs
  /// the vehicle's endurance.
  double flyaway_max_range_m = 0.0;
  double air_density_kgpm3 = 0.0;  ///< >= 0; 0: ISA at the scene's reference altitude
  bool keep_series = true;         ///< fill PathPofResult::series
  /// Fill PrimitiveRisk::cells with each population cell's share (the planner's stencils need
  /// them); the flyaway's spread over the whole map is left out of the cells (not of the risk).
  bool keep_cells = false;
  /// Worker threads for kernel builds and correlations (results do not depend on it), >= 1.
  unsigned threads = 1;

  /// 004 Table 4: spacing 25 / 100 / 50 / 1000 m, kernel cells 5 / 50 / 20 / 1000 m, population
  /// 25 / 250 / 100 / 1000 m, A_person 0.3 / 0.6 / 0.3 / 0.6 m^2, S 0.3 / 0.3 / 0.6 / 0.3, BC /
  /// BC / AWKE / BC; kernel nodes 6 / 8 / 3 (see tools/bench/time_quality_study.cpp).
  static std::array<PofEventOptions, 4> table4();
  PofEventOptions& event(DescentEvent e) { return events[static_cast<std::size_t>(e)]; }
  const PofEventOptions& event(DescentEvent e) const { return events[static_cast<std::size_t>(e)]; }
  /// Throws InputError naming the field.
  void validate() const;
};

/// POF against time of one event (004 Fig. 11): one entry per path sample.
struct PofSeries {
  DescentEvent event = DescentEvent::ballistic;
  std::vector<double> time_s;                      ///< sample time [s]
  std::vector<double> duration_s;                  ///< flight time the sample stands for [s]
  std::vector<double> fatalities_per_flight_hour;  ///< rate x p_impact x p_fatal [1/h]
  std::vector<double> lost_mass;                   ///< impact probability off the map
};

/// Per-event totals.
struct PofEventTotal {
  DescentEvent event = DescentEvent::ballistic;
  double fatalities_per_flight_hour = 0.0;  ///< time-weighted mean along the path
  double fatalities_per_mission = 0.0;
  double lost_mass = 0.0;  ///< time-weighted mean impact probability off the map
  std::size_t samples = 0;
  std::size_t kernels_built = 0;  ///< distinct cached kernels (0 for flyaway)
};

/// The result with its per-event detail.
struct PathPofResult {
  RiskResult result;
  std::array<PofEventTotal, 4> events{};
  std::vector<PofSeries> series;  ///< one per event when keep_series
};

/// Called with (done, total) work units during an evaluation (for progress bars).
using PofProgress = std::function<void(std::size_t done, std::size_t total)>;

/// The path POF evaluator of 004 (name "pof"). Immutable; evaluate() is thread-safe.
class PathPofEvaluator final : public RiskEvaluator {
 public:
  /// Throws InputError for invalid options.
  explicit PathPofEvaluator(const PathPofOptions& options = {});
  std::string name() const override { return "pof"; }
  /// See RiskEvaluator. events_per_flight_hour holds the four events (their sum is
  /// fatalities_per_flight_hour), lost_mass the failure-rate-weighted share of impacts off the
  /// map. Also throws InputError for negative failure rates, a vehicle without the descent
  /// data an event with a non-zero rate needs, a point below the terrain, or a flyaway range
  /// that runs out (elapsed time beyond the endurance).
  RiskResult evaluate(const Trajectory& trajectory, const RiskScene& scene) const override;
  /// linear for PofSheltering::layer (1 - S/10 where the map has a sheltering layer), none for
  /// event_factor (the layer is ignored; the event's exposure factor applies everywhere).
  ShelteringModel sheltering_model() const override {
    return options_.sheltering == PofSheltering::layer ? ShelteringModel::linear
                                                       : ShelteringModel::none;
  }
  /// evaluate() with the per-event detail and series; `progress` (may be empty) is called after
  /// each block of samples.
  PathPofResult evaluate_detailed(const Trajectory& trajectory, const RiskScene& scene,
                                  const PofProgress& progress = {}) const;
  const PathPofOptions& options() const { return options_; }

 private:
  PathPofOptions options_;
};

}  // namespace riskplan
