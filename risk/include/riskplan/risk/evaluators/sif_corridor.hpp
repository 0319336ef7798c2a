#pragma once
// The statistical impact footprint (SIF) corridor of 000 ("Statistic Approach", "Risk Evaluation
// by means of the SIF"): a seeded Monte Carlo of the fall from perturbed initial conditions
// gives the mean and covariance of the impact point; its sigma, 2 sigma and 3 sigma ellipses,
// with uniform density inside each ring, sweep three nested corridors along the trajectory.
//
// Choices and corrections (see also dla_corridor.hpp, whose options and pieces are shared):
//  - 000's Gamma_j divides corridor m's equivalent exposure by the area A_m sigma of ellipse m
//    while weighting the time in ring k by p_k sigma. Over uniform density that gives about 1.5
//    times the DLA (the paper's own claim is equality). Here ring k carries its mass p_k sigma
//    spread uniformly over its own area A_k sigma - A_(k-1) sigma (the "discrete PDF" of 000
//    Fig. 6c), so the weight of corridor m is t_e,c_m = sum_{k >= m} q_k (t_k,c_m - t_(k-1),c_m)
//    with q_k = p_k sigma / (A_k sigma - A_(k-1) sigma); Gamma_j = p_F sum_i A_l sum_m A_m,i
//    t_e,c_m rho_i / t_M. SifWeighting::printed_000 keeps the printed form for comparison.
//  - The 1.1% of the mass outside the 3 sigma ellipse (1 - e^-4.5) is by default spread over
//    the three rings in proportion to their mass ("spread over the inner ellipses", 000), so
//    totals over uniform density equal the DLA's; SifTailMass::drop leaves it out (the totals
//    are then 0.989 of the DLA's) and says so in the report.
//  - t_k,c_m is the area-weighted average over the net corridor m of the time a point spends in
//    ellipse k: along a straight piece the exact semi-ellipse L_k(y) / V (000 Fig. 12); in a
//    turn 000's semi-elliptic profile in r between R_i,k and R_e,k (from the ellipse sampled
//    with ellipse_points points, 000 Fig. 13), scaled so that it integrates to A_k dt.
//  - A primitive too short for its 3 sigma ellipse to pass a point in less than the primitive's
//    duration (hover) is scored with the three rings themselves at its midpoint state.
//  - The Monte Carlo draws the five navigation errors of 000 (independent normals, so the
//    correlation comes out near zero for the drag-free fall, as 000 assumes). A draw that puts
//    the vehicle at or below the ground falls where it is (fall time 0). Mean wind is ignored.
//  - The SIF uses 000's DLA area A_l of the nominal fall (dla_corridor.hpp).

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "riskplan/risk/evaluators/dla_corridor.hpp"

namespace riskplan {

class SifTable;

/// How the mass outside the 3 sigma ellipse is handled.
enum class SifTailMass {
  spread,  ///< scale the three ring masses by 1 / (1 - e^-4.5) (default)
  drop,    ///< ignore it: totals are 0.989 of the exact footprint's
};

/// Which Gamma_j formula.
enum class SifWeighting {
  conserving,   ///< ring densities p_k / ring area (the default; see the file comment)
  printed_000,  ///< 000 as printed: corridor m divided by A_m sigma
};

/// "spread" / "drop".
std::string_view to_string(SifTailMass tail);
/// Inverse of to_string. Throws InputError naming the value.
SifTailMass parse_sif_tail_mass(std::string_view text);
/// "conserving" / "printed_000".
std::string_view to_string(SifWeighting weighting);
/// Inverse of to_string. Throws InputError naming the value.
SifWeighting parse_sif_weighting(std::string_view text);

/// The navigation errors of 000 (standard deviations of independent normal errors at failure)
/// and the discretisation of the SIF. 000 prints no values; the defaults are assumptions for a
/// small fixed wing with GNSS navigation.
struct SifOptions {
  CorridorOptions corridor;
  double sigma_altitude_m = 2.0;       ///< sigma_h, height error [m], >= 0
  double sigma_airspeed_mps = 1.0;     ///< sigma_V, along-track speed error [m/s], >= 0
  double sigma_climb_rate_mps = 0.5;   ///< sigma_hdot, climb-rate error [m/s], >= 0
  double sigma_cross_track_m = 2.0;    ///< sigma_s, cross-track position error [m], >= 0
  double sigma_cross_speed_mps = 0.5;  ///< sigma_v, cross-track speed error [m/s], >= 0
  std::size_t samples = 2000;          ///< Monte Carlo draws per state, >= 100
  std::size_t ellipse_points = 100;    ///< points on each ellipse (000: 100), >= 8
  SifTailMass tail_mass = SifTailMass::spread;
  SifWeighting weighting = SifWeighting::conserving;

