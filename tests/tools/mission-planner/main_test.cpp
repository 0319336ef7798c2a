#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <string>
#include <utility>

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

// With --json, a refusal by the command line itself (a missing argument, an unknown flag) is the
// one JSON object on stdout too, as bad input found later is: before, stdout stayed empty.
TEST(MissionPlannerMain, ACommandLineRefusedUnderJsonIsOneJsonObject) {
  for (const auto& [args, named] :
       {std::pair<std::string, std::string>{"evaluate --json", "mission"},
        {"plan missions/examples/coastal_town.yaml --json --bogus 1", "--bogus"},
        {"descent --json --vehicle Talon", "model"}}) {
    const auto r = run_planner(args);
    EXPECT_EQ(r.exit_code, 2) << args;
    const auto out = nlohmann::json::parse(r.stdout_text);
    EXPECT_EQ(out.at("valid"), false) << args;
    EXPECT_EQ(out.at("exit_code"), 2) << args;
    EXPECT_NE(out.at("error").get<std::string>().find(named), std::string::npos) << out;
    EXPECT_NE(r.stderr_text.find(named), std::string::npos) << r.stderr_text;  // as before
  }
  EXPECT_EQ(run_planner("evaluate").stdout_text, "");  // without --json, text on stderr only
}

}  // namespace
}  // namespace riskplan::test
