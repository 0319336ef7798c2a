#pragma once
// A smooth risk field for the trajectory NLP (issue 6 part 3). Cell-wise risk is piecewise
// constant along a track, so a gradient-based solver sees a staircase; the field smooths the
// per-cell risk rate with a Gaussian and interpolates it with C1 bicubic (Catmull-Rom) patches, so
// that the risk integrated along a primitive with fixed quadrature is differentiable in the
// primitive's parameters. It is a surrogate: the NLP reports the exact evaluator's risk of its
// result. The field also carries a smooth clearance: signed distance to the nearest blocked cell
// (no-fly, or -1 in a risk map, 001 eqs 12-13) or to the map border, whichever is closer.

#include <optional>

#include "riskplan/core/grid.hpp"
#include "riskplan/risk/evaluators/corridor_geometry.hpp"
#include "riskplan/risk/evaluators/evaluator.hpp"

namespace riskplan {

/// Settings of the smoothing.
struct RiskFieldOptions {
  /// Standard deviation of the Gaussian smoothing [m], >= 0; 0 takes two cells. The kernel is cut
  /// at 3 sigma and renormalised over the cells inside the map, so the border is not darkened.
  double smoothing_sigma_m = 0.0;
  /// Uniform density of the calibration scene of for_linear_evaluator [people/m^2], > 0.
  double calibration_density_ppm2 = 1e-3;
  /// Share of a primitive's impact mass allowed beyond footprint_reach_m, in (0, 1).
  double lost_mass_fraction = 1e-3;

  /// Throws InputError naming the field.
  void validate() const;
};

/// The flight the linear-evaluator calibration flies: straight and level at this altitude and
/// airspeed.
struct CalibrationFlight {
  double altitude_m = 100.0;   ///< above the reference point [m], > 0
  double airspeed_mps = 20.0;  ///< [m/s], > 0
};

/// How the rate of a linear evaluator depends on the flight (fitted by for_linear_evaluator to
/// three calibration flights): rate(V, h) = rate_ref (V / V_ref)^a (h / h_ref)^b, and the
/// footprint's centre lies offset_ahead_m ahead of the vehicle along its heading.
struct FlightScaling {
  double airspeed_ref_mps = 0.0;  ///< 0: no scaling (a risk map: rate per hour at its altitude)
  double altitude_ref_m = 0.0;
  double airspeed_exponent = 0.0;  ///< a
  double altitude_exponent = 0.0;  ///< b
  double offset_ahead_m = 0.0;     ///< footprint centre ahead of the vehicle [m]
  /// Distance from the track within which all but lost_mass_fraction of the footprint's mass
  /// falls [m] (0 for a risk map): the track must keep it from the map border.
  double footprint_reach_m = 0.0;
  /// The factor (V / V_ref)^a (h / h_ref)^b, 1 without scaling; V and h clamped to >= 10% of the
  /// reference so a trial point of a solver stays finite.
  double factor(double airspeed_mps, double altitude_m) const;
  /// The factor and its partial derivatives d/dV [1/(m/s)] and d/dh [1/m] (zero where V or h is
  /// held at its 10% floor, and without scaling).
  double factor(double airspeed_mps, double altitude_m, double& d_airspeed_per_mps,
                double& d_altitude_per_m) const;
};

/// Smoothed risk rate and clearance over a grid. Immutable; const methods are thread-safe.
class RiskField {
 public:
  /// From a per-cell risk rate [fatalities per flight hour] (a risk map): cells < 0 are blocked
  /// (001 marks no-fly and obstacle cells -1) and take the largest rate of the map before
  /// smoothing, so that the smoothed risk rises towards them; `no_fly` (1 = blocked, optional)
  /// adds blocked cells. Throws InputError for a non-finite rate, a no-fly grid of another
  /// geometry or values other than 0/1, or invalid options.
  RiskField(const Grid<double>& rate_per_h, const std::optional<Grid<double>>& no_fly,
            const RiskFieldOptions& options = {});

