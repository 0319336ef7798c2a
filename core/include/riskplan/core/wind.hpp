#pragma once
// Wind, with the one conversion between the meteorological convention of mission files and the
// internal NED velocity (DESIGN.md: convert once, in one place).

#include <string>

#include "riskplan/core/types.hpp"

namespace riskplan {

/// Mean wind and its uncertainty. Direction is where the wind blows FROM, clockwise from north
/// (meteorological habit), in radians internally; mission files use degrees (`from_deg`).
struct Wind {
  double from_rad = 0.0;       ///< direction the wind comes from [rad], clockwise from north
  double from_std_rad = 0.0;   ///< standard deviation of that direction [rad]
  double speed_mps = 0.0;      ///< mean wind speed [m/s], >= 0
  double speed_std_mps = 0.0;  ///< standard deviation of the wind speed [m/s], >= 0

  /// Throws InputError naming the field for NaN or negative speeds/standard deviations.
  void validate() const;
  bool operator==(const Wind&) const = default;
};

/// Air velocity in the horizontal NED plane [m/s] for a wind blowing FROM `from_rad` (clockwise
/// from north) at `speed_mps`: the air moves towards from_rad + pi. A wind from the north (0)
/// gives (-speed, 0): it pushes things south.
Vec2 wind_velocity_ne(double from_rad, double speed_mps);

/// The direction psi used by 003/004 (the direction the air moves TO, counter-clockwise from
/// east) [rad] for a meteorological direction `from_rad`. psi = pi/2 - (from_rad + pi), wrapped.
double psi_from_meteorological(double from_rad);

/// Inverse of psi_from_meteorological.
double meteorological_from_psi(double psi_rad);

}  // namespace riskplan
