#pragma once
// The tightest margin of each flight limit over a route (issue 11 part 5: the `plan` JSON's
// `limits` object). Computed from the primitives alone, as a pilot would check them.

#include <optional>
#include <string>

#include "riskplan/core/vehicle.hpp"
#include "riskplan/optimizer/flight_limits.hpp"
#include "riskplan/primitives/trajectory.hpp"

namespace riskplan {

/// Smallest margin (limit - value; >= 0 within the limit) of each limit over a route, and where.
/// A margin is absent when the route has nothing it applies to (no junction between primitives,
/// a rotorcraft's bank).
struct FlightMargins {
  double min_airspeed_mps = 0.0;  ///< the band used [m/s]
  double max_airspeed_mps = 0.0;
  double airspeed_low_margin_mps = 0.0;    ///< min over primitives with V > 0 of V - min
  double airspeed_high_margin_mps = 0.0;   ///< min over primitives of max - V
  double power_margin_w = 0.0;             ///< min of (1 - reserve) P_max - P_required [W]
  std::optional<double> bank_margin_deg;   ///< fixed wing: max_bank - max |bank|
  std::optional<double> roll_margin_deg;   ///< min over junctions (and the start from wings level)
  std::optional<double> accel_margin_mps;  ///< min over junctions of accel * min(d) - |dV|
  double duration_margin_s = 0.0;          ///< min duration - min_primitive_s
  bool within = false;                     ///< every margin >= 0 (to 1e-9 relative rounding)
  std::string tightest;                    ///< name of the limit with the smallest relative margin
};

/// The margins of `trajectory` against `limits` with the airspeed band [min, max] resolved for
/// the vehicle (PrimitiveLibrary::min_airspeed_mps / max_airspeed_mps). The vehicle starts
/// wings level, so the first primitive's bank counts as a roll from 0. Throws InputError for an
/// empty trajectory or invalid limits.
FlightMargins flight_margins(const Trajectory& trajectory, const Vehicle& vehicle,
                             const FlightLimits& limits, double min_airspeed_mps,
                             double max_airspeed_mps, double reference_alt_msl_m,
                             double gravity_mps2 = 9.80665);

}  // namespace riskplan
