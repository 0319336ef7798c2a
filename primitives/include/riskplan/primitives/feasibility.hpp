#pragma once
// Whether the vehicle can fly a primitive: load factor, lift coefficient and required power
// (000 eqs 5-7, corrected; see below) for fixed wings, momentum theory plus parasite power for
// rotorcraft. Each limit is reported as a margin (limit - value) an optimiser can constrain >= 0.
//
// Fixed wing (parabolic polar C_D = C_D0 + K C_L^2, q = 0.5 rho V^2):
//   n_z = cos(gamma) sqrt(1 + (V chidot / g)^2)          (000 eq 5 corrected)
//   C_L = n_z (W / S) / q                                  (000 eq 6)
//   P   = V (q S C_D0 + K (n_z W)^2 / (q S)) + W hdot      (000 eq 7 corrected)
// The printed eq 5, n_z = 1 + (V chidot / g)^2, is not the coordinated-turn load factor: lift
// balances W cos(gamma) in the vertical plane of the path and the centripetal force
// m V cos(gamma) chidot horizontally, so tan(bank) = V chidot / g. The printed eq 7,
// 0.5 rho V^2 S C_D0 + 2 K W^2 / (rho V^2 S) + W hdot, adds two drag forces [N] to a climb power
// [W]; the required power is drag times speed plus climb power, with the induced drag of the
// actual lift n_z W.
//
// Rotorcraft (momentum theory, disc normal to the thrust, total disc area A = N pi r^2): the
// thrust vector balances weight, parasite drag D = 0.5 rho V^2 f along the velocity and the
// centripetal force m V cos(gamma) chidot. With v_h = sqrt(T / (2 rho A)) and the freestream split
// into V_perp (along the thrust axis, > 0 climbing through the disc) and V_par (in the disc),
// the induced velocity solves Glauert's v_i = v_h^2 / sqrt(V_par^2 + (V_perp + v_i)^2) and
// P = T (kappa v_i + V_perp) = kappa T v_i + D V + W hdot.

#include <optional>
#include <string>
#include <vector>

#include "riskplan/core/vehicle.hpp"
#include "riskplan/primitives/primitive.hpp"
#include "riskplan/primitives/trajectory.hpp"

namespace riskplan {

/// Conditions the primitive is flown in.
struct FlightConditions {
  double altitude_msl_m = 0.0;  ///< highest altitude above sea level on the primitive [m]
  double gravity_mps2 = 9.80665;
};

/// Values and margins of one primitive. Margins are positive when within the limit.
struct PrimitiveFeasibility {
  bool feasible = false;
  /// Empty when feasible, else every violated limit with its value and limit, joined by "; ",
  /// e.g. "load factor 3.22 exceeds limit 3; power required 551 W exceeds available 500 W".
  std::string reason;
  /// Model caveat that does not by itself make the primitive infeasible, e.g. a rotorcraft in
  /// the vortex ring state: "outside momentum-theory range (vortex ring state): ...". Empty if
  /// none.
  std::string note;
  double air_density_kgpm3 = 0.0;
  double load_factor = 0.0;                ///< fixed wing n_z = L / W; rotorcraft T / W
  std::optional<double> lift_coefficient;  ///< C_L (fixed wing with V > 0 only)
  /// P_n [W]; negative when descending gives more power than the flight needs. +infinity for a
  /// fixed wing at V = 0 (the induced power grows without bound as V -> 0).
  double power_required_w = 0.0;
  std::optional<double> load_factor_margin;       ///< n_z,max - n_z (fixed wing only)
  std::optional<double> lift_coefficient_margin;  ///< C_L,max - C_L (fixed wing with V > 0)
  double power_margin_w = 0.0;  ///< P_max - P_n [W]; -infinity for a fixed wing at V = 0
  std::optional<double> airspeed_margin_mps;  ///< v_max - V [m/s] (rotorcraft only)
};

/// Feasibility of one primitive at the ISA density of `conditions.altitude_msl_m`. Never returns
/// NaN. A fixed wing at zero airspeed is infeasible with reason "fixed wing cannot fly at 0 m/s",
/// load factor 1 (margin n_z,max - 1), no lift coefficient, and infinite power required (margin
/// -infinity). A rotorcraft is limited by power and by rotorcraft.max_speed_mps. In the vortex
/// ring state (-2 v_h < V_perp < 0 with edgewise speed V_par < v_h) momentum theory does not
/// apply: `note` says "outside momentum-theory range", the power reported is the hover power
/// kappa T v_h at the same thrust, and the verdict rests on that power. For V_perp <= -2 v_h the
/// windmill-brake branch of the Glauert relation is used (note says so). A descent so steep and
/// fast that the required thrust would point downward is infeasible. Throws InputError for an
/// invalid vehicle, primitive, gravity, or an altitude outside the ISA model.
PrimitiveFeasibility check_feasibility(const Primitive& primitive, const Vehicle& vehicle,
                                       const FlightConditions& conditions = {});

/// Feasibility of each primitive of a trajectory, with the density at each primitive's highest
/// altitude (reference altitude `reference_alt_msl_m` + max(h at start, h at end)). Throws
/// InputError for an invalid vehicle or gravity, or naming the primitive whose altitude is
/// outside the ISA model.
std::vector<PrimitiveFeasibility> check_feasibility(const Trajectory& trajectory,
                                                    const Vehicle& vehicle,
                                                    double reference_alt_msl_m,
                                                    double gravity_mps2 = 9.80665);

}  // namespace riskplan
