// The EGM96 geoid read with GDAL against values PROJ computes on the command line.

#include "riskplan/core/geoid.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "riskplan/core/error.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan::test {
namespace {

TEST(Geoid, UndulationsMatchProjBilinearInterpolation) {
  const auto geoid = egm96();
  // From PROJ, which also interpolates the grid bilinearly:
  //   printf "9.64 56.3 0 0\n86.925 27.988 0 0\n179.9 -16.5 0 0\n-179.93 -16.5 0 0\n
  //           -0.0417 51.4779 0 0\n" |
  //     cct -d 6 +proj=vgridshift +grids=/usr/share/proj/egm96_15.gtx +multiplier=1
  // (the printed height is 0 + N). 1e-5 m covers the six printed decimals.
  EXPECT_NEAR(geoid->undulation_m(56.3, 9.64), 39.636696, 1e-5);        // Kolding-Aalborg ref
  EXPECT_NEAR(geoid->undulation_m(27.988, 86.925), -28.867667, 1e-5);   // Everest
  EXPECT_NEAR(geoid->undulation_m(-16.5, 179.9), 53.043659, 1e-5);      // west of the antimeridian
  EXPECT_NEAR(geoid->undulation_m(-16.5, -179.93), 52.346221, 1e-5);    // east of it (wraps)
  EXPECT_NEAR(geoid->undulation_m(-16.5, 180.07), 52.346221, 1e-5);     // the same, lon > 180
  EXPECT_NEAR(geoid->undulation_m(51.4779, -0.0417), 45.841102, 1e-5);  // Greenwich
  // AMSL = h - N, and back.
  EXPECT_NEAR(geoid->amsl_m(56.3, 9.64, 100.0), 100.0 - 39.636696, 1e-5);
  EXPECT_NEAR(geoid->ellipsoidal_m(56.3, 9.64, geoid->amsl_m(56.3, 9.64, 100.0)), 100.0, 1e-12);
}

TEST(Geoid, RefusesBadInputAndFiles) {
  const auto geoid = egm96();
  EXPECT_THROW(geoid->undulation_m(91.0, 0.0), InputError);
  EXPECT_THROW(geoid->undulation_m(std::nan(""), 0.0), InputError);
  EXPECT_NO_THROW(geoid->undulation_m(90.0, 0.0));
  EXPECT_NO_THROW(geoid->undulation_m(-90.0, 0.0));
  TempDir dir;
  write_text(dir / "n.gtx", "not a grid");
  expect_file_error([&] { Geoid::load(dir / "n.gtx"); }, {"n.gtx", "proj-data"});
  expect_file_error([&] { Geoid::load(dir / "missing.gtx"); }, {"missing.gtx"});
}

}  // namespace
}  // namespace riskplan::test
