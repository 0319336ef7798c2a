#include <sstream>

#include "exchange_fixture.hpp"

namespace riskplan::test {
namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    out.push_back(line);
  return out;
}

TEST(QgcWpl, HeaderHomeAndTabSeparatedItems) {
  const auto t = sample_track_export();
  const auto lines = lines_of(exchange::to_qgc_wpl(t));
  const auto items = exchange::parse_qgc_plan(exchange::to_qgc_plan(t), "t.plan");
  // header, home, then the items of the .plan: its waypoints and two speed changes.
  ASSERT_EQ(lines.size(), 2u + items.waypoints.size() + 2u);
  EXPECT_EQ(lines[0], "QGC WPL 110");
  for (std::size_t i = 1; i < lines.size(); ++i) {
    EXPECT_EQ(std::count(lines[i].begin(), lines[i].end(), '\t'), 11) << lines[i];
    EXPECT_EQ(lines[i].substr(0, lines[i].find('\t')), std::to_string(i - 1));
  }
  EXPECT_EQ(lines[1].substr(0, 9), "0\t1\t0\t16\t");  // home: current, MAV_FRAME_GLOBAL
}

TEST(QgcWpl, ParsesBackToTheSameWaypoints) {
  const auto t = sample_track_export();
  const auto route = exchange::parse_qgc_wpl(exchange::to_qgc_wpl(t), "t.waypoints");
  expect_same_waypoints(t, route);
  EXPECT_EQ(route.airspeed_mps.value_or(0.0), 20.0);
}

TEST(QgcWpl, ReadsSpaceSeparatedGlobalFrameItems) {
  const std::string text =
      "QGC WPL 110\n"
      "0 1 0 16 0 0 0 0 40.0 18.0 100 1\n"
      "1 0 0 16 0 0 0 0 40.001 18.0 150 1\n"
      "2 0 3 16 0 0 0 0 40.002 18.001 30 1\n";
  const auto route = exchange::parse_qgc_wpl(text, "s.txt");
  ASSERT_EQ(route.waypoints.size(), 2u);
  EXPECT_EQ(route.waypoints[0].datum, exchange::AltitudeDatum::amsl);
  EXPECT_EQ(route.waypoints[1].datum, exchange::AltitudeDatum::home);
  EXPECT_FALSE(route.airspeed_mps);
  const GeoFrame frame(GeoPoint{40.0, 18.0, 0.0});
  const auto ned = exchange::route_ned(route, {frame, egm96(), {}});
  // Undulations N from PROJ, bilinear like the reader:
  //   printf "18.0 40.0 0 0\n18.0 40.001 0 0\n" |
  //     cct -d 6 +proj=vgridshift +grids=/usr/share/proj/egm96_15.gtx +multiplier=1
  // printed 39.073280 at home (40, 18) and 39.079672 at (40.001, 18). 1e-5 m covers the six
  // printed decimals.
  EXPECT_NEAR(frame.to_geo(ned[0]).alt_m, 150.0 + 39.079672, 1e-5);         // global: AMSL + N
  EXPECT_NEAR(frame.to_geo(ned[1]).alt_m, 100.0 + 39.073280 + 30.0, 1e-5);  // over home AMSL
}

TEST(QgcWpl, BadFilesNameTheFileAndLine) {
  expect_file_error([] { exchange::parse_qgc_wpl("QGC WPL 120\n", "v.txt"); },
                    {"v.txt:1", "QGC WPL 110"});
  const std::string home = "QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\t40\t18\t100\t1\n";
  expect_file_error(
      [&] { exchange::parse_qgc_wpl(home + "1\t0\t3\t16\t0\t0\t0\t0\t40\t18\n", "f.txt"); },
      {"f.txt:3", "12 fields"});
  expect_file_error(
      [&] { exchange::parse_qgc_wpl(home + "1\t0\t3\t16\t0\t0\t0\t0\t4O\t18\t5\t1\n", "n.txt"); },
      {"n.txt:3", "PARAM5", "'4O'"});
  expect_file_error(
      [&] { exchange::parse_qgc_wpl(home + "\n1\t0\t1\t16\t0\t0\t0\t0\t40\t18\t5\t1\n", "t.txt"); },
      {"t.txt:4", "frame 1 "});
  expect_file_error(
      [&] { exchange::parse_qgc_wpl(home + "2\t0\t3\t16\t0\t0\t0\t0\t40\t18\t5\t1\n", "i.txt"); },
      {"i.txt:3", "INDEX 2, expected 1"});
}

}  // namespace
}  // namespace riskplan::test
