#pragma once
// The deterministic lethal area (DLA) risk corridor of 000 ("Deterministic Approach" and "Risk
// Evaluation by means of the DLA"), and the machinery the SIF corridor shares with it: options,
// the fall model, the DLA's size and position relative to the vehicle, and the split of a
// trajectory into corridor pieces.
//
// Risk of primitive j (000): Gamma_j = p_F sum_i A_c,i (t_e / t_M) rho_i, the expected
// fatalities per flight hour it adds to the mission; this code reports p_F sum_i A_c,i t_e rho_i
// as fatalities_per_mission (so Gamma_j = fatalities_per_mission / t_M) and the mission total
// per flight hour as sum_j Gamma_j.
//
// Choices the paper leaves open, made here:
//  - p_F is the failure rate of the events the method models: by default the ballistic rate
//    (loss of lift or power, the event that ends in the fall 000 describes), optionally the
//    total rate of all four events (every failure treated as a ballistic fall: conservative).
//  - The DLA of a piece is taken at the state halfway through it, with the height above the
//    terrain under the vehicle there. Primitives whose height above ground changes (climbs,
//    descents, or any primitive over a terrain layer) are split into pieces of at most
//    piece_length_m of ground track; the default 5 m changes totals by far less than 0.1%
//    (tests/risk/evaluators/dla_corridor_test.cpp).
//  - Straight pieces: the band swept by the DLA's centre, of the DLA's width and exactly the
//    piece's length, t_e = l / V (000 Fig. 9); consecutive pieces tile the band.
//  - Turning pieces: the annulus sector between R_i and R_e swept by the DLA's centre (the
//    radii from the rectangle's corners, rectangle_turn_radii, which reduce to 000 eq 8 when the
//    rectangle lies ahead of the vehicle), with t_e the area-weighted average over the sector
//    as drawn (arcs as polygons at spatial_step_m), t_e = A_l dt / A_sector, so that
//    sum A_c t_e = A_l dt holds exactly (000 Fig. 10 averages along a radius instead).
//  - A primitive that moves less than the DLA's own length (hover, slow flight: the case where
//    000 Figs 9b and 11 diverge) is scored with the DLA itself at its midpoint state and
//    t_e = the primitive's duration: nobody is exposed longer than the primitive lasts.
//  - Mean wind is ignored, as in 000 (the path-POF evaluator models wind).

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "riskplan/core/failure_rates.hpp"
#include "riskplan/core/vehicle.hpp"
#include "riskplan/primitives/trajectory.hpp"
#include "riskplan/risk/descent/ballistic.hpp"
#include "riskplan/risk/descent/descent.hpp"
#include "riskplan/risk/evaluators/corridor_geometry.hpp"
#include "riskplan/risk/evaluators/evaluator.hpp"
#include "riskplan/risk/harm/lethal_area.hpp"

namespace riskplan {

/// The fall after the failure.
enum class FallModel {
  parabolic,  ///< drag-free parabola, as in 000
  ballistic,  ///< quadratic drag (003, ballistic.hpp), vehicle frontal area and mean C_D
};

/// "parabolic" / "ballistic".
std::string_view to_string(FallModel model);
/// Inverse of to_string. Throws InputError naming the value.
FallModel parse_fall_model(std::string_view text);

/// Which failure rate of the mission is 000's p_F.
enum class FailureRateSource {
  ballistic,  ///< the ballistic (loss of lift/power) rate only: the event the fall models
  total,      ///< the sum over all four events, each treated as a ballistic fall
};

/// "ballistic" / "total".
std::string_view to_string(FailureRateSource source);
/// Inverse of to_string. Throws InputError naming the value.
FailureRateSource parse_failure_rate_source(std::string_view text);

/// p_F [events per flight hour] for a source. Throws InputError for a negative or non-finite
/// rate.
double corridor_failure_rate_per_h(const FailureRates& rates, FailureRateSource source);

/// Options of the corridor evaluators (DLA, and the corridor part of the SIF).
struct CorridorOptions {
  FallModel fall_model = FallModel::parabolic;
  BallisticMethod ballistic_method = BallisticMethod::accurate;  ///< for FallModel::ballistic
  FailureRateSource failure_rate = FailureRateSource::ballistic;
  ShelteringModel sheltering = ShelteringModel::linear;  ///< used when a sheltering layer exists
  PersonSize person{};             ///< r_p = 0.3 m, h_p = 1.8 m (assumed; 000 gives no values)
  double vehicle_width_m = 0.0;    ///< b [m], >= 0; 0 takes the wing span (fixed wing) or twice
                                   ///< the characteristic radius (rotorcraft) of the vehicle
  double spatial_step_m = 5.0;     ///< arc sampling and map-exit check step [m], > 0 (000: 5 m)
  double piece_length_m = 5.0;     ///< longest piece where the height above ground varies, > 0
  double air_density_kgpm3 = 0.0;  ///< for the drag fall, >= 0; 0: ISA at the reference altitude
  bool keep_cells = true;          ///< fill PrimitiveRisk::cells

