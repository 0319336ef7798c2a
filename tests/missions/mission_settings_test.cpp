// The optional `risk_map:` and `planning:` sections: defaults, values, refusals, round trip.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mission_fixture.hpp"
#include "riskplan/missions/mission.hpp"

namespace riskplan {
namespace {

using test::base_mission_yaml;
using test::MissionFolder;
using ::testing::HasSubstr;

std::string with_sections(const std::string& sections) {
  return base_mission_yaml() + sections;
}

TEST(MissionSettings, AbsentSectionsGiveTheDefaults) {
  const MissionFolder folder;
  const Mission m = folder.load(base_mission_yaml());
  EXPECT_EQ(m.risk_map, RiskMapSpec{});
  EXPECT_EQ(m.planning, PlanningSpec{});
  EXPECT_EQ(m.planning.headings, 16u);
  EXPECT_DOUBLE_EQ(m.risk_map.threshold_per_h, 1e-6);
}

TEST(MissionSettings, SectionsAreReadWithEveryKey) {
  const MissionFolder folder;
  const Mission m = folder.load(with_sections(
      "risk_map: {altitude_m: {mean: 60, std: 5}, airspeed_mps: {min: 0, max: 16}, cell_m: 20,\n"
      "           threshold_per_h: 1.0e-7}\n"
      "planning: {airspeeds_mps: [16, 20], altitude_layers_m: [40, 60, 80], headings: 8,\n"
      "           lattice_spacing_m: 50, lambda_per_s: 1.0e-9, risk_budget_per_h: 1.0e-6,\n"
      "           terrain_clearance_m: 20}\n"));
  EXPECT_EQ(m.risk_map.altitude_m, Distribution::normal(60, 5));
  EXPECT_EQ(m.risk_map.airspeed_mps, Distribution::uniform(0, 16));
  EXPECT_EQ(m.risk_map.cell_m, 20.0);
  EXPECT_EQ(m.risk_map.threshold_per_h, 1e-7);
  EXPECT_EQ(m.planning.airspeeds_mps, (std::vector<double>{16, 20}));
  EXPECT_EQ(m.planning.altitude_layers_m, (std::vector<double>{40, 60, 80}));
  EXPECT_EQ(m.planning.headings, 8u);
  EXPECT_EQ(m.planning.lattice_spacing_m, 50.0);
  EXPECT_EQ(m.planning.lambda_per_s, 1e-9);
  EXPECT_EQ(m.planning.risk_budget_per_h, 1e-6);
  EXPECT_FALSE(m.planning.risk_budget_per_mission.has_value());
  EXPECT_EQ(m.planning.terrain_clearance_m, 20.0);
}

struct BadSection {
  std::string yaml;
  std::string message;
};

class MissionSettingsRefuses : public ::testing::TestWithParam<BadSection> {};

TEST_P(MissionSettingsRefuses, NamingKeyAndValue) {
  const MissionFolder folder;
  EXPECT_THAT(folder.error_of(with_sections(GetParam().yaml)), HasSubstr(GetParam().message));
}

INSTANTIATE_TEST_SUITE_P(
    Sections, MissionSettingsRefuses,
    ::testing::Values(
        BadSection{"planning: {headings: 6}\n", "planning.headings"},
        BadSection{"planning: {headings: 12}\n", "4, 8 or 16"},
        BadSection{"planning: {airspeeds_mps: [20, -3]}\n", "planning.airspeeds_mps[1]"},
        BadSection{"planning: {airspeeds_mps: []}\n", "planning.airspeeds_mps"},
        BadSection{"planning: {lambda_per_s: -1}\n", "planning.lambda_per_s"},
        BadSection{"planning: {risk_budget_per_h: 1e-6, risk_budget_per_mission: 1e-7}\n",
                   "not both"},
        BadSection{"planning: {lattice_spacing_m: 0}\n", "planning.lattice_spacing_m"},
        BadSection{"planning: {speed: 20}\n", "speed"},
        BadSection{"risk_map: {cell_m: -5}\n", "risk_map.cell_m"},
        BadSection{"risk_map: {threshold_per_h: 0}\n", "risk_map.threshold_per_h"},
        BadSection{"risk_map: {airspeed_mps: {mean: -3, std: 1}}\n", "risk_map.airspeed_mps"},
        BadSection{"risk_map: {altitude: 50}\n", "altitude"}));

TEST(MissionSettings, SectionsSurviveSaveAndLoad) {
  const MissionFolder folder;
  const Mission m = folder.load(
      with_sections("risk_map: {altitude_m: 55, airspeed_mps: {mean: 18, std: 2}, cell_m: 25}\n"
                    "planning: {airspeeds_mps: [18], altitude_layers_m: [50, 70], headings: 16,\n"
                    "           lambda_per_s: 2.5e-10, risk_budget_per_mission: 3.0e-8}\n"));
  save_mission(m, folder / "saved.yaml");
  const Mission reloaded = load_mission(folder / "saved.yaml");
  EXPECT_EQ(reloaded.risk_map, m.risk_map);
  EXPECT_EQ(reloaded.planning, m.planning);
}

}  // namespace
}  // namespace riskplan
