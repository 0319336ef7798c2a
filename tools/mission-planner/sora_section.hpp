#pragma once
// The SORA 2.5 ground risk of a trajectory (issue 15 part 5) for `evaluate --json` and `report`:
// the Table 2 iGRC from the vehicle and the highest population density over the trajectory's
// footprint plus its ground risk buffer, and the raw Annex F iGRC from riskplan's critical area.

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "riskplan/missions/mission.hpp"
#include "riskplan/risk/evaluators/sora.hpp"

namespace riskplan::cli {

/// Impact angle of the critical area [deg]: 35 degrees below the horizontal, the glide the
/// JARUS critical-area model of Annex F assumes for its reference aircraft (riskplan's own
/// ballistic descents are steeper, its glides shallower; 35 degrees sits between them).
inline constexpr double kSoraImpactAngleDeg = 35.0;

/// What the SORA classification of one trajectory used and found.
struct SoraAssessment {
  SoraInputs inputs;
  SoraIgrc igrc;
  /// How max_speed_mps was found: "rotorcraft max_speed_mps" or "power-limited top level speed
  /// (optimizer primitive library, no power reserve)".
  std::string speed_source;
  /// Ground risk buffer [m]: the 1:1 rule, the highest height above ground along the trajectory.
  double ground_risk_buffer_m = 0.0;
  double max_height_agl_m = 0.0;
  double max_density_ppm2 = 0.0;   ///< over the footprint plus buffer [people/m^2]
  double critical_area_m2 = 0.0;   ///< 001 eq 6 at kSoraImpactAngleDeg, r_uav = dimension / 2
  double tlos_per_h = 1e-6;        ///< target level of safety [fatalities per flight hour]
  std::optional<double> raw_igrc;  ///< Annex F: 1 - log10(TLOS / (D A_c)); empty for D A_c = 0
};

/// The assessment of `trajectory` in `mission`. The footprint is the ground track sampled every
/// half population cell; a cell counts when its centre lies within the buffer of a sample.
/// Throws InputError when the vehicle's speed or dimension cannot be found (named).
SoraAssessment assess_sora(const Mission& mission, const NamedTrajectory& trajectory,
                           double tlos_per_h = 1e-6);

/// The `sora` JSON object of evaluate and report: igrc, column, row (with their labels),
/// description, the inputs, buffer, density, critical area and raw Annex F iGRC.
nlohmann::json sora_json(const SoraAssessment& assessment);

}  // namespace riskplan::cli