  /// Throws InputError naming the field; also when all along-track errors (sigma_h, sigma_V,
  /// sigma_hdot) or both cross-track errors are zero (the footprint would have no area).
  void validate() const;
};

/// The nominal state at failure the SIF depends on.
struct SifState {
  double ground_speed_mps = 0.0;  ///< V_0, horizontal speed [m/s], >= 0
  double altitude_m = 0.0;        ///< h_0, height above ground [m], > 0
  double climb_rate_mps = 0.0;    ///< hdot_0, positive up [m/s]
};

/// The impact point's distribution relative to the nominal event point (000: mu_x, mu_y,
/// sigma_x, sigma_y, rho_xy), along the track and across it (positive right) [m].
struct SifStats {
  double mean_along_m = 0.0;
  double mean_cross_m = 0.0;
  double sigma_along_m = 0.0;
  double sigma_cross_m = 0.0;
  double correlation = 0.0;
  std::size_t below_ground_draws = 0;  ///< draws that started at or below the ground
};

/// Masses of the sigma ring, the 2 sigma ring and the 3 sigma ring of a bivariate normal,
/// (1 - e^-1/2, e^-1/2 - e^-2, e^-2 - e^-9/2) = (0.3935, 0.4712, 0.1242) (000: 0.394, 0.471,
/// 0.124).
std::array<double, 3> sif_ring_masses();

/// The Monte Carlo of 000 for one state: `samples` draws of (dh, dV, dhdot, ds, dv) in that
/// order from Rng(seed), each through the fall model (drag coefficient `drag_coef`), mean and
/// sample covariance of the impact points. The same seed and state give the same numbers.
/// Throws InputError for an invalid state or options.
SifStats sif_monte_carlo(const SifState& state, const SifOptions& options, const DescentModel& fall,
                         double drag_coef, std::uint64_t seed);

/// The standard normal draws (dh, dV, dhdot, ds, dv) that sif_monte_carlo uses for a seed, in
/// order. Throws InputError for samples < 2.
std::vector<std::array<double, 5>> sif_standard_draws(std::size_t samples, std::uint64_t seed);

/// sif_monte_carlo with given standard normal draws (so that many states can share them, as the
/// SIF table does).
SifStats sif_monte_carlo(const SifState& state, const SifOptions& options, const DescentModel& fall,
                         double drag_coef, const std::vector<std::array<double, 5>>& draws);

/// First-order error propagation through the drag-free parabola (the reference the SIF table
/// divides by): t = (hdot + sqrt(hdot^2 + 2 g h)) / g, var t = (sigma_h^2 + t^2 sigma_hdot^2) /
/// (hdot^2 + 2 g h), sigma_x^2 = V^2 var t + sigma_V^2 (t^2 + var t), sigma_y^2 = sigma_s^2 +
/// sigma_v^2 (t^2 + var t), mean (V t, 0), no correlation. Throws InputError for an invalid
/// state.
SifStats sif_linearised_parabolic(const SifState& state, const SifOptions& options,
                                  double gravity_mps2 = kStandardGravity_mps2);

/// Weights of the three net corridors of a straight piece: t_e,c_m with the ring densities
/// folded in [s / m^2], i.e. each m^2 of corridor m adds p_F A_l t_e,c_m rho fatalities.
struct SifStraightWeights {
  std::array<double, 3> weight_s_per_m2{};
};

/// t_e,c_m for a straight piece flown at ground speed V > 0, for ellipses of the given stats and
/// ring masses `p` (after the tail handling), using the exact semi-elliptic exposure profile
/// L_k(y) / V (000 Fig. 12) averaged over each net corridor. `weighting` selects the formula.
/// Throws InputError for non-positive sigmas or speed, or |correlation| >= 1.
SifStraightWeights sif_straight_weights(const SifStats& stats, const std::array<double, 3>& p,
                                        SifWeighting weighting, double ground_speed_mps);

/// The SIF corridor evaluator of 000. Without a table every distinct state gets a fresh Monte
/// Carlo (cached within one evaluation); with a table (sif_table.hpp) states inside its domain
/// are interpolated and the others get a fresh Monte Carlo (counted in the report). Immutable;
/// evaluate() is thread-safe.
class SifCorridorEvaluator final : public RiskEvaluator {
 public:
  /// Throws InputError for invalid options.
  explicit SifCorridorEvaluator(const SifOptions& options = {},
                                std::shared_ptr<const SifTable> table = nullptr);
  std::string name() const override { return "sif"; }
  /// See RiskEvaluator; also throws InputError when the table was built for other inputs than
  /// the scene and options need (naming both keys), or for a degenerate footprint.
  RiskResult evaluate(const Trajectory& trajectory, const RiskScene& scene) const override;
  /// SifOptions::corridor.sheltering.
  ShelteringModel sheltering_model() const override { return options_.corridor.sheltering; }
  /// evaluate() plus the corridor pieces (levels 1-3).
  CorridorEvaluation evaluate_with_corridors(const Trajectory& trajectory,
                                             const RiskScene& scene) const;
  /// The options it was built with.
  const SifOptions& options() const { return options_; }

 private:
  CorridorEvaluation run(const Trajectory& trajectory, const RiskScene& scene,
                         bool keep_pieces) const;
  SifOptions options_;
  std::shared_ptr<const SifTable> table_;
};

}  // namespace riskplan
