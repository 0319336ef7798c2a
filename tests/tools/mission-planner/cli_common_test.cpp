// The safe command-line boundary of mission-planner (tools/mission-planner/cli_common): numeric
// options refuse negatives, non-digits, NaN and infinities naming the option; every exception
// becomes a documented exit code (2 for riskplan::Error and out of memory, 70 for anything
// else), never a signal; risk gates fail safe on a non-finite risk.

#include "cli_common.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <new>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "cli_test_support.hpp"
#include "riskplan/core/error.hpp"

namespace riskplan::test {
namespace {

using cli::Domain;

// ---- the parsers behind every numeric option -------------------------------------------------

TEST(CliNumbers, FiniteNumbersAreAcceptedAndEverythingElseRefused) {
  for (const char* ok : {"1", "1e-6", "+3", "-0.5", "0", "1.5E3", "2.2250738585072014e-308"})
    EXPECT_FALSE(cli::number_problem(ok, Domain::any)) << ok;
  for (const char* bad : {"nan", "NaN", "inf", "-inf", "infinity", "1e999", "-1e400", "0x10", "",
                          " 1", "1 ", "1,5", "abc", "1e", "--1", "++1"})
    EXPECT_TRUE(cli::number_problem(bad, Domain::any)) << bad;
  EXPECT_TRUE(cli::number_problem("0", Domain::positive));
  EXPECT_TRUE(cli::number_problem("-1e-9", Domain::non_negative));
  EXPECT_FALSE(cli::number_problem("0", Domain::non_negative));
  EXPECT_NE(cli::number_problem("1e999", Domain::any)->find("range of a double"),
            std::string::npos);
}

TEST(CliNumbers, WholeNumbersAreDigitsOnlyWithinTheirRange) {
  for (const char* ok : {"0", "7", "18446744073709551615"})
    EXPECT_FALSE(cli::whole_problem(ok, 0, UINT64_MAX)) << ok;
  for (const char* bad : {"-1", "+1", "1e3", "0x10", "1.0", "", " 1", "18446744073709551616",
                          "99999999999999999999999"})
    EXPECT_TRUE(cli::whole_problem(bad, 0, UINT64_MAX)) << bad;
  EXPECT_TRUE(cli::whole_problem("1025", 0, 1024));
  EXPECT_TRUE(cli::whole_problem("0", 1, 10));
  EXPECT_NE(cli::whole_problem("-1", 0, 1024)->find("from 0 to 1024"), std::string::npos);
}

// ---- the exception boundary ------------------------------------------------------------------

int guarded(const std::function<int()>& body, const std::string& stage = "testing") {
  cli::CommonOptions options;
  options.quiet = true;
  options.stage(stage);
  return cli::run_guarded(options, body);
}

TEST(CliBoundary, EveryExceptionBecomesADocumentedExitCode) {
  EXPECT_EQ(guarded([] { return 0; }), cli::kOk);
  EXPECT_EQ(guarded([] { return 3; }), cli::kNoSolution);
  EXPECT_EQ(guarded([]() -> int { throw InputError("--x: bad"); }), cli::kBadInput);
  EXPECT_EQ(guarded([]() -> int { throw FileError("f: bad"); }), cli::kBadInput);
  EXPECT_EQ(guarded([]() -> int { throw std::bad_alloc(); }), cli::kBadInput);
  EXPECT_EQ(guarded([]() -> int { throw std::length_error("vector::reserve"); }), cli::kBadInput);
  EXPECT_EQ(guarded([]() -> int { throw std::out_of_range("json number overflow"); }),
            cli::kInternalError);
  // nlohmann's out_of_range.406 ("number overflow"), where no reader turned it into FileError.
  EXPECT_EQ(guarded([] { return static_cast<int>(nlohmann::json::parse("[1e999]").size()); }),
            cli::kInternalError);
  EXPECT_EQ(guarded([]() -> int { throw 42; }), cli::kInternalError);
}

TEST(CliBoundary, OutOfMemoryNamesTheStageAndJsonCarriesTheExitCode) {
  cli::CommonOptions options;
  options.json = true;
  options.stage("building the risk map");
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  const int code = cli::run_guarded(options, []() -> int { throw std::bad_alloc(); });
  const std::string out = testing::internal::GetCapturedStdout();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, cli::kBadInput);
  EXPECT_NE(err.find("out of memory while building the risk map"), std::string::npos) << err;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j.at("valid"), false);
  EXPECT_EQ(j.at("exit_code"), 2);
}

