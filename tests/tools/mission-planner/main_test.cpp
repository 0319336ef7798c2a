#include <gtest/gtest.h>

#include "cli_test_support.hpp"

namespace riskplan::test {
namespace {

TEST(MissionPlannerMain, NoArgumentsPrintsUsageWithTheExampleCommand) {
  const auto r = run_planner("");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.stdout_text.find("Usage"), std::string::npos) << r.stdout_text;
  EXPECT_NE(r.stdout_text.find("missions/examples/coastal_town.yaml"), std::string::npos);
}

TEST(MissionPlannerMain, VersionPrintsTheVersion) {
  const auto r = run_planner("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.stdout_text.find("mission-planner 0."), std::string::npos) << r.stdout_text;
}

TEST(MissionPlannerMain, UnknownSubcommandIsBadInput) {
  const auto r = run_planner("fly-me-to-the-moon");
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace
}  // namespace riskplan::test
