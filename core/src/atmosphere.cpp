#include "riskplan/core/atmosphere.hpp"

#include <cmath>
#include <string>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"
#include "riskplan/core/types.hpp"

namespace riskplan {
namespace {
constexpr double kT0_K = 288.15;          // ISA sea-level temperature
constexpr double kLapse_Kpm = 0.0065;     // troposphere lapse rate
constexpr double kGasConstant = 287.053;  // specific gas constant of dry air [J/(kg K)]
constexpr double kMinAltitude_m = -500.0;
constexpr double kMaxAltitude_m = 11000.0;  // tropopause: the lapse-rate model ends here
}  // namespace

double isa_density_kgpm3(double altitude_msl_m) {
  require_finite(altitude_msl_m, "altitude for the ISA density");
  if (altitude_msl_m < kMinAltitude_m || altitude_msl_m > kMaxAltitude_m) {
    throw InputError("altitude " + format_exact(altitude_msl_m) +
                     " m is outside the ISA troposphere model (-500 m to 11000 m)");
  }
  const double exponent = kStandardGravity_mps2 / (kGasConstant * kLapse_Kpm) - 1.0;
  return kSeaLevelDensity_kgpm3 * std::pow(1.0 - kLapse_Kpm * altitude_msl_m / kT0_K, exponent);
}

double isa_density_slope_kgpm4(double altitude_msl_m) {
  const double rho = isa_density_kgpm3(altitude_msl_m);  // checks the range
  const double exponent = kStandardGravity_mps2 / (kGasConstant * kLapse_Kpm) - 1.0;
  return -exponent * (kLapse_Kpm / kT0_K) * rho / (1.0 - kLapse_Kpm * altitude_msl_m / kT0_K);
}

double isa_density_curvature_kgpm5(double altitude_msl_m) {
  const double rho = isa_density_kgpm3(altitude_msl_m);  // checks the range
  const double exponent = kStandardGravity_mps2 / (kGasConstant * kLapse_Kpm) - 1.0;
  const double u = 1.0 - kLapse_Kpm * altitude_msl_m / kT0_K;
  return exponent * (exponent - 1.0) * (kLapse_Kpm / kT0_K) * (kLapse_Kpm / kT0_K) * rho / (u * u);
}

}  // namespace riskplan
