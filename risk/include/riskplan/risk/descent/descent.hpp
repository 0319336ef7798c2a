#pragma once
// What happens after a failure: the descent models of 000, 003 and 004 behind one interface. Each
// gives the impact point relative to the event point (along and across the track through the
// air, before wind), the drop time and the impact velocity, from the state at failure.

#include <cstdint>
#include <string>
#include <string_view>

#include "riskplan/core/types.hpp"

namespace riskplan {

/// How a DescentResult was computed.
enum class DescentMethod {
  closed_form,        ///< an exact closed form (parabola, glide, drag-free fall, zero height)
  printed_003,        ///< 003 section II-C "actual calculations" with the continued fraction (14)
  semi_decoupled,     ///< 003 eqs 2-3 with the v_x = v_y crossing solved exactly
  table,              ///< interpolated exact drag solution (BallisticTable)
  ode,                ///< the drag ODE m v' = m g - c|v|v integrated (003 eq 1)
  ode_then_terminal,  ///< parachute: drag ODE during the deployment delay, then terminal drop
};

/// "closed_form", "003", "semi_decoupled", "table", "ode", "ode_then_terminal".
std::string_view to_string(DescentMethod method);

/// The state at failure plus the per-failure model parameters that are uncertain (drawn per
/// sample, see uncertainty.hpp). A model reads only the fields it uses (DescentModel::uses).
struct DescentInput {
  double altitude_m = 0.0;           ///< height above ground at failure [m], >= 0
  double airspeed_mps = 0.0;         ///< horizontal airspeed at failure [m/s], >= 0
  double vertical_speed_mps = 0.0;   ///< vertical speed at failure [m/s], down positive (003)
  double heading_rad = 0.0;          ///< course through the air [rad], clockwise from north
  double drag_coef = 0.9;            ///< C_D in ballistic descent, >= 0 (003 Table I)
  double glide_ratio = 12.0;         ///< horizontal per vertical distance in a glide, > 0
  double parachute_drag_coef = 1.3;  ///< C_d,p of the parachute, > 0 (004 eq 2)

  /// Throws InputError naming the field for NaN/infinity or a negative altitude or airspeed
  /// (model-specific fields are checked by the model that uses them).
  void validate() const;
};

/// Which DescentInput fields a model's result depends on (bit set of DescentInputField).
enum DescentInputField : std::uint32_t {
  kUsesAltitude = 1u << 0,
  kUsesAirspeed = 1u << 1,
  kUsesVerticalSpeed = 1u << 2,
  kUsesDragCoef = 1u << 3,
  kUsesGlideRatio = 1u << 4,
  kUsesParachuteDragCoef = 1u << 5,
};

/// Impact relative to the event point in the air frame (no wind). Along-track distance is
/// measured in the direction of the heading, cross-track positive to the right of it.
struct DescentResult {
  double distance_m = 0.0;        ///< along-track distance from the event point [m]
  double cross_m = 0.0;           ///< cross-track offset, positive right [m]
  double time_s = 0.0;            ///< drop time from the event to ground contact [s]
  double impact_vx_mps = 0.0;     ///< horizontal impact velocity along the track [m/s]
  double impact_vy_mps = 0.0;     ///< vertical impact velocity, down positive [m/s]
  double impact_speed_mps = 0.0;  ///< |v| at impact [m/s]
  double impact_angle_rad = 0.0;  ///< angle of the impact velocity below the horizontal [rad]
  double impact_energy_j = 0.0;   ///< kinetic energy 0.5 m |v|^2 at impact [J] (001 eq 11)
  DescentMethod method = DescentMethod::closed_form;
};

/// A descent model. Implementations are immutable after construction, so descend() may be called
/// from many threads at once.
class DescentModel {
 public:
  virtual ~DescentModel() = default;
  /// The impact for one failure state. Throws InputError naming the field for input outside the
  /// model's domain; never returns NaN.
  virtual DescentResult descend(const DescentInput& input) const = 0;
  /// Bit set of DescentInputField: the inputs the result depends on.
  virtual std::uint32_t uses() const = 0;
  /// Mass of the falling vehicle [kg] (for energies).
  virtual double mass_kg() const = 0;
  /// "parabolic", "ballistic", "glide" or "parachute".
  virtual std::string_view name() const = 0;
};

/// Fills speed, angle and energy of a result from its velocity components and the mass.
void finish_impact(DescentResult& result, double mass_kg);

/// Parameters of the drag-free parabolic fall of 000 ("Deterministic Approach").
struct ParabolicParams {
  double mass_kg = 1.0;                         ///< > 0
  double gravity_mps2 = kStandardGravity_mps2;  ///< > 0
  /// Throws InputError naming the field.
  void validate() const;
};

/// Drag-free fall (000): x = v_x t, h = v_y t + g t^2 / 2. Uses altitude and both speeds.
class ParabolicDescent final : public DescentModel {
 public:
  /// Throws InputError for invalid parameters.
  explicit ParabolicDescent(const ParabolicParams& params);
  DescentResult descend(const DescentInput& input) const override;
  std::uint32_t uses() const override { return kUsesAltitude | kUsesAirspeed | kUsesVerticalSpeed; }
  double mass_kg() const override { return params_.mass_kg; }
  std::string_view name() const override { return "parabolic"; }

