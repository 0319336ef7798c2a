#pragma once
// Batched ballistic descent: the accurate model of ballistic.hpp (the exact solution of
// m v' = m g - c |v| v, 003 eq 1, tabulated by BallisticTable) over arrays of inputs in one call.
// Structure of arrays in and out, no virtual call per sample; each sample gives bit for bit what
// BallisticDescent(..., BallisticMethod::accurate).descend() gives for it, including the ODE
// fallback outside the table and the exact closed forms at h = 0 or C_D = 0.

#include <cstddef>

#include "riskplan/risk/descent/ballistic.hpp"

namespace riskplan {

/// A read-only strided view of doubles: element i is data[i * stride]. Stride 0 repeats one value
/// (a broadcast scalar); stride 1 is a contiguous array.
struct DoubleView {
  const double* data = nullptr;
  std::ptrdiff_t stride = 1;  ///< in elements (not bytes)
  /// Element i (no bounds check: i < the batch count).
  double operator[](std::size_t i) const { return data[static_cast<std::ptrdiff_t>(i) * stride]; }
};

/// Inputs of `count` descents, one view per quantity (each holding `count` elements, or one with
/// stride 0).
struct BallisticBatchInput {
  std::size_t count = 0;
  DoubleView mass_kg;            ///< m [kg], > 0
  DoubleView frontal_area_m2;    ///< A [m^2], > 0
  DoubleView drag_coef;          ///< C_D [-], >= 0 (0: the drag-free parabola)
  DoubleView altitude_m;         ///< h above ground at the failure [m], >= 0
  DoubleView vx_mps;             ///< horizontal speed [m/s], >= 0
  DoubleView vy_mps;             ///< vertical speed [m/s], down positive (003), finite
  DoubleView air_density_kgpm3;  ///< rho [kg/m^3], > 0
  DoubleView gravity_mps2;       ///< g [m/s^2], > 0
};

/// Output arrays of `count` elements each; the optional ones may be null (not written).
struct BallisticBatchOutput {
  double* distance_m = nullptr;        ///< horizontal distance to the impact [m] (required)
  double* time_s = nullptr;            ///< drop time [s] (required)
  double* impact_speed_mps = nullptr;  ///< |v| at impact [m/s] (required)
  double* impact_vx_mps = nullptr;     ///< horizontal impact velocity [m/s] (optional)
  double* impact_vy_mps = nullptr;     ///< vertical impact velocity, down positive (optional)
};

/// Evaluates every descent of `input` into `output` with `table` (default: the process-wide
/// table). Returns how many samples fell outside the table and were integrated (the slow path).
/// Throws InputError naming the quantity, the sample index and the value for a non-finite input,
/// m, A, rho or g <= 0, or h, v_x or C_D < 0 (nothing is written then); InputError for a null
/// view or output. Safe to call from several threads on different outputs.
std::size_t ballistic_descent_batch(const BallisticBatchInput& input,
                                    const BallisticBatchOutput& output,
                                    const BallisticTable& table = *default_ballistic_table());

}  // namespace riskplan
