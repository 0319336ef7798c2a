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

TEST(QgcPlan, TakeoffSpeedChangesAndOneWaypointPerPrimitive) {
  const auto t = plan_export();
  const json items = json::parse(exchange::to_qgc_plan(t))["mission"]["items"];
  std::vector<int> commands;
  for (const json& item : items)
    commands.push_back(item["command"]);
  // takeoff, 20 m/s, 2 waypoints, 15 m/s, 2 waypoints (sample_track_export's airspeeds).
  EXPECT_EQ(commands, (std::vector<int>{22, 178, 16, 16, 178, 16, 16}));
  EXPECT_EQ(items[1]["params"][1], 20.0);
  EXPECT_EQ(items[4]["params"][1], 15.0);
  for (std::size_t i = 0; i < items.size(); ++i)
    EXPECT_EQ(items[i]["doJumpId"], i + 1);
  // Relative heights over the home position at the reference altitude (12 m): the end of the
  // climbing turn is 15 m higher than the start's 50 m, up to the curvature of the tangent plane
  // (under 0.1 m within 1 km).
  EXPECT_NEAR(items[3]["params"][6].get<double>(), 65.0, 0.1);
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
  expect_same_waypoints(exchange::route_points(t), route.waypoints);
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
  frame["mission"]["items"][2]["frame"] = 10;
  expect_refused(frame, {"mission.items[2]", "frame 10"});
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
