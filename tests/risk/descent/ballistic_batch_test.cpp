#include "riskplan/risk/descent/ballistic_batch.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "riskplan/core/error.hpp"
#include "riskplan/core/random.hpp"

namespace riskplan {
namespace {

/// Random failures over the issue-3 grid and beyond it (h = 0, C_D = 0, very low and very high
/// drops, fast climbs), so the table, the ODE fallback and the closed forms are all exercised.
struct Samples {
  std::vector<double> mass, area, cd, h, vx, vy, rho, g;
};

Samples samples(std::size_t n) {
  Rng rng(11);
  Samples s;
  for (std::size_t i = 0; i < n; ++i) {
    s.mass.push_back(rng.uniform(0.5, 25.0));
    s.area.push_back(rng.uniform(0.02, 0.2));
    s.cd.push_back(i % 17 == 0 ? 0.0 : rng.uniform(0.5, 1.2));
    s.h.push_back(i % 13 == 0 ? 0.0
                              : (i % 11 == 0 ? rng.uniform(0.0, 0.05) : rng.uniform(1.0, 3000.0)));
    s.vx.push_back(rng.uniform(0.0, 60.0));
    s.vy.push_back(i % 7 == 0 ? rng.uniform(-40.0, 40.0) : rng.uniform(-5.0, 5.0));
    s.rho.push_back(rng.uniform(0.9, 1.3));
    s.g.push_back(9.80665);
  }
  return s;
}

BallisticBatchInput input_of(const Samples& s) {
  BallisticBatchInput in;
  in.count = s.mass.size();
  in.mass_kg = {s.mass.data(), 1};
  in.frontal_area_m2 = {s.area.data(), 1};
  in.drag_coef = {s.cd.data(), 1};
  in.altitude_m = {s.h.data(), 1};
  in.vx_mps = {s.vx.data(), 1};
  in.vy_mps = {s.vy.data(), 1};
  in.air_density_kgpm3 = {s.rho.data(), 1};
  in.gravity_mps2 = {s.g.data(), 1};
  return in;
}

struct Outputs {
  explicit Outputs(std::size_t n) : distance(n), time(n), speed(n), vx(n), vy(n) {}
  BallisticBatchOutput view() {
    return {distance.data(), time.data(), speed.data(), vx.data(), vy.data()};
  }
  std::vector<double> distance, time, speed, vx, vy;
};

TEST(BallisticBatch, EverySampleEqualsTheScalarAccurateModelBitForBit) {
  const Samples s = samples(5000);
  Outputs out(s.mass.size());
  const std::size_t integrated = ballistic_descent_batch(input_of(s), out.view());
  std::size_t off_table = 0;
  for (std::size_t i = 0; i < s.mass.size(); ++i) {
    const BallisticDescent model({s.mass[i], s.area[i], s.rho[i], s.g[i]});
    DescentInput in;
    in.altitude_m = s.h[i];
    in.airspeed_mps = s.vx[i];
    in.vertical_speed_mps = s.vy[i];
    in.drag_coef = s.cd[i];
    const DescentResult r = model.descend(in);
    off_table += r.method != DescentMethod::table;
    ASSERT_EQ(out.distance[i], r.distance_m) << i;
    ASSERT_EQ(out.time[i], r.time_s) << i;
    ASSERT_EQ(out.speed[i], r.impact_speed_mps) << i;
    ASSERT_EQ(out.vx[i], r.impact_vx_mps) << i;
    ASSERT_EQ(out.vy[i], r.impact_vy_mps) << i;
  }
  EXPECT_EQ(integrated, off_table);
  EXPECT_GT(off_table, 0u);  // the fallback was exercised
  EXPECT_LT(off_table, s.mass.size() / 2);
}

TEST(BallisticBatch, StrideZeroBroadcastsOneValue) {
  const std::vector<double> h{10.0, 50.0, 200.0};
  const double m = 3.75, a = 0.1, cd = 0.9, vx = 20.0, vy = 1.0, rho = 1.225, g = 9.81;
  BallisticBatchInput in;
  in.count = h.size();
  in.mass_kg = {&m, 0};
  in.frontal_area_m2 = {&a, 0};
  in.drag_coef = {&cd, 0};
  in.altitude_m = {h.data(), 1};
  in.vx_mps = {&vx, 0};
  in.vy_mps = {&vy, 0};
  in.air_density_kgpm3 = {&rho, 0};
  in.gravity_mps2 = {&g, 0};
  Outputs out(h.size());
  ballistic_descent_batch(in, out.view());
  const BallisticDescent model({m, a, rho, g});
  for (std::size_t i = 0; i < h.size(); ++i) {
    DescentInput d;
    d.altitude_m = h[i];
    d.airspeed_mps = vx;
    d.vertical_speed_mps = vy;
    d.drag_coef = cd;
    EXPECT_EQ(out.distance[i], model.descend(d).distance_m);
  }
  EXPECT_LT(out.distance[0], out.distance[1]);  // a higher drop goes further
  EXPECT_LT(out.distance[1], out.distance[2]);
}

TEST(BallisticBatch, RefusesInputOutsideTheDomainNamingQuantityAndIndex) {
  Samples s = samples(10);
  s.h[4] = -1.0;
  Outputs out(10);
  try {
    ballistic_descent_batch(input_of(s), out.view());
    FAIL() << "a negative altitude was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("altitude_m[4]"), std::string::npos) << e.what();
  }
  s = samples(10);
  s.vy[2] = NAN;
  EXPECT_THROW(ballistic_descent_batch(input_of(s), out.view()), InputError);
  s = samples(10);
  s.mass[9] = 0.0;
  EXPECT_THROW(ballistic_descent_batch(input_of(s), out.view()), InputError);
  BallisticBatchOutput missing = out.view();
  missing.time_s = nullptr;
  EXPECT_THROW(ballistic_descent_batch(input_of(samples(3)), missing), InputError);
}

}  // namespace
}  // namespace riskplan
