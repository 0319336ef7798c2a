#include "riskplan/exchange/geofence.hpp"

#include <gtest/gtest.h>

#include "exchange_fixture.hpp"
#include "riskplan/core/random.hpp"
#include "riskplan/risk/evaluators/corridor_geometry.hpp"

namespace riskplan::test {
namespace {

using exchange::GeofenceMode;
using exchange::no_fly_outlines;

// Signed shoelace area with east as x and north as y: positive for counter-clockwise rings.
double signed_area_m2(const std::vector<Vec2>& ring) {
  double sum = 0.0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[(i + 1) % ring.size()];
    sum += a.y() * b.x() - b.y() * a.x();
  }
  return 0.5 * sum;
}

bool inside(const std::vector<Vec2>& ring, const Vec2& p) {
  bool in = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[j];
    if ((a.x() > p.x()) != (b.x() > p.x()) &&
        p.y() < (b.y() - a.y()) * (p.x() - a.x()) / (b.x() - a.x()) + a.y())
      in = !in;
  }
  return in;
}

TEST(Geofence, MergedOutlinesFollowRegionsAndCoverTheHole) {
  const auto outlines = no_fly_outlines(sample_no_fly(), GeofenceMode::merged);
  // L, ring, and the two corner-touching cells as two regions.
  ASSERT_EQ(outlines.polygons.size(), 4u);
  EXPECT_EQ(outlines.holes_covered, 1u);
  std::vector<std::size_t> vertices;
  double area = 0.0;
  for (const auto& ring : outlines.polygons) {
    EXPECT_GT(signed_area_m2(ring), 0.0) << "counter-clockwise";
    vertices.push_back(ring.size());
    area += signed_area_m2(ring);
  }
  std::sort(vertices.begin(), vertices.end());
  EXPECT_EQ(vertices, (std::vector<std::size_t>{4, 4, 4, 6}));  // three squares and the L
  // 3 (L) + 9 (ring with its covered hole) + 2 cells of 2500 m^2; exact in binary.
  EXPECT_DOUBLE_EQ(area, 14 * 2500.0);
}

TEST(Geofence, PerCellGivesOneSquarePerNoFlyCell) {
  const auto outlines = no_fly_outlines(sample_no_fly(), GeofenceMode::per_cell);
  EXPECT_EQ(outlines.polygons.size(), 13u);
  EXPECT_EQ(outlines.holes_covered, 0u);
  for (const auto& ring : outlines.polygons)
    EXPECT_DOUBLE_EQ(signed_area_m2(ring), 2500.0);
}

TEST(Geofence, EveryNoFlyCellCentreLiesInExactlyOneOutlineOfARandomMask) {
  Rng rng(7);
  Grid<double> mask(make_geometry(20, 25, 10.0, 100.0, -50.0), 0.0);
  for (double& v : mask.values())
    v = rng.uniform(0.0, 1.0) < 0.45 ? 1.0 : 0.0;
  const auto outlines = no_fly_outlines(mask, GeofenceMode::merged);
  for (std::size_t r = 0; r < mask.rows(); ++r) {
    for (std::size_t c = 0; c < mask.cols(); ++c) {
      const Vec2 centre = mask.geometry().cell_center({r, c});
      std::size_t hits = 0;
      for (const auto& ring : outlines.polygons)
        hits += inside(ring, centre) ? 1 : 0;
      if (mask(r, c) == 1.0)
        EXPECT_EQ(hits, 1u) << "cell " << r << "," << c;
      else if (outlines.holes_covered == 0)
        EXPECT_EQ(hits, 0u) << "cell " << r << "," << c;
      else
        EXPECT_LE(hits, 1u) << "cell " << r << "," << c;
    }
  }
}

TEST(Geofence, RefusesMaskValuesOtherThanZeroAndOne) {
  Grid<double> mask = sample_no_fly();
  mask(2, 3) = 0.5;
  try {
    no_fly_outlines(mask, GeofenceMode::merged);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("row 2, col 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(exchange::parse_geofence_mode("merge"), InputError);
  EXPECT_EQ(exchange::parse_geofence_mode("per_cell"), GeofenceMode::per_cell);
}

}  // namespace
}  // namespace riskplan::test