 private:
  ParabolicParams params_;
};

/// Parameters of the uncontrolled glide (004 2.2.2).
struct GlideParams {
  double mass_kg = 1.0;          ///< > 0
  double glide_speed_mps = 0.0;  ///< horizontal glide speed v_g [m/s], > 0
  /// Throws InputError naming the field.
  void validate() const;
};

/// Uncontrolled glide (004 2.2.2, 002 eqs 2.16-2.17): x = gamma h along the track, t = x / v_g;
/// the impact velocity is (v_g, v_g / gamma), i.e. along the glide path. Uses altitude and
/// glide ratio; the state's speeds are ignored (the glide is in equilibrium).
class GlideDescent final : public DescentModel {
 public:
  /// Throws InputError for invalid parameters.
  explicit GlideDescent(const GlideParams& params);
  DescentResult descend(const DescentInput& input) const override;
  std::uint32_t uses() const override { return kUsesAltitude | kUsesGlideRatio; }
  double mass_kg() const override { return params_.mass_kg; }
  std::string_view name() const override { return "glide"; }

 private:
  GlideParams params_;
};

/// Parameters of the parachute descent (004 2.2.3, 002 2.5.3).
struct ParachuteParams {
  double mass_kg = 1.0;                               ///< > 0
  double frontal_area_m2 = 0.0;                       ///< drag area during the delay, >= 0
  double parachute_area_m2 = 0.0;                     ///< A_p [m^2], > 0
  double deploy_delay_s = 0.0;                        ///< time from failure to open canopy, >= 0
  double air_density_kgpm3 = kSeaLevelDensity_kgpm3;  ///< rho, > 0
  double gravity_mps2 = kStandardGravity_mps2;        ///< > 0
  /// Throws InputError naming the field.
  void validate() const;
};

/// Terminal drop speed under a canopy, sqrt(2 m g / (rho A_p C_d,p)) [m/s]. 004 eq 2 and 002 eq
/// 2.18 print it without rho; DESIGN.md restores the density (001 Fig. 14 agrees with it).
/// Throws InputError for non-positive arguments.
double parachute_drop_speed_mps(double mass_kg, double gravity_mps2, double air_density_kgpm3,
                                double parachute_area_m2, double parachute_drag_coef);

/// Parachute descent: for deploy_delay_s the vehicle falls ballistically with drag coefficient
/// drag_coef (drag ODE); then the canopy opens instantly, the air-relative horizontal speed drops
/// to zero and the vertical speed to the terminal drop speed (004 2.2.3), which it keeps to the
/// ground. If the ground comes first the impact is the ballistic one (method "ode").
class ParachuteDescent final : public DescentModel {
 public:
  /// Throws InputError for invalid parameters.
  explicit ParachuteDescent(const ParachuteParams& params);
  DescentResult descend(const DescentInput& input) const override;
  std::uint32_t uses() const override;
  double mass_kg() const override { return params_.mass_kg; }
  std::string_view name() const override { return "parachute"; }

 private:
  ParachuteParams params_;
};

}  // namespace riskplan
