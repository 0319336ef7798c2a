#pragma once
// Ballistic descent with quadratic drag, m v' = m g - c |v| v, c = rho C_D A / 2 (003 eq 1).
//
// Four ways to compute it (BallisticMethod):
//  - accurate (default): the exact ODE solution, tabulated once over its three non-dimensional
//    inputs (v_x / Gamma, v_y / Gamma, c h / m; Gamma = sqrt(m g / c)) and interpolated
//    (BallisticTable). Outside the table it integrates the ODE. Error against the ODE is a few
//    tenths of a percent over the range of the issue grid (see
//    tests/risk/descent/ballistic_test.cpp).
//  - printed_003: 003 section II-C "actual calculations" with the truncated continued fraction
//    for the crossing time (eq 14), kept for comparison with published numbers. It is off by
//    tens of percent for light, draggy aircraft; where it has no real value (|v_y| >= Gamma) or
//    gives a non-finite number the ODE is used and the result says "ode".
//  - semi_decoupled: 003 eqs 2-3 with the v_x = v_y crossing solved exactly (as 003 suggests).
//  - ode: always integrate (the reference).

#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "riskplan/risk/descent/descent.hpp"
#include "riskplan/risk/descent/ode.hpp"

namespace riskplan {

struct BallisticBatchInput;
struct BallisticBatchOutput;

/// Vehicle and environment of a ballistic descent. The drag coefficient is per failure
/// (DescentInput::drag_coef) because it is uncertain (003 Table I).
struct BallisticParams {
  double mass_kg = 1.0;                               ///< m, > 0
  double frontal_area_m2 = 0.1;                       ///< A, > 0
  double air_density_kgpm3 = kSeaLevelDensity_kgpm3;  ///< rho, > 0
  double gravity_mps2 = kStandardGravity_mps2;        ///< g, > 0
  /// Throws InputError naming the field.
  void validate() const;
};

/// Which computation BallisticDescent uses (see the top of this header).
enum class BallisticMethod { accurate, printed_003, semi_decoupled, ode };

/// "accurate", "003", "semi_decoupled", "ode".
std::string_view to_string(BallisticMethod method);
/// Inverse of to_string (also accepts "table" for accurate). Throws InputError naming the value.
BallisticMethod parse_ballistic_method(std::string_view text);

/// Impact of the unit drag descent (UnitDragRhs): time in Gamma / g, distance in m / c,
/// velocities in Gamma.
struct UnitImpact {
  double time = 0.0;
  double distance = 0.0;
  double vx = 0.0;
  double vy = 0.0;
  double angle_rad = 0.0;  ///< atan2(vy, vx)
};

/// Shape of a BallisticTable: axis ranges and node counts.
struct BallisticTableOptions {
  double max_vx = 8.0;            ///< largest v_x / Gamma, > 0
  double max_abs_vy = 1.5;        ///< largest |v_y| / Gamma, > 0
  double min_height = 1e-4;       ///< smallest c h / m, > 0
  double max_height = 1e3;        ///< largest c h / m, > min_height
  double max_froude = 50.0;       ///< largest (v_x/Gamma)^2 / (c h/m) = v_x^2 / (g h) served
  std::size_t vx_nodes = 31;      ///< nodes on sqrt(v_x / Gamma), >= 2
  std::size_t vy_nodes = 61;      ///< nodes on v_y / Gamma, >= 2
  std::size_t height_nodes = 71;  ///< nodes on ln(c h / m), >= 2
  OdeOptions ode{1e-10, 1e-12};   ///< integrator tolerances for the nodes
  /// Throws InputError naming the field.
  void validate() const;
};

/// The exact solution of the unit drag descent (UnitDragRhs), tabulated over
/// (a = v_x/Gamma, b = v_y/Gamma, H = c h/m) and interpolated trilinearly in (sqrt(a), b, ln H).
/// What is tabulated are slowly varying ratios to cheap references (drop time to the drag-free
/// one plus H, distance to a t/(1+t), v_x to a, v_y to the drag-free v_y saturated at 1), so the
/// interpolation error stays near 0.1%. Immutable after construction.
class BallisticTable {
 public:
  /// Integrates one trajectory per (a, b) node through all height nodes. Throws InputError for
  /// invalid options.
  explicit BallisticTable(const BallisticTableOptions& options = {});

