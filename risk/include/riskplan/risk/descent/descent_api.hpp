#pragma once
// Everything the `mission-planner descent MODEL` subcommand needs, so the command line only
// parses options and prints: a request struct (model name, vehicle, distributions, wind), one
// deterministic descent at the means, and a seeded Monte Carlo summary per quantity.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "riskplan/core/memory_budget.hpp"

#include "riskplan/core/random.hpp"
#include "riskplan/risk/descent/ballistic.hpp"
#include "riskplan/risk/descent/descent.hpp"
#include "riskplan/risk/descent/uncertainty.hpp"
#include "riskplan/risk/descent/wind_model.hpp"

namespace riskplan {

/// The descent models of the subcommand.
enum class DescentModelKind { parabolic, ballistic, glide, parachute, flyaway };

/// "parabolic", "ballistic", "glide", "parachute", "flyaway".
std::string_view to_string(DescentModelKind kind);
/// Inverse of to_string. Throws InputError naming the value and the accepted names.
DescentModelKind parse_descent_model(std::string_view text);

/// A descent request. Defaults are ISA sea-level air (1.225 kg/m^3) and standard gravity.
struct DescentRequest {
  DescentModelKind model = DescentModelKind::ballistic;
  BallisticMethod ballistic_method = BallisticMethod::accurate;  ///< "--method 003" etc.
  double mass_kg = 0.0;                                          ///< > 0
  double frontal_area_m2 = 0.0;                       ///< ballistic / parachute delay, >= 0
  double air_density_kgpm3 = kSeaLevelDensity_kgpm3;  ///< > 0
  double gravity_mps2 = kStandardGravity_mps2;        ///< > 0
  /// Altitude, vx (airspeed), vy (down positive), heading, C_D, glide ratio, C_d,p.
  DescentUncertainty inputs;
  double glide_speed_mps = 0.0;    ///< glide (and the glide that ends a flyaway), > 0 there
  double parachute_area_m2 = 0.0;  ///< parachute, > 0 there
  double deploy_delay_s = 0.0;     ///< parachute, >= 0
  double max_range_m = 0.0;        ///< flyaway R_max, > 0 there
  double cruise_speed_mps = 0.0;   ///< flyaway v_c, > 0 there
  double flyaway_beta = 0.5;       ///< flyaway near-field weight, [0, 1]
  double sigma_va_m = 0.0;         ///< flyaway near-field sigma, > 0 there
  Distribution wind_speed_mps = Distribution::fixed(0.0);  ///< >= 0 draws kept
  Distribution wind_from_rad = Distribution::fixed(0.0);   ///< where it blows from, cw from N
  ImpactFrame frame = ImpactFrame::air;  ///< frame of the reported impact velocities

  /// Throws InputError naming the option (by its command-line spelling where there is one) for
  /// a value the chosen model needs and does not have.
  void validate() const;
};

/// The model object of a request (parabolic, ballistic, glide or parachute). Throws InputError
/// for flyaway, which is a density (see FlyawayDensity), and for an invalid request.
std::unique_ptr<DescentModel> make_descent_model(const DescentRequest& request);

/// One descent at the means of the inputs. distance_m / cross_m are along / right of the mean
/// heading and include the drift of the mean wind over the drop time; impact velocities are in
/// request.frame (impact_vx_mps is the horizontal speed). For flyaway: distance_m is the mean
/// distance from the event point, cross_m 0, time_s that distance over the cruise speed, and the
/// impact is that of the glide that ends it (glide speed, mean glide ratio).
DescentResult evaluate_descent(const DescentRequest& request);

/// Mean, median and the 5% / 95% quantiles (linear interpolation between order statistics).
struct QuantitySummary {
  double mean = 0.0;
  double median = 0.0;
  double p05 = 0.0;
  double p95 = 0.0;
};

/// Summary of values; throws InputError for an empty list or a non-finite value.
QuantitySummary summarize(std::vector<double> values);

/// Monte Carlo summary: `samples` draws, `rejected` of them unphysical, and one summary per
/// quantity, named as in the subcommand's JSON: distance_m, cross_m, time_s, impact_speed_mps,
/// impact_vx_mps, impact_vy_mps, impact_angle_deg, impact_energy_j (in that order).
struct DescentSummary {
  std::size_t samples = 0;
  std::size_t rejected = 0;
  std::vector<std::pair<std::string, QuantitySummary>> quantities;
};

/// Draws `samples` failures with Rng(seed) through the request's model and wind (sample_impacts;
/// flyaway draws from its density) and summarises them. Same seed, same numbers. Throws
/// InputError for an invalid request, samples = 0, or when every draw is rejected; ResourceError
/// naming --samples before anything is allocated when the draws would not fit in `budget`.
DescentSummary summarize_descent(const DescentRequest& request, std::size_t samples,
                                 std::uint64_t seed,
                                 const MemoryBudget& budget = MemoryBudget::machine_default());

/// Memory summarize_descent needs for `samples` draws [bytes] (a double, so that any count the
/// user writes, however large, gives its true size).
double descent_summary_bytes(double samples);

}  // namespace riskplan