TEST(CliBoundary, AnUnexpectedExceptionIsAnInternalErrorWithItsMessage) {
  cli::CommonOptions options;
  options.stage("reading the route");
  testing::internal::CaptureStderr();
  const int code = cli::run_guarded(options, []() -> int { throw std::logic_error("bug here"); });
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 70);
  EXPECT_NE(err.find("internal error while reading the route: bug here"), std::string::npos) << err;
}

TEST(CliGates, ANonFiniteRiskNeverPassesAGate) {
  const cli::Limit limit{1e-6, "1e-6"};
  EXPECT_TRUE(cli::within_limit(1e-7, limit, "--max-risk", "evaluating C"));
  EXPECT_TRUE(cli::within_limit(1e-6, limit, "--max-risk", "evaluating C"));
  EXPECT_FALSE(cli::within_limit(2e-6, limit, "--max-risk", "evaluating C"));
  for (double bad : {NAN, INFINITY, -INFINITY}) {
    try {
      cli::within_limit(bad, limit, "--max-risk", "evaluating C");
      ADD_FAILURE() << "a non-finite risk passed the gate";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("evaluating C"), std::string::npos) << what;
      EXPECT_NE(what.find("--max-risk 1e-6"), std::string::npos) << what;  // as written
    }
  }
  EXPECT_THROW(cli::require_finite_result(NAN, "risk", "stage"), InputError);
  EXPECT_NO_THROW(cli::require_finite_result(0.0, "risk", "stage"));
}

// 10^12 draws need hundreds of terabytes: refused with exit 2 naming --samples (by the memory
// budget, or by the boundary's "out of memory while drawing ... (--samples)"), never an abort.
// The address space is capped at 8 GB so the test cannot exhaust the machine either way.
TEST(CliBoundary, ASampleCountBeyondMemoryIsBadInputNamingTheOption) {
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer reserves terabytes of address space at start, so prlimit --as kills it
  // before main: the boundary this test checks is the Release build's.
  GTEST_SKIP() << "prlimit --as is not meaningful under AddressSanitizer";
#endif
  const auto r = run_command("cd " + shell_quote(source_dir().string()) +
                             " && prlimit --as=8000000000 " + shell_quote(MISSION_PLANNER_EXE) +
                             " descent ballistic --vehicle Talon --altitude-m 100 --samples "
                             "1000000000000");
  EXPECT_TRUE(exited_normally(r)) << r.exit_code;
  EXPECT_EQ(r.exit_code, 2) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("--samples"), std::string::npos) << r.stderr_text;
}

// ---- end to end: the cases of issue 13 -------------------------------------------------------

void expect_refused(const std::string& args, const std::vector<std::string>& fragments) {
  const auto r = run_planner(args);
  EXPECT_TRUE(exited_normally(r)) << args << ": exit " << r.exit_code;
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.stderr_text;
  for (const std::string& f : fragments)
    EXPECT_NE(r.stderr_text.find(f), std::string::npos) << args << ": no '" << f << "' in\n"
                                                        << r.stderr_text;
}

