#include "riskplan/primitives/trajectory.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "riskplan/core/error.hpp"
#include "riskplan/core/random.hpp"
#include "riskplan/core/types.hpp"

namespace riskplan {
namespace {

// ODE state (north, east, h, chi) of the primitive equations x' = V cos g cos chi,
// y' = V cos g sin chi, h' = hdot, chi' = chidot.
using OdeState = std::array<double, 4>;

OdeState derivative(const Primitive& p, const OdeState& s) {
  const double vg = p.ground_speed_mps();
  return {vg * std::cos(s[3]), vg * std::sin(s[3]), p.climb_rate_mps, p.turn_rate_radps};
}

// Classic fixed-step RK4 over `duration_s` with steps of at most `max_step_s`.
OdeState integrate_rk4(const Primitive& p, OdeState s, double duration_s, double max_step_s) {
  const int steps = static_cast<int>(std::ceil(duration_s / max_step_s));
  const double h = duration_s / steps;
  const auto add = [](const OdeState& a, const OdeState& b, double f) {
    return OdeState{a[0] + f * b[0], a[1] + f * b[1], a[2] + f * b[2], a[3] + f * b[3]};
  };
  for (int i = 0; i < steps; ++i) {
    const OdeState k1 = derivative(p, s);
    const OdeState k2 = derivative(p, add(s, k1, h / 2));
    const OdeState k3 = derivative(p, add(s, k2, h / 2));
    const OdeState k4 = derivative(p, add(s, k3, h));
    for (int j = 0; j < 4; ++j)
      s[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
  }
  return s;
}

// RK4 step used against the closed form. chi is linear in t, so RK4 integrates it exactly and
// reduces to Simpson's rule on x' = V cos g cos(chi(t)), whose error per step is at most
// h^5 V cos g |chidot|^4 / 2880. Over the flight that is at most
// 100 m * |chidot|^4 h^4 / 2880 per 100 m of ground track: with |chidot| <= 1 rad/s and
// h = 0.01 s, 3.5e-11 m per 100 m, far below the 1e-6 m per 100 m asserted. Rounding over at
// most 3000 steps of positions below ~1.2 km adds < 3000 * 2.3e-13 m ~ 7e-10 m.
constexpr double kRk4Step_s = 0.01;

// A random primitive of one of several kinds: straight, left/right turns, climbing and
// descending turns, hover, tiny turn rates and vertical flight.
Primitive random_primitive(Rng& rng, int kind) {
  const double speed = rng.uniform(0.5, 40.0);
  const double turn = rng.uniform(0.01, 1.0) * (rng.uniform() < 0.5 ? -1.0 : 1.0);
  const double duration = rng.uniform(0.5, 30.0);
  const double climb = speed * rng.uniform(-0.9, 0.9);
  switch (kind % 8) {
    case 0:
      return {speed, 0.0, 0.0, duration};
    case 1:
      return {speed, 0.0, std::abs(turn), duration};
    case 2:
      return {speed, 0.0, -std::abs(turn), duration};
    case 3:
      return {speed, std::abs(climb), turn, duration};
    case 4:
      return {speed, -std::abs(climb), turn, duration};
    case 5:
      return {0.0, 0.0, turn, duration};
    case 6:
      return {speed, climb, turn * std::pow(10.0, rng.uniform(-14.0, -6.0)), duration};
    default:
      return {speed, rng.uniform() < 0.5 ? speed : -speed, turn, duration};
  }
}

double heading_difference(double a, double b) {
  return std::abs(wrap_pi(a - b));
}

TEST(Trajectory, PrimitiveDisplacementMatchesRk4ForRandomPrimitives) {
  Rng rng(20240611);
  double worst_per_100m = 0.0;
  for (int i = 0; i < 240; ++i) {
    const Primitive p = random_primitive(rng, i);
    const double chi0 = rng.uniform(-kPi, kPi);
    const Vec3 d = primitive_displacement(p, chi0, p.duration_s);
    const OdeState ref = integrate_rk4(p, {0.0, 0.0, 0.0, chi0}, p.duration_s, kRk4Step_s);
    const double error = (d - Vec3(ref[0], ref[1], -ref[2])).norm();
    // Hover flies 0 m and both computations give exactly zero displacement then.
    EXPECT_LE(error, 1e-6 * p.path_length_m() / 100.0)
        << "primitive " << i << " V=" << p.airspeed_mps << " hdot=" << p.climb_rate_mps
        << " chidot=" << p.turn_rate_radps << " dt=" << p.duration_s;
    if (p.path_length_m() > 0.0) {
      worst_per_100m = std::max(worst_per_100m, error / (p.path_length_m() / 100.0));
    }
  }
  std::cout << "[ info     ] worst closed form vs RK4 error: " << worst_per_100m
            << " m per 100 m flown\n";
}

TEST(Trajectory, ClosedFormEqualsCorrectedTurnFormulaOfDesign) {
  // DESIGN.md: R = V cos g / chidot, dx = R[sin(a) cos chi0 - (1 - cos a) sin chi0],
  // dy = R[sin(a) sin chi0 + (1 - cos a) cos chi0], a = chidot t.
  for (const double chidot : {0.4, -0.4, 0.05, -1.3}) {
    const Primitive p{25.0, 3.0, chidot, 12.0};
    const double chi0 = 0.7;
    const double t = 9.0;
    const double r = p.ground_speed_mps() / chidot;
    const double a = chidot * t;
    const Vec3 d = primitive_displacement(p, chi0, t);
    // The two forms round differently; positions are ~100 m, so 1e-11 m is a few hundred ulps.
    EXPECT_NEAR(d.x(), r * (std::sin(a) * std::cos(chi0) - (1 - std::cos(a)) * std::sin(chi0)),
                1e-11);
    EXPECT_NEAR(d.y(), r * (std::sin(a) * std::sin(chi0) + (1 - std::cos(a)) * std::cos(chi0)),
                1e-11);
    EXPECT_DOUBLE_EQ(d.z(), -3.0 * t);
  }
}

TEST(Trajectory, StartsAtItsStartPoseToTheToleranceWithHeadingsWrapped) {
  const Pose start{Vec3(10.0, -5.0, -50.0), 3.14159};
  const Trajectory t(start, {{20.0, 0.0, 0.0, 5.0}});
  EXPECT_TRUE(t.starts_at(start));
  // The same heading a turn away (wrapped), and a position 0.5e-6 m off.
  EXPECT_TRUE(t.starts_at(Pose{Vec3(10.0, -5.0 + 0.5e-6, -50.0), 3.14159 - 2.0 * kPi}));
  EXPECT_FALSE(t.starts_at(Pose{Vec3(10.0, -5.0 + 2e-6, -50.0), 3.14159}));
  EXPECT_FALSE(t.starts_at(Pose{Vec3(10.0, -5.0, -50.0), 3.14159 + 2e-6}));
  EXPECT_TRUE(t.starts_at(Pose{Vec3(10.0, -4.0, -50.0), 3.14159}, 1.5));  // a looser tolerance
  EXPECT_FALSE(Trajectory(start, {}).starts_at(start));                   // no primitives
}

TEST(Trajectory, LeftTurnFromNorthEndsToTheWest) {
  // A quarter turn to the left (chidot < 0) from heading north, radius 100 m. The printed 000
  // eq 4 with sign(chidot) gives dy = R sign(chidot)(1 - cos) = +100 m (east): wrong.
  const Primitive left{10.0, 0.0, -0.1, kPi / 2 / 0.1};
  const Vec3 d = primitive_displacement(left, 0.0, left.duration_s);
  EXPECT_NEAR(d.x(), 100.0, 1e-9);  // rounding of ~100 m values
  EXPECT_NEAR(d.y(), -100.0, 1e-9);
  const Trajectory trajectory({Vec3::Zero(), 0.0}, {left});
  EXPECT_NEAR(trajectory.end().heading_rad, -kPi / 2, 1e-12);  // now heading west
  EXPECT_LT(trajectory.end().velocity_ned_mps.y(), -9.999);
  const Primitive right{10.0, 0.0, 0.1, kPi / 2 / 0.1};
  EXPECT_NEAR(primitive_displacement(right, 0.0, right.duration_s).y(), 100.0, 1e-9);
}

TEST(Trajectory, TinyTurnRateKeepsLateralOffsetWithoutCancellation) {
  // a = chidot t = 1e-10 rad over s = 1000 m: the exact lateral offset R (1 - cos a) is
  // s (1 - cos a) / a = s a / 2 (1 - a^2 / 12 ...) = 5e-8 m, while 1 - cos(1e-10) rounds to 0 in
  // double, so the textbook form would return 0.
  const Primitive p{10.0, 0.0, 1e-12, 100.0};
  const Vec3 d = primitive_displacement(p, 0.0, 100.0);
  EXPECT_NEAR(d.y() / 5e-8, 1.0, 1e-12);  // relative rounding only
  EXPECT_NEAR(d.x(), 1000.0, 1e-12);
  const Primitive straight{10.0, 0.0, 0.0, 100.0};
  EXPECT_EQ(primitive_displacement(straight, 0.0, 100.0).y(), 0.0);
  EXPECT_THROW(primitive_displacement(straight, 0.0, std::nan("")), InputError);
  EXPECT_THROW(primitive_displacement(straight, std::nan(""), 1.0), InputError);
}

TEST(Trajectory, HoverKeepsPositionAndRotatesHeading) {
  const Pose start{Vec3(5.0, -3.0, -40.0), 0.2};
  const Trajectory trajectory(start, {{0.0, 0.0, 0.1, 10.0}});
  const State end = trajectory.end();
  EXPECT_EQ(end.position_ned_m, start.position_ned_m);
  EXPECT_NEAR(end.heading_rad, 1.2, 1e-15);
  EXPECT_EQ(end.velocity_ned_mps, Vec3::Zero());
  EXPECT_EQ(end.distance_m, 0.0);
  EXPECT_DOUBLE_EQ(end.time_s, 10.0);
}

// A random trajectory of `count` primitives of every kind.
Trajectory random_trajectory(std::uint64_t seed, int count) {
  Rng rng(seed);
  std::vector<Primitive> primitives;
  for (int i = 0; i < count; ++i)
    primitives.push_back(random_primitive(rng, i * 5 + 3));
  return Trajectory({Vec3(100.0, -50.0, -80.0), rng.uniform(-kPi, kPi)}, primitives);
}

TEST(Trajectory, RandomTrajectoryIsContinuousAndMatchesRk4AcrossPrimitives) {
  const Trajectory trajectory = random_trajectory(7, 40);
  OdeState ode{trajectory.start().position_ned_m.x(), trajectory.start().position_ned_m.y(),
               -trajectory.start().position_ned_m.z(), trajectory.start().heading_rad};
  double flown_m = 0.0;
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    const Primitive& p = trajectory.primitives()[k];
    const State end_k = trajectory.state_in_primitive(k, p.duration_s);
    const State start_next = trajectory.primitive_start(k + 1);
    EXPECT_EQ(end_k.position_ned_m, start_next.position_ned_m) << "primitive " << k;
    EXPECT_EQ(end_k.time_s, start_next.time_s);
    EXPECT_EQ(end_k.distance_m, start_next.distance_m);
    EXPECT_LE(heading_difference(end_k.heading_rad, start_next.heading_rad), 1e-15);
    // Just before and at the boundary: the position moves by at most V * 1e-9 s.
    const State before = trajectory.state_at(start_next.time_s - 1e-9);
    const State at = trajectory.state_at(start_next.time_s);
    EXPECT_LE((before.position_ned_m - at.position_ned_m).norm(), 40.0 * 1.1e-9);
    // Independent check: one RK4 integration carried through all primitives.
    ode = integrate_rk4(p, ode, p.duration_s, kRk4Step_s);
    flown_m += p.path_length_m();
    const Vec3 ode_position(ode[0], ode[1], -ode[2]);
    // Same per-100 m bound as for single primitives, accumulated along the flight.
    EXPECT_LE((ode_position - start_next.position_ned_m).norm(), 1e-6 * flown_m / 100.0 + 1e-9)
        << "after primitive " << k;
    EXPECT_LE(heading_difference(ode[3], start_next.heading_rad), 1e-9);
  }
}

TEST(Trajectory, StateAtFindsThePrimitiveFlownAtEachTime) {
  const Trajectory trajectory(
      {Vec3::Zero(), 0.0}, {{20.0, 0.0, 0.0, 5.0}, {20.0, 0.0, 0.2, 10.0}, {0.0, 0.0, 0.0, 3.0}});
  EXPECT_EQ(trajectory.state_at(0.0).primitive_index, 0u);
  EXPECT_EQ(trajectory.state_at(4.999).primitive_index, 0u);
  EXPECT_EQ(trajectory.state_at(5.0).primitive_index, 1u);  // boundaries belong to the later one
  EXPECT_EQ(trajectory.state_at(14.5).primitive_index, 1u);
  EXPECT_EQ(trajectory.state_at(15.0).primitive_index, 2u);
  EXPECT_EQ(trajectory.state_at(18.0).primitive_index, 2u);
  EXPECT_DOUBLE_EQ(trajectory.duration_s(), 18.0);
  EXPECT_DOUBLE_EQ(trajectory.primitive_start_time_s(2), 15.0);
  EXPECT_DOUBLE_EQ(trajectory.primitive_start_time_s(3), 18.0);
  const State s = trajectory.state_at(10.0);  // 5 s into the turn
  EXPECT_DOUBLE_EQ(s.turn_rate_radps, 0.2);
  EXPECT_NEAR(s.heading_rad, 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(s.distance_m, 200.0);
}

TEST(Trajectory, VelocityIsNedAndMatchesPositionDerivative) {
  const Trajectory trajectory = random_trajectory(11, 12);
  Rng rng(3);
  for (int i = 0; i < 50; ++i) {
    const std::size_t k = static_cast<std::size_t>(rng.uniform(0.0, 12.0));
    const double dt = trajectory.primitives()[k].duration_s;
    const double tau = rng.uniform(0.01, dt - 0.01);
    const double h = 1e-3;
    const State s = trajectory.state_in_primitive(k, tau);
    const Vec3 rate = (trajectory.state_in_primitive(k, tau + h).position_ned_m -
                       trajectory.state_in_primitive(k, tau - h).position_ned_m) /
                      (2 * h);
    // Central difference error h^2/6 |x'''| <= 1e-6/6 * V chidot^2 <= 1e-6/6 * 40 m/s * 1/s^2
    // ~ 7e-6 m/s, plus position rounding ~1e-12 m / 2e-3 s.
    EXPECT_LE((rate - s.velocity_ned_mps).norm(), 1e-5) << "primitive " << k;
    EXPECT_DOUBLE_EQ(s.velocity_ned_mps.z(), -s.climb_rate_mps);
    const double vg = trajectory.primitives()[k].ground_speed_mps();
    EXPECT_NEAR(s.velocity_ned_mps.x(), vg * std::cos(s.heading_rad), 1e-12);
    EXPECT_NEAR(s.velocity_ned_mps.y(), vg * std::sin(s.heading_rad), 1e-12);
  }
}

TEST(Trajectory, DistanceIsGroundTrackLength) {
  const Trajectory trajectory = random_trajectory(5, 20);
  double sum = 0.0;
  for (const Primitive& p : trajectory.primitives())
    sum += p.ground_length_m();
  EXPECT_NEAR(trajectory.length_m(), sum, 1e-9 * sum);  // summation order only
  // A polyline through the ground track is shorter than the arcs it cuts: a chord of arc length
  // c on radius R is c sinc(c / 2R) >= c (1 - c^2 / (24 R^2)); bound the deficit with the
  // tightest turn of the trajectory.
  const double step = 0.05;
  double min_radius = std::numeric_limits<double>::infinity();
  for (const Primitive& p : trajectory.primitives()) {
    if (p.turn_rate_radps != 0.0 && p.ground_speed_mps() > 0.0) {
      min_radius = std::min(min_radius, p.ground_speed_mps() / std::abs(p.turn_rate_radps));
    }
  }
  const double deficit = step * step / (24.0 * min_radius * min_radius);
  ASSERT_LT(deficit, 0.01);  // the check below must be meaningful
  const std::vector<Vec2> track = trajectory.ground_track(step);
  double polyline = 0.0;
  for (std::size_t i = 1; i < track.size(); ++i)
    polyline += (track[i] - track[i - 1]).norm();
  // 1e-9 relative: rounding of ~1e5 chord lengths summed.
  EXPECT_LE(polyline, trajectory.length_m() * (1 + 1e-9));
  EXPECT_GE(polyline, trajectory.length_m() * (1 - deficit - 1e-9));
}

TEST(Trajectory, TimesOutsideTheTrajectoryAreRefused) {
  const Trajectory trajectory({Vec3::Zero(), 0.0}, {{20.0, 0.0, 0.1, 10.0}});
  EXPECT_THROW(trajectory.state_at(-1e-6), InputError);
  EXPECT_THROW(trajectory.state_at(10.0 + 1e-6), InputError);
  EXPECT_THROW(trajectory.state_at(std::numeric_limits<double>::quiet_NaN()), InputError);
  EXPECT_THROW(trajectory.state_in_primitive(0, 10.1), InputError);
  EXPECT_THROW(trajectory.state_in_primitive(0, -0.1), InputError);
  EXPECT_THROW(trajectory.state_in_primitive(1, 0.0), InputError);
  EXPECT_THROW(trajectory.primitive_start(2), InputError);
  // Within the documented 1e-9 s slack the end is returned.
  const State end = trajectory.state_at(10.0 + 5e-10);
  EXPECT_EQ(end.position_ned_m, trajectory.end().position_ned_m);
  EXPECT_EQ(end.time_s, 10.0);
  try {
    trajectory.state_at(12.5);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("12.5"), std::string::npos) << e.what();
  }
}

TEST(Trajectory, ConstructorNamesTheInvalidPrimitive) {
  try {
    Trajectory({Vec3::Zero(), 0.0}, {{20.0, 0.0, 0.0, 10.0}, {20.0, 0.0, 0.0, -1.0}});
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("primitive 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("duration_s"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Trajectory({Vec3(std::nan(""), 0.0, 0.0), 0.0}, {}), InputError);
}

TEST(Trajectory, DefaultTrajectoryIsEmptyAtTheOrigin) {
  const Trajectory trajectory;
  EXPECT_TRUE(trajectory.empty());
  EXPECT_EQ(trajectory.duration_s(), 0.0);
  EXPECT_EQ(trajectory.end().position_ned_m, Vec3::Zero());
  EXPECT_EQ(trajectory.state_at(0.0).position_ned_m, Vec3::Zero());
  EXPECT_EQ(trajectory.sample_by_time(1.0).size(), 1u);
  EXPECT_EQ(trajectory.sample_by_distance(1.0).size(), 1u);
}

TEST(Trajectory, SampleByTimeIsEvenlySpacedAndEndsAtTheEnd) {
  const Trajectory trajectory({Vec3::Zero(), 0.0}, {{20.0, 1.0, 0.1, 10.0}, {15.0, 0.0, 0.0, 2.5}});
  const std::vector<State> samples = trajectory.sample_by_time(1.0);
  ASSERT_EQ(samples.size(), 14u);  // 0, 1, ..., 12 and the end at 12.5
  for (std::size_t i = 0; i + 1 < samples.size(); ++i) {
    EXPECT_DOUBLE_EQ(samples[i].time_s, static_cast<double>(i));
  }
  EXPECT_EQ(samples.back().time_s, 12.5);
  EXPECT_EQ(samples.back().position_ned_m, trajectory.end().position_ned_m);
  // A step that divides the duration does not produce a duplicate end sample.
  EXPECT_EQ(trajectory.sample_by_time(0.5).size(), 26u);
  EXPECT_THROW(trajectory.sample_by_time(0.0), InputError);
  EXPECT_THROW(trajectory.sample_by_time(-1.0), InputError);
  EXPECT_THROW(trajectory.sample_by_time(1e-12), InputError);  // 1.25e13 samples
}

TEST(Trajectory, SampleByDistanceIsSpacedAlongTheGroundTrackAndIncludesTheEnd) {
  // 200 m straight climb (ground), a 100 m arc and 55 m straight: 355 m of ground track.
  const double v = 20.0;
  const Primitive climb{v, 2.0, 0.0, 200.0 / std::sqrt(v * v - 4.0)};
  const Trajectory trajectory({Vec3::Zero(), 0.3},
                              {climb, {v, 0.0, -0.2, 5.0}, {v, 0.0, 0.0, 55.0 / v}});
  ASSERT_NEAR(trajectory.length_m(), 355.0, 1e-12);
  const std::vector<State> samples = trajectory.sample_by_distance(10.0);
  ASSERT_EQ(samples.size(), 37u);  // 0, 10, ..., 350 and the end at 355
  for (std::size_t i = 0; i + 1 < samples.size(); ++i) {
    // Distances are j * step up to rounding of the time-distance round trip.
    EXPECT_NEAR(samples[i].distance_m, 10.0 * static_cast<double>(i), 1e-9);
    if (i > 0) {
      // Ground chord between samples: exactly 10 m on straights, 2R sin(5/R) <= 10 m on arcs.
      const double chord = (samples[i].position_ne() - samples[i - 1].position_ne()).norm();
      EXPECT_LE(chord, 10.0 + 1e-9);
      EXPECT_GE(chord, 10.0 * (1 - 1.0 / 24.0 * (10.0 / 100.0) * (10.0 / 100.0)) - 1e-9);
    }
  }
  EXPECT_EQ(samples.back().time_s, trajectory.duration_s());
  EXPECT_EQ(samples.back().position_ned_m, trajectory.end().position_ned_m);
  EXPECT_EQ(trajectory.sample_by_distance(5.0).size(), 72u);  // 0..355 by 5, no duplicate end
  EXPECT_THROW(trajectory.sample_by_distance(0.0), InputError);
  EXPECT_THROW(trajectory.sample_by_distance(std::nan("")), InputError);
}

TEST(Trajectory, SampleByDistanceKeepsHoverStartAndEnd) {
  const Trajectory trajectory(
      {Vec3::Zero(), 0.0}, {{10.0, 0.0, 0.0, 2.5}, {0.0, 0.0, 0.3, 30.0}, {10.0, 0.0, 0.0, 2.5}});
  const std::vector<State> samples = trajectory.sample_by_distance(10.0);
  // 0 m, 10 m, 20 m, hover start (25 m, t = 2.5 s), hover end (25 m, t = 32.5 s), 30 m, 40 m,
  // 50 m (end).
  ASSERT_EQ(samples.size(), 8u);
  EXPECT_DOUBLE_EQ(samples[3].time_s, 2.5);
  EXPECT_DOUBLE_EQ(samples[4].time_s, 32.5);
  EXPECT_EQ(samples[3].position_ned_m, samples[4].position_ned_m);
  EXPECT_DOUBLE_EQ(samples[5].distance_m, 30.0);
  EXPECT_DOUBLE_EQ(samples[5].time_s, 33.0);
  EXPECT_DOUBLE_EQ(samples.back().distance_m, 50.0);
  // A trajectory that only hovers still has its start and end.
  const Trajectory hover({Vec3::Zero(), 0.0}, {{0.0, 0.0, 0.0, 4.0}});
  const std::vector<State> hs = hover.sample_by_distance(1.0);
  ASSERT_EQ(hs.size(), 2u);
  EXPECT_EQ(hs[0].time_s, 0.0);
  EXPECT_EQ(hs[1].time_s, 4.0);
}

TEST(Trajectory, GroundTrackContainsEveryPrimitiveEndOnce) {
  const Trajectory trajectory(
      {Vec3::Zero(), 0.0}, {{10.0, 0.0, 0.0, 2.5}, {0.0, 0.0, 0.3, 30.0}, {10.0, 0.0, 0.1, 3.3}});
  const std::vector<Vec2> track = trajectory.ground_track(10.0);
  // Start, 10, 20, end of leg 1 (25 m), 30, 40, 50, end of the arc (58 m); hover adds nothing.
  ASSERT_EQ(track.size(), 8u);
  EXPECT_EQ(track[3], trajectory.primitive_start(1).position_ne());
  EXPECT_EQ(track.back(), trajectory.end().position_ne());
  for (std::size_t i = 1; i < track.size(); ++i) {
    EXPECT_GT((track[i] - track[i - 1]).norm(), 1.0) << "repeated point " << i;
  }
  EXPECT_THROW(trajectory.ground_track(-1.0), InputError);
}

// Message of the InputError thrown by trajectory_from_waypoints ("" if none).
std::string waypoint_error(const std::vector<Vec3>& waypoints,
                           const WaypointOptions& options = {}) {
  try {
    trajectory_from_waypoints(waypoints, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Waypoints, RouteEndsAtLastWaypointAndCutsCornersByTheArcGeometry) {
  const std::vector<Vec3> wp{
      {0, 0, -50}, {600, 0, -80}, {900, 500, -80}, {300, 900, -40}, {-200, 700, -40}};
  const WaypointOptions options{20.0, 0.2};  // R = 100 m
  const Trajectory route = trajectory_from_waypoints(wp, options);
  EXPECT_EQ(route.start().position_ned_m, wp.front());
  EXPECT_NEAR(route.start().heading_rad, 0.0, 1e-15);  // pointing at waypoint 1 (north)
  EXPECT_LE((route.end().position_ned_m - wp.back()).norm(), 1e-6);
  // Primitives alternate straight, arc, straight, ...; arc k sits at interior waypoint k.
  ASSERT_EQ(route.size(), 7u);
  for (std::size_t i = 1; i + 1 < wp.size(); ++i) {
    const std::size_t arc = 2 * i - 1;
    const Primitive& p = route.primitives()[arc];
    const Vec3 in = wp[i] - wp[i - 1];
    const Vec3 out = wp[i + 1] - wp[i];
    const double dchi = wrap_pi(std::atan2(out.y(), out.x()) - std::atan2(in.y(), in.x()));
    EXPECT_NEAR(p.heading_change_rad(), dchi, 1e-12) << "waypoint " << i;
    EXPECT_EQ(p.climb_rate_mps, 0.0);
    const State mid = route.state_in_primitive(arc, p.duration_s / 2);
    // The arc midpoint lies on the bisector at R (1/cos(dchi/2) - 1) from the corner, at the
    // waypoint's altitude; 1e-9 m covers the rounding of positions of ~1 km.
    const double expected = 100.0 * (1.0 / std::cos(dchi / 2) - 1.0);
    EXPECT_NEAR((mid.position_ned_m - wp[i]).norm(), expected, 1e-9) << "waypoint " << i;
    // The arc starts R tan(|dchi|/2) before the corner on the incoming leg, level with it.
    const Vec2 in_dir = in.head<2>().normalized();
    const Vec2 tangent_ne = wp[i].head<2>() - in_dir * 100.0 * std::tan(std::abs(dchi) / 2);
    const State arc_start = route.primitive_start(arc);
    EXPECT_LE((arc_start.position_ne() - tangent_ne).norm(), 1e-9) << "waypoint " << i;
    EXPECT_NEAR(arc_start.position_ned_m.z(), wp[i].z(), 1e-9);
  }
}

TEST(Waypoints, StraightsCarryTheClimbAtConstantAngle) {
  const std::vector<Vec3> wp{{0, 0, 0}, {400, 0, -60}, {400, 500, -20}};
  const Trajectory route = trajectory_from_waypoints(wp, {15.0, 0.3});
  ASSERT_EQ(route.size(), 3u);
  const double r = 15.0 / 0.3;  // a 90 degree turn: tangent distance R
  const Primitive& first = route.primitives()[0];
  const double straight = 400.0 - r;
  EXPECT_NEAR(first.climb_rate_mps, 15.0 * std::sin(std::atan(60.0 / straight)), 1e-12);
  EXPECT_NEAR(first.ground_length_m(), straight, 1e-9);
  EXPECT_NEAR(route.primitive_start(1).altitude_m(), 60.0, 1e-9);  // level arc at waypoint 1
  EXPECT_NEAR(route.primitive_start(2).altitude_m(), 60.0, 1e-9);
  EXPECT_LT(route.primitives()[2].climb_rate_mps, 0.0);
  EXPECT_NEAR(route.end().altitude_m(), 20.0, 1e-9);
  EXPECT_LE((route.end().position_ned_m - wp.back()).norm(), 1e-6);
}

TEST(Waypoints, TwoWaypointsGiveOneStraightLeg) {
  const Trajectory route = trajectory_from_waypoints({{0, 0, -10}, {-300, -400, -10}}, {});
  ASSERT_EQ(route.size(), 1u);
  EXPECT_NEAR(route.length_m(), 500.0, 1e-12);
  EXPECT_LE((route.end().position_ned_m - Vec3(-300, -400, -10)).norm(), 1e-6);
}

TEST(Waypoints, BadRoutesAreRefusedNamingTheWaypoint) {
  EXPECT_NE(waypoint_error({{0, 0, 0}}).find("at least 2"), std::string::npos);
  const std::string coincide = waypoint_error({{0, 0, 0}, {100, 0, 0}, {100, 0, 0}});
  EXPECT_NE(coincide.find("waypoint 1 and waypoint 2 coincide"), std::string::npos) << coincide;
  const std::string vertical = waypoint_error({{0, 0, 0}, {0, 0, -50}});
  EXPECT_NE(vertical.find("waypoint 1"), std::string::npos) << vertical;
  // R = 100 m, 90 degree turns need 100 m on each side: a 150 m middle leg is too short.
  const std::string short_leg =
      waypoint_error({{0, 0, 0}, {500, 0, 0}, {500, 150, 0}, {0, 150, 0}}, {20.0, 0.2});
  EXPECT_NE(short_leg.find("leg from waypoint 1 to waypoint 2"), std::string::npos) << short_leg;
  EXPECT_NE(short_leg.find("shorter"), std::string::npos) << short_leg;
  const std::string reversal = waypoint_error({{0, 0, 0}, {500, 0, 0}, {100, 0, 0}});
  EXPECT_NE(reversal.find("waypoint 1"), std::string::npos) << reversal;
  const std::string nan = waypoint_error({{0, 0, 0}, {std::nan(""), 0, 0}});
  EXPECT_NE(nan.find("waypoint 1"), std::string::npos) << nan;
  EXPECT_NE(waypoint_error({{0, 0, 0}, {100, 0, 0}}, {0.0, 0.2}).find("airspeed"),
            std::string::npos);
  EXPECT_NE(waypoint_error({{0, 0, 0}, {100, 0, 0}}, {20.0, -0.2}).find("turn_rate"),
            std::string::npos);
}

}  // namespace
}  // namespace riskplan
