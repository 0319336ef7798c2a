#include "riskplan/risk/descent/ballistic.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace riskplan {
namespace {

constexpr double kG = 9.81;
constexpr double kRho = 1.225;

struct GridPoint {
  double mass, area, cd, altitude, vx, vy;
};

/// The grid of the issue: masses 0.5-25 kg, areas 0.02-0.2 m^2, C_D 0.5-1.2, altitudes 10-400 m,
/// speeds 0-30 m/s, vertical speed -5..+5 m/s (2160 points, each also solved by the ODE).
std::vector<GridPoint> issue_grid() {
  std::vector<GridPoint> grid;
  for (double m : {0.5, 1.4, 3.75, 10.0, 25.0}) {
    for (double a : {0.02, 0.06, 0.2}) {
      for (double cd : {0.5, 0.9, 1.2}) {
        for (double h : {10.0, 50.0, 150.0, 400.0}) {
          for (double vx : {0.0, 10.0, 20.0, 30.0}) {
            for (double vy : {-5.0, 0.0, 5.0})
              grid.push_back({m, a, cd, h, vx, vy});
          }
        }
      }
    }
  }
  return grid;
}

struct ErrorStats {
  std::vector<double> distance, speed, time;
  std::size_t fallbacks = 0;  // results that came from the ODE instead of the method asked for
  static double max(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }
  static double median(std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  }
};

/// Relative error of distance (absolute in metres when the reference is 0, i.e. hover: both are
/// then exactly 0), speed and time of `method` against the ODE over the issue grid.
ErrorStats errors_on_grid(BallisticMethod method) {
  ErrorStats stats;
  for (const GridPoint& p : issue_grid()) {
    const BallisticDescent model({p.mass, p.area, kRho, kG}, method);
    const DescentInput in{p.altitude, p.vx, p.vy, 0.0, p.cd};
    const DescentResult r = model.descend(in);
    const double c = 0.5 * kRho * p.cd * p.area;
    const auto ref = solve_drag_descent({p.mass, c, kG, p.altitude, p.vx, p.vy});
    EXPECT_TRUE(std::isfinite(r.distance_m) && std::isfinite(r.time_s) &&
                std::isfinite(r.impact_speed_mps) && std::isfinite(r.impact_angle_rad) &&
                std::isfinite(r.impact_energy_j))
        << "non-finite result at m=" << p.mass << " A=" << p.area << " cd=" << p.cd
        << " h=" << p.altitude << " vx=" << p.vx << " vy=" << p.vy;
    if (r.method == DescentMethod::ode)
      ++stats.fallbacks;
    const double ref_speed = std::hypot(ref.vx_mps, ref.vy_mps);
    stats.distance.push_back(ref.distance_m > 0.0
                                 ? std::abs(r.distance_m - ref.distance_m) / ref.distance_m
                                 : std::abs(r.distance_m));
    stats.speed.push_back(std::abs(r.impact_speed_mps - ref_speed) / ref_speed);
    stats.time.push_back(std::abs(r.time_s - ref.time_s) / ref.time_s);
  }
  return stats;
}

void print_stats(const char* name, const ErrorStats& s) {
  std::printf(
      "[ballistic vs ODE, %zu points] %-15s distance max %.4f median %.5f | speed max %.4f "
      "median %.5f | time max %.4f | ODE fallbacks %zu\n",
      s.distance.size(), name, ErrorStats::max(s.distance), ErrorStats::median(s.distance),
      ErrorStats::max(s.speed), ErrorStats::median(s.speed), ErrorStats::max(s.time), s.fallbacks);
}

TEST(BallisticTest, AccurateMethodMatchesTheOdeOverTheIssueGrid) {
  const ErrorStats s = errors_on_grid(BallisticMethod::accurate);
  print_stats("accurate", s);
  // The issue's goal is 5% distance and 3% speed. The table is designed for ~0.3% (trilinear
  // interpolation of smooth ratios, measured max 0.2-0.4% when it was tuned); 1% / 0.5% / 1%
  // leave room for platform rounding while still failing on any real regression.
  EXPECT_LT(ErrorStats::max(s.distance), 0.01);
  EXPECT_LT(ErrorStats::max(s.speed), 0.005);
  EXPECT_LT(ErrorStats::max(s.time), 0.01);
  EXPECT_EQ(s.fallbacks, 0u) << "every grid point is inside the table";
}

TEST(BallisticTest, PrintedClosedFormIsFiniteButInaccurateForLightDraggyAircraft) {
  const ErrorStats printed = errors_on_grid(BallisticMethod::printed_003);
  print_stats("printed 003", printed);
  const ErrorStats semi = errors_on_grid(BallisticMethod::semi_decoupled);
  print_stats("semi_decoupled", semi);
  // The issue (and measurement) say the printed form is off by tens of percent somewhere on
  // this grid; this documents that it is not accurate everywhere, so it must not be the default.
  EXPECT_GT(ErrorStats::max(printed.distance), 0.2);
  // With the exact crossing the semi-decoupled model is better than the continued fraction.
  EXPECT_LT(ErrorStats::max(semi.distance), ErrorStats::max(printed.distance));
}

TEST(BallisticTest, BreakdownCasesOfThePrintedFormGiveFiniteCorrectAnswers) {
  // Light, draggy: Gamma = sqrt(0.5 * 9.81 / 0.147) = 5.8 m/s.
  const BallisticParams light{0.5, 0.2, kRho, kG};
  const double c = 0.5 * kRho * 1.2 * 0.2;
  const double gamma = std::sqrt(0.5 * kG / c);
  const std::vector<DescentInput> cases{
      {50.0, 0.0, 0.0, 0.0, 1.2},            // hover
      {50.0, 2.0, 5.0, 0.0, 1.2},            // v_x < v_y, crossing from eq 14 below zero
      {50.0, 10.0, 2.0 * gamma, 0.0, 1.2},   // vertical speed above terminal: H_d complex
      {50.0, 10.0, gamma, 0.0, 1.2},         // exactly terminal: case (8) of 003
      {50.0, 10.0, -3.0 * gamma, 0.0, 1.2},  // strong climb
      {0.5, 25.0, 0.0, 0.0, 1.2},            // a few decimetres, fast
  };
  for (const auto method :
       {BallisticMethod::accurate, BallisticMethod::printed_003, BallisticMethod::semi_decoupled}) {
    const BallisticDescent model(light, method);
    for (const DescentInput& in : cases) {
      const DescentResult r = model.descend(in);
      const auto ref =
          solve_drag_descent({0.5, c, kG, in.altitude_m, in.airspeed_mps, in.vertical_speed_mps});
      ASSERT_TRUE(std::isfinite(r.distance_m) && std::isfinite(r.impact_speed_mps))
          << to_string(method) << " vx=" << in.airspeed_mps << " vy=" << in.vertical_speed_mps;
      EXPECT_GE(r.time_s, 0.0);
      if (method == BallisticMethod::accurate) {
        // Inside the table 1% (as on the grid); outside it the ODE itself, exactly.
        EXPECT_NEAR(r.distance_m, ref.distance_m, 0.01 * ref.distance_m + 1e-9);
        EXPECT_NEAR(r.impact_speed_mps, std::hypot(ref.vx_mps, ref.vy_mps),
                    0.005 * std::hypot(ref.vx_mps, ref.vy_mps));
      }
    }
    // Where 003's formulas have no real value the result says it came from the ODE.
    const DescentResult above = model.descend(cases[2]);
    if (method != BallisticMethod::accurate) {
      EXPECT_EQ(above.method, DescentMethod::ode);
    }
  }
}

TEST(BallisticTest, Figure1ExampleOf003) {
  // 003 Fig. 1: ground at 60 m, m = 5, c = 0.052 (g 9.82, rho 1.3, A 0.1 -> C_D 0.8),
  // v_y,i = -15, v_x,i = 12. The printed form and the ODE are printed for the record.
  const BallisticParams p{5.0, 0.1, 1.3, 9.82};
  const DescentInput in{60.0, 12.0, -15.0, 0.0, 0.8};
  const auto ref = solve_drag_descent({5.0, 0.052, 9.82, 60.0, 12.0, -15.0});
  const DescentResult acc = BallisticDescent(p).descend(in);
  const DescentResult printed = BallisticDescent(p, BallisticMethod::printed_003).descend(in);
  std::printf("[003 Fig. 1] ODE x=%.2f m t=%.2f s | accurate x=%.2f | printed 003 x=%.2f t=%.2f\n",
              ref.distance_m, ref.time_s, acc.distance_m, printed.distance_m, printed.time_s);
  EXPECT_EQ(acc.method, DescentMethod::table);
  EXPECT_NEAR(acc.distance_m, ref.distance_m, 0.01 * ref.distance_m);  // table accuracy, as above
  EXPECT_EQ(printed.method, DescentMethod::printed_003);
  // The printed form must at least be in the right range for the paper's own example (25%).
  EXPECT_NEAR(printed.distance_m, ref.distance_m, 0.25 * ref.distance_m);
}

TEST(BallisticTest, OutsideTheTableTheOdeIsUsedAndSaysSo) {
  const BallisticDescent model({0.5, 0.2, kRho, kG});
  const DescentInput high{5000.0, 10.0, 0.0, 0.0, 1.2};  // c h / m = 1470 > 1000
  const DescentResult r = model.descend(high);
  EXPECT_EQ(r.method, DescentMethod::ode);
  const auto ref = solve_drag_descent({0.5, 0.5 * kRho * 1.2 * 0.2, kG, 5000.0, 10.0, 0.0});
  EXPECT_DOUBLE_EQ(r.distance_m, ref.distance_m);
  EXPECT_FALSE(default_ballistic_table()->lookup(9.0, 0.0, 1.0).has_value());
  EXPECT_FALSE(default_ballistic_table()->lookup(1.0, 2.0, 1.0).has_value());
  EXPECT_FALSE(default_ballistic_table()->lookup(1.0, 0.0, 1e-5).has_value());
  EXPECT_FALSE(default_ballistic_table()->lookup(3.0, 0.0, 0.1).has_value());  // v^2/(g h) = 90
  EXPECT_FALSE(default_ballistic_table()->lookup(std::nan(""), 0.0, 1.0).has_value());
}

TEST(BallisticTest, TableReproducesTheOdeAtItsNodes) {
  // At a node the interpolation weights are 0/1, so only float storage (6e-8) and the
  // integrator tolerance remain: 1e-6 relative.
  BallisticTableOptions o;
  o.vx_nodes = 3;
  o.vy_nodes = 3;
  o.height_nodes = 5;
  o.max_vx = 4.0;
  o.max_abs_vy = 1.0;
  o.min_height = 0.01;
  o.max_height = 100.0;
  o.max_froude = 1e9;
  const BallisticTable table(o);
  const double a = 1.0, b = 0.0, h = 1.0;  // sqrt(1/4) * 2 = node 1, node 1, ln-node 2
  const auto u = table.lookup(a, b, h);
  ASSERT_TRUE(u.has_value());
  const auto ref = integrate_until<4>(UnitDragRhs{}, 0.0, OdeVector<4>{0.0, 0.0, a, b}, 1, h);
  EXPECT_NEAR(u->time, ref.t, 1e-6 * ref.t);
  EXPECT_NEAR(u->distance, ref.y[0], 1e-6 * ref.y[0]);
  EXPECT_NEAR(u->vx, ref.y[2], 1e-6 * ref.y[2]);
  EXPECT_NEAR(u->vy, ref.y[3], 1e-6 * ref.y[3]);
  EXPECT_THROW(BallisticTable(BallisticTableOptions{.vx_nodes = 1}), InputError);
}

TEST(BallisticTest, ImpactAngleAndEnergyFollowFromTheVelocity) {
  const BallisticDescent model({3.75, 0.1, kRho, kG});
  for (double vx : {0.0, 1.0, 18.0, 30.0}) {
    for (double vy : {-4.0, 0.0, 4.0}) {
      const DescentResult r = model.descend({100.0, vx, vy, 0.0, 0.9});
      ASSERT_EQ(r.method, DescentMethod::table);
      // The fast arctangent on the table path is accurate to ~1e-10 rad.
      EXPECT_NEAR(r.impact_angle_rad, std::atan2(r.impact_vy_mps, r.impact_vx_mps), 1e-9);
      EXPECT_NEAR(r.impact_energy_j, 0.5 * 3.75 * r.impact_speed_mps * r.impact_speed_mps,
                  1e-12 * r.impact_energy_j);
      EXPECT_EQ(r.cross_m, 0.0);
    }
  }
}

TEST(BallisticTest, ZeroDragAndZeroHeightAreExactClosedForms) {
  const BallisticDescent model({2.0, 0.1, kRho, kG});
  const DescentResult free = model.descend({20.0, 10.0, 0.0, 0.0, 0.0});
  EXPECT_EQ(free.method, DescentMethod::closed_form);
  EXPECT_NEAR(free.time_s, std::sqrt(2.0 * 20.0 / kG), 1e-12);
  const DescentResult ground = model.descend({0.0, 10.0, 3.0, 0.0, 0.9});
  EXPECT_EQ(ground.time_s, 0.0);
  EXPECT_EQ(ground.impact_vx_mps, 10.0);
  EXPECT_EQ(ground.impact_vy_mps, 3.0);
}

TEST(BallisticTest, BadInputAndNamesAreHandled) {
  const BallisticDescent model({2.0, 0.1, kRho, kG});
  EXPECT_THROW(model.descend({20.0, 10.0, 0.0, 0.0, -0.1}), InputError);
  EXPECT_THROW(model.descend({-1.0, 10.0, 0.0, 0.0, 0.9}), InputError);
  EXPECT_THROW(model.descend({10.0, std::nan(""), 0.0, 0.0, 0.9}), InputError);
  EXPECT_THROW(BallisticDescent({0.0, 0.1, kRho, kG}), InputError);
  EXPECT_THROW(BallisticDescent({1.0, 0.1, kRho, kG}, BallisticMethod::accurate, nullptr),
               InputError);
  EXPECT_EQ(parse_ballistic_method("003"), BallisticMethod::printed_003);
  EXPECT_EQ(parse_ballistic_method("accurate"), BallisticMethod::accurate);
  EXPECT_EQ(to_string(parse_ballistic_method("semi_decoupled")), "semi_decoupled");
  EXPECT_THROW(parse_ballistic_method("exact"), InputError);
  EXPECT_EQ(default_ballistic_table(), default_ballistic_table());  // built once
}

}  // namespace
}  // namespace riskplan
