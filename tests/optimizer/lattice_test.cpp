// Positions are compared to 1e-9 m: they are sums of a few exact multiples of the spacing.
#include "riskplan/optimizer/lattice.hpp"

#include <gtest/gtest.h>

#include <set>

#include "lattice_test_support.hpp"
#include "riskplan/core/error.hpp"
#include "riskplan/core/types.hpp"

namespace riskplan {
namespace {

// 30 x 40 cells of 10 m, north edge 100 m, west edge -150 m; lattice spacing 20 m (2 cells) with
// the origin 3 m below a cell's north edge and 7 m east of its west edge.
struct Fixture {
  PrimitiveLibrary library{test::talon(), test::small_library_options()};
  GridGeometry map = test::make_geometry(30, 40, 10.0, 100.0, -150.0);
  Vec2 origin{-3.0, 7.0};
  Lattice lattice{library, map, origin};
};

TEST(Lattice, IdsAreUniqueDenseAndRoundTrip) {
  const Fixture f;
  const Lattice& l = f.lattice;
  std::set<std::uint64_t> seen;
  for (int n = l.north_min(); n <= l.north_max(); ++n) {
    for (int e = l.east_min(); e <= l.east_max(); ++e) {
      for (unsigned k = 0; k < 16; ++k) {
        for (unsigned layer = 0; layer < 2; ++layer) {
          const LatticeState s{n, e, k, layer};
          const auto id = l.id(s);
          EXPECT_LT(id, l.state_count());
          EXPECT_EQ(l.state(id), s);
          seen.insert(id);
        }
      }
    }
  }
  EXPECT_EQ(seen.size(), l.state_count());
  EXPECT_THROW(l.id({l.north_max() + 1, 0, 0, 0}), InputError);
  EXPECT_THROW(l.state(l.state_count()), InputError);
}

TEST(Lattice, CoversExactlyThePointsWhoseCellIsOnTheMap) {
  const Fixture f;
  const Lattice& l = f.lattice;
  for (int n = l.north_min() - 2; n <= l.north_max() + 2; ++n) {
    for (int e = l.east_min() - 2; e <= l.east_max() + 2; ++e) {
      const LatticeState s{n, e, 0, 0};
      const Vec2 p = l.position_ne(s);
      const auto cell = f.map.cell_of(p);
      EXPECT_EQ(l.contains(s), cell.has_value()) << to_string(s);
      if (cell) {
        const auto [row, col] = l.cell_of(s);
        EXPECT_EQ(row, static_cast<long>(cell->row));
        EXPECT_EQ(col, static_cast<long>(cell->col));
      }
    }
  }
}

TEST(Lattice, PosesAndStatesCorrespond) {
  const Fixture f;
  const LatticeState s{2, -3, 5, 1};
  const Pose p = f.lattice.pose(s);
  EXPECT_NEAR(p.position_ned_m.x(), -3.0 + 40.0, 1e-9);
  EXPECT_NEAR(p.position_ned_m.y(), 7.0 - 60.0, 1e-9);
  EXPECT_DOUBLE_EQ(p.position_ned_m.z(), -60.0);
  EXPECT_DOUBLE_EQ(p.heading_rad, f.library.heading_rad(5));
  EXPECT_EQ(f.lattice.state_at(p), s);
  Pose off = p;
  off.position_ned_m.x() += 0.5;
  EXPECT_FALSE(f.lattice.state_at(off).has_value());
  off = p;
  off.heading_rad += 0.01;
  EXPECT_FALSE(f.lattice.state_at(off).has_value());
  off = p;
  off.position_ned_m.z() = -50.0;
  EXPECT_FALSE(f.lattice.state_at(off).has_value());
  off = p;
  off.position_ned_m.x() += 1000.0;
  EXPECT_FALSE(f.lattice.state_at(off).has_value());
}

TEST(Lattice, TrajectoryOfMovesEndsAtTheAppliedState) {
  const Fixture f;
  LatticeState s{0, 0, 0, 0};
  const LatticeState start = s;
  std::vector<std::size_t> moves;
  // Take the last move available each time: turns, climbs and straights in turn.
  for (int i = 0; i < 6; ++i) {
    const auto from = f.library.moves_from(s.heading, s.layer);
    moves.push_back(from[static_cast<std::size_t>(i) % from.size()]);
    s = f.lattice.apply(s, moves.back());
  }
  const Trajectory t = f.lattice.trajectory(start, moves);
  const Pose end = f.lattice.pose(s);
  EXPECT_NEAR((t.end().position_ned_m - end.position_ned_m).norm(), 0.0, 1e-9);
  EXPECT_NEAR(wrap_pi(t.end().heading_rad - end.heading_rad), 0.0, 1e-9);
}

TEST(Lattice, RefusesMismatchedMovesSpacingsAndOrigins) {
  const Fixture f;
  const std::size_t m = f.library.moves_from(3, 0).front();
  EXPECT_THROW(f.lattice.apply({0, 0, 0, 0}, m), InputError);
  EXPECT_THROW(f.lattice.trajectory({0, 0, 0, 0}, {m}), InputError);
  EXPECT_THROW(Lattice(f.library, test::make_geometry(30, 40, 15.0, 100.0, -150.0), f.origin),
               InputError);
  EXPECT_THROW(Lattice(f.library, f.map, Vec2(500.0, 0.0)), InputError);
  EXPECT_THROW(Lattice(f.library, f.map, Vec2(std::nan(""), 0.0)), InputError);
  // Spacing equal to the cell size is fine.
  EXPECT_NO_THROW(Lattice(f.library, test::make_geometry(10, 10, 20.0, 100.0, -150.0), f.origin));
}

}  // namespace
}  // namespace riskplan