  /// Throws InputError naming the field.
  void validate() const;
};

/// The DLA of one failure state: 000's rectangle envelope placed relative to the vehicle. In the
/// body frame (along the heading, across positive right) it spans along [along_lo_m,
/// along_hi_m] = [D - d - L_s, D + (sqrt7 - 1) d + L_s] and across cross_m +- L_s, where D is the
/// fall distance, d = h_p / tan(gamma) the final segment and L_s = sqrt7 (r_p + b/2): the extra
/// (sqrt7 - 1) d lies beyond the impact point (000 Fig. 3b, eq 8).
struct DlaFootprint {
  double fall_distance_m = 0.0;  ///< D, along-track distance to the impact point [m]
  double cross_m = 0.0;          ///< cross-track offset of the impact point [m]
  double fall_time_s = 0.0;
  double impact_angle_rad = 0.0;  ///< gamma at impact, below the horizontal
  double impact_energy_j = 0.0;
  double final_segment_m = 0.0;  ///< d
  double half_width_m = 0.0;     ///< L_s
  double along_lo_m = 0.0;
  double along_hi_m = 0.0;
  double length_m = 0.0;  ///< l = sqrt7 (b + 2 r_p + d)
  double width_m = 0.0;   ///< sqrt7 (b + 2 r_p)
  double area_m2 = 0.0;   ///< A_l = l x width

  /// Along-track position of the rectangle's centre [m].
  double center_along_m() const { return 0.5 * (along_lo_m + along_hi_m); }
};

/// The DLA for a fall result, vehicle width b and person. Throws InputError for b <= 0, an
/// invalid person or an impact angle outside (0, pi/2] (e.g. a failure at ground level).
DlaFootprint dla_footprint(const DescentResult& fall, double vehicle_width_m,
                           const PersonSize& person);

/// Exposure time of a straight primitive, t_e = l / V [s] (000 Fig. 9b). Throws InputError for
/// V <= 0.
double dla_straight_exposure_s(const DlaFootprint& dla, double ground_speed_mps);

/// Average exposure time over the annulus a turning DLA sweeps, 2 A_l / (|chidot| (R_e^2 -
/// R_i^2)) [s] (000 Figs 10-11; area-weighted, see the file comment), for ground speed V >= 0 and
/// turn rate chidot != 0 (R = V / chidot). Throws InputError otherwise.
double dla_turn_exposure_s(const DlaFootprint& dla, double ground_speed_mps,
                           double turn_rate_radps);

/// b for a vehicle: options.vehicle_width_m when > 0, else the wing span (fixed wing) or twice
/// the characteristic radius (rotorcraft). Throws InputError naming the field when it is 0.
double corridor_vehicle_width_m(const Vehicle& vehicle, const CorridorOptions& options);

/// Air density for the drag fall: options.air_density_kgpm3 when > 0, else ISA at the scene's
/// reference altitude. Throws InputError outside the ISA range.
double corridor_air_density_kgpm3(const RiskScene& scene, const CorridorOptions& options);

/// The fall model of the options for a vehicle (ballistic: frontal area from the vehicle's
/// descent parameters). Throws InputError for invalid vehicle data.
std::unique_ptr<DescentModel> make_corridor_fall_model(const CorridorOptions& options,
                                                       const Vehicle& vehicle,
                                                       double air_density_kgpm3);

/// One stretch of a primitive over which the DLA is held constant.
struct CorridorSample {
  double tau0_s = 0.0;  ///< start time into the primitive [s]
  double tau1_s = 0.0;  ///< end time into the primitive [s]
  State start;
  State end;
  State mid;                    ///< state at (tau0 + tau1) / 2, where the fall is evaluated
  double altitude_agl_m = 0.0;  ///< height above the terrain under `mid` [m], > 0
  DescentResult fall;           ///< nominal fall from `mid`
};

/// A primitive cut into corridor samples.
struct PrimitivePlan {
  std::size_t index = 0;
  Primitive primitive;
  double ground_speed_mps = 0.0;
  bool turning = false;                ///< false also for turns too gentle to bend the track
  double signed_turn_radius_m = 0.0;   ///< V cos(gamma) / chidot, positive right; 0 when straight
  std::vector<CorridorSample> pieces;  ///< consecutive, covering [0, duration]
  CorridorSample whole;                ///< one sample over the whole primitive
};

/// Splits a trajectory into corridor samples and runs the nominal fall for each. Throws
/// InputError for an empty trajectory, a ground track that leaves the map (naming the point and
/// time), a height above ground <= 0, or more than 10^6 pieces.
std::vector<PrimitivePlan> plan_corridor(const Trajectory& trajectory, const RiskScene& scene,
                                         const CorridorOptions& options, const DescentModel& fall,
                                         double drag_coef);

/// A risk result together with the corridor pieces it came from (for plots).
struct CorridorEvaluation {
  RiskResult result;
  std::vector<CorridorPiece> pieces;
};

/// The DLA corridor evaluator of 000. Immutable; evaluate() is thread-safe.
class DlaCorridorEvaluator final : public RiskEvaluator {
 public:
  /// Throws InputError for invalid options.
  explicit DlaCorridorEvaluator(const CorridorOptions& options = {});
  std::string name() const override { return "dla"; }
  /// See RiskEvaluator; also throws InputError for invalid failure rates, vehicle or cells
  /// with invalid density or sheltering values inside the corridor.
  RiskResult evaluate(const Trajectory& trajectory, const RiskScene& scene) const override;
  /// CorridorOptions::sheltering.
  ShelteringModel sheltering_model() const override { return options_.sheltering; }
  /// evaluate() plus the corridor pieces.
  CorridorEvaluation evaluate_with_corridors(const Trajectory& trajectory,
                                             const RiskScene& scene) const;
  /// The options it was built with.
  const CorridorOptions& options() const { return options_; }

 private:
  CorridorEvaluation run(const Trajectory& trajectory, const RiskScene& scene,
                         bool keep_pieces) const;
  CorridorOptions options_;
};

/// Fills the mission totals of a result (per mission, per flight hour, per primitive per hour)
/// from its primitives' fatalities_per_mission and the duration. Used by the corridor
/// evaluators.
void finish_corridor_result(RiskResult& result, const Trajectory& trajectory);

}  // namespace riskplan