TEST(CliOptions, NegativeOrNonDigitCountsAreRefusedNamingTheOption) {
  expect_refused("descent ballistic --vehicle Talon --altitude-m 100 --samples -1",
                 {"--samples", "'-1'"});
  expect_refused("descent ballistic --vehicle Talon --altitude-m 100 --samples 1e12",
                 {"--samples", "1e12"});
  expect_refused("descent ballistic --vehicle Talon --altitude-m 100 --seed -1",
                 {"--seed", "'-1'"});
  expect_refused("check missions/examples/coastal_town.yaml --threads -1", {"--threads"});
  expect_refused("check missions/examples/coastal_town.yaml --threads 2000", {"--threads"});
  expect_refused("evaluate missions/examples/coastal_town.yaml --method sif --samples -5",
                 {"--samples"});
  expect_refused("evaluate missions/examples/coastal_town.yaml --png-size 1e3", {"--png-size"});
  expect_refused("plan missions/examples/coastal_town.yaml --nlp-iterations -1",
                 {"--nlp-iterations"});
}

TEST(CliOptions, NanAndInfinitiesAreRefusedByEveryFloatingOption) {
  const std::string m = "missions/examples/coastal_town.yaml";
  const TempDir dir;
  const std::string never = shell_quote((dir / "never").string());
  expect_refused("evaluate " + m + " --max-risk nan", {"--max-risk", "'nan'"});
  expect_refused("evaluate " + m + " --max-risk inf", {"--max-risk", "'inf'"});
  expect_refused("evaluate " + m + " --max-risk 1e999", {"--max-risk", "range of a double"});
  expect_refused("evaluate " + m + " --sigma-h nan", {"--sigma-h"});
  expect_refused("map " + m + " --out " + never + " --cell-m nan", {"--cell-m"});
  expect_refused("plan " + m + " --max-risk nan", {"--max-risk"});
  expect_refused("plan " + m + " --lambda inf", {"--lambda"});
  expect_refused("plan " + m + " --risk-budget nan", {"--risk-budget"});
  expect_refused("export " + m + " --trajectory C --to csv " + never + " --sample-step-m nan",
                 {"--sample-step-m"});
  expect_refused("descent ballistic --vehicle Talon --altitude-m 100 --mass-kg nan", {"--mass-kg"});
  expect_refused("descent ballistic --vehicle Talon --altitude-m 100 --gravity-mps2 inf",
                 {"--gravity-mps2"});
  expect_refused("descent ballistic --vehicle Talon --altitude-m nan", {"--altitude-m"});
  EXPECT_FALSE(std::filesystem::exists(dir / "never"));
}

TEST(CliOptions, ALimitIsEchoedAsWritten) {
  const auto r =
      run_planner("evaluate missions/examples/coastal_town.yaml --trajectory C --max-risk 1e-12");
  EXPECT_EQ(r.exit_code, 1) << r.stderr_text;
  EXPECT_NE(r.stdout_text.find("above --max-risk 1e-12\n"), std::string::npos) << r.stdout_text;
}

TEST(CliOptions, HelpDocumentsTheExitCodes) {
  for (const char* command : {"--help", "evaluate --help", "map --help", "descent --help"}) {
    const auto r = run_planner(command);
    EXPECT_EQ(r.exit_code, 0) << command;
    EXPECT_NE(r.stdout_text.find("Exit codes:"), std::string::npos) << command;
    EXPECT_NE(r.stdout_text.find("70  internal error"), std::string::npos) << command;
  }
}

TEST(CliImport, APlanHoldingAnOverflowingNumberIsRefusedNotAborted) {
  TempDir dir;
  const auto route = dir / "big.plan";
  write_text(route, R"({"fileType": "Plan", "version": 1, "mission": {"plannedHomePosition":
    [55.0, 10.0, 1e999], "items": []}})");
  const std::string before = read_text(route);
  const auto out = dir / "out.yaml";
  const auto r =
      run_planner("import missions/examples/coastal_town.yaml " + shell_quote(route.string()) +
                  " --name X --out " + shell_quote(out.string()));
  EXPECT_TRUE(exited_normally(r)) << r.exit_code;
  EXPECT_EQ(r.exit_code, 2) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("big.plan"), std::string::npos) << r.stderr_text;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(read_text(route), before);
}

}  // namespace
}  // namespace riskplan::test
