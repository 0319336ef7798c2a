#pragma once
// International Standard Atmosphere (ISA), troposphere only.

namespace riskplan {

/// Air density of the ISA troposphere at a geometric altitude above mean sea level [kg/m^3]:
/// rho = rho0 (1 - L h / T0)^(g / (R L) - 1), with T0 = 288.15 K, L = 0.0065 K/m.
/// The altitude is used as geopotential altitude; below 3 km geometric and geopotential altitude
/// differ by less than 0.05%, far below the uncertainty of the air mass itself.
/// Valid from -500 m to 11000 m; throws InputError outside that range or for NaN.
double isa_density_kgpm3(double altitude_msl_m);

/// Derivative of isa_density_kgpm3 with respect to the altitude [kg/m^4]:
/// d rho / d h = -(g / (R L) - 1) (L / T0) rho / (1 - L h / T0) (negative: the air thins with
/// height). Same range and errors as isa_density_kgpm3.
double isa_density_slope_kgpm4(double altitude_msl_m);

/// Second derivative of isa_density_kgpm3 with respect to the altitude [kg/m^5]:
/// e (e - 1) (L / T0)^2 rho / (1 - L h / T0)^2 with e = g / (R L) - 1. Same range and errors.
double isa_density_curvature_kgpm5(double altitude_msl_m);

}  // namespace riskplan
