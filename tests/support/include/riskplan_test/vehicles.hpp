#pragma once
// Test vehicles shared by every test executable (core cannot see the missions catalogue).

#include "riskplan/core/vehicle.hpp"

namespace riskplan::test {

/// The Talon of 001 Table 2 (descent data) with assumed fixed-wing performance: S = 0.8 m^2,
/// b = 1.718 m, C_D0 = 0.03, K = 0.045, C_Lmax = 1.3, n_z,max = 3, 500 W. The feasibility tests'
/// hand computations use exactly these numbers.
Vehicle talon();

/// The DJI Phantom 4 of 001 Table 2 (descent data) with assumed rotor data: 4 rotors of
/// r = 0.12 m, kappa = 1.15, f = 0.02 m^2, 200 W, top speed 20 m/s.
Vehicle phantom();

}  // namespace riskplan::test
