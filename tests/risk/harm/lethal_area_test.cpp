#include "riskplan/risk/harm/lethal_area.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "riskplan/core/error.hpp"
#include "riskplan/core/types.hpp"

namespace riskplan {
namespace {

/// Area of the unscaled stadium (rectangle d x w with half discs of diameter w on both ends) by
/// counting points of a 1 mm lattice.
double stadium_area_by_sampling(double d, double w) {
  const double h = 1e-3, r = 0.5 * w;
  long inside = 0;
  for (double x = -r + h / 2; x < d + r; x += h) {
    for (double y = -r + h / 2; y < r; y += h) {
      const double dx = x < 0 ? x : (x > d ? x - d : 0.0);  // distance along beyond the segment
      if (dx * dx + y * y <= r * r)
        ++inside;
    }
  }
  return static_cast<double>(inside) * h * h;
}

TEST(LethalAreaTest, DlaStadiumIsSevenTimesTheSampledShape) {
  const PersonSize person;  // r 0.3, h 1.8
  const double span = 0.88 * 2, angle = 0.6;
  const double d = person.height_m / std::tan(angle);
  const double w = span + 2 * person.radius_m;
  // The 1 mm lattice resolves the outline to ~perimeter * 1e-3 / area ~ 1e-3 relative.
  EXPECT_NEAR(dla_stadium_area_m2(span, angle, person), 7.0 * stadium_area_by_sampling(d, w),
              2e-3 * dla_stadium_area_m2(span, angle, person));
}

TEST(LethalAreaTest, RectangleEnvelopesTheStadium) {
  const PersonSize person;
  for (double angle : {0.2, 0.6, 1.2, kPi / 2}) {
    const RectangleArea r = dla_rectangle(1.0, angle, person);
    const double d = glide_path_length_m(person.height_m, angle);
    // 000: length sqrt7 (b + 2 r_p + d), width sqrt7 (b + 2 r_p).
    EXPECT_NEAR(r.length_m, std::sqrt(7.0) * (1.6 + d), 1e-12);
    EXPECT_NEAR(r.width_m, std::sqrt(7.0) * 1.6, 1e-12);
    EXPECT_GT(r.area_m2, dla_stadium_area_m2(1.0, angle, person));
    // The stadium fills all but the four corners, (1 - pi/4) w^2 of the scaled shape.
    EXPECT_NEAR(r.area_m2 - dla_stadium_area_m2(1.0, angle, person),
                7.0 * (1 - kPi / 4) * 1.6 * 1.6, 1e-9);
  }
}

TEST(LethalAreaTest, ExposedAreasAtVerticalImpactAndTheirAngleDependence) {
  const PersonSize person;
  // Vertical impact: only the footprint remains.
  EXPECT_NEAR(exposed_area_001_m2(0.88, kPi / 2, person), kPi * 1.18 * 1.18, 1e-12);
  EXPECT_NEAR(exposed_area_002_m2(1.76, 1.0, kPi / 2, person), (1.76 + 0.6) * (1.0 + 0.6), 1e-12);
  // Shallower impacts sweep a longer glide path (001 eq 6, 002 eq 2.26).
  double prev1 = 0, prev2 = 0;
  for (double angle = 1.5; angle > 0.05; angle -= 0.1) {
    const double a1 = exposed_area_001_m2(0.88, angle, person);
    const double a2 = exposed_area_002_m2(1.76, 1.0, angle, person);
    EXPECT_GT(a1, prev1);
    EXPECT_GT(a2, prev2);
    prev1 = a1, prev2 = a2;
  }
  EXPECT_NEAR(exposed_area_001_m2(0.2, 0.5, person), 2 * 0.5 * 1.8 / std::tan(0.5) + kPi * 0.25,
              1e-12);
}

TEST(LethalAreaTest, ModelsAreSelectableAndRefuseBadAngles) {
  const DlaStadiumArea stadium(1.0);
  const DlaRectangleArea rectangle(1.0);
  const ExposedArea001 a001(0.5);
  const ExposedArea002 a002(1.0, 0.8);
  const ExposedAreaModel* models[] = {&stadium, &rectangle, &a001, &a002};
  for (const ExposedAreaModel* m : models) {
    EXPECT_GT(m->area_m2(0.7), 0.0) << m->name();
    EXPECT_THROW(m->area_m2(0.0), InputError) << m->name();
    EXPECT_THROW(m->area_m2(2.0), InputError) << m->name();
  }
  EXPECT_EQ(stadium.area_m2(0.7), dla_stadium_area_m2(1.0, 0.7, PersonSize{}));
  EXPECT_THROW(DlaStadiumArea(0.0), InputError);
  EXPECT_THROW(ExposedArea001(0.5, PersonSize{-1.0, 1.8}), InputError);
}

}  // namespace
}  // namespace riskplan
