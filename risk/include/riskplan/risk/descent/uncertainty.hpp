#pragma once
// Uncertain failure states (003 III-A, 001 3.1-3.3, 004 Tables 2-3) and seeded Monte Carlo
// propagation through a descent model and the wind: impact points with their impact speed, angle
// and energy. Draws outside a model's physical domain (a negative drag coefficient from a normal,
// a negative speed) are rejected and counted, never redrawn silently (003 III-B notes the same
// loss of probability).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "riskplan/core/random.hpp"
#include "riskplan/core/types.hpp"
#include "riskplan/risk/descent/descent.hpp"
#include "riskplan/risk/descent/wind_model.hpp"

namespace riskplan {

/// The distribution of every DescentInput field. A model reads only the ones it uses.
struct DescentUncertainty {
  Distribution altitude_m = Distribution::fixed(100.0);
  Distribution airspeed_mps = Distribution::fixed(0.0);
  Distribution vertical_speed_mps = Distribution::fixed(0.0);  ///< down positive
  /// Heading [rad] clockwise from north; U(0, 2 pi) is 001's uniform-heading mode.
  Distribution heading_rad = Distribution::fixed(0.0);
  Distribution drag_coef = Distribution::fixed(0.9);
  Distribution glide_ratio = Distribution::fixed(12.0);
  Distribution parachute_drag_coef = Distribution::fixed(1.3);

  /// Every field fixed at the value in `input`.
  static DescentUncertainty fixed(const DescentInput& input);
  /// The input made of every field's mean.
  DescentInput mean_input() const;
  /// Throws InputError naming the field for an invalid distribution.
  void validate() const;
};

/// Frame of the impact velocity stored with samples and kernels: relative to the air (004,
/// whose parachute impacts are at the drop speed) or to the ground (001 3.5-3.7 and 002 eqs
/// 2.24-2.25: the wind adds to the horizontal impact velocity).
enum class ImpactFrame { air, ground };

/// True when every field `model` uses is inside its physical domain: altitude, airspeed and
/// drag coefficient >= 0, glide ratio and parachute drag coefficient > 0.
bool is_physical(const DescentModel& model, const DescentInput& input);

/// The (north, east) offset of a point `along_m` ahead and `cross_m` to the right of a track
/// with heading `heading_rad` (clockwise from north).
Vec2 track_offset_ne(double along_m, double cross_m, double heading_rad);

/// Impact point relative to the event point: the air-frame impact turned to the heading plus the
/// wind drift over the drop time (003 eq 29).
Vec2 impact_position_ne(const DescentResult& descent, double heading_rad,
                        const Vec2& wind_velocity_ne);

/// Impact velocity (north, east, down) [m/s] in the given frame.
Vec3 impact_velocity_ned(const DescentResult& descent, double heading_rad,
                         const Vec2& wind_velocity_ne, ImpactFrame frame);

/// One propagated failure.
struct ImpactSample {
  DescentInput input;                ///< the drawn failure state
  DescentResult descent;             ///< the model's impact in the air frame
  Vec2 wind_ne = Vec2::Zero();       ///< drawn wind velocity [m/s]
  Vec2 position_ne = Vec2::Zero();   ///< impact point after wind, relative to the event [m]
  Vec3 velocity_ned = Vec3::Zero();  ///< impact velocity in the set's frame [m/s]
  double speed_mps = 0.0;            ///< |velocity_ned|
  double angle_rad = 0.0;            ///< below the horizontal, of velocity_ned
  double energy_j = 0.0;             ///< 0.5 m speed^2
};

/// Samples of one Monte Carlo run. drawn = samples.size() + rejected.
struct ImpactSampleSet {
  std::vector<ImpactSample> samples;
  std::size_t drawn = 0;
  std::size_t rejected = 0;
  ImpactFrame frame = ImpactFrame::ground;
  double mass_kg = 0.0;
};

/// Draws `count` failure states and winds with Rng(seed) (inputs in DescentUncertainty field
/// order, then the wind), rejects unphysical draws and propagates the others through `model`.
/// Same seed, same samples. Throws InputError for invalid distributions or count = 0.
ImpactSampleSet sample_impacts(const DescentModel& model, const DescentUncertainty& uncertainty,
                               const WindModel& wind, std::size_t count, std::uint64_t seed,
                               ImpactFrame frame = ImpactFrame::ground);

}  // namespace riskplan
