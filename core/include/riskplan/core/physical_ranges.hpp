#pragma once
// The documented range of every physical input (missions/README.md, "Accepted ranges"). Mission
// keys and command-line options are checked against these at load, so that no product or power
// of accepted inputs can overflow downstream (e.g. mass x g^2 / area stays far below 1e300).
// The bounds are generous (several times any real small or medium UAS) and are not model limits.

#include <string>
#include <string_view>

namespace riskplan {

/// A closed range [lo, hi] (open at lo when lo_open) with its unit, for messages.
struct PhysicalRange {
  double lo = 0.0;
  double hi = 0.0;
  std::string_view unit;
  bool lo_open = false;  ///< (lo, hi]: lo itself is refused (masses, areas, durations)

  /// True when `value` is finite and inside the range.
  bool contains(double value) const;
  /// "(0, 10000] kg".
  std::string describe() const;
};

/// Throws InputError "<what> = <value> is outside the accepted range <range>" unless `value` is
/// in `range` (NaN and infinities never are).
void require_in_range(double value, const PhysicalRange& range, const std::string& what);

namespace ranges {
inline constexpr PhysicalRange mass_kg{0.0, 1e4, "kg", true};
inline constexpr PhysicalRange area_m2{0.0, 1e3, "m^2", true};
inline constexpr PhysicalRange area_or_zero_m2{0.0, 1e3, "m^2"};
inline constexpr PhysicalRange length_m{0.0, 1e3, "m", true};
inline constexpr PhysicalRange power_w{0.0, 1e8, "W", true};
inline constexpr PhysicalRange speed_mps{0.0, 300.0, "m/s", true};    ///< airspeeds > 0
inline constexpr PhysicalRange speed_or_zero_mps{0.0, 300.0, "m/s"};  ///< hover allowed
inline constexpr PhysicalRange vertical_speed_mps{-300.0, 300.0, "m/s"};
inline constexpr PhysicalRange speed_std_mps{0.0, 100.0, "m/s"};
inline constexpr PhysicalRange wind_speed_mps{0.0, 100.0, "m/s"};  ///< above any recorded gust
inline constexpr PhysicalRange wind_speed_std_mps{0.0, 50.0, "m/s"};
inline constexpr PhysicalRange turn_rate_deg_s{-720.0, 720.0, "deg/s"};
inline constexpr PhysicalRange duration_s{0.0, 1e6, "s", true};
inline constexpr PhysicalRange duration_or_zero_s{0.0, 1e6, "s"};
inline constexpr PhysicalRange delay_s{0.0, 1e3, "s"};
inline constexpr PhysicalRange drag_coef{0.0, 10.0, ""};
inline constexpr PhysicalRange glide_ratio{0.0, 100.0, ""};
inline constexpr PhysicalRange lift_coef{0.0, 10.0, "", true};
inline constexpr PhysicalRange load_factor{1.0, 20.0, ""};
inline constexpr PhysicalRange power_factor{1.0, 10.0, ""};
inline constexpr PhysicalRange failure_rate_per_h{0.0, 100.0, "per flight hour"};
inline constexpr PhysicalRange lambda_per_s{0.0, 1e3, "per s"};
inline constexpr PhysicalRange risk_per_h{0.0, 1e3, "fatalities per flight hour", true};
inline constexpr PhysicalRange risk_per_mission{0.0, 1e3, "fatalities per mission", true};
inline constexpr PhysicalRange air_density_kgpm3{0.0, 10.0, "kg/m^3", true};
inline constexpr PhysicalRange gravity_mps2{0.0, 100.0, "m/s^2", true};
inline constexpr PhysicalRange altitude_m{-1e3, 2e4, "m"};  ///< above the reference point
inline constexpr PhysicalRange altitude_positive_m{0.0, 2e4, "m", true};
inline constexpr PhysicalRange reference_alt_m{-1e3, 1e4, "m"};  ///< above the ellipsoid
inline constexpr PhysicalRange agl_m{0.0, 2e4, "m"};
inline constexpr PhysicalRange position_m{-1e7, 1e7, "m"};  ///< north/east of the reference
inline constexpr PhysicalRange tolerance_m{0.0, 1e5, "m", true};
inline constexpr PhysicalRange heading_tolerance_deg{0.0, 180.0, "deg", true};  ///< goal headings
inline constexpr PhysicalRange cell_m{0.0, 1e5, "m", true};
inline constexpr PhysicalRange clearance_m{0.0, 1e4, "m"};
inline constexpr PhysicalRange population_ppm2{0.0, 100.0, "people/m^2"};  ///< crowds: ~4
inline constexpr PhysicalRange height_m{-1e3, 1e4, "m"};  ///< terrain and obstacle heights
inline constexpr PhysicalRange memory_gb{0.0, 1e6, "GB", true};
}  // namespace ranges

}  // namespace riskplan
