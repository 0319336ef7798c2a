#include "exchange_fixture.hpp"

namespace riskplan::test {
namespace {

TEST(TrackExport, RoutePointsAreTheStartEveryPrimitiveEndAndPointsAlongTheTurns) {
  const auto t = sample_track_export();
  const auto points = exchange::route_points(t);
  std::vector<exchange::RoutePoint> ends;
  for (const auto& p : points)
    if (p.primitive_end)
      ends.push_back(p);
  ASSERT_EQ(ends.size(), t.trajectory.size() + 1);
  EXPECT_GT(points.size(), ends.size());  // the two turns are split
  for (std::size_t k = 0; k < ends.size(); ++k) {
    const State s = t.trajectory.primitive_start(k);
    EXPECT_EQ(ends[k].time_s, s.time_s);
    EXPECT_EQ(ends[k].altitude_m, s.altitude_m());
    // The frame's inverse gives the local point back to 1e-6 m (GeographicLib round trip).
    EXPECT_LT((t.frame.to_ned(ends[k].position) - s.position_ned_m).norm(), 1e-6);
  }
  for (std::size_t i = 1; i < points.size(); ++i) {
    EXPECT_GT(points[i].time_s, points[i - 1].time_s);
    const State s = t.trajectory.state_at(points[i].time_s);
    EXPECT_LT((t.frame.to_ned(points[i].position) - s.position_ned_m).norm(), 1e-6) << i;
    EXPECT_EQ(points[i].airspeed_mps, t.trajectory.primitives()[points[i].primitive].airspeed_mps);
  }
  EXPECT_EQ(ends[3].airspeed_mps, 15.0);
  EXPECT_EQ(ends[0].airspeed_mps, 20.0);
}

TEST(TrackExport, SamplesIncludeEveryPrimitiveBoundary) {
  auto t = sample_track_export();
  t.sample_step_m = 33.0;
  const auto samples = exchange::track_samples(t);
  for (std::size_t k = 0; k <= t.trajectory.size(); ++k) {
    const double start = t.trajectory.primitive_start_time_s(k);
    EXPECT_TRUE(std::any_of(samples.begin(), samples.end(),
                            [&](const State& s) { return s.time_s == start; }))
        << "boundary " << k;
  }
  for (std::size_t i = 1; i < samples.size(); ++i)
    EXPECT_LE(samples[i].distance_m - samples[i - 1].distance_m, 33.0 + 1e-9);  // rounding only
}

TEST(TrackExport, ValidateNamesWhatIsWrong) {
  auto t = sample_track_export();
  t.risk = sample_risk(t.trajectory);
  t.risk->primitives.pop_back();
  EXPECT_THROW(t.validate(), InputError);
  t.risk = sample_risk(t.trajectory);
  t.risk->primitives[1].fatalities_per_mission = std::nan("");
  try {
    t.validate();
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("primitive 1"), std::string::npos) << e.what();
  }
  exchange::TrackExport empty;
  EXPECT_THROW(exchange::to_geojson(empty), InputError);
  auto bad_step = sample_track_export();
  bad_step.sample_step_m = 0.0;
  EXPECT_THROW(exchange::to_kml(bad_step), InputError);
}

TEST(TrackExport, FormatsParseAndWriteAllPutsEveryFileInTheFolder) {
  EXPECT_EQ(exchange::parse_export_format("plan"), exchange::ExportFormat::plan);
  EXPECT_THROW(exchange::parse_export_format("gpx"), InputError);
  TempDir dir;
  const auto written = exchange::write_all_exports(sample_track_export(), dir / "out");
  ASSERT_EQ(written.size(), 6u);
  for (const char* name :
       {"T1.geojson", "T1.kml", "T1.csv", "T1-samples.csv", "T1.plan", "T1.waypoints"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(dir / "out" / name)) << name;
    EXPECT_FALSE(read_text(dir / "out" / name).empty()) << name;
  }
  expect_file_error([&] { exchange::write_text_file(dir / "out" / "T1.plan" / "x", "text"); },
                    {"T1.plan"});
}

TEST(TrackExport, ForAMissionTakesItsFrameVehicleAndNoFlyLayer) {
  const Mission m = load_mission(source_dir() / "missions/examples/coastal_town.yaml");
  const auto t = exchange::track_export_for(m, m.trajectories.at(0));
  EXPECT_EQ(t.trajectory_name, m.trajectories[0].name);
  EXPECT_EQ(t.frame.reference().lat_deg, m.reference.lat_deg);
  EXPECT_EQ(t.cruise_speed_mps, m.vehicle.cruise_speed_mps);
  ASSERT_TRUE(t.no_fly.has_value());
  EXPECT_EQ(t.no_fly->geometry(), m.layers.geometry());
}

// A re-plan's saved mission holds the flight before its start: a trajectory from that start
// continues the flight (its home is where it took off), one from elsewhere does not.
TEST(TrackExport, ARouteFromTheStartOfAFlownMissionTakesItsTakeOffPoint) {
  Mission m = load_mission(source_dir() / "missions/examples/coastal_town.yaml");
  const NamedTrajectory from_start{
      "from start", Trajectory(m.start, {{18.0, 0.0, 0.0, 20.0}}), "primitives", {}, {}};
  EXPECT_FALSE(exchange::track_export_for(m, from_start).take_off_ned_m.has_value());
  const Vec3 take_off = m.start.position_ned_m - Vec3(60.0, 0.0, 0.0);
  m.flown_before = Trajectory(Pose{take_off, 0.0}, {{15.0, 0.0, 0.0, 4.0}});
  const auto t = exchange::track_export_for(m, from_start);
  ASSERT_TRUE(t.take_off_ned_m.has_value());
  EXPECT_EQ(*t.take_off_ned_m, take_off);
  ASSERT_NE(m.trajectories.at(0).trajectory.start(), m.start);
  EXPECT_FALSE(exchange::track_export_for(m, m.trajectories[0]).take_off_ned_m.has_value());
}

}  // namespace
}  // namespace riskplan::test
