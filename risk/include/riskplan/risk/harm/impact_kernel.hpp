#pragma once
// Impact kernels: the probability of impact per cell of a grid relative to the event point,
// with the probability-weighted mean impact energy per cell and the impact velocity (angle,
// horizontal and vertical speed) of the probability-weighted mean velocity per cell, as 001
// keeps the impact velocities per cell (3.1, 3.3, 3.6).
//
// Kernels come from
//  - Monte Carlo samples (kernel_from_samples: the histogram of the sample impact points);
//  - the descent model with deterministic quadrature of its uncertain inputs and 004 eq 6 for
//    the wind (build_kernel): M = sum_k p_k M_k, M_k the wind displacement PDF for drop time t_k,
//    each shifted to the no-wind impact point of its atoms. Heading is one of the uncertain
//    inputs, so 001's uniform heading is the distribution U(0, 2 pi), not another code path;
//  - the flyaway density (build_flyaway_kernel).
// Cell centres sit at integer multiples of the cell size, so the event point is a cell centre.
// Mass is 1 minus what falls outside the extent (lost_mass), conditioned on the physical part of
// the input distributions (rejected_fraction says how much was not).

#include <cstddef>
#include <string_view>

#include "riskplan/core/failure_rates.hpp"
#include "riskplan/core/grid.hpp"
#include "riskplan/core/types.hpp"
#include "riskplan/risk/descent/descent.hpp"
#include "riskplan/risk/descent/flyaway.hpp"
#include "riskplan/risk/descent/uncertainty.hpp"
#include "riskplan/risk/descent/wind_model.hpp"

namespace riskplan {

/// The four descent events of 004 2.2 / 001 3.1-3.4.
enum class DescentEvent { ballistic, glide, parachute, flyaway };

/// "ballistic", "glide", "parachute", "flyaway".
std::string_view to_string(DescentEvent event);
/// Inverse of to_string (also "uncontrolled_glide"). Throws InputError naming the value.
DescentEvent parse_descent_event(std::string_view text);

/// The failure rate of one event [events per flight hour], as stored (not validated).
double failure_rate_per_h(const FailureRates& rates, DescentEvent event);
/// `rates` with every event but `event` set to 0, to score one event alone.
FailureRates only_event(const FailureRates& rates, DescentEvent event);

/// Impact PDF cell size of 004 Table 4 [m]: ballistic 5, glide 50, parachute 20, flyaway 1000.
double table4_kernel_cell_m(DescentEvent event);
/// Population-map resolution of 004 Table 4 [m]: 25, 250, 100, 1000 (the grid the kernel is
/// correlated with in eq 7).
double table4_population_cell_m(DescentEvent event);

/// How a kernel is discretised.
struct KernelOptions {
  double cell_m = 5.0;  ///< cell side [m], > 0
  /// 0: the extent grows to hold all mass; > 0: the square [-e, e]^2 around the event point
  /// (rounded out to whole cells), mass outside it is lost_mass.
  double half_extent_m = 0.0;
  std::size_t max_cells = 16'000'000;          ///< larger grids are refused
  std::size_t nodes_per_dimension = 16;        ///< quadrature nodes per uncertain input, >= 1
  std::size_t max_descent_evaluations = 4096;  ///< nodes per input are reduced to fit, >= 1
  /// Spacing of heading, wind and drop-time nodes in impact displacement, in cells (> 0).
  double node_spacing_cells = 0.5;
  std::size_t max_nodes_per_axis = 512;     ///< cap on those node counts, >= 1
  ImpactFrame frame = ImpactFrame::ground;  ///< frame of the stored impact velocity/energy
  std::size_t flyaway_subsamples = 2;       ///< density samples per cell side, >= 1

  /// Options with the 004 Table 4 cell size of an event.
  static KernelOptions for_event(DescentEvent event);
  /// Throws InputError naming the field.
  void validate() const;
};

/// Impact probability per cell relative to the event point, with per-cell impact conditions.
class ImpactKernel {
 public:
  /// Assembles a kernel; all grids must share `probability`'s geometry. Throws InputError for
  /// mismatched geometry, negative or non-finite values, or lost_mass/rejected outside [0, 1].
  ImpactKernel(Grid<double> probability, Grid<double> mean_energy_j, Grid<double> mean_angle_rad,
               Grid<double> mean_horizontal_speed_mps, Grid<double> mean_vertical_speed_mps,
               double lost_mass, double rejected_fraction);

  /// Geometry relative to the event point: (0, 0) is the event, a cell centre.
  const GridGeometry& geometry() const { return probability_.geometry(); }
  double cell_m() const { return geometry().cell_m; }
  /// Impact probability per cell (sums to mass()).
  const Grid<double>& probability() const { return probability_; }
  /// Probability-weighted mean impact energy per cell [J] (0 where the probability is 0).
  const Grid<double>& mean_energy_j() const { return energy_; }
  /// Angle below the horizontal of the probability-weighted mean impact velocity per cell [rad].
  const Grid<double>& mean_angle_rad() const { return angle_; }
  /// Horizontal and vertical (down) components of that mean velocity [m/s].
  const Grid<double>& mean_horizontal_speed_mps() const { return horizontal_; }
  const Grid<double>& mean_vertical_speed_mps() const { return vertical_; }

  /// Total probability in the grid = 1 - lost_mass().
  double mass() const;
  /// Probability that fell outside the grid's extent.
  double lost_mass() const { return lost_mass_; }
  /// Probability of the input distributions that was unphysical and conditioned away.
  double rejected_fraction() const { return rejected_fraction_; }
  /// Mean impact point relative to the event [m] (over the mass in the grid).
  Vec2 mean_position_ne() const;
  /// Covariance of the impact point [m^2] (cell centres; over the mass in the grid).
  Eigen::Matrix2d covariance_ne() const;
  /// Expected impact energy [J] over the mass in the grid (001 eq 9 for the kernel).
  double expected_energy_j() const;
  /// The kernel's geometry moved so that its origin lies at `event_ne` in the map frame.
  GridGeometry placed_at(const Vec2& event_ne) const;

 private:
  Grid<double> probability_, energy_, angle_, horizontal_, vertical_;
  double lost_mass_ = 0.0;
  double rejected_fraction_ = 0.0;
};

/// Histogram of Monte Carlo impact points (each accepted sample weighs 1 / accepted count, in the
/// cell containing it), with the samples' energies and velocities averaged per cell. The
/// extent is options.half_extent_m or the samples' bounding box. Throws InputError for an empty
/// set or invalid options.
ImpactKernel kernel_from_samples(const ImpactSampleSet& samples, const KernelOptions& options);

/// The kernel of a descent model under uncertainty and wind, by quadrature of the uncertain
/// inputs (nodes_per_dimension each, fewer if the tensor product exceeds
/// max_descent_evaluations) and 004 eq 6 for the wind. Positions are deposited bilinearly, which
/// keeps the mean impact point exact and widens the spread by about a cell. Throws InputError for
/// invalid input, when no quadrature node is physical, or when the grid would exceed max_cells.
ImpactKernel build_kernel(const DescentModel& model, const DescentUncertainty& uncertainty,
                          const WindModel& wind, const KernelOptions& options);

/// The flyaway density integrated over each cell (flyaway_subsamples^2 midpoint samples),
/// with the constant impact conditions of the glide that ends it. The automatic extent covers
/// the support of the linear part and 6 sigma_va of the near part.
ImpactKernel build_flyaway_kernel(const FlyawayDensity& density, const KernelOptions& options);

}  // namespace riskplan
