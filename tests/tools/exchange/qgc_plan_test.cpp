#include <GeographicLib/Geodesic.hpp>
#include <cmath>

#include <nlohmann/json.hpp>

#include "exchange_fixture.hpp"

namespace riskplan::test {
namespace {

using nlohmann::json;

exchange::TrackExport plan_export() {
  auto t = sample_track_export();
  t.no_fly = sample_no_fly();
  return t;
}

TEST(QgcPlan, HasTheKeysQGroundControlRequires) {
  const json doc = json::parse(exchange::to_qgc_plan(plan_export()));
  EXPECT_EQ(doc["fileType"], "Plan");
  EXPECT_EQ(doc["version"], 1);
  ASSERT_TRUE(doc.contains("groundStation"));
  const json& m = doc["mission"];
  for (const char* key : {"cruiseSpeed", "firmwareType", "hoverSpeed", "items",
                          "plannedHomePosition", "vehicleType", "version"})
    EXPECT_TRUE(m.contains(key)) << key;
  EXPECT_EQ(m["version"], 2);
  ASSERT_FALSE(m["items"].empty());
  for (const json& item : m["items"]) {
    for (const char* key : {"autoContinue", "command", "doJumpId", "frame", "params", "type"})
      EXPECT_TRUE(item.contains(key)) << key;
    EXPECT_EQ(item["params"].size(), 7u);
  }
  EXPECT_TRUE(doc["geoFence"]["circles"].is_array());
  EXPECT_EQ(doc["geoFence"]["version"], 2);
  EXPECT_TRUE(doc["rallyPoints"]["points"].empty());
  EXPECT_EQ(doc["rallyPoints"]["version"], 2);
}

TEST(QgcPlan, TakeoffSpeedChangesAndWaypointsAlongTheTurns) {
  const auto t = plan_export();
  const json items = json::parse(exchange::to_qgc_plan(t))["mission"]["items"];
  std::vector<int> commands;
  for (const json& item : items)
    commands.push_back(item["command"]);
  // The 90 deg climbing turn (R = 19.975 m/s / 0.1047 rad/s = 190.7 m) needs pieces of at most
  // 2 acos(1 - 1 / 190.7) = 11.7 deg for a 1 m sagitta: 8; the 40 deg turn at R = 214.9 m
  // pieces of 11.1 deg: 4. Takeoff, 20 m/s, 1 + 8 waypoints, 15 m/s, 1 + 4 waypoints.
  std::vector<int> expected{22, 178, 16};
  expected.insert(expected.end(), 8, 16);
  expected.push_back(178);
  expected.insert(expected.end(), 5, 16);
  EXPECT_EQ(commands, expected);
  EXPECT_EQ(items[1]["params"][1], 20.0);
  EXPECT_EQ(items[11]["params"][1], 15.0);
  for (std::size_t i = 0; i < items.size(); ++i) {
    EXPECT_EQ(items[i]["doJumpId"], i + 1);
    if (items[i]["command"] != 178) {
      EXPECT_EQ(items[i]["frame"], 3);  // MAV_FRAME_GLOBAL_RELATIVE_ALT
    }
  }
  // Relative to home on the ground at the start, the reference height (no terrain layer): the
  // end of the climbing turn is 15 m above the start's 50 m, exactly (heights are kept apart
  // from the projection; 1e-9 m for the sums of doubles).
  EXPECT_NEAR(items[10]["params"][6].get<double>(), 65.0, 1e-9);
  EXPECT_NEAR(items[0]["params"][6].get<double>(), 50.0, 1e-9);
}

// A straight climb due north from the reference: 100 km at 25 m/s climbing 0.5 m/s, then 70 km
// more climbing 0.25 m/s, from 20 m above the reference (ellipsoidal height 35 m).
exchange::TrackExport far_export() {
  exchange::TrackExport t;
  t.trajectory_name = "far";
  t.frame = GeoFrame(GeoPoint{56.3, 9.64, 35.0});
  const double vg1 = std::sqrt(25.0 * 25.0 - 0.5 * 0.5);
  const double vg2 = std::sqrt(25.0 * 25.0 - 0.25 * 0.25);
  t.trajectory = Trajectory(Pose{Vec3(0.0, 0.0, -20.0), 0.0},
                            {{25.0, 0.5, 0.0, 100000.0 / vg1}, {25.0, 0.25, 0.0, 70000.0 / vg2}});
  t.geoid = egm96();
  return t;
}

TEST(QgcPlan, AltitudesFarFromTheReferenceAreTheHeightsAboveHomeComputedByHand) {
  const auto t = far_export();
  const json doc = json::parse(exchange::to_qgc_plan(t));
  const json& items = doc["mission"]["items"];
  // By hand: home is the ground under the start at the reference height (no terrain layer), so
  // the altitude above home is the height above the reference: 20 + 0.5 t1 at 100 km and
  // 20 + 0.5 t1 + 0.25 t2 at 170 km. (A tangent plane would put them 785 m and 2.27 km lower.)
  const double t1 = t.trajectory.primitives()[0].duration_s;
  const double t2 = t.trajectory.primitives()[1].duration_s;
  const double h100 = 20.0 + 0.5 * t1, h170 = h100 + 0.25 * t2;
  std::vector<json> waypoints;
  for (const json& item : items)
    if (item["command"] == 16)
      waypoints.push_back(item);
  ASSERT_EQ(waypoints.size(), 2u);  // straight legs within 1 m of their geodesics need no split
  EXPECT_NEAR(waypoints[0]["params"][6].get<double>(), h100, 0.1);
  EXPECT_NEAR(waypoints[1]["params"][6].get<double>(), h170, 0.1);
  // The positions are the geodesic 100 km and 170 km due north of the reference (azimuthal
  // equidistant keeps distance and azimuth from the centre); GeographicLib's Direct problem
  // stands in for the hand computation. 1e-8 deg is 1 mm.
  const auto& wgs84 = GeographicLib::Geodesic::WGS84();
  for (const auto& [item, distance] :
       {std::pair{waypoints[0], 100000.0}, {waypoints[1], 170000.0}}) {
    double lat = 0.0, lon = 0.0;
    wgs84.Direct(56.3, 9.64, 0.0, distance, lat, lon);
    EXPECT_NEAR(item["params"][4].get<double>(), lat, 1e-8) << distance;
    EXPECT_NEAR(item["params"][5].get<double>(), lon, 1e-8) << distance;
    // And back into the mission frame: 100 and 170 km north, 1 mm.
    const Vec3 ned = t.frame.to_ned({lat, lon, 0.0});
    EXPECT_NEAR(ned.x(), distance, 1e-3);
    EXPECT_NEAR(ned.y(), 0.0, 1e-3);
  }
  // plannedHomePosition is AMSL: the reference's 35 m above the ellipsoid minus N = 39.636696 m
  // at (56.3, 9.64) from `echo "9.64 56.3 0 0" | cct -d 6 +proj=vgridshift
  // +grids=/usr/share/proj/egm96_15.gtx +multiplier=1`; 1e-5 m covers its six decimals.
  EXPECT_NEAR(doc["mission"]["plannedHomePosition"][2].get<double>(), 35.0 - 39.636696, 1e-5);
}

TEST(QgcPlan, AmslFrameSubtractsTheGeoidAtEachWaypoint) {
  const auto t = far_export();
  exchange::QgcOptions o;
  o.altitude_frame = exchange::AltitudeFrame::amsl;
  const json doc = json::parse(exchange::to_qgc_plan(t, o));
  EXPECT_EQ(doc["mission"]["globalPlanAltitudeMode"], 2);
  for (const json& item : doc["mission"]["items"]) {
    if (item["command"] == 178)
      continue;
    EXPECT_EQ(item["frame"], 0);  // MAV_FRAME_GLOBAL
  }
  // The start: 35 + 20 m above the ellipsoid at the reference, minus N there (cct value above).
  EXPECT_NEAR(doc["mission"]["items"][0]["params"][6].get<double>(), 55.0 - 39.636696, 1e-5);
  // Read back: frame 0 is AMSL, so the heights above the ellipsoid come back.
  const auto route = exchange::parse_qgc_plan(doc.dump(), "amsl.plan");
  expect_same_waypoints(t, route);
}

TEST(QgcPlan, TerrainFrameGivesHeightsAboveTheTerrainLayer) {
  auto t = plan_export();
  // Terrain rising eastwards by 1 m per 50 m cell column over the sample track's area.
  Grid<double> terrain(make_geometry(40, 40, 50.0, 1500.0, -500.0), 0.0);
  for (std::size_t r = 0; r < 40; ++r)
    for (std::size_t c = 0; c < 40; ++c)
      terrain(r, c) = static_cast<double>(c);
  t.terrain_height_m = terrain;
  exchange::QgcOptions o;
  o.altitude_frame = exchange::AltitudeFrame::terrain;
  const json items = json::parse(exchange::to_qgc_plan(t, o))["mission"]["items"];
  const auto points = exchange::route_points(t);
  std::size_t p = 0;
  for (const json& item : items) {
    if (item["command"] == 178)
      continue;
    EXPECT_EQ(item["frame"], 10);  // MAV_FRAME_GLOBAL_TERRAIN_ALT
    const Vec2 ne = t.frame.to_ned(points[p].position).head<2>();
    const auto col = static_cast<double>(std::floor((ne.y() + 500.0) / 50.0));
    EXPECT_NEAR(item["params"][6].get<double>(), points[p].altitude_m - col, 1e-6) << p;
    ++p;
  }
  EXPECT_EQ(p, points.size());
  expect_same_waypoints(t, exchange::parse_qgc_plan(exchange::to_qgc_plan(t, o), "t.plan"));
}

TEST(QgcPlan, HomeIsTheGroundUnderTheStart) {
  auto t = plan_export();
  t.terrain_height_m = Grid<double>(make_geometry(40, 40, 50.0, 1500.0, -500.0), 7.5);
  const json doc = json::parse(exchange::to_qgc_plan(t));
  // The start is 50 m above the reference and the ground 7.5 m: 42.5 m above home.
  EXPECT_NEAR(doc["mission"]["items"][0]["params"][6].get<double>(), 42.5, 1e-9);
  const GeoPoint home = exchange::home_position(t);
  EXPECT_NEAR(doc["mission"]["plannedHomePosition"][2].get<double>(),
              12.0 + 7.5 - t.geoid->undulation_m(home.lat_deg, home.lon_deg), 1e-9);
}

// A re-planned route starts in the air: home is where the flight took off, on the ground there
// (the terrain below the take-off point, not below the route's start), and the mission starts
// with a waypoint. Terrain 7.5 m at the take-off point and 2.5 m under the route's start.
TEST(QgcPlan, ARouteThatContinuesAFlightHasItsHomeWhereTheFlightTookOff) {
  auto t = plan_export();
  Grid<double> terrain(make_geometry(40, 40, 50.0, 1500.0, -500.0), 2.5);
  const Vec3 take_off(-200.0, 120.0, -7.5);
  const auto cell = terrain.geometry().cell_of(take_off.head<2>());
  ASSERT_TRUE(cell.has_value());
  terrain[*cell] = 7.5;
  t.terrain_height_m = terrain;
  const json before = json::parse(exchange::to_qgc_plan(t));
  EXPECT_EQ(before["mission"]["items"][0]["command"], 22);  // NAV_TAKEOFF
  EXPECT_NEAR(before["mission"]["items"][0]["params"][6].get<double>(), 47.5, 1e-9);
  t.take_off_ned_m = take_off;
  const json doc = json::parse(exchange::to_qgc_plan(t));
  EXPECT_EQ(doc["mission"]["items"][0]["command"], 16);  // NAV_WAYPOINT
  // The start is 50 m above the reference and the take-off ground 7.5 m: 42.5 m above home.
  EXPECT_NEAR(doc["mission"]["items"][0]["params"][6].get<double>(), 42.5, 1e-9);
  const GeoPoint home = exchange::home_position(t);
  const GeoPoint expected = t.frame.to_geo(take_off);
  EXPECT_NEAR(home.lat_deg, expected.lat_deg, 1e-12);
  EXPECT_NEAR(home.lon_deg, expected.lon_deg, 1e-12);
  EXPECT_NEAR(doc["mission"]["plannedHomePosition"][0].get<double>(), expected.lat_deg, 1e-12);
  EXPECT_NEAR(doc["mission"]["plannedHomePosition"][2].get<double>(),
              12.0 + 7.5 - t.geoid->undulation_m(home.lat_deg, home.lon_deg), 1e-9);
}

TEST(QgcPlan, WithoutAGeoidTheExportIsRefused) {
  auto t = plan_export();
  t.geoid = nullptr;
  try {
    exchange::to_qgc_plan(t);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("egm96_15.gtx"), std::string::npos) << e.what();
  }
}

TEST(QgcPlan, GeofenceHasOneExclusionPolygonPerNoFlyRegion) {
  const json fence = json::parse(exchange::to_qgc_plan(plan_export()))["geoFence"];
  ASSERT_EQ(fence["polygons"].size(), 4u);  // geofence_test: four merged outlines
  for (const json& p : fence["polygons"]) {
    EXPECT_EQ(p["inclusion"], false);
    EXPECT_EQ(p["version"], 1);
    EXPECT_GE(p["polygon"].size(), 4u);
  }
}

TEST(QgcPlan, ParsesBackToTheSameWaypointsAndSpeed) {
  const auto t = plan_export();
  const auto route = exchange::parse_qgc_plan(exchange::to_qgc_plan(t), "t.plan");
  expect_same_waypoints(t, route);
  ASSERT_TRUE(route.airspeed_mps);
  EXPECT_EQ(*route.airspeed_mps, 20.0);
  EXPECT_EQ(route.ignored_items, 1u);  // the second speed change
}

TEST(QgcPlan, WithoutTakeoffStartsWithAWaypoint) {
  exchange::QgcOptions o;
  o.takeoff = false;
  const json items = json::parse(exchange::to_qgc_plan(plan_export(), o))["mission"]["items"];
  EXPECT_EQ(items[0]["command"], 16);
}

TEST(QgcPlan, BadFilesNameTheFileAndKey) {
  auto plan = json::parse(exchange::to_qgc_plan(plan_export()));
  auto expect_refused = [](json doc, const std::vector<std::string>& fragments) {
    expect_file_error([&] { exchange::parse_qgc_plan(doc.dump(), "bad.plan"); }, fragments);
  };
  json wrong_type = plan;
  wrong_type["fileType"] = "Mission";
  expect_refused(wrong_type, {"bad.plan", "fileType", "\"Mission\""});
  json complex = plan;
  complex["mission"]["items"][2]["type"] = "ComplexItem";
  expect_refused(complex, {"bad.plan", "mission.items[2].type", "SimpleItem"});
  json short_params = plan;
  short_params["mission"]["items"][3]["params"].erase(0);
  expect_refused(short_params, {"mission.items[3].params", "7 values"});
  json frame = plan;
  frame["mission"]["items"][2]["frame"] = 1;
  expect_refused(frame, {"mission.items[2]", "frame 1 "});
  json text_lat = plan;
  text_lat["mission"]["items"][2]["params"][4] = "north";
  expect_refused(text_lat, {"mission.items[2].params[4]", "number"});
  json no_home = plan;
  no_home["mission"].erase("plannedHomePosition");
  expect_refused(no_home, {"bad.plan", "mission", "plannedHomePosition"});
  expect_file_error([] { exchange::parse_qgc_plan("{\n\n  \"fileType\": Plan}", "x.plan"); },
                    {"x.plan:3", "not valid JSON"});
}

}  // namespace
}  // namespace riskplan::test