  /// The interpolated impact, or std::nullopt outside the table's domain (a > max_vx, |b| >
  /// max_abs_vy, H outside [min_height, max_height], a^2 / H > max_froude, or non-finite).
  std::optional<UnitImpact> lookup(double a, double b, double height) const;

  const BallisticTableOptions& options() const { return options_; }

 private:
  // The batched descent (ballistic_batch.hpp) repeats lookup() inline over arrays.
  friend std::size_t ballistic_descent_batch(const BallisticBatchInput& input,
                                             const BallisticBatchOutput& output,
                                             const BallisticTable& table);
  std::size_t index(std::size_t i, std::size_t j, std::size_t k) const {
    return (i * options_.vy_nodes + j) * options_.height_nodes + k;
  }
  BallisticTableOptions options_;
  double a_step_ = 0.0;  // step of sqrt(a / max_vx) scaled to [0, vx_nodes - 1]
  double b_step_ = 0.0;
  double s_min_ = 0.0;
  double s_step_ = 0.0;
  // Reciprocals for the lookup, which must not divide more than it has to.
  double inv_max_vx_ = 0.0, inv_b_step_ = 0.0, inv_s_step_ = 0.0;
  std::vector<std::array<float, 4>> nodes_;
};

/// The table built with default options, built once per process on first use (thread-safe) and
/// never modified afterwards.
std::shared_ptr<const BallisticTable> default_ballistic_table();

/// Ballistic descent with quadratic drag (003 section II). Uses altitude, both speeds and the
/// drag coefficient; negative vertical speed is a climb. A zero drag coefficient is the
/// drag-free parabola.
class BallisticDescent final : public DescentModel {
 public:
  /// Throws InputError for invalid parameters or a null table.
  explicit BallisticDescent(
      const BallisticParams& params, BallisticMethod method = BallisticMethod::accurate,
      std::shared_ptr<const BallisticTable> table = default_ballistic_table());
  DescentResult descend(const DescentInput& input) const override;
  std::uint32_t uses() const override {
    return kUsesAltitude | kUsesAirspeed | kUsesVerticalSpeed | kUsesDragCoef;
  }
  double mass_kg() const override { return params_.mass_kg; }
  std::string_view name() const override { return "ballistic"; }

  const BallisticParams& params() const { return params_; }
  BallisticMethod method() const { return method_; }
  /// c = rho C_D A / 2 [kg/m] for a drag coefficient.
  double drag_factor(double drag_coef) const {
    return 0.5 * params_.air_density_kgpm3 * drag_coef * params_.frontal_area_m2;
  }

 private:
  DescentResult by_ode(const DescentInput& input, double c) const;
  BallisticParams params_;
  double inv_mass_ = 0.0;
  BallisticMethod method_;
  std::shared_ptr<const BallisticTable> table_;
};

/// The printed closed form of 003 II-C "actual calculations" for c > 0, h > 0: distance, time and
/// impact velocity, or std::nullopt where it has no finite real value (|v_y| >= Gamma, or an
/// intermediate that is not finite). v_x >= 0.
std::optional<DragDescentSolution> ballistic_printed_003(double mass_kg, double c_kgpm,
                                                         double gravity_mps2, double altitude_m,
                                                         double vx_mps, double vy_mps);

/// The semi-decoupled model of 003 eqs 2-3 with the exact crossing time (Newton/bisection on the
/// monotone v_x(t) - v_y(t)), or std::nullopt for v_y >= Gamma, where eq 7 has no real value.
std::optional<DragDescentSolution> ballistic_semi_decoupled(double mass_kg, double c_kgpm,
                                                            double gravity_mps2, double altitude_m,
                                                            double vx_mps, double vy_mps);

}  // namespace riskplan
