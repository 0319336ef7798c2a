#include "riskplan/plot/map_plot.hpp"

#include <gtest/gtest.h>

#include "riskplan/core/error.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan::plot {
namespace {

TEST(MapPlot, ViewIsNorthUpAndRoundTrips) {
  const MapView view(test::make_geometry(20, 40, 10.0, 100.0, -50.0), 400);
  EXPECT_EQ(view.width(), 400);
  EXPECT_EQ(view.height(), 200);
  EXPECT_DOUBLE_EQ(view.metres_per_pixel(), 1.0);
  // North-west corner at the image's top-left; going north moves up the image.
  EXPECT_NEAR(view.to_pixel({100.0, -50.0}).norm(), 0.0, 1e-12);
  EXPECT_LT(view.to_pixel({90.0, 0.0}).y(), view.to_pixel({10.0, 0.0}).y());
  const Vec2 p = view.to_map(17, 33);
  EXPECT_NEAR(view.to_pixel(p).x(), 17.5, 1e-9);
  EXPECT_NEAR(view.to_pixel(p).y(), 33.5, 1e-9);
}

TEST(MapPlot, PalettesRunFromLightToDark) {
  EXPECT_EQ(heat_colour(0.0), (Rgb{255, 255, 178}));
  EXPECT_EQ(heat_colour(1.0), (Rgb{128, 0, 38}));
  EXPECT_EQ(grey_colour(0.0), (Rgb{255, 255, 255}));
  EXPECT_EQ(grey_colour(2.0), grey_colour(1.0));  // outside [0, 1]: the nearest end
  EXPECT_EQ(viridis_colour(0.0), (Rgb{68, 1, 84}));
  EXPECT_EQ(viridis_colour(1.0), (Rgb{253, 231, 37}));
  EXPECT_EQ(viridis_colour(-1.0), viridis_colour(0.0));
}

TEST(MapPlot, ViewRefusesTooFewPixels) {
  EXPECT_THROW(MapView(test::make_geometry(2, 2, 1.0), 8), InputError);
}

}  // namespace
}  // namespace riskplan::plot
