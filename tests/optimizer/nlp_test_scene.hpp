#pragma once
// The scene the NLP tests share: a 2 km x 2 km map of 20 m cells with a dense Gaussian
// population blob in the middle, a no-fly box north of it, a Talon at 100 m and a hand-made
// feasible detour from the west edge to the east edge around the blob's north side.

#include <cmath>
#include <vector>

#include "riskplan/core/layers.hpp"
#include "riskplan/optimizer/risk_field.hpp"
#include "riskplan/optimizer/trajectory_problem.hpp"
#include "riskplan/primitives/trajectory.hpp"
#include "riskplan/risk/evaluators/dla_corridor.hpp"
#include "riskplan/risk/evaluators/evaluator.hpp"
#include "riskplan_test/support.hpp"
#include "riskplan_test/vehicles.hpp"

namespace riskplan::test {

/// Splits every primitive into `pieces` equal-duration primitives (same track).
inline Trajectory split_primitives(const Trajectory& t, std::size_t pieces) {
  std::vector<Primitive> out;
  for (const Primitive& p : t.primitives()) {
    for (std::size_t i = 0; i < pieces; ++i) {
      Primitive q = p;
      q.duration_s = p.duration_s / static_cast<double>(pieces);
      out.push_back(q);
    }
  }
  return Trajectory(t.start(), out);
}

class BlobScene {
 public:
  static constexpr double kAltitude_m = 100.0;
  static constexpr double kBlobNorth_m = -1000.0;
  static constexpr double kBlobEast_m = 1000.0;

  explicit BlobScene(bool with_no_fly = true) {
    const GridGeometry g = make_geometry(100, 100, 20.0);  // north 0 .. -2000, east 0 .. 2000
    layers_.population_ppm2 = Grid<double>(g, 0.0);
    for (std::size_t r = 0; r < g.rows; ++r) {
      for (std::size_t c = 0; c < g.cols; ++c) {
        const Vec2 p = g.cell_center({r, c});
        const double d2 = (p - Vec2(kBlobNorth_m, kBlobEast_m)).squaredNorm();
        // 3000 people/km^2 at the centre, sigma 250 m, over 10 people/km^2 of countryside.
        layers_.population_ppm2(r, c) = 1e-5 + 3e-3 * std::exp(-0.5 * d2 / (250.0 * 250.0));
      }
    }
    if (with_no_fly) {
      Grid<double> nf(g, 0.0);
      // 200 m x 200 m box centred 550 m north of the blob.
      for (std::size_t r = 0; r < g.rows; ++r) {
        for (std::size_t c = 0; c < g.cols; ++c) {
          const Vec2 p = g.cell_center({r, c});
          if (std::abs(p.x() - (kBlobNorth_m + 550.0)) < 100.0 &&
              std::abs(p.y() - kBlobEast_m) < 100.0)
            nf(r, c) = 1.0;
        }
      }
      layers_.no_fly = nf;
    }
  }
  BlobScene(const BlobScene&) = delete;
  BlobScene& operator=(const BlobScene&) = delete;

  const RiskScene& scene() const { return scene_; }
  const Layers& layers() const { return layers_; }

  /// From (-1000, 200) to (-1000, 1800) through (-1000 + offset, 1000), fly-by arcs.
  static Trajectory detour(double north_offset_m = 300.0, std::size_t pieces = 1) {
    WaypointOptions w;
    w.airspeed_mps = 18.0;
    w.turn_rate_radps = 0.15;
    const double h = -kAltitude_m;
    return split_primitives(
        trajectory_from_waypoints(
            {Vec3(kBlobNorth_m, 200.0, h), Vec3(kBlobNorth_m + north_offset_m, kBlobEast_m, h),
             Vec3(kBlobNorth_m, 1800.0, h)},
            w),
        pieces);
  }
  /// Straight line from the start to the goal.
  static Trajectory straight() {
    return Trajectory(Pose{Vec3(kBlobNorth_m, 200.0, -kAltitude_m), kPi / 2},
                      {Primitive{18.0, 0.0, 0.0, 1600.0 / 18.0}});
  }
  static TrajectoryGoal goal() {
    TrajectoryGoal g;
    g.position_ned_m = Vec3(kBlobNorth_m, 1800.0, -kAltitude_m);
    g.position_tolerance_m = 20.0;
    g.altitude_tolerance_m = 5.0;
    return g;
  }
  static TrajectoryProblemOptions options(double lambda_per_s) {
    TrajectoryProblemOptions o;
    o.lambda_per_s = lambda_per_s;
    o.min_altitude_m = 60.0;
    o.max_altitude_m = 120.0;
    return o;
  }

 private:
  Layers layers_;
  Vehicle vehicle_ = talon();
  FailureRates failure_rates_{1e-3, 0.0, 0.0, 0.0};  // ballistic only, per flight hour
  RiskScene scene_{layers_, vehicle_, Wind{}, failure_rates_, 0.0, 1};
};

}  // namespace riskplan::test