  /// For an evaluator that is linear in population density (DLA, SIF, path POF): the evaluator
  /// scores straight level flights over a uniform-density copy of the scene's map (no sheltering,
  /// terrain, obstacles or no-fly) at the flight's airspeed and altitude, at 1.25 x the airspeed
  /// and at 1.5 x the altitude, to get c = risk rate per unit density [fatalities per flight
  /// hour per person/m^2] (000: p_F A_l for the DLA) and its power-law dependence on speed and
  /// altitude (scaling()); the field is c x the effective density rho (1 - p_S) of the
  /// evaluator's sheltering_model() (fatality_001 is refused), smoothed with the footprint's
  /// cross-track spread (at least one cell); the footprint's centre offset ahead of the vehicle and
  /// its reach come from the per-cell contributions of the first flight. The exact evaluator still
  /// scores every result (and the NLP corrects this surrogate with it, see
  /// TrajectoryProblemOptions::risk_correction). Blocked cells: the scene's no-fly layer. Throws
  /// InputError when the map is too small for the calibration flight (the message says so), for an
  /// invalid scene, flight or options.
  static RiskField for_linear_evaluator(const RiskEvaluator& evaluator, const RiskScene& scene,
                                        const CalibrationFlight& flight,
                                        const RiskFieldOptions& options = {});

  const GridGeometry& geometry() const { return rate_.geometry(); }
  /// The smoothed rate on the cell centres [fatalities per flight hour].
  const Grid<double>& smoothed_rate_per_h() const { return rate_; }
  /// Signed distance from each cell centre to the nearest blocked cell's edge [m]: positive in
  /// free cells, negative in blocked ones; a map without blocked cells holds the map diagonal.
  const Grid<double>& blocked_distance_m() const { return distance_; }
  /// The smoothing sigma actually used [m].
  double sigma_m() const { return sigma_m_; }
  /// The flight dependence of the rate (no scaling for a field built from a risk map).
  const FlightScaling& scaling() const { return scaling_; }

  /// Smoothed rate at a point [fatalities per flight hour], bicubic between cell centres. A
  /// point outside the map takes the value at the nearest point of the map (the clearance keeps
  /// tracks inside). Throws InputError for a non-finite point.
  double rate_per_h(const Vec2& point_ne) const;
  /// The rate and its gradient d/d(north, east) [fatalities per flight hour per m] (exact
  /// derivative of the bicubic; zero across a coordinate clamped onto the map).
  double rate_per_h(const Vec2& point_ne, Vec2& gradient_per_h_m) const;
  /// The rate, its gradient and its Hessian [per flight hour per m^2] (exact second derivatives
  /// of the bicubic within a cell; they jump on cell lines).
  double rate_per_h(const Vec2& point_ne, Vec2& gradient_per_h_m,
                    Eigen::Matrix2d& hessian_per_h_m2) const;
  /// Clearance at a point [m]: min(bicubic blocked_distance_m, signed distance to the map border
  /// (negative outside)). Throws InputError for a non-finite point.
  double clearance_m(const Vec2& point_ne) const;
  /// The clearance and its gradient [m per m] (of the nearer of the two distances).
  double clearance_m(const Vec2& point_ne, Vec2& gradient) const;
  /// The clearance, its gradient and Hessian [1/m] (zero where the border is the nearer).
  double clearance_m(const Vec2& point_ne, Vec2& gradient, Eigen::Matrix2d& hessian) const;
  /// Signed distance from a point to the map border [m], negative outside.
  double border_distance_m(const Vec2& point_ne) const;
  /// The border distance and its gradient [m per m]: the inward normal of the nearest side (the
  /// first of north, south, west, east at a tie).
  double border_distance_m(const Vec2& point_ne, Vec2& gradient) const;

 private:
  Grid<double> rate_;
  Grid<double> distance_;
  double sigma_m_ = 0.0;
  FlightScaling scaling_;
};

/// Separable Gaussian smoothing of a grid with standard deviation sigma [m] (cut at 3 sigma,
/// weights renormalised over the cells inside the map). sigma = 0 returns the grid unchanged.
/// Throws InputError for a negative or non-finite sigma or a non-finite value.
Grid<double> gaussian_smooth(const Grid<double>& grid, double sigma_m);

/// C1 bicubic (Catmull-Rom) interpolation between cell centres, the point clamped into the
/// rectangle of the outermost centres. Throws InputError for a non-finite point or an empty grid.
double sample_bicubic(const Grid<double>& grid, const Vec2& point_ne);
/// The same value, and when `gradient_ne` is not null its exact gradient d/d(north, east) [value
/// per m] (the interpolant is C1, so the gradient is continuous; zero along a coordinate clamped
/// onto the outermost centres).
double sample_bicubic(const Grid<double>& grid, const Vec2& point_ne, Vec2* gradient_ne);
/// The same, and when `hessian_ne` is not null its Hessian d2/d(north, east)^2 [value per m^2]
/// (exact within a cell, jumping on cell lines; zero across a clamped coordinate).
double sample_bicubic(const Grid<double>& grid, const Vec2& point_ne, Vec2* gradient_ne,
                      Eigen::Matrix2d* hessian_ne);

}  // namespace riskplan
